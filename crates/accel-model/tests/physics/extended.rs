//! The extended physics (docs/model.md §10) against closed forms and its limit in the paper's
//! model; calibration (§12) recovering a known η (the HTTP side is in `extended_api.rs`).

use crate::support::cars::{gearing, intrepid, rest_resistance, road, run_for};

use accel_model::calibration::{calibrate, CalibrationError, Observed, Parameter};
use accel_model::comparison::fit::reference_from_observations;
use accel_model::dynamics::extended::{DrivenAxle, Extension, ExtensionSpec, ShiftState};
use accel_model::dynamics::forces::Limit;
use accel_model::dynamics::vehicle::Vehicle;
use accel_model::dynamics::{
    equilibrium_speed_mps, simulate, Driver, Scenario, Simulation, StopCondition,
};
use accel_model::units::{C1, G_MPS2};
use approx::assert_relative_eq;

fn with(spec: ExtensionSpec) -> Vehicle {
    intrepid().with_extension(Extension::new(spec).unwrap())
}

#[test]
fn a_neutral_extension_is_the_papers_model() {
    // No transfer, δ = 1, no gearing, no shifts: Eq 24–29 as the paper writes them.
    let paper = run_for(intrepid(), road(0.6), 40.0);
    let ext = run_for(
        with(ExtensionSpec::neutral(DrivenAxle::Front)),
        road(0.6),
        40.0,
    );
    assert_eq!(paper.trajectory.len(), ext.trajectory.len());
    for (a, b) in paper
        .trajectory
        .speed_mps
        .iter()
        .zip(&ext.trajectory.speed_mps)
    {
        assert_relative_eq!(a, b, max_relative = 1e-12);
    }
    assert_eq!(paper.trajectory.limit, ext.trajectory.limit);
    let uf_paper = equilibrium_speed_mps(&intrepid(), &road(0.6), 0.0).unwrap();
    let uf_ext = equilibrium_speed_mps(
        &with(ExtensionSpec::neutral(DrivenAxle::Front)),
        &road(0.6),
        0.0,
    )
    .unwrap();
    assert_relative_eq!(uf_paper, uf_ext, max_relative = 1e-9);
}

#[test]
fn weight_transfer_at_the_friction_limit_is_solved_exactly() {
    // Intrepid, M = 2040 kg, f_ta = 0.535, μ = 0.9, h/L = 0.25, δ = 1.
    // Rear drive: a = (μ·g·M·f − R)/(M − μ·M·h/L); front: denominator M + μ·M·h/L.
    let (m, f, mu, hl) = (2040.0, 0.535, 0.9, 0.25);
    let r = rest_resistance(m);
    for (axle, sign) in [(DrivenAxle::Rear, 1.0), (DrivenAxle::Front, -1.0)] {
        let v = with(ExtensionSpec {
            cg_height_to_wheelbase: hl,
            ..ExtensionSpec::neutral(axle)
        });
        let run = run_for(v, road(mu), 0.1);
        let want = (mu * G_MPS2 * m * f - r) / (m - sign * mu * m * hl);
        assert_relative_eq!(run.trajectory.accel_mps2[0], want, max_relative = 1e-12);
        // And the friction force is μ·g·M·(f ± h/L·a/g): the load that acceleration gives.
        let load = f + sign * hl * want / G_MPS2;
        assert_relative_eq!(
            run.trajectory.tractive_force_n[0],
            mu * G_MPS2 * m * load,
            max_relative = 1e-12
        );
        assert_eq!(run.trajectory.limit[0], Limit::Friction);
    }
    // All-wheel drive: no transfer, a = μ·g − R/M.
    let v = with(ExtensionSpec {
        cg_height_to_wheelbase: hl,
        ..ExtensionSpec::neutral(DrivenAxle::All)
    });
    let run = run_for(v, road(mu), 0.1);
    assert_relative_eq!(
        run.trajectory.accel_mps2[0],
        (mu * G_MPS2 * m * f - r) / m,
        max_relative = 1e-12
    );
}

#[test]
fn the_axle_load_is_clamped_to_the_whole_weight() {
    // f_ta = 0.9 on the rear, h/L = 0.5, μ = 1.5: the linear solution would put 1.9 of the
    // weight on the axle; it carries at most all of it, a = (μ·g·M − R)/M.
    let mut spec = intrepid().spec().clone();
    spec.tractive_axle_fraction = 0.9;
    let v = Vehicle::new(spec).unwrap().with_extension(
        Extension::new(ExtensionSpec {
            cg_height_to_wheelbase: 0.5,
            ..ExtensionSpec::neutral(DrivenAxle::Rear)
        })
        .unwrap(),
    );
    let run = run_for(v, road(1.5), 0.1);
    let m = 2040.0;
    assert_relative_eq!(
        run.trajectory.accel_mps2[0],
        (1.5 * G_MPS2 * m - rest_resistance(m)) / m,
        max_relative = 1e-12
    );
}

