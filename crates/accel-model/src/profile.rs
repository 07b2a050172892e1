//! The maximum acceleration against speed on a constant grade: the dynamics model's
//! `a(v) = (F(v) − R(v, G))/M` (Eq 20, 26, 29), sampled for simulators that take a
//! speed-dependent acceleration limit (SUMO's `speedTable`/`maxAccelProfile`).

use crate::dynamics::extended::steady_traction;
use crate::dynamics::road::Road;
use crate::dynamics::vehicle::Vehicle;
use crate::dynamics::{equilibrium_speed_mps, forces, CannotClimb, Limit};
use crate::error::ModelError;

/// Most samples in one profile.
pub const MAX_POINTS: usize = 10_000;

/// The step of a profile's speeds when none is given, m/s.
pub const SPEED_STEP_MPS: f64 = 0.5;

/// The simulator's step the shift factor is fitted for, s (SUMO's default of 1 s is too
/// coarse for accelerations; its checks run at 0.1 s).
pub const SIM_STEP_S: f64 = 0.1;

/// A sampled acceleration profile.
#[derive(Debug, Clone, PartialEq)]
pub struct AccelProfile {
    /// Speeds, m/s, increasing from 0 to the equilibrium speed.
    pub speed_mps: Vec<f64>,
    /// Maximum acceleration at each speed, m/s², clipped at 0 (0 at the equilibrium speed).
    pub accel_mps2: Vec<f64>,
    /// The equilibrium speed, m/s (the last speed).
    pub equilibrium_speed_mps: f64,
    /// The friction-to-power crossover speed, m/s, when below the equilibrium speed (always
    /// one of the speeds: the profile's kink).
    pub crossover_speed_mps: Option<f64>,
}

/// Samples `a(v) = (F(v) − R(v, G))/M` at `0, step, 2·step, …` below `u_f`, at the
/// crossover speed, and at `u_f` itself (where it is 0). Between samples a simulator
/// interpolates linearly; the crossover point keeps the kink of Eq 26 exact.
///
/// # Errors
/// [`ModelError::Invalid`] naming `speed_step_mps` (in [0.01, 10], at most 10 000 points);
/// [`ModelError::Unreachable`] naming `grade` when the vehicle cannot climb it.
///
/// ```
/// use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
/// use accel_model::profile::accel_profile;
/// use accel_model::dynamics::road::Road;
/// // Table 1: the 1995 Dodge Intrepid.
/// let v = Vehicle::new(VehicleSpec { power_kw: 120.1, efficiency: 0.68, mass_kg: 2040.0,
///     tractive_axle_fraction: 0.535, frontal_area_m2: 2.3, drag_coefficient: 0.31,
///     power_factor: PowerFactor::FULL }).unwrap();
/// let p = accel_profile(&v, &Road::flat(), 0.0, 0.5).unwrap();
/// assert_eq!(*p.accel_mps2.last().unwrap(), 0.0);
/// assert!((p.equilibrium_speed_mps * 3.6 - 192.76).abs() < 0.01);
/// ```
pub fn accel_profile(
    vehicle: &Vehicle,
    road: &Road,
    grade: f64,
    step_mps: f64,
) -> Result<AccelProfile, ModelError> {
    crate::rules::SPEED_STEP_MPS.check(step_mps)?;
    let uf = equilibrium_speed_mps(vehicle, road, grade).map_err(|e: CannotClimb| {
        ModelError::Unreachable {
            field: "grade".into(),
            reason: e.to_string(),
        }
    })?;
    let n = (uf / step_mps).ceil() as usize + 2;
    if n > MAX_POINTS {
        return Err(ModelError::invalid(
            "speed_step_mps",
            format!("{step_mps} m/s up to {uf:.2} m/s would be {n} points, more than {MAX_POINTS}"),
        ));
    }
    let ext = vehicle.extension();
    let crossover = match ext {
        None => vehicle.crossover_speed_mps(road.spec().friction_coefficient),
        // Extended physics: the first listed speed that is engine-limited after friction.
        Some(e) => {
            let limit = |v: f64| steady_traction(vehicle, road, e, v, grade).forces.limit;
            (1..n)
                .map(|i| i as f64 * step_mps)
                .take_while(|&v| v < uf)
                .find(|&v| limit(v) == Limit::Power && limit(v - step_mps) == Limit::Friction)
        }
    }
    .filter(|&c| c < uf);
    let mut speeds: Vec<f64> = (0..n)
        .map(|i| i as f64 * step_mps)
        .take_while(|&v| v < uf)
        .collect();
    if let Some(c) = crossover {
        let i = speeds.partition_point(|&v| v < c);
        if speeds.get(i) != Some(&c) {
            speeds.insert(i, c);
        }
    }
    speeds.push(uf);
    let mass = vehicle.spec().mass_kg;
    let mut accel: Vec<f64> = speeds
        .iter()
        .map(|&v| {
            match ext {
                None => forces(vehicle, road, v, grade).net_n() / mass,
                Some(e) => steady_traction(vehicle, road, e, v, grade).accel_mps2,
            }
            .max(0.0)
        })
        .collect();
    // At u_f itself F = R to rounding: exactly 0.
    if let Some(last) = accel.last_mut() {
        *last = 0.0;
    }
    Ok(AccelProfile {
        speed_mps: speeds,
        accel_mps2: accel,
        equilibrium_speed_mps: uf,
        crossover_speed_mps: crossover,
    })
}

