//! The acceleration profile as Eclipse SUMO `<vType>` XML (`speedTable`, `maxAccelProfile`,
//! `desAccelProfile`, SUMO ≥ 1.23): one vType, or an `<additional>` of one per grade.

use std::fmt::Write as _;

use accel_model::energy_model::EnergyModel;
use accel_model::profile::AccelProfile;
use accel_model::units::mps_to_kmh;

/// The vType attributes this service sets for an electric car too (SUMO's energy model).
pub const RESERVED_ELECTRIC: [&str; 2] = ["emissionClass", "mass"];

/// The vType attributes this service sets; a caller's attributes may not set them.
pub const RESERVED: [&str; 7] = [
    "id",
    "accel",
    "maxSpeed",
    "speedTable",
    "maxAccelProfile",
    "desAccelProfile",
    "carFollowModel",
];

/// SUMO's car-following models.
pub const CAR_FOLLOW_MODELS: [&str; 17] = [
    "Krauss",
    "KraussOrig1",
    "KraussPS",
    "KraussX",
    "SmartSK",
    "Daniel1",
    "IDM",
    "IDMM",
    "EIDM",
    "PWagner2009",
    "BKerner",
    "Wiedemann",
    "W99",
    "Rail",
    "ACC",
    "CACC",
    "CC",
];

/// Whether `name` may be written as an XML attribute name here (a letter or `_`, then
/// letters, digits, `_ . : -`; at most 64 characters).
pub fn is_attribute_name(name: &str) -> bool {
    name.len() <= 64
        && name
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_.:-".contains(c))
}

/// Whether `id` may be a vType id: 1–64 characters without white space or XML markup.
pub fn is_vtype_id(id: &str) -> bool {
    !(id.is_empty()
        || id.chars().count() > 64
        || id
            .chars()
            .any(|c| c.is_whitespace() || "<>&\"'".contains(c)))
}

/// One vType: the profile on one constant grade and what produced it.
#[derive(Debug, Clone, Copy)]
pub struct VType<'a> {
    /// The grade, percent.
    pub grade_percent: f64,
    /// The catalogue id of the vehicle, if any.
    pub vehicle_id: Option<&'a str>,
    /// The vehicle's name, if any.
    pub vehicle_name: Option<&'a str>,
    /// Tyre–pavement friction μ.
    pub friction_coefficient: f64,
    /// Altitude coefficient `C_h`.
    pub altitude_coefficient: f64,
    /// Driver factor γ (Eq 33): `desAccelProfile` is γ times the maximum.
    pub acceleration_factor: f64,
    /// The maximum acceleration against speed.
    pub profile: &'a AccelProfile,
    /// A sentence to add to the comment (how the profile was adjusted), if any.
    pub note: Option<&'a str>,
    /// An electric car's parameters of SUMO's energy model (`emissionClass="MMPEVEM"`, its
    /// `mass` and a `<param>` each), if any.
    pub energy: Option<&'a EnergyModel>,
}

/// How the vTypes are written.
#[derive(Debug, Clone, Copy)]
pub struct VTypeOptions<'a> {
    /// The vType id (with several, each gets `_grade{g}` after it).
    pub base_id: &'a str,
    /// `carFollowModel`, one of [`CAR_FOLLOW_MODELS`].
    pub car_follow_model: &'a str,
    /// The step of `speedTable`, m/s.
    pub speed_step_mps: f64,
    /// Further attributes, names checked by [`is_attribute_name`], values as text.
    pub attributes: &'a [(String, String)],
    /// An `<additional>` of several vTypes (ids with the grade) rather than one.
    pub several: bool,
}

/// Whether XML 1.0 allows `c` in a document at all (§2.2 `Char`): not the C0 controls but
/// tab, line feed and carriage return, and not U+FFFE, U+FFFF. (Surrogates cannot occur in a
/// Rust `str`.)
pub fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r') || (c >= ' ' && c != '\u{FFFE}' && c != '\u{FFFF}')
}

/// Text safe inside a double-quoted XML attribute value: `&`, `<`, `>`, `"` and `'` as
/// entities; tab, line feed and carriage return as character references (a parser would
/// otherwise normalise them to spaces, XML 1.0 §3.3.3); a character XML cannot carry at all
/// (a C0 control, U+FFFE, U+FFFF) as U+FFFD. Whatever `s` is, the result cannot end the
/// attribute or start markup, and it reads back as `s` where `s` is representable.
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c if !is_xml_char(c) => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// Text that may stand inside `<!-- … -->` (XML 1.0 §2.5): characters XML cannot carry as
/// U+FFFD, `<` `>` `&` `"` `'` escaped for readers that look for markup, no `--` anywhere (each
/// second hyphen of a pair becomes `‐`, U+2010), and no `-` at the end (it would make `--->`).
pub fn comment_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '-' if out.ends_with('-') => out.push('\u{2010}'),
            c if !is_xml_char(c) => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    if out.ends_with('-') {
        out.pop();
        out.push('\u{2010}');
    }
    out
}

