//! The model against numbers with a source: docs/model.md §9 (the paper's Intrepid), closed forms
//! and identities between models, and properties for every valid input.

use accel_model::comparison::polynomial::{Polynomial, PolynomialInputs};
use accel_model::comparison::searle::Searle;
use accel_model::dynamics::grade::GradeProfile;
use accel_model::dynamics::road::{Road, RoadSpec};
use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
use accel_model::dynamics::{
    equilibrium, equilibrium_speed_mps, forces, simulate, Driver, EquilibriumCriterion, Limit,
    Scenario, Simulation, StopCondition, StopReason,
};
use accel_model::ModelError;
use approx::assert_relative_eq;
use proptest::prelude::*;

fn vehicle(id: &str) -> Vehicle {
    accel_model::table1::vehicle(id).unwrap()
}

fn road(grade: GradeProfile, ch: f64) -> Road {
    Road::new(RoadSpec {
        altitude_coefficient: ch,
        ..RoadSpec::with_grade(grade)
    })
    .unwrap()
}

fn scenario(v: Vehicle, road: Road, until: StopCondition) -> Scenario {
    Scenario::new(
        v,
        road,
        Driver::default(),
        Simulation::new(0.1, 0.0, until, 1_000_000).unwrap(),
    )
}

fn to_equilibrium() -> StopCondition {
    StopCondition::Equilibrium(EquilibriumCriterion::default())
}

#[test]
fn intrepid_flat_road_equilibrium_speeds_of_model_md_9() {
    // docs/model.md §9: 195.7 km/h with C_h = 0.95, 192.8 km/h with C_h = 1.0.
    let v = vehicle("dodge-intrepid-1995");
    let uf95 = equilibrium_speed_mps(&v, &road(GradeProfile::flat(), 0.95), 0.0).unwrap() * 3.6;
    let uf100 = equilibrium_speed_mps(&v, &road(GradeProfile::flat(), 1.0), 0.0).unwrap() * 3.6;
    assert!((uf95 - 195.7).abs() < 0.05, "{uf95}");
    assert!((uf100 - 192.8).abs() < 0.05, "{uf100}");
}

#[test]
fn tractive_force_equals_resistance_at_the_equilibrium() {
    for id in [
        "geo-metro-1996",
        "dodge-intrepid-1995",
        "chevrolet-blazer-1995",
    ] {
        let v = vehicle(id);
        for grade in [-0.02, 0.0, 0.03, 0.08] {
            let r = road(GradeProfile::Constant(grade), 0.95);
            let uf = equilibrium_speed_mps(&v, &r, grade).unwrap();
            let f = forces(&v, &r, uf, grade);
            assert!(
                f.net_n().abs() < 1e-6 * f.tractive_n,
                "{id} {grade}: F − R = {}",
                f.net_n()
            );
            // Just below it the vehicle still accelerates, just above it decelerates.
            assert!(forces(&v, &r, uf * 0.999, grade).net_n() > 0.0);
            assert!(forces(&v, &r, uf * 1.001, grade).net_n() < 0.0);
        }
    }
}

#[test]
fn intrepid_on_the_smart_road_as_in_model_md_9() {
    // Eq 34 to 1600 m then 2.608 %, C_h = 1.0, β = γ = 1, no smoothing, Δt = 0.1 s:
    // u_f = 169.09 km/h, equilibrium at about 151.3 s and 5999 m with the default criterion.
    let s = scenario(
        vehicle("dodge-intrepid-1995"),
        road(GradeProfile::smart_road(), 1.0),
        to_equilibrium(),
    );
    let e = equilibrium(&s, EquilibriumCriterion::default()).unwrap();
    assert!(
        (e.speed_mps * 3.6 - 169.09).abs() < 0.01,
        "{}",
        e.speed_mps * 3.6
    );
    assert!((e.time_s - 151.3).abs() < 0.25, "{}", e.time_s);
    assert!((e.distance_m - 5999.0).abs() < 10.0, "{}", e.distance_m);
    // The paper's own (169 km/h, 5994 m, 152 s) are within a step and a few metres of these.
    assert!((e.time_s - 152.0).abs() < 1.0 && (e.distance_m - 5994.0).abs() < 15.0);
}