/// Most steps of [`AccelProfile::time_to_speed`]'s run (10 000 s at 0.1 s).
const MAX_STEPS: usize = 100_000;

impl AccelProfile {
    /// The acceleration at `v` (m/s) as a simulator reads the profile: linear between the
    /// samples, the first below them, 0 from the equilibrium speed on.
    pub fn accel_at(&self, v: f64) -> f64 {
        let (s, a) = (&self.speed_mps, &self.accel_mps2);
        let i = s.partition_point(|&x| x <= v);
        match i {
            0 => a[0],
            i if i >= s.len() => 0.0,
            i => {
                let w = (v - s[i - 1]) / (s[i] - s[i - 1]);
                a[i - 1] + w * (a[i] - a[i - 1])
            }
        }
    }

    /// The time from rest to `speed_mps` of a simulator that steps the profile: the paper's
    /// step (Eq 24–25) with the acceleration read at the current speed, `v_n = v_{n−1} +
    /// a(v_{n−1})·Δt` (SUMO's Krauss model with σ = 0 and this profile does so), the time
    /// interpolated within the step that reaches it; none if the profile does not reach it.
    pub fn time_to_speed(&self, speed_mps: f64, dt_s: f64) -> Option<f64> {
        self.time_to_speed_scaled(1.0, speed_mps, dt_s)
    }

    /// [`AccelProfile::time_to_speed`] of the profile [`AccelProfile::scaled`] by `factor`,
    /// without making it.
    fn time_to_speed_scaled(&self, factor: f64, speed_mps: f64, dt_s: f64) -> Option<f64> {
        if speed_mps >= self.equilibrium_speed_mps {
            return None;
        }
        let mut v = 0.0_f64;
        for n in 1..=MAX_STEPS {
            let a = factor * self.accel_at(v);
            let next = crate::dynamics::step::next_speed(v, a, dt_s);
            if next >= speed_mps {
                let w = (speed_mps - v) / (next - v);
                return Some(((n - 1) as f64 + w) * dt_s);
            }
            if next <= v {
                return None;
            }
            v = next;
        }
        None
    }

    /// Every acceleration times `factor` (> 0): the same speeds, the same equilibrium speed
    /// (where the acceleration is 0), a run `1/factor` as long to any speed.
    pub fn scaled(&self, factor: f64) -> Self {
        Self {
            accel_mps2: self.accel_mps2.iter().map(|a| a * factor).collect(),
            ..self.clone()
        }
    }

    /// The factor that carries a run's gear shifts on average into this profile (on the
    /// flat, from rest): the one with which a simulator stepping [`SIM_STEP_S`] reaches
    /// 100 km/h in `t0_100_s`, the run's predicted time; none without a time or a factor.
    pub fn shift_factor(&self, t0_100_s: Option<f64>) -> Option<f64> {
        t0_100_s.and_then(|t| self.factor_for_time(crate::units::kmh_to_mps(100.0), t, SIM_STEP_S))
    }