fn list(values: impl Iterator<Item = f64>) -> String {
    let mut out = String::new();
    for (i, v) in values.enumerate() {
        if i > 0 {
            out.push(' ');
        }
        // Six decimals: far below SUMO's own float precision of its tables.
        let _ = write!(out, "{}", (v * 1e6).round() / 1e6);
    }
    out
}

fn grade_label(g: f64) -> String {
    let r = (g * 1e6).round() / 1e6;
    format!("{r}")
}

/// The XML document: a declaration, then one `<vType>` (or an `<additional>` of several),
/// each after a comment that says what produced it.
pub fn write_vtypes(options: &VTypeOptions<'_>, vtypes: &[VType<'_>]) -> String {
    let several = options.several;
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    if several {
        out.push_str("<additional>\n");
    }
    for v in vtypes {
        let indent = if several { "    " } else { "" };
        let id = if several {
            format!("{}_grade{}", options.base_id, grade_label(v.grade_percent))
        } else {
            options.base_id.to_owned()
        };
        write_vtype(&mut out, indent, &id, None, v, options);
    }
    if several {
        out.push_str("</additional>\n");
    }
    out
}

/// One member of a `<vTypeDistribution>`: its vType id, its probability and its vType.
#[derive(Debug, Clone, Copy)]
pub struct Member<'a> {
    /// The vType id (checked by [`is_vtype_id`]).
    pub id: &'a str,
    /// Its weight in the distribution (> 0; SUMO normalises the weights).
    pub probability: f64,
    /// The profile and what produced it.
    pub vtype: VType<'a>,
}

/// An `<additional>` with one `<vTypeDistribution id="…">` of the members, each a `<vType>`
/// with its `probability` (SUMO draws a vehicle's type from them in proportion).
pub fn write_distribution(
    options: &VTypeOptions<'_>,
    distribution_id: &str,
    members: &[Member<'_>],
) -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<additional>\n");
    let _ = writeln!(
        out,
        "    <vTypeDistribution id=\"{}\">",
        xml_escape(distribution_id)
    );
    for m in members {
        write_vtype(
            &mut out,
            "        ",
            m.id,
            Some(m.probability),
            &m.vtype,
            options,
        );
    }
    out.push_str("    </vTypeDistribution>\n</additional>\n");
    out
}

