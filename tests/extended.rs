//! The extended physics (docs/model.md §10) against closed forms and its limit in the paper's
//! model; calibration (§12) recovering a known η; vehicles from published specs (§11).

mod support;

use accel_profiles::catalogue::Catalogue;
use accel_profiles::model::calibration::{calibrate, CalibrationError, Observed, Parameter};
use accel_profiles::model::comparison::fit::reference_from_observations;
use accel_profiles::model::dynamics::extended::{
    DrivenAxle, EngineCurve, Extension, ExtensionSpec, Gearing, GearingSpec,
};
use accel_profiles::model::dynamics::forces::Limit;
use accel_profiles::model::dynamics::grade::GradeProfile;
use accel_profiles::model::dynamics::road::{Road, RoadSpec};
use accel_profiles::model::dynamics::vehicle::Vehicle;
use accel_profiles::model::dynamics::{
    equilibrium_speed_mps, simulate, Driver, Scenario, Simulation, StopCondition,
};
use accel_profiles::model::units::{mps_to_kmh, C1, G_MPS2};
use approx::assert_relative_eq;
use serde_json::json;
use support::*;

fn intrepid() -> Vehicle {
    Catalogue::builtin()
        .vehicle("dodge-intrepid-1995")
        .unwrap()
        .vehicle
        .clone()
}

fn road(mu: f64) -> Road {
    Road::new(RoadSpec {
        friction_coefficient: mu,
        ..RoadSpec::with_grade(GradeProfile::flat())
    })
    .unwrap()
}

fn run_for(vehicle: Vehicle, road: Road, t_s: f64) -> accel_profiles::model::dynamics::Run {
    simulate(&Scenario {
        vehicle,
        road,
        driver: Driver::default(),
        simulation: Simulation::new(0.1, 0.0, StopCondition::Time { t_s }, 100_000).unwrap(),
    })
    .unwrap()
}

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

