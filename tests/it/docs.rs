//! The operator's documentation against the binary: every flag of `--help` has its row in
//! docs/operations.md's configuration table, with its environment variable and its default.

use accel_profiles::config::Config;
use clap::CommandFactory;

#[test]
fn every_flag_of_help_is_in_the_operations_guide_with_its_variable_and_default() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/operations.md");
    let doc = std::fs::read_to_string(path).unwrap();
    // The configuration section's table (other sections have tables of other tools' options).
    let rows: Vec<Vec<String>> = doc
        .lines()
        .skip_while(|l| *l != "## Configuration")
        .skip(1)
        .take_while(|l| !l.starts_with("## "))
        .filter(|l| l.starts_with("| `--"))
        .map(|l| l.split('|').map(|c| c.trim().to_owned()).collect())
        .collect();
    let command = Config::command();
    let mut checked = 0;
    for arg in command.get_arguments() {
        let Some(long) = arg.get_long() else { continue };
        if ["help", "version"].contains(&long) {
            continue;
        }
        let flag = format!("`--{long}`");
        let row = rows
            .iter()
            .find(|r| r.get(1) == Some(&flag))
            .unwrap_or_else(|| panic!("docs/operations.md has no row for {flag}"));
        let env = arg
            .get_env()
            .map(|e| format!("`{}`", e.to_string_lossy()))
            .unwrap_or_default();
        assert_eq!(row[2], env, "{flag}: its environment variable");
        let default: Vec<String> = arg
            .get_default_values()
            .iter()
            .map(|v| v.to_string_lossy().into_owned())
            .collect();
        if let [d] = default.as_slice() {
            // The table writes a default as the flag takes it (`text` quoted as code).
            assert!(
                row[3] == *d || row[3] == format!("`{d}`"),
                "{flag}: default {d} in --help, {} in the guide",
                row[3]
            );
        }
        checked += 1;
    }
    assert_eq!(
        checked,
        rows.len(),
        "a row of the guide is no flag of --help"
    );
    assert!(checked >= 22, "{checked} flags");
}