#[test]
fn magnitudes_of_model_md_9_on_the_smart_road() {
    // S-10 (printed power) about 159 km/h at 1600 m, the Intrepid about 148 km/h; the
    // Intrepid's friction-limited start about 2.5 m/s² (C_h = 0.95, the paper's).
    let at_1600 = |id: &str| {
        let run = simulate(&scenario(
            vehicle(id),
            road(GradeProfile::smart_road(), 0.95),
            StopCondition::Distance { x_m: 1600.0 },
        ))
        .unwrap();
        (
            run.trajectory.speed_mps.last().unwrap() * 3.6,
            run.trajectory.accel_mps2[0],
            run.trajectory.limit[0],
        )
    };
    let (s10, _, _) = at_1600("chevrolet-s10-1995");
    let (intrepid, a0, limit) = at_1600("dodge-intrepid-1995");
    assert!((s10 - 159.0).abs() < 1.5, "{s10}");
    assert!((intrepid - 148.0).abs() < 1.5, "{intrepid}");
    assert!((a0 - 2.5).abs() < 0.05 && limit == Limit::Friction, "{a0}");
}

#[test]
fn first_step_is_the_hand_calculation_of_eq_24_25() {
    // Intrepid, flat, C_h = 1, from rest: F = 9.8066·0.535·2040·0.6 = 6421.754 N,
    // R = 9.8066·2040·1.25e−3·4.575 = 114.405 N, a_1 = 6307.349/2040 = 3.09184 m/s²,
    // v_1 = 0.309184 m/s, x_1 = 0.0309184 m (Eq 25 uses the new speed).
    let run = simulate(&scenario(
        vehicle("dodge-intrepid-1995"),
        Road::flat(),
        StopCondition::Time { t_s: 0.2 },
    ))
    .unwrap();
    let f = 9.8066 * 0.535 * 2040.0 * 0.6;
    let r = 9.8066 * 2040.0 * 1.25e-3 * 4.575;
    let a1 = (f - r) / 2040.0;
    assert_relative_eq!(run.trajectory.accel_mps2[0], a1, max_relative = 1e-12);
    assert_relative_eq!(run.trajectory.speed_mps[1], a1 * 0.1, max_relative = 1e-12);
    assert_relative_eq!(run.trajectory.x_m[1], a1 * 0.1 * 0.1, max_relative = 1e-12);
    assert_eq!(run.trajectory.len(), 3);
    assert_eq!(run.summary.stop, StopReason::Time);
}

#[test]
fn searle_identity_with_the_dynamics_model() {
    // No resistance, no friction limit, β = γ = 1: constant power, i.e. Searle with η_a = η
    // and k = η·P/M (docs/model.md §5). From 5 m/s, the error shrinks as Δt → 0 (first order).
    let v = Vehicle::new(VehicleSpec {
        power_kw: 120.1,
        efficiency: 0.68,
        mass_kg: 2040.0,
        tractive_axle_fraction: 1.0,
        frontal_area_m2: 1e-12,
        drag_coefficient: 1e-12,
        power_factor: PowerFactor::FULL,
    })
    .unwrap();
    let r = Road::new(RoadSpec {
        friction_coefficient: 1.5,
        rolling_cr: 0.0,
        ..RoadSpec::with_grade(GradeProfile::flat())
    })
    .unwrap();
    let searle = Searle::new(Searle::k_from_power(0.68, 120.1, 2040.0), 18.0 / 3.6).unwrap();
    let (_, u_exact, _) = searle.at(30.0);
    let mut errors = Vec::new();
    for dt in [0.1, 0.01, 0.001] {
        let run = simulate(&Scenario::new(
            v.clone(),
            r.clone(),
            Driver::default(),
            Simulation::new(dt, 18.0, StopCondition::Time { t_s: 30.0 }, 1_000_000).unwrap(),
        ))
        .unwrap();
        assert!(run.trajectory.limit.iter().all(|l| *l == Limit::Power));
        errors.push((run.trajectory.speed_mps.last().unwrap() - u_exact).abs());
    }
    assert!(errors[2] < 1e-3 * u_exact, "{errors:?}");
    assert!(
        errors[1] < errors[0] / 5.0 && errors[2] < errors[1] / 5.0,
        "{errors:?}"
    );
}