#[test]
fn the_mass_factor_divides_the_net_force() {
    // Power-limited from the start (μ = 1.5 on all wheels), δ = 1.1: a = (F − R)/(1.1·M)
    // against the paper's (F − R)/M at the same state (the first step from 100 km/h).
    let m = 2040.0;
    let v0 = 100.0 / 3.6;
    let sim = Simulation::new(0.1, 100.0, StopCondition::Time { t_s: 0.1 }, 10).unwrap();
    let scenario = |vehicle: Vehicle| Scenario::new(vehicle, road(0.6), Driver::default(), sim);
    let paper = simulate(&scenario(intrepid())).unwrap();
    let ext = simulate(&scenario(with(ExtensionSpec {
        mass_factor_base: 1.1,
        ..ExtensionSpec::neutral(DrivenAxle::Front)
    })))
    .unwrap();
    assert_eq!(paper.trajectory.limit[0], Limit::Power);
    let f = 1000.0 * 0.68 * 120.1 / v0;
    let r =
        C1 * 0.31 * 2.30 * 100.0 * 100.0 + G_MPS2 * m * 1.25 / 1000.0 * (0.0328 * 100.0 + 4.575);
    assert_relative_eq!(
        paper.trajectory.accel_mps2[0],
        (f - r) / m,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        ext.trajectory.accel_mps2[0],
        (f - r) / (1.1 * m),
        max_relative = 1e-12
    );
}

#[test]
fn the_limiter_sets_the_top_speed() {
    // 120 kW in a light, slippery body: the top gear's max_rpm binds first. v_lim =
    // n_max·2π/60·r/(i_5·i_f) = 6300·2π/60·0.30/(0.82·4.0) = 60.34 m/s (hand calculation).
    let mut spec = intrepid().spec().clone();
    spec.drag_coefficient = 0.05;
    let v = Vehicle::new(spec).unwrap().with_extension(
        Extension::new(ExtensionSpec {
            gearing: Some(gearing(6300.0)),
            ..ExtensionSpec::neutral(DrivenAxle::Front)
        })
        .unwrap(),
    );
    let want = 6300.0 * 2.0 * std::f64::consts::PI / 60.0 * 0.30 / (0.82 * 4.0);
    assert_relative_eq!(want, 60.34, epsilon = 0.01);
    let uf = equilibrium_speed_mps(&v, &road(0.6), 0.0).unwrap();
    assert_relative_eq!(uf, want, max_relative = 1e-9);
    // A run reaches it and stops at the equilibrium (the limiter holds a = 0).
    let run = simulate(&Scenario::new(
        v,
        road(0.6),
        Driver::default(),
        Simulation::paper_default(),
    ))
    .unwrap();
    assert!(
        (run.summary.final_speed_mps - want).abs() < 0.5,
        "{}",
        run.summary.final_speed_mps
    );
}

#[test]
fn shifts_cut_the_traction_for_the_shift_time() {
    let v = with(ExtensionSpec {
        gearing: Some(gearing(6300.0)),
        shift_time_s: 0.3,
        ..ExtensionSpec::neutral(DrivenAxle::Front)
    });
    let run = run_for(v, road(0.9), 30.0);
    let limits = &run.trajectory.limit;
    // Each shift is 3 rows of 0.1 s with no tractive force, and the acceleration is then
    // −R/M exactly.
    let mut shifts = 0;
    let mut i = 0;
    while i < limits.len() {
        if limits[i] == Limit::Shift {
            let start = i;
            while i < limits.len() && limits[i] == Limit::Shift {
                assert_eq!(run.trajectory.tractive_force_n[i], 0.0);
                let r =
                    run.trajectory.aero_resistance_n[i] + run.trajectory.rolling_resistance_n[i];
                assert_relative_eq!(
                    run.trajectory.accel_mps2[i],
                    -r / 2040.0,
                    max_relative = 1e-12
                );
                i += 1;
            }
            assert_eq!(i - start, 3, "a shift of 0.3 s at Δt 0.1 s");
            shifts += 1;
        }
        i += 1;
    }
    assert!(shifts >= 3, "{shifts} shifts in 30 s");
}

