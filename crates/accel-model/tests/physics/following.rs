//! Car following with the dynamics cap (Eq 1–4): against the dynamics model, the rules'
//! closed-form steady states, a property of never colliding, and the queue discharge against
//! field ranges and the HCM's grade rule.

use accel_model::cancel::Cancel;
use accel_model::dynamics::grade::GradeProfile;
use accel_model::dynamics::road::{Road, RoadSpec};
use accel_model::dynamics::{simulate, Driver, Scenario, Simulation, StopCondition};
use accel_model::following::*;
use approx::assert_relative_eq;
use proptest::prelude::*;

fn vehicle(id: &str) -> accel_model::dynamics::vehicle::Vehicle {
    accel_model::table1::vehicle(id).unwrap()
}

fn road(grade_percent: f64) -> Road {
    Road::new(RoadSpec::with_grade(
        GradeProfile::constant_percent(grade_percent).unwrap(),
    ))
    .unwrap()
}

fn follower(
    id: &str,
    road: Road,
    rule: SteadyState,
    reaction_time_s: f64,
    spacing: f64,
) -> Follower {
    Follower {
        dynamics: Dynamics {
            vehicle: vehicle(id),
            road,
            driver: Driver::default(),
        },
        rule,
        reaction_time_s,
        braking_mps2: 3.0,
        initial_spacing_m: spacing,
        seen_spacing_m: spacing,
        initial_speed_mps: 0.0,
    }
}

fn constant(speed_mps: f64) -> Leader {
    Leader::Profile {
        t_s: vec![0.0],
        speed_mps: vec![speed_mps],
    }
}

#[test]
fn behind_a_far_faster_leader_a_follower_is_the_dynamics_model_exactly() {
    // The Smart Road (Eq 34) from 0 m: the follower starts at 0, the leader 50 km ahead.
    let smart = Road::new(RoadSpec::with_grade(GradeProfile::smart_road())).unwrap();
    let rule = SteadyState::pipes(7.0, 1.2, 300.0 / 3.6).unwrap();
    let f = follower("dodge-intrepid-1995", smart.clone(), rule, 1.0, 50_000.0);
    let steps = 600;
    let run = run_platoon(
        &constant(150.0),
        50_000.0,
        &[f],
        0.1,
        Until::Steps(steps),
        &Cancel::never(),
    )
    .unwrap();
    let free = simulate(&Scenario::new(
        vehicle("dodge-intrepid-1995"),
        smart,
        Driver::default(),
        Simulation::new(0.1, 0.0, StopCondition::Time { t_s: 60.0 }, 100_000).unwrap(),
    ))
    .unwrap();
    let me = &run.tracks[1];
    assert_eq!(run.t_s, free.trajectory.t_s);
    assert_eq!(me.x_m, free.trajectory.x_m, "bit for bit");
    assert_eq!(me.speed_mps, free.trajectory.speed_mps);
    assert_eq!(me.accel_mps2, free.trajectory.accel_mps2);
    assert!(me.constraint.iter().all(|&c| c == Constraint::Dynamics));
}

#[test]
fn behind_a_slow_leader_the_spacing_settles_at_the_rules_steady_state() {
    let u_lead = 40.0 / 3.6;
    let pipes = SteadyState::pipes(7.0, 1.2, 100.0 / 3.6).unwrap();
    let van_aerde = SteadyState::van_aerde(100.0 / 3.6, 80.0 / 3.6, 2000.0, 140.0).unwrap();
    for rule in [pipes, van_aerde] {
        let f = follower("honda-accord-1998", road(0.0), rule, 1.0, 200.0);
        let run = run_platoon(
            &constant(u_lead),
            200.0,
            &[f],
            0.1,
            Until::Steps(3000),
            &Cancel::never(),
        )
        .unwrap();
        let (lead, me) = (&run.tracks[0], &run.tracks[1]);
        let spacing = lead.x_m.last().unwrap() - me.x_m.last().unwrap();
        // Closed form: Pipes h_j + c_3·u; Van Aerde c_1 + c_2/(u_f − u) + c_3·u.
        assert_relative_eq!(spacing, rule.spacing_at(u_lead), epsilon = 1e-6);
        assert_relative_eq!(*me.speed_mps.last().unwrap(), u_lead, epsilon = 1e-9);
        assert_eq!(*me.constraint.last().unwrap(), Constraint::CarFollowing);
    }
    // Pipes by hand: 7 + 1.2 · 11.111 = 20.333 m.
    assert_relative_eq!(
        pipes.spacing_at(u_lead),
        7.0 + 1.2 * 40.0 / 3.6,
        epsilon = 1e-12
    );
}