/// Resistance at rest on the flat (Eq 29): rolling only, `g·M·C_r/1000·c3`.
fn rest_resistance(m: f64) -> f64 {
    G_MPS2 * m * 1.25 / 1000.0 * 4.575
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
    let scenario = |vehicle: Vehicle| Scenario {
        vehicle,
        road: road(0.6),
        driver: Driver::default(),
        simulation: sim,
    };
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

fn gearing(max_rpm: f64) -> Gearing {
    Gearing::new(GearingSpec {
        gear_ratios: vec![3.55, 1.9, 1.31, 0.97, 0.82],
        final_drive: 4.0,
        wheel_radius_m: 0.30,
        rated_rpm: 6000.0,
        max_rpm,
        launch_rpm: 4200.0,
        curve: EngineCurve::Petrol,
        max_torque_nm: None,
    })
    .unwrap()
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
    let run = simulate(&Scenario {
        vehicle: v,
        road: road(0.6),
        driver: Driver::default(),
        simulation: Simulation::paper_default(),
    })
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
    let base = Scenario {
        vehicle: Vehicle::new(spec).unwrap(),
        road: road(0.6),
        driver: Driver::default(),
        simulation: Simulation::new(0.1, 0.0, StopCondition::Time { t_s: 40.0 }, 100_000).unwrap(),
    };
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

#[tokio::test]
async fn calibrations_endpoint_fits_and_refuses() {
    let truth = run_for(intrepid(), road(0.6), 30.0);
    let t: Vec<f64> = truth.trajectory.t_s.iter().step_by(10).copied().collect();
    let u: Vec<f64> = truth
        .trajectory
        .speed_mps
        .iter()
        .step_by(10)
        .map(|&v| mps_to_kmh(v))
        .collect();
    let body = json!({
        "vehicle": {"id": "dodge-intrepid-1995", "efficiency": 0.75},
        "observations": {"t_s": t, "speed_kmh": u},
        "parameters": ["efficiency"]
    });
    let r = post("/v1/calibrations", &body).await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let v = r.json();
    let eta = v["fitted"]["efficiency"].as_f64().unwrap();
    assert!((eta - 0.68).abs() < 1e-3, "{eta}");
    assert_eq!(v["initial"]["efficiency"], 0.75);
    assert!(v["after"]["domains"]["speed_time_kmh"].as_f64().unwrap() < 0.05);
    assert!(v["before"]["domains"]["speed_time_kmh"].as_f64().unwrap() > 1.0);
    // Friction from a run above the crossover speed: 422 at /parameters/0.
    let rolling: Vec<f64> = u.iter().map(|&s| s.max(90.0)).collect();
    let r = post(
        "/v1/calibrations",
        &json!({
            "vehicle": {"id": "dodge-intrepid-1995"},
            "simulation": {"initial_speed_kmh": 90.0},
            "observations": {"t_s": [0, 1, 2, 3], "speed_kmh": [rolling[0], 92.0, 94.0, 95.5]},
            "parameters": ["friction_coefficient"]
        }),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/parameters/0");
    // The mass factor needs the extended physics.
    let r = post(
        "/v1/calibrations",
        &json!({
            "vehicle": {"id": "dodge-intrepid-1995"},
            "observations": {"t_s": [0, 1, 2], "speed_kmh": [0, 10, 20]},
            "parameters": ["mass_factor"]
        }),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/parameters/0/mass_factor");
}

#[tokio::test]
async fn published_specs_are_estimated_and_reported() {
    let r = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"specs": {"power_kw": 74, "empty_mass_kg": 1225, "body": "hatchback",
            "width_m": 1.76, "height_m": 1.51, "driven_wheels": "front"}}}),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let v = r.json();
    let est = &v["vehicle"]["estimated"];
    assert_eq!(est["mass_kg"]["value"], 1300.0);
    assert_relative_eq!(
        est["frontal_area_m2"]["value"].as_f64().unwrap(),
        0.85 * 1.76 * 1.51,
        max_relative = 1e-12
    );
    assert_eq!(est["efficiency"]["value"], 0.7);
    assert!(
        v["vehicle"].get("physics").is_none(),
        "paper physics by default"
    );
    // Under the extended physics the gearing is refused without it, and the driveline
    // efficiency replaces the paper's; a value given beside the specs is not estimated.
    let r = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"specs": {"power_kw": 74, "empty_mass_kg": 1225, "body": "hatchback",
            "width_m": 1.76, "height_m": 1.51, "driven_wheels": "front"}, "drag_coefficient": 0.31,
            "physics": {"variant": "extended"}}}),
    )
    .await;
    let v = r.json();
    assert_eq!(v["vehicle"]["physics"], "extended");
    assert_eq!(v["vehicle"]["estimated"]["efficiency"]["value"], 0.85);
    assert!(v["vehicle"]["estimated"].get("drag_coefficient").is_none());
    assert_eq!(
        v["vehicle"]["estimated"]["road/friction_coefficient"]["value"],
        1.1
    );
    // Extended-only fields on a paper vehicle are refused, not ignored.
    let r = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"id": "geo-metro-1996", "gearing": {"gear_ratios": [3.5, 2.0],
            "final_drive": 4.0, "wheel_radius_m": 0.28, "rated_rpm": 5700}}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/vehicle/gearing");
    let r = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"id": "geo-metro-1996"}, "road": {"surface": "wet", "friction_coefficient": 0.5}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/road/surface");
}

async fn post_csv(uri: &str, body: &str) -> Reply {
    send(
        axum::http::Request::post(uri)
            .header("content-type", "text/csv")
            .body(axum::body::Body::from(body.to_owned()))
            .unwrap(),
    )
    .await
}