/// One `<vType>` after its comment, at `indent`.
fn write_vtype(
    out: &mut String,
    indent: &str,
    id: &str,
    probability: Option<f64>,
    v: &VType<'_>,
    options: &VTypeOptions<'_>,
) {
    let p = v.profile;
    let g = v.grade_percent;
    let gamma = v.acceleration_factor;
    let mut comment = format!(
        "generated by accel-profiles {}: the Rakha-Lucic vehicle dynamics model (Rakha, Snare and Dion 2004, Eq 20, 26, 29), vehicle {} ({}), grade {} %, friction {}, altitude coefficient {}, driver factor {}. maxAccelProfile is the maximum acceleration against speed on this grade, clipped at 0 and ending at the equilibrium speed {:.4} m/s ({:.3} km/h); desAccelProfile is it times the driver factor; speedTable every {} m/s with the friction/power crossover{}. Krauss and IDM apply the profile and add nothing for slope: use this vType on {} % roads only. KraussPS subtracts g sin(theta) itself: give it the 0 % profile. EIDM deviates unless its own terms are switched off.",
        env!("CARGO_PKG_VERSION"),
        v.vehicle_id.unwrap_or("inline"),
        v.vehicle_name.unwrap_or("inline vehicle"),
        grade_label(g),
        v.friction_coefficient,
        v.altitude_coefficient,
        gamma,
        p.equilibrium_speed_mps,
        mps_to_kmh(p.equilibrium_speed_mps),
        options.speed_step_mps,
        p.crossover_speed_mps.map_or_else(|| " (none below the equilibrium speed)".to_owned(), |c| format!(" at {c:.4} m/s")),
        grade_label(g),
    );
    if let Some(note) = v.note {
        comment.push(' ');
        comment.push_str(note);
    }
    if v.energy.is_some() {
        comment.push_str(" Electric: no gearbox, so no shift factor; maxSpeed is the drive's limit. The profile is the model's acceleration at the fastest mean speed of a 0.1 s step from each speed, 0.1 % under it, so that SUMO's electric energy model (MMPEVEM, whose parameters follow from the same vehicle) never sees a step beyond the motor's torque or power: step at 0.1 s or finer.");
    }
    let max_accel = p.accel_mps2.iter().copied().fold(0.0, f64::max);
    let _ = writeln!(out, "{indent}<!-- {} -->", comment_text(&comment));
    let _ = write!(out, "{indent}<vType id=\"{}\"", xml_escape(id));
    if let Some(w) = probability {
        let _ = write!(out, " probability=\"{w}\"");
    }
    if let Some(e) = v.energy {
        let _ = write!(
            out,
            " emissionClass=\"MMPEVEM\" mass=\"{}\"",
            (e.mass_kg * 1e6).round() / 1e6
        );
    }
    let _ = write!(
        out,
        " accel=\"{}\" maxSpeed=\"{}\" carFollowModel=\"{}\"",
        (max_accel * 1e6).ceil() / 1e6,
        (p.equilibrium_speed_mps * 1e6).round() / 1e6,
        options.car_follow_model
    );
    for (k, v) in options.attributes {
        let _ = write!(out, " {k}=\"{}\"", xml_escape(v));
    }
    let _ = write!(
        out,
        " speedTable=\"{}\" maxAccelProfile=\"{}\" desAccelProfile=\"{}\"",
        list(p.speed_mps.iter().copied()),
        list(p.accel_mps2.iter().copied()),
        list(p.accel_mps2.iter().map(|a| a * gamma)),
    );
    match v.energy {
        None => out.push_str("/>\n"),
        Some(e) => {
            out.push_str(">\n");
            for (key, value) in e.params() {
                let _ = writeln!(
                    out,
                    "{indent}    <param key=\"{key}\" value=\"{}\"/>",
                    xml_escape(&value)
                );
            }
            let _ = writeln!(out, "{indent}</vType>");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn profile() -> AccelProfile {
        AccelProfile {
            speed_mps: vec![0.0, 0.5, 1.0],
            accel_mps2: vec![2.0, 1.0, 0.0],
            equilibrium_speed_mps: 1.0,
            crossover_speed_mps: None,
        }
    }

    /// The document with one caller-given attribute and vehicle name.
    fn document(name: &str, value: &str) -> String {
        let p = profile();
        let attributes = vec![("note".to_owned(), value.to_owned())];
        let options = VTypeOptions {
            base_id: "v",
            car_follow_model: "Krauss",
            speed_step_mps: 0.5,
            attributes: &attributes,
            several: false,
        };
        let v = VType {
            grade_percent: 0.0,
            vehicle_id: None,
            vehicle_name: Some(name),
            friction_coefficient: 0.6,
            altitude_coefficient: 1.0,
            acceleration_factor: 1.0,
            profile: &p,
            note: None,
            energy: None,
        };
        write_vtypes(&options, &[v])
    }

    /// What an XML parser reads of `s` after [`xml_escape`]: `s` with the characters XML
    /// cannot carry as U+FFFD.
    fn representable(s: &str) -> String {
        s.chars()
            .map(|c| if is_xml_char(c) { c } else { '\u{FFFD}' })
            .collect()
    }

    fn check(name: &str, value: &str) {
        let xml = document(name, value);
        let doc = roxmltree::Document::parse(&xml).unwrap_or_else(|e| panic!("{e} in {xml}"));
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "vType", "{xml}");
        // Exactly one element: nothing broke out of the attribute or the comment.
        assert_eq!(
            doc.descendants().filter(|n| n.is_element()).count(),
            1,
            "{xml}"
        );
        assert_eq!(
            root.attribute("note"),
            Some(representable(value).as_str()),
            "{xml}"
        );
        assert_eq!(root.attribute("id"), Some("v"));
        assert_eq!(root.attributes().count(), 8, "{xml}");
        let comments: Vec<&str> = doc
            .descendants()
            .filter(|n| n.is_comment())
            .filter_map(|n| n.text())
            .collect();
        assert_eq!(comments.len(), 1);
        assert!(!comments[0].contains("--") && comments[0].contains("Rakha-Lucic"));
    }

    #[test]
    fn hostile_attribute_values_and_names_stay_inside() {
        for s in [
            "\"/><vType id=\"evil\" accel=\"99",
            "' onload='x",
            "<!-- a --> <b>&amp;</b>",
            "a & b && c; &#x41; &unknown;",
            "--",
            "---",
            "----->",
            "end-",
            "-",
            "tab\tnew\nline\rreturn",
            "nul\u{0}bell\u{7}esc\u{1b}del\u{7f}",
            "\u{FFFE}\u{FFFF}",
            "]]> <![CDATA[ x ]]>",
            "é ü 中文 🚗",
            "",
        ] {
            check(s, s);
        }
    }

    proptest! {
        #[test]
        fn any_text_stays_inside(name in any::<String>(), value in any::<String>()) {
            check(&name, &value);
        }

        #[test]
        fn markup_heavy_text_stays_inside(
            name in "[-<>&\"'!\\[\\] \t\n\r\u{0}-\u{1f}a]{0,40}",
            value in "[-<>&\"'!\\[\\] \t\n\r\u{0}-\u{1f}a]{0,40}",
        ) {
            check(&name, &value);
        }
    }
}