#[test]
fn when_the_leader_brakes_hard_collision_avoidance_binds() {
    // 60 km/h, then an 8 m/s² stop from t = 40 s.
    let v = 60.0 / 3.6;
    let leader = Leader::Profile {
        t_s: vec![0.0, 40.0, 40.0 + v / 8.0],
        speed_mps: vec![v, v, 0.0],
    };
    let rule = SteadyState::pipes(7.0, 1.2, 60.0 / 3.6).unwrap();
    let mut f = follower(
        "honda-accord-1998",
        road(0.0),
        rule,
        1.0,
        rule.spacing_at(v),
    );
    f.initial_speed_mps = v;
    f.seen_spacing_m = rule.spacing_at(v);
    let run = run_platoon(&leader, 0.0, &[f], 0.1, Until::Steps(700), &Cancel::never()).unwrap();
    let me = &run.tracks[1];
    let braking: Vec<Constraint> = (400..430).map(|k| me.constraint[k]).collect();
    assert!(braking.contains(&Constraint::Collision), "{braking:?}");
    let min_spacing = (0..run.t_s.len())
        .map(|k| run.tracks[0].x_m[k] - me.x_m[k])
        .fold(f64::INFINITY, f64::min);
    assert!(min_spacing >= 7.0 - 1e-9, "{min_spacing}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn a_platoon_never_collides(
        speeds in prop::collection::vec(0.0f64..35.0, 2..8),
        hold in prop::collection::vec(1.0f64..20.0, 8),
        grade in -6.0f64..8.0,
        reaction in 0.0f64..2.0,
        gap in 1.0f64..2.5,
        van_aerde in any::<bool>(),
    ) {
        // A leader that speeds up and brakes, at up to 10 m/s², at random.
        let mut t_s = vec![0.0];
        let mut speed_mps = vec![speeds[0]];
        for (i, &s) in speeds.iter().enumerate().skip(1) {
            let dv = (s - speed_mps.last().unwrap()).abs();
            t_s.push(t_s.last().unwrap() + hold[i].max(dv / 10.0));
            speed_mps.push(s);
        }
        let leader = Leader::Profile { t_s, speed_mps };
        let rule = if van_aerde {
            SteadyState::van_aerde(120.0 / 3.6, 90.0 / 3.6, 2000.0, 140.0).unwrap()
        } else {
            SteadyState::pipes(7.0, gap, 120.0 / 3.6).unwrap()
        };
        let hj = rule.jam_spacing_m();
        let followers: Vec<Follower> = ["honda-accord-1998", "geo-metro-1996", "bmw-740i-1995"]
            .iter()
            .map(|id| follower(id, road(grade), rule, reaction, hj))
            .collect();
        let run = run_platoon(&leader, 0.0, &followers, 0.1, Until::Steps(1500), &Cancel::never()).unwrap();
        for pair in run.tracks.windows(2) {
            for k in 0..run.t_s.len() {
                prop_assert!(pair[0].x_m[k] - pair[1].x_m[k] >= hj - 1e-9);
                prop_assert!(pair[1].speed_mps[k] >= 0.0);
            }
        }
    }
}

fn queue(id: &str, grade: f64, n: usize) -> Discharge {
    let rule = SteadyState::pipes(7.0, 1.2, 50.0 / 3.6).unwrap();
    let f = follower(id, road(grade), rule, 1.0, 7.0);
    discharge(&vec![f; n], 1.0, 0.1, 100_000, &Cancel::never()).unwrap()
}

#[test]
fn a_queue_whose_first_vehicle_stands_at_the_line_crosses_it_at_once() {
    // `setback_m` 0: position 1 is at the line at t = 0 (a generated request found the
    // crossing's interpolation reading the row before the first, a panic).
    let rule = SteadyState::pipes(7.0, 1.2, 50.0 / 3.6).unwrap();
    let f = follower("honda-accord-1998", road(0.0), rule, 1.0, 7.0);
    let d = discharge(&vec![f; 8], 0.0, 0.1, 100_000, &Cancel::never()).unwrap();
    assert_eq!(d.crossing_s[0], 0.0);
    assert_eq!(d.headways_s[0], 0.0);
    // The rest cross later, one after the other.
    assert!(d.crossing_s.windows(2).all(|w| w[1] > w[0]));
}

#[test]
fn queue_discharge_on_a_flat_road_is_in_the_field_range() {
    // Field studies and the HCM: saturation headways of about 1.8–2.2 s (HCM 2010's base
    // saturation flow 1900 pc/h/ln is 1.89 s) and a start-up lost time of about 1–3 s
    // (HCM default 2 s).
    for id in ["honda-accord-1998", "geo-metro-1996", "ford-taurus-1998"] {
        let d = queue(id, 0.0, 20);
        assert!(
            (1.8..=2.2).contains(&d.saturation_headway_s),
            "{id}: {}",
            d.saturation_headway_s
        );
        assert!(
            (0.8..=3.0).contains(&d.start_up_lost_time_s),
            "{id}: {}",
            d.start_up_lost_time_s
        );
        assert_relative_eq!(
            d.saturation_flow_veh_per_h,
            3600.0 / d.saturation_headway_s,
            epsilon = 1e-9
        );
        // The definitions, by hand: headways sum to the last crossing, and the lost time is
        // the first four headways' excess over h_s.
        assert_relative_eq!(
            d.headways_s.iter().sum::<f64>(),
            *d.crossing_s.last().unwrap(),
            epsilon = 1e-9
        );
        let excess: f64 = d.headways_s[..4]
            .iter()
            .map(|h| h - d.saturation_headway_s)
            .sum();
        assert_relative_eq!(d.start_up_lost_time_s, excess, epsilon = 1e-12);
    }
}

#[test]
fn uphill_the_flow_falls_less_than_the_hcm_rule_and_more_for_weaker_cars() {
    // HCM: f_g = 1 − G/200, 3 % less flow at +6 %. The model reduces the flow only where a
    // vehicle's maximum acceleration binds (Eq 2); a strong car barely, a weak one more.
    let reduction = |id: &str| {
        1.0 - queue(id, 6.0, 20).saturation_flow_veh_per_h
            / queue(id, 0.0, 20).saturation_flow_veh_per_h
    };
    let (accord, metro) = (reduction("honda-accord-1998"), reduction("geo-metro-1996"));
    let hcm = 6.0 / 200.0;
    assert!(accord > 0.0 && accord < hcm, "{accord}");
    assert!(metro > accord && metro < hcm, "{metro} vs {accord}");
    // And more start-up lost time uphill: slower starts.
    assert!(
        queue("geo-metro-1996", 6.0, 20).start_up_lost_time_s
            > queue("geo-metro-1996", 0.0, 20).start_up_lost_time_s
    );
}