#[test]
fn polynomial_for_the_papers_intrepid_inputs_is_not_valid() {
    // docs/model.md §9: (169 km/h, 5994 m, 152 s) gives m ≈ −0.643, not valid.
    let p = Polynomial::calibrate(PolynomialInputs {
        uf_mps: 169.0 / 3.6,
        xf_m: 5994.0,
        tf_s: 152.0,
        u0_mps: 0.0,
    })
    .unwrap();
    assert!((p.m + 0.643).abs() < 5e-4 && !p.valid);
}

#[test]
fn smoothing_delays_the_start_and_is_step_independent() {
    // Eq 35 with α = 0.08 per 0.1 s: ã_1 = 0.08·a_1. At Δt = 0.05 the same α is rescaled, so
    // the speed at 10 s agrees with the Δt = 0.1 run to first order in Δt.
    let v = vehicle("dodge-intrepid-1995");
    let run = |dt: f64| {
        simulate(&Scenario::new(
            v.clone(),
            Road::flat(),
            Driver::new(1.0, Some(0.08)).unwrap(),
            Simulation::new(dt, 0.0, StopCondition::Time { t_s: 10.0 }, 1_000_000).unwrap(),
        ))
        .unwrap()
    };
    let (a, b) = (run(0.1), run(0.05));
    let raw = (forces(&v, &Road::flat(), 0.0, 0.0).net_n()) / 2040.0;
    assert_relative_eq!(a.trajectory.accel_mps2[0], 0.08 * raw, max_relative = 1e-12);
    let (ua, ub) = (
        a.trajectory.speed_mps.last().unwrap(),
        b.trajectory.speed_mps.last().unwrap(),
    );
    assert!((ua - ub).abs() < 0.01 * ua, "{ua} vs {ub}");
}

#[test]
fn a_grade_beyond_the_friction_limit_leaves_the_vehicle_at_rest() {
    // Intrepid: friction limit 0.535·0.6 ≈ 32 % of its weight: it cannot start on 40 %.
    let s = scenario(
        vehicle("dodge-intrepid-1995"),
        road(GradeProfile::Constant(0.40), 1.0),
        StopCondition::Time { t_s: 10.0 },
    );
    let run = simulate(&s).unwrap();
    assert_eq!(run.summary.stop, StopReason::CannotMove);
    assert_eq!(run.trajectory.speed_mps, vec![0.0]);
    let e = equilibrium(&s, EquilibriumCriterion::default()).unwrap_err();
    assert!(matches!(e, ModelError::Unreachable { .. }), "{e:?}");
}

#[test]
fn unreachable_speed_is_an_error_not_a_loop() {
    let s = scenario(
        vehicle("geo-metro-1996"),
        Road::flat(),
        StopCondition::Speed { speed_kmh: 250.0 },
    );
    assert_eq!(
        simulate(&s).unwrap_err().field(),
        "simulation/until/speed_kmh"
    );
    // Eq 34's grade is least at its end (2.608 % at 1600 m): a speed above that grade's u_f
    // is refused before any step is taken.
    let v = vehicle("dodge-intrepid-1995");
    let uf = equilibrium_speed_mps(&v, &Road::flat(), 0.0260792).unwrap() * 3.6;
    let s = scenario(
        v,
        road(GradeProfile::smart_road(), 1.0),
        StopCondition::Speed {
            speed_kmh: uf + 0.01,
        },
    );
    assert!(matches!(simulate(&s), Err(ModelError::Unreachable { .. })));
}