#[tokio::test]
async fn fleet_predictions_answer_every_row_or_list_every_bad_cell() {
    let head = "id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m,colour";
    let r = post_csv(
        "/v1/fleet/predictions?physics=paper",
        &format!("{head}\na,74,1225,front,hatchback,1.76,1.51,red\nb,110,1400,rear,sedan,1.8,1.45,blue\n"),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    assert!(r.content_type.starts_with("text/csv"));
    assert_eq!(r.headers["x-ignored-columns"], "colour");
    let text = String::from_utf8(r.body.clone()).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 3);
    assert!(rows[0].starts_with("id,t0_100_s,vmax_kmh,"));
    assert!(rows[1].starts_with("a,") && rows[2].starts_with("b,"));
    // Row a under the paper mapping is the paper's model for the estimated vehicle: its top
    // speed is the equilibrium of η 0.70, M 1300, f 0.6, A 0.85·1.76·1.51, C_d 0.30.
    let v = Vehicle::new(accel_profiles::model::dynamics::vehicle::VehicleSpec {
        power_kw: 74.0,
        efficiency: 0.70,
        mass_kg: 1300.0,
        tractive_axle_fraction: 0.6,
        frontal_area_m2: 0.85 * 1.76 * 1.51,
        drag_coefficient: 0.30,
        power_factor: accel_profiles::model::dynamics::vehicle::PowerFactor::FULL,
    })
    .unwrap();
    let uf = mps_to_kmh(equilibrium_speed_mps(&v, &road(0.6), 0.0).unwrap());
    let got: f64 = rows[1].split(',').nth(2).unwrap().parse().unwrap();
    assert!((got - uf).abs() < 1e-4, "{got} vs {uf}");
    // Compressed (gzip, as httpx and browsers ask): the stream ends cleanly (it once panicked
    // when the encoder polled it after its end).
    let r = send(
        axum::http::Request::post("/v1/fleet/predictions")
            .header("content-type", "text/csv")
            .header("accept-encoding", "gzip")
            .body(axum::body::Body::from(format!(
                "{head}\na,74,1225,front,hatchback,1.76,1.51,red\n"
            )))
            .unwrap(),
    )
    .await;
    assert_eq!(r.status, 200);
    assert_eq!(r.headers["content-encoding"], "gzip");
    // Two bad cells in two rows: both listed, by line and column; nothing answered.
    let r = post_csv(
        "/v1/fleet/predictions",
        &format!("{head}\na,74,1225,front,hatchback,1.76,1.51,red\nb,-1,1400,rear,sedan,1.8,1.45,x\nc,90,1400,sideways,sedan,1.8,1.45,y\n"),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    let errors = p["errors"].as_array().unwrap();
    assert_eq!(errors.len(), 2, "{p}");
    assert_eq!(errors[0]["pointer"], "/lines/3/power_kw");
    assert_eq!(errors[1]["pointer"], "/lines/4/wheel_drive");
    // A missing required column, and JSON instead of CSV.
    let r = post_csv("/v1/fleet/predictions", "id,power_kw\na,74\n").await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/lines/1/empty_mass_kg");
    let r = post("/v1/fleet/predictions", &json!({})).await;
    r.problem(415, "unsupported-media-type");
}

#[tokio::test]
async fn the_sumo_export_takes_the_same_vehicles_and_physics() {
    // The same published specs under both physics: the vType's acceleration (its maximum,
    // from rest) is the friction limit's, μ·g·f_ta − R/M, in each; under the extended
    // physics on dry asphalt with weight transfer it is higher for this rear-driven car.
    let vehicle = |physics: &str| {
        json!({"specs": {"power_kw": 150, "empty_mass_kg": 1300, "body": "coupe", "width_m": 1.8,
            "height_m": 1.3, "driven_wheels": "rear"}, "physics": {"variant": physics}})
    };
    let accel = |xml: &[u8]| -> f64 {
        let s = String::from_utf8_lossy(xml).to_string();
        let at = s.find(" accel=\"").expect("an accel attribute") + 8;
        s[at..at + s[at..].find('"').unwrap()].parse().unwrap()
    };
    let paper = post("/v1/sumo/vtype", &json!({"vehicle": vehicle("paper")})).await;
    assert_eq!(
        paper.status,
        200,
        "{}",
        String::from_utf8_lossy(&paper.body)
    );
    let ext = post("/v1/sumo/vtype", &json!({"vehicle": vehicle("extended")})).await;
    assert_eq!(ext.status, 200, "{}", String::from_utf8_lossy(&ext.body));
    let (a_paper, a_ext) = (accel(&paper.body), accel(&ext.body));
    // Paper mapping: μ 0.6, f_ta 0.45, M 1375 kg: 0.6·9.8066·0.45 − R/M at rest.
    let want = 0.6 * G_MPS2 * 0.45 - rest_resistance(1375.0) / 1375.0;
    assert!((a_paper - want).abs() < 0.01, "{a_paper} vs {want}");
    assert!(a_ext > a_paper * 1.5, "{a_ext} vs {a_paper}");
}
