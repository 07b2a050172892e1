//! The words of a fleet table (docs/model.md §11): the cells that name a drive, a body, a
//! fuel and a transmission, and the gear ratios as brochures and the development table write
//! them. Each reader takes the cell as written (case folded by the caller) and says, when it
//! refuses it, which words it takes.

use crate::dynamics::extended::DrivenAxle;
use crate::specs::{Body, Fuel, Transmission};

/// Most gears a gearbox of the table may have.
pub const MAX_GEARS: usize = 12;

/// `front`/`fwd`, `rear`/`rwd`, `front+rear`/`all`/`awd`/`4wd`.
///
/// # Errors
/// The rule, with the word, for any other word.
pub fn driven_axle(word: &str) -> Result<DrivenAxle, String> {
    match word {
        "front" | "fwd" => Ok(DrivenAxle::Front),
        "rear" | "rwd" => Ok(DrivenAxle::Rear),
        "front+rear" | "all" | "awd" | "4wd" => Ok(DrivenAxle::All),
        _ => Err(format!("must be front, rear or front+rear (got {word:?})")),
    }
}

/// The body types of the table, with their common other names (`saloon`, `estate`, …).
///
/// # Errors
/// The rule, with the word, for any other word.
pub fn body(word: &str) -> Result<Body, String> {
    match word {
        "hatchback" => Ok(Body::Hatchback),
        "sedan" | "saloon" => Ok(Body::Sedan),
        "stationwagon" | "estate" | "wagon" => Ok(Body::Stationwagon),
        "suv" | "crossover" | "suv/crossover" => Ok(Body::SuvCrossover),
        "mpv" | "van" => Ok(Body::Mpv),
        "cabriolet" | "convertible" | "roadster" => Ok(Body::Cabriolet),
        "coupe" | "coupé" | "coup?" => Ok(Body::Coupe),
        _ => Err(format!(
            "must be hatchback, sedan, stationwagon, suv/crossover, mpv, cabriolet or coupe (got {word:?})"
        )),
    }
}

/// `petrol`/`gasoline` (also when not given) or `diesel`.
///
/// # Errors
/// The rule, with the word, for any other word.
pub fn fuel(word: Option<&str>) -> Result<Fuel, String> {
    match word {
        None | Some("petrol" | "gasoline") => Ok(Fuel::Petrol),
        Some("diesel") => Ok(Fuel::Diesel),
        Some(f) => Err(format!("must be petrol or diesel (got {f:?})")),
    }
}

/// `manual` (also when not given) or `automatic`/`auto`.
///
/// # Errors
/// The rule, with the word, for any other word.
pub fn transmission(word: Option<&str>) -> Result<Transmission, String> {
    match word {
        None | Some("manual") => Ok(Transmission::Manual),
        Some("automatic" | "auto") => Ok(Transmission::Automatic),
        Some(t) => Err(format!("must be manual or automatic (got {t:?})")),
    }
}

/// `yes`/`true`/`1` (turbocharged or supercharged) or `no`/`false`/`0` (also when not given).
///
/// ```
/// use accel_model::vocabulary::turbo;
/// assert_eq!(turbo(Some("yes")), Ok(true));
/// assert_eq!(turbo(None), Ok(false));
/// assert!(turbo(Some("twin")).is_err());
/// ```
///
/// # Errors
/// The rule, with the word, for any other word.
pub fn turbo(word: Option<&str>) -> Result<bool, String> {
    match word {
        Some("yes" | "true" | "1") => Ok(true),
        None | Some("no" | "false" | "0") => Ok(false),
        Some(w) => Err(format!("must be yes or no (got {w:?})")),
    }
}

/// `[4.1- 2.16- 1.34]` (the development table's form), `4.1 2.16 1.34` or `4.1;2.16;1.34`:
/// 1 to [`MAX_GEARS`] positive ratios, first gear first.
///
/// ```
/// use accel_model::vocabulary::gear_ratios;
/// assert_eq!(gear_ratios("[3.55- 1.9- 1.31]"), Ok(vec![3.55, 1.9, 1.31]));
/// assert!(gear_ratios("[3.55- 0]").is_err());
/// ```
///
/// # Errors
/// The rule, with the cell, for anything else.
pub fn gear_ratios(cell: &str) -> Result<Vec<f64>, String> {
    let inner = cell.trim().trim_start_matches('[').trim_end_matches(']');
    let parsed: Option<Vec<f64>> = inner
        .split(|c: char| c == '-' || c == ';' || c == '|' || c.is_whitespace())
        .filter(|p| !p.is_empty())
        .map(str::parse::<f64>)
        .collect::<Result<_, _>>()
        .ok();
    parsed
        .filter(|v| (1..=MAX_GEARS).contains(&v.len()))
        .filter(|v| v.iter().all(|&g| g.is_finite() && g > 0.0))
        .ok_or_else(|| {
            format!("must be 1 to 12 positive ratios, first gear first, as [4.1- 2.16- …] or space-separated (got {cell:?})")
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_word_of_the_table_is_read_and_others_are_refused_with_the_word() {
        assert_eq!(driven_axle("4wd"), Ok(DrivenAxle::All));
        assert_eq!(body("estate"), Ok(Body::Stationwagon));
        assert_eq!(fuel(None), Ok(Fuel::Petrol));
        assert_eq!(transmission(Some("auto")), Ok(Transmission::Automatic));
        assert_eq!(
            driven_axle("both"),
            Err("must be front, rear or front+rear (got \"both\")".to_owned())
        );
        assert!(fuel(Some("lpg")).unwrap_err().contains("\"lpg\""));
        assert_eq!(
            gear_ratios("4.1;2.16 1.34|1"),
            Ok(vec![4.1, 2.16, 1.34, 1.0])
        );
        assert!(gear_ratios(&"1 ".repeat(13)).is_err());
        assert!(gear_ratios("[]").is_err());
    }
}