#[test]
fn step_bound_is_enforced() {
    let s = Simulation::new(0.001, 0.0, StopCondition::Time { t_s: 2000.0 }, 1_000_000);
    assert!(matches!(s, Err(ModelError::StepLimit { .. })));
    let sc = Scenario::new(
        vehicle("geo-metro-1996"),
        Road::flat(),
        Driver::default(),
        Simulation::new(0.1, 0.0, StopCondition::Distance { x_m: 1.0e6 }, 1000).unwrap(),
    );
    assert!(matches!(
        simulate(&sc),
        Err(ModelError::StepLimit { limit: 1000, .. })
    ));
}

#[test]
fn speed_criteria_stop_near_the_equilibrium() {
    let v = vehicle("honda-accord-1998");
    let uf = equilibrium_speed_mps(&v, &Road::flat(), 0.0).unwrap();
    for c in [
        EquilibriumCriterion::WithinKmh { speed_kmh: 1.0 },
        EquilibriumCriterion::FractionOfSpeed { fraction: 0.99 },
    ] {
        let run = simulate(&scenario(
            v.clone(),
            Road::flat(),
            StopCondition::Equilibrium(c),
        ))
        .unwrap();
        let u = *run.trajectory.speed_mps.last().unwrap();
        let before = run.trajectory.speed_mps[run.trajectory.len() - 2];
        assert!(
            c.is_met(0.0, u, Some(uf)) && !c.is_met(1.0, before, Some(uf)),
            "{c:?}"
        );
    }
}

fn any_vehicle() -> impl Strategy<Value = Vehicle> {
    (
        20.0..400.0f64,
        0.3..1.0f64,
        500.0..4000.0f64,
        0.3..1.0f64,
        1.0..4.0f64,
        0.2..0.6f64,
    )
        .prop_map(|(p, e, m, f, a, cd)| {
            Vehicle::new(VehicleSpec {
                power_kw: p,
                efficiency: e,
                mass_kg: m,
                tractive_axle_fraction: f,
                frontal_area_m2: a,
                drag_coefficient: cd,
                power_factor: PowerFactor::FULL,
            })
            .unwrap()
        })
}