    /// The factor `k` for [`AccelProfile::scaled`] with which a simulator stepping `dt_s`
    /// reaches `speed_mps` from rest in `time_s`: how a speed-indexed profile carries on
    /// average what it cannot hold by speed, such as the gear shifts of a run from rest
    /// (the engine off for the shift time, the car slowed by its resistance). Found by the
    /// fixed point `k ← k·t(k)/time_s` to 1e−6 relative; none if the profile does not reach
    /// the speed or the factor would leave (0.05, 20).
    pub fn factor_for_time(&self, speed_mps: f64, time_s: f64, dt_s: f64) -> Option<f64> {
        let mut k = 1.0_f64;
        for _ in 0..50 {
            let t = self.time_to_speed_scaled(k, speed_mps, dt_s)?;
            let next = k * t / time_s;
            if !(0.05..20.0).contains(&next) {
                return None;
            }
            if (next - k).abs() <= 1e-6 * k {
                return Some(next);
            }
            k = next;
        }
        Some(k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::grade::GradeProfile;
    use crate::dynamics::road::RoadSpec;
    use crate::dynamics::vehicle::Vehicle;
    use crate::dynamics::{simulate, Driver, Scenario, Simulation, StopCondition};
    use approx::assert_relative_eq;

    /// Table 1: the 1995 Dodge Intrepid.
    fn intrepid() -> Vehicle {
        crate::table1::vehicle("dodge-intrepid-1995").unwrap()
    }

    #[test]
    fn samples_are_the_dynamics_models_acceleration() {
        // Each sample equals the acceleration the integrator applies at that speed (γ = 1).
        let road = Road::new(RoadSpec::with_grade(GradeProfile::Constant(0.03))).unwrap();
        let p = accel_profile(&intrepid(), &road, 0.03, 0.5).unwrap();
        let run = simulate(&Scenario::new(
            intrepid(),
            road.clone(),
            Driver::default(),
            Simulation::new(0.1, 0.0, StopCondition::Time { t_s: 1.0 }, 1000).unwrap(),
        ))
        .unwrap();
        assert_relative_eq!(
            p.accel_mps2[0],
            run.trajectory.accel_mps2[0],
            max_relative = 1e-12
        );
        // Friction-limited start: (9.8066·0.535·2040·0.6 − 9.8066·2040·(1.25e−3·4.575 + 0.03))/2040.
        let a0 = 9.8066 * 0.535 * 0.6 - 9.8066 * (1.25e-3 * 4.575 + 0.03);
        assert_relative_eq!(p.accel_mps2[0], a0, max_relative = 1e-12);
    }

    #[test]
    fn crossover_and_equilibrium_are_table_points() {
        let p = accel_profile(&intrepid(), &Road::flat(), 0.0, 2.0).unwrap();
        let c = p.crossover_speed_mps.unwrap();
        assert!(p.speed_mps.contains(&c));
        assert_eq!(*p.speed_mps.last().unwrap(), p.equilibrium_speed_mps);
        assert!(p.speed_mps.windows(2).all(|w| w[1] > w[0]));
        assert!(p.accel_mps2.iter().all(|&a| a >= 0.0));
        assert_eq!(
            accel_profile(&intrepid(), &Road::flat(), 0.0, 0.001)
                .unwrap_err()
                .field(),
            "speed_step_mps"
        );
        let steep = Road::new(RoadSpec::with_grade(GradeProfile::Constant(0.45))).unwrap();
        assert_eq!(
            accel_profile(&intrepid(), &steep, 0.45, 0.5)
                .unwrap_err()
                .field(),
            "grade"
        );
    }

    #[test]
    fn a_stepped_profile_of_constant_acceleration_takes_v_over_a_and_scales_as_one_over_k() {
        // a = 2 m/s² up to 40 m/s: 30 m/s in 15 s exactly at any step (Euler is exact here).
        let p = AccelProfile {
            speed_mps: vec![0.0, 39.999, 40.0],
            accel_mps2: vec![2.0, 2.0, 0.0],
            equilibrium_speed_mps: 40.0,
            crossover_speed_mps: None,
        };
        assert_relative_eq!(p.accel_at(20.0), 2.0);
        assert_eq!(p.accel_at(41.0), 0.0);
        assert_relative_eq!(p.time_to_speed(30.0, 0.1).unwrap(), 15.0, epsilon = 1e-9);
        assert_relative_eq!(
            p.scaled(0.8).time_to_speed(30.0, 0.1).unwrap(),
            15.0 / 0.8,
            epsilon = 1e-9
        );
        // The factor that makes it 20 s is 15/20.
        assert_relative_eq!(
            p.factor_for_time(30.0, 20.0, 0.1).unwrap(),
            0.75,
            epsilon = 1e-6
        );
        assert_eq!(p.time_to_speed(40.0, 0.1), None);
    }

    #[test]
    fn the_paper_profile_stepped_is_the_integrators_run() {
        // No shifts, no smoothing: the profile stepped as a simulator steps it reaches
        // 100 km/h when the integrator's run does (to the profile's linear interpolation).
        let v = intrepid();
        let p = accel_profile(&v, &Road::flat(), 0.0, 0.1).unwrap();
        let run = simulate(&Scenario::new(
            v,
            Road::flat(),
            Driver::default(),
            Simulation::new(0.1, 0.0, StopCondition::Speed { speed_kmh: 100.0 }, 100_000).unwrap(),
        ))
        .unwrap();
        let (t_model, _) = run.summary.to_100_kmh.unwrap();
        let t_profile = p.time_to_speed(100.0 / 3.6, 0.1).unwrap();
        assert_relative_eq!(t_profile, t_model, max_relative = 2e-3);
        assert_relative_eq!(
            p.factor_for_time(100.0 / 3.6, t_model, 0.1).unwrap(),
            1.0,
            max_relative = 2e-3
        );
    }
}
