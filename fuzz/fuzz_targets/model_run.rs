//! The model on any scenario the validators accept: arbitrary numbers for every field,
//! kept when `resolve` accepts them, then the run, the equilibrium (also side by side, as a
//! batch runs it) and the five-model comparison. Never a panic, a non-finite number in a
//! trajectory or summary, a run longer than its step bound, or an equilibrium side by side
//! that differs from the one run alone.
#![no_main]

use accel_profiles::catalogue::Catalogue;
use accel_profiles::http::scenario::{Limits, ScenarioRequest};
use accel_model::comparison::compare::compare;
use accel_model::dynamics::{equilibria, equilibrium, simulate};
use arbitrary::{Arbitrary, Unstructured};
use libfuzzer_sys::fuzz_target;
use serde_json::json;

const MAX_STEPS: usize = 5_000;

/// A number for a field: mostly within `[lo, hi]` (the validators' ranges, so that most
/// inputs reach the model), sometimes any f64 at all (to probe the validators' edges).
fn pick(u: &mut Unstructured<'_>, lo: f64, hi: f64) -> arbitrary::Result<f64> {
    if u.ratio(9, 10)? {
        let frac = f64::from(u.arbitrary::<u32>()?) / f64::from(u32::MAX);
        Ok(lo + (hi - lo) * frac)
    } else {
        u.arbitrary()
    }
}

#[derive(Debug)]
struct Input {
    power_kw: f64,
    efficiency: f64,
    mass_kg: f64,
    tractive_axle_fraction: f64,
    frontal_area_m2: f64,
    drag_coefficient: f64,
    grade_percent: f64,
    friction: f64,
    altitude_m: f64,
    gamma: f64,
    alpha: Option<f64>,
    dt_s: f64,
    initial_speed_kmh: f64,
    until: (u8, f64),
}

impl<'a> Arbitrary<'a> for Input {
    fn arbitrary(u: &mut Unstructured<'a>) -> arbitrary::Result<Self> {
        Ok(Self {
            power_kw: pick(u, 1.0, 1000.0)?,
            efficiency: pick(u, 0.0, 1.0)?,
            mass_kg: pick(u, 10.0, 100_000.0)?,
            tractive_axle_fraction: pick(u, 0.0, 1.0)?,
            frontal_area_m2: pick(u, 0.1, 20.0)?,
            drag_coefficient: pick(u, 0.0, 2.0)?,
            grade_percent: pick(u, -50.0, 50.0)?,
            friction: pick(u, 0.0, 1.5)?,
            altitude_m: pick(u, -500.0, 5000.0)?,
            gamma: pick(u, 0.0, 1.0)?,
            alpha: if u.arbitrary()? {
                Some(pick(u, 0.0, 1.0)?)
            } else {
                None
            },
            dt_s: pick(u, 0.001, 1.0)?,
            initial_speed_kmh: pick(u, 0.0, 300.0)?,
            until: (u.arbitrary()?, pick(u, 0.0, 10_000.0)?),
        })
    }
}

fn finite(name: &str, values: &[f64]) {
    assert!(values.iter().all(|v| v.is_finite()), "{name}: {values:?}");
}

fuzz_target!(|data: &[u8]| {
    let Ok(i) = Input::arbitrary(&mut Unstructured::new(data)) else {
        return;
    };
    let until = match i.until.0 % 4 {
        0 => json!({"time_s": i.until.1}),
        1 => json!({"distance_m": i.until.1}),
        2 => json!({"speed_kmh": i.until.1}),
        _ => json!({"equilibrium": {}}),
    };
    let mut driver = json!({"acceleration_factor": i.gamma});
    if let Some(a) = i.alpha {
        driver["smoothing_alpha"] = json!(a);
    }
    // serde_json refuses NaN and infinities as JSON; they are checked by the body parser.
    let Ok(body) = serde_json::to_value(json!({
        "vehicle": {"power_kw": i.power_kw, "efficiency": i.efficiency, "mass_kg": i.mass_kg,
            "tractive_axle_fraction": i.tractive_axle_fraction, "frontal_area_m2": i.frontal_area_m2,
            "drag_coefficient": i.drag_coefficient},
        "road": {"grade": {"kind": "constant", "grade_percent": i.grade_percent},
            "friction_coefficient": i.friction, "altitude_m": i.altitude_m},
        "driver": driver,
        "simulation": {"dt_s": i.dt_s, "initial_speed_kmh": i.initial_speed_kmh, "until": until},
    })) else {
        return;
    };
    let Ok(req) = serde_json::from_value::<ScenarioRequest>(body) else {
        return;
    };
    static CATALOGUE: std::sync::OnceLock<Catalogue> = std::sync::OnceLock::new();
    let catalogue = CATALOGUE.get_or_init(Catalogue::builtin);
    let Ok(resolved) = req.resolve(
        catalogue,
        Limits::new(MAX_STEPS),
        "",
    ) else {
        return;
    };
    let s = &resolved.scenario;
    if let Ok(run) = simulate(s) {
        let t = &run.trajectory;
        assert!(
            t.len() <= MAX_STEPS + 1 && !t.is_empty(),
            "{} rows",
            t.len()
        );
        finite("t_s", &t.t_s);
        finite("x_m", &t.x_m);
        finite("speed_mps", &t.speed_mps);
        finite("accel_mps2", &t.accel_mps2);
        assert!(t.speed_mps.iter().all(|&v| v >= 0.0));
        let m = &run.summary;
        finite(
            "summary",
            &[
                m.duration_s,
                m.distance_m,
                m.final_speed_mps,
                m.top_speed_mps,
            ],
        );
        assert_eq!(m.rows, t.len());
    }
    let criterion = resolved.criterion_or_default();
    let one = equilibrium(s, criterion);
    if let Ok(e) = &one {
        finite("equilibrium", &[e.speed_mps, e.time_s, e.distance_m]);
    }
    // Side by side, as a batch runs them (alone, and two at once): the very same result.
    // Compared as text, so that the same bits compare equal even where a value is NaN.
    let both = equilibria(&[(s, criterion), (s, criterion)]);
    for got in &both {
        assert_eq!(format!("{got:?}"), format!("{one:?}"));
    }
    if let Ok(c) = compare(s, criterion, None) {
        for m in &c.models {
            if let Some(k) = &m.trajectory {
                finite("comparison t_s", &k.t_s);
                // A closed form outside its domain may report non-finite accelerations
                // (written as null); the dynamics model never does.
                if m.model == "dynamics" {
                    finite("dynamics speed", &k.speed_mps);
                    finite("dynamics accel", &k.accel_mps2);
                }
            }
        }
    }
});