#[test]
fn an_upshift_is_not_undone_while_the_lower_gear_has_no_room() {
    // First to second is a step of 3.55/1.9 = 1.87, wider than max_rpm/launch_rpm =
    // 6300/4200 = 1.5: just after the upshift at first gear's limiter (v = 6300·2π/60·0.30/
    // (3.55·4.0) = 13.94 m/s) the engine turns below launch_rpm in second. Going back to
    // first there would put it at the limiter again, and the two would alternate, each
    // change a traction cut: the driver keeps second until first has room below 0.9·max_rpm.
    let v = with(ExtensionSpec {
        gearing: Some(gearing(6300.0)),
        shift_time_s: 0.3,
        ..ExtensionSpec::neutral(DrivenAxle::Front)
    });
    let (ext, power) = (v.extension().unwrap(), v.spec().power_kw);
    let g = ext.gearing().unwrap();
    let mut state = ShiftState::default();
    state.select(ext, power, 14.5, 0.0);
    assert_eq!(
        state.gear(),
        Some(1),
        "second gear just above first's limiter"
    );
    // 13.8 m/s: first at 6237 rpm (no room below 5670), second at 3339 rpm (< 4200).
    assert!(g.engine_rpm(0, 13.8) > 0.9 * g.max_rpm());
    assert!(g.engine_rpm(1, 13.8) < g.launch_rpm());
    assert_eq!(
        g.best_gear(13.8, power).0,
        0,
        "first gives more force there"
    );
    state.select(ext, power, 13.8, 1.0);
    assert_eq!(state.gear(), Some(1));
    // 12 m/s (the speed falling on a grade): first at 5424 rpm has room; second lugs.
    state.select(ext, power, 12.0, 2.0);
    assert_eq!(state.gear(), Some(0));
}

/// xorshift64*: noise for the calibration test, reproducible.
fn noise(seed: &mut u64) -> f64 {
    *seed ^= *seed >> 12;
    *seed ^= *seed << 25;
    *seed ^= *seed >> 27;
    let u = (seed.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
    2.0 * u - 1.0
}

#[test]
fn calibration_recovers_a_known_efficiency_from_noisy_runs() {
    // Runs of the Intrepid with η = 0.68, sampled every 0.5 s for 40 s, speeds with
    // uniform noise of ±0.5 km/h; the fit starts from η = 0.80.
    let truth = run_for(intrepid(), road(0.6), 40.0);
    let mut seed = 0x1234_5678_9abc_def0;
    let idx: Vec<usize> = (0..truth.trajectory.len()).step_by(5).collect();
    let t: Vec<f64> = idx.iter().map(|&i| truth.trajectory.t_s[i]).collect();
    let u: Vec<f64> = idx
        .iter()
        .map(|&i| (truth.trajectory.speed_mps[i] + noise(&mut seed) * 0.5 / 3.6).max(0.0))
        .collect();
    let reference = reference_from_observations(&t, &u, None).unwrap();
    let mut spec = intrepid().spec().clone();
    spec.efficiency = 0.80;
    let base = Scenario::new(
        Vehicle::new(spec).unwrap(),
        road(0.6),
        Driver::default(),
        Simulation::new(0.1, 0.0, StopCondition::Time { t_s: 40.0 }, 100_000).unwrap(),
    );
    let c = calibrate(
        &base,
        &[Parameter::Efficiency],
        &t,
        &Observed::Speed(u),
        &reference,
    )
    .unwrap();
    let eta = c.fitted[0].value;
    assert!((eta - 0.68).abs() < 0.01, "η = {eta}");
    assert!(c.fitted[0].uncertainty > 0.0 && c.fitted[0].uncertainty < 0.01);
    assert!(c.residual_rmse_after < 0.5 && c.residual_rmse_after < c.residual_rmse_before);
    // Friction cannot be told from a run that starts above the crossover speed (power-
    // limited throughout): refused, naming the parameter.
    let rolling = Scenario {
        simulation: Simulation::new(0.1, 80.0, StopCondition::Time { t_s: 40.0 }, 100_000).unwrap(),
        ..base.clone()
    };
    let run = simulate(&rolling).unwrap();
    let t: Vec<f64> = run.trajectory.t_s.iter().step_by(5).copied().collect();
    let u: Vec<f64> = run
        .trajectory
        .speed_mps
        .iter()
        .step_by(5)
        .copied()
        .collect();
    let reference = reference_from_observations(&t, &u, None).unwrap();
    let err = calibrate(
        &rolling,
        &[Parameter::Efficiency, Parameter::FrictionCoefficient],
        &t,
        &Observed::Speed(u),
        &reference,
    )
    .unwrap_err();
    assert!(
        matches!(err, CalibrationError::Unidentifiable { index: 1, .. }),
        "{err:?}"
    );
}