fn any_grade() -> impl Strategy<Value = GradeProfile> {
    prop_oneof![
        (-0.1..0.15f64).prop_map(GradeProfile::Constant),
        Just(GradeProfile::smart_road()),
        proptest::collection::vec(-8.0..12.0f64, 4..10).prop_map(|rises| {
            let x: Vec<f64> = (0..rises.len()).map(|i| 150.0 * i as f64).collect();
            let mut y = vec![0.0];
            for r in &rises[1..] {
                y.push(y.last().unwrap() + r);
            }
            GradeProfile::stations(x, y).unwrap_or(GradeProfile::flat())
        }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// For any valid vehicle and road, run from rest without smoothing for 120 s: every speed
    /// is finite and non-negative, distance never decreases, and no speed exceeds the
    /// equilibrium speed of the road's least grade (no run outpaces the easiest road).
    #[test]
    fn runs_are_physical(v in any_vehicle(), g in any_grade(), mu in 0.3..1.0f64) {
        let r = Road::new(RoadSpec { friction_coefficient: mu, ..RoadSpec::with_grade(g) }).unwrap();
        let (least, _) = r.grade().grade_range();
        let ceiling = equilibrium_speed_mps(&v, &r, least).unwrap_or(0.0);
        let run = simulate(&scenario(v, r, StopCondition::Time { t_s: 120.0 })).unwrap();
        for w in run.trajectory.x_m.windows(2) { prop_assert!(w[1] >= w[0]); }
        for &s in &run.trajectory.speed_mps {
            prop_assert!(s.is_finite() && s >= 0.0);
            prop_assert!(s <= ceiling * (1.0 + 1e-9) + 1e-12, "{} > {}", s, ceiling);
        }
    }

    /// For any input the validators accept (the whole documented range of every field: any
    /// vehicle, grade from −50 % to 50 %, friction, step, initial speed, stop condition and
    /// driver), running the model returns a run or an error, never panics; a run has finite
    /// values, at most `max_steps + 1` rows, and a summary that agrees with its last row.
    #[test]
    fn valid_inputs_run_or_are_refused(
        p in 1.0..5000.0f64, e in 0.01..=1.0f64, m in 10.0..100000.0f64, f in 0.01..=1.0f64,
        a in 0.01..50.0f64, cd in 0.01..3.0f64, g in -50.0..=50.0f64, mu in 0.01..=1.5f64,
        dt in 0.001..=1.0f64, u0 in 0.0..=400.0f64, until in 0.001..1.0e4f64, kind in 0..6u8,
        gamma in 0.01..=1.0f64, alpha in proptest::option::of(0.01..=1.0f64),
    ) {
        let v = Vehicle::new(VehicleSpec { power_kw: p, efficiency: e, mass_kg: m,
            tractive_axle_fraction: f, frontal_area_m2: a, drag_coefficient: cd,
            power_factor: PowerFactor::FULL }).unwrap();
        let r = Road::new(RoadSpec { friction_coefficient: mu,
            ..RoadSpec::with_grade(GradeProfile::constant_percent(g).unwrap()) }).unwrap();
        let cond = match kind {
            0 => StopCondition::Time { t_s: until.min(dt * 19_000.0) },
            1 => StopCondition::Distance { x_m: until },
            2 => StopCondition::Speed { speed_kmh: u0 + until.min(400.0 - u0).max(1e-3) },
            3 => StopCondition::Equilibrium(EquilibriumCriterion::AccelBelow { accel_mps2: until.min(10.0) }),
            4 => StopCondition::Equilibrium(EquilibriumCriterion::WithinKmh { speed_kmh: until.min(100.0) }),
            _ => StopCondition::Equilibrium(EquilibriumCriterion::FractionOfSpeed { fraction: (until / 1.0e4).min(0.999) }),
        };
        let Ok(sim) = Simulation::new(dt, u0, cond, 20_000) else { return Ok(()) };
        let s = Scenario::new(v, r, Driver::new(gamma, alpha).unwrap(), sim);
        if let Ok(run) = simulate(&s) {
            let t = &run.trajectory;
            prop_assert!(t.len() <= 20_001);
            prop_assert!(t.speed_mps.iter().chain(&t.x_m).chain(&t.accel_mps2).all(|x| x.is_finite()));
            prop_assert_eq!(run.summary.rows, t.len());
            prop_assert_eq!(run.summary.final_speed_mps, *t.speed_mps.last().unwrap());
        }
        let _ = equilibrium(&s, EquilibriumCriterion::default());
    }

    /// For any inputs at all, finite or not, building the model types returns a value or an
    /// error (non-finite and out-of-range values are refused) and never panics.
    #[test]
    fn garbage_is_refused_without_panic(
        p in prop::num::f64::ANY, e in prop::num::f64::ANY, m in prop::num::f64::ANY,
        g in prop::num::f64::ANY, dt in prop::num::f64::ANY, until in prop::num::f64::ANY,
        kind in 0..4u8,
    ) {
        let spec = VehicleSpec { power_kw: p, efficiency: e, mass_kg: m, tractive_axle_fraction: 0.5,
            frontal_area_m2: 2.0, drag_coefficient: 0.3, power_factor: PowerFactor::FULL };
        let cond = match kind {
            0 => StopCondition::Time { t_s: until },
            1 => StopCondition::Distance { x_m: until },
            2 => StopCondition::Speed { speed_kmh: until },
            _ => StopCondition::Equilibrium(EquilibriumCriterion::AccelBelow { accel_mps2: until }),
        };
        let built = (Vehicle::new(spec), GradeProfile::constant_percent(g), Simulation::new(dt, 0.0, cond, 20_000));
        if !p.is_finite() { prop_assert!(built.0.is_err()); }
        if !g.is_finite() { prop_assert!(built.1.is_err()); }
        if !dt.is_finite() { prop_assert!(built.2.is_err()); }
        let _ = Polynomial::calibrate(PolynomialInputs { uf_mps: p, xf_m: e, tf_s: m, u0_mps: g });
    }
}
