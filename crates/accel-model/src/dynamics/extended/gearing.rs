//! Gearing and the engine's full-load curve (docs/model.md §10.4–10.5): the wheel force the
//! engine can give at a speed in each gear, and the gear an ideal driver selects.

use crate::error::{check_range, ModelError};
use crate::rules;
use std::f64::consts::PI;

/// The shape of the engine's full-load power curve, `P(n)/P_max = c1·r + c2·r² − c3·r³` with
/// `r = n/n_rated` (Leiderman's polynomial; Wong, *Theory of Ground Vehicles*, §3.1, and
/// Gillespie, *Fundamentals of Vehicle Dynamics*, ch. 2): `(1, 1, 1)` for spark-ignition
/// (petrol), `(0.6, 1.4, 1)` for direct-injection diesel. Both give `P = P_max` at `r = 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineCurve {
    /// Spark ignition: `(c1, c2, c3) = (1, 1, 1)`.
    Petrol,
    /// Compression ignition: `(c1, c2, c3) = (0.6, 1.4, 1)`.
    Diesel,
}

impl EngineCurve {
    /// `(c1, c2, c3)`.
    pub fn coefficients(self) -> (f64, f64, f64) {
        match self {
            Self::Petrol => (1.0, 1.0, 1.0),
            Self::Diesel => (0.6, 1.4, 1.0),
        }
    }

    /// `P(n)/P_max` at `r = n/n_rated` (never below 0).
    ///
    /// ```
    /// use accel_model::dynamics::extended::EngineCurve;
    /// assert_eq!(EngineCurve::Petrol.power_fraction(1.0), 1.0);
    /// assert!((EngineCurve::Diesel.power_fraction(1.0) - 1.0).abs() < 1e-15);
    /// // Petrol torque T ∝ P/n = c1 + c2·r − c3·r² peaks at r = 0.5, 1.25 × the torque at P_max.
    /// assert!((EngineCurve::Petrol.power_fraction(0.5) / 0.5 - 1.25).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn power_fraction(self, r: f64) -> f64 {
        let (c1, c2, c3) = self.coefficients();
        (c1 * r + c2 * r * r - c3 * r * r * r).max(0.0)
    }
}

/// A vehicle's gearbox, final drive, wheel and engine speeds, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Gearing {
    gear_ratios: Vec<f64>,
    final_drive: f64,
    wheel_radius_m: f64,
    rated_rpm: f64,
    max_rpm: f64,
    launch_rpm: f64,
    curve: EngineCurve,
    boost_torque_ratio: Option<f64>,
    max_torque_nm: Option<f64>,
}

/// The unchecked parts of a [`Gearing`].
#[derive(Debug, Clone, PartialEq)]
pub struct GearingSpec {
    /// Gear ratios, first gear first, each in (0, 10], 1–12 of them.
    pub gear_ratios: Vec<f64>,
    /// Final drive (axle) ratio, in (0, 10].
    pub final_drive: f64,
    /// Dynamic rolling radius of the driven wheels, m, in [0.15, 0.8].
    pub wheel_radius_m: f64,
    /// Engine speed at rated power, rpm, in [1000, 20000].
    pub rated_rpm: f64,
    /// Highest engine speed used (the upshift point and the limiter), rpm, in
    /// [rated_rpm, 1.5·rated_rpm].
    pub max_rpm: f64,
    /// Engine speed held while the clutch or converter slips at launch, rpm, in
    /// [0.2·rated_rpm, rated_rpm].
    pub launch_rpm: f64,
    /// The full-load curve's shape.
    pub curve: EngineCurve,
    /// Turbocharged: the boost plateau's torque over the torque at rated power, `τ`, in
    /// [1, 2]; none: naturally aspirated (the curve alone). See [`Gearing::power_fraction`].
    pub boost_torque_ratio: Option<f64>,
    /// The engine's torque ceiling, N·m, in (0, 5000], if known (the launch limit).
    pub max_torque_nm: Option<f64>,
}

impl Gearing {
    /// Checks every field, naming it (`gear_ratios/2`, `final_drive`, ...).
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming the first field out of range.
    pub fn new(spec: GearingSpec) -> Result<Self, ModelError> {
        if spec.gear_ratios.is_empty() || spec.gear_ratios.len() > 12 {
            return Err(ModelError::invalid(
                "gear_ratios",
                "must list 1 to 12 ratios, first gear first",
            ));
        }
        for (i, &g) in spec.gear_ratios.iter().enumerate() {
            let field = format!("gear_ratios/{i}");
            // Not necessarily falling: gearboxes with two output shafts and two final drives
            // list ratios against one of them (the development data has ten such cars).
            rules::GEAR_RATIO.check_as(&field, g)?;
        }
        rules::FINAL_DRIVE.check(spec.final_drive)?;
        rules::WHEEL_RADIUS_M.check(spec.wheel_radius_m)?;
        rules::RATED_RPM.check(spec.rated_rpm)?;
        let n = spec.rated_rpm;
        check_range("max_rpm", spec.max_rpm, n, false, 1.5 * n, false)?;
        check_range("launch_rpm", spec.launch_rpm, 0.2 * n, false, n, false)?;
        if let Some(t) = spec.max_torque_nm {
            rules::MAX_TORQUE_NM.check(t)?;
        }
        if let Some(tau) = spec.boost_torque_ratio {
            rules::BOOST_TORQUE_RATIO.check(tau)?;
        }
        Ok(Self {
            gear_ratios: spec.gear_ratios,
            final_drive: spec.final_drive,
            wheel_radius_m: spec.wheel_radius_m,
            rated_rpm: spec.rated_rpm,
            max_rpm: spec.max_rpm,
            launch_rpm: spec.launch_rpm,
            curve: spec.curve,
            boost_torque_ratio: spec.boost_torque_ratio,
            max_torque_nm: spec.max_torque_nm,
        })
    }

    /// Highest engine speed, rpm.
    pub fn max_rpm(&self) -> f64 {
        self.max_rpm
    }

    /// Launch engine speed, rpm.
    pub fn launch_rpm(&self) -> f64 {
        self.launch_rpm
    }

    /// Engine speed at rated power, rpm.
    pub fn rated_rpm(&self) -> f64 {
        self.rated_rpm
    }

    /// The gear ratios, first gear first.
    pub fn gear_ratios(&self) -> &[f64] {
        &self.gear_ratios
    }

    /// The final drive ratio.
    pub fn final_drive(&self) -> f64 {
        self.final_drive
    }

    /// The dynamic wheel radius, m.
    pub fn wheel_radius_m(&self) -> f64 {
        self.wheel_radius_m
    }

    /// The full-load curve.
    pub fn curve(&self) -> EngineCurve {
        self.curve
    }

    /// The torque ceiling, N·m.
    pub fn max_torque_nm(&self) -> Option<f64> {
        self.max_torque_nm
    }

    /// The boost plateau's torque ratio `τ`, if turbocharged.
    pub fn boost_torque_ratio(&self) -> Option<f64> {
        self.boost_torque_ratio
    }

    /// Full-load power over `P_max` at `r = n/n_rated` (§10.4): the curve's, and for a
    /// turbocharged engine below rated speed the larger of that and the boost plateau
    /// `min(τ·r, 1)`. The boost controller holds the torque at `τ` times the torque at rated
    /// power until the power reaches `P_max`, and then the power, to rated speed (a
    /// brochure's "110 kW at 5000–6000 rpm, 250 N·m at 1500–3500 rpm"); above rated speed
    /// the curve alone. Boost only adds torque: with `τ = 1` a petrol curve is unchanged (its
    /// `P ≥ r·P_max` on [0, 1]). The engine never runs below `launch_rpm` under load (the
    /// clutch slips there), above any turbocharger's spool-up speed at the defaults.
    ///
    /// ```
    /// use accel_model::dynamics::extended::{EngineCurve, Gearing, GearingSpec};
    /// let turbo = |tau| Gearing::new(GearingSpec {
    ///     gear_ratios: vec![3.5, 1.0], final_drive: 4.0, wheel_radius_m: 0.3,
    ///     rated_rpm: 5000.0, max_rpm: 5250.0, launch_rpm: 3500.0,
    ///     curve: EngineCurve::Petrol, boost_torque_ratio: tau, max_torque_nm: None,
    /// }).unwrap();
    /// // At r = 0.7 the petrol curve gives 0.7 + 0.49 − 0.343 = 0.847; a plateau of
    /// // 1.3 × the rated torque gives 0.91; from r = 1/1.3 = 0.77 to 1, P_max.
    /// assert!((turbo(None).power_fraction(0.7) - 0.847).abs() < 1e-12);
    /// assert!((turbo(Some(1.3)).power_fraction(0.7) - 0.91).abs() < 1e-12);
    /// assert_eq!(turbo(Some(1.3)).power_fraction(0.85), 1.0);
    /// // Above rated speed, the curve: 1.05 + 1.1025 − 1.157625.
    /// assert!((turbo(Some(1.3)).power_fraction(1.05) - 0.994_875).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn power_fraction(&self, r: f64) -> f64 {
        let curve = self.curve.power_fraction(r);
        match self.boost_torque_ratio {
            Some(tau) if r < 1.0 => curve.max((tau * r).min(1.0)),
            _ => curve,
        }
    }

    /// The number of gears.
    pub fn gears(&self) -> usize {
        self.gear_ratios.len()
    }

    /// Overall ratio of gear `i` (0-based): `i_g·i_f`.
    #[inline]
    pub fn overall_ratio(&self, gear: usize) -> f64 {
        self.gear_ratios[gear] * self.final_drive
    }

    /// Engine speed in gear `gear` at `speed_mps` with the clutch closed, rpm:
    /// `n = v·i_g·i_f/r·60/(2π)`.
    #[inline]
    pub fn engine_rpm(&self, gear: usize, speed_mps: f64) -> f64 {
        speed_mps / self.wheel_radius_m * self.overall_ratio(gear) * 60.0 / (2.0 * PI)
    }

    /// The speed at which gear `gear` reaches `max_rpm`, m/s.
    pub fn top_speed_in_gear_mps(&self, gear: usize) -> f64 {
        self.max_rpm * 2.0 * PI / 60.0 * self.wheel_radius_m / self.overall_ratio(gear)
    }

    /// Wheel force from the engine in `gear` at `speed_mps`, N, before the driveline's
    /// efficiency: `T(n)·i_g·i_f/r`, `T(n) = P(n)/ω(n)` from the full-load power of rated
    /// power `power_kw` ([`Gearing::power_fraction`], capped at `max_torque_nm`), with the
    /// engine held at `launch_rpm` while the wheels turn slower than that (clutch or
    /// converter slipping). `None` above `max_rpm`.
    #[inline]
    pub fn wheel_force_n(&self, gear: usize, speed_mps: f64, power_kw: f64) -> Option<f64> {
        let n = self.engine_rpm(gear, speed_mps);
        if n > self.max_rpm * (1.0 + 1e-12) {
            return None;
        }
        let n = n.max(self.launch_rpm);
        let omega = n * 2.0 * PI / 60.0;
        let mut torque = 1000.0 * power_kw * self.power_fraction(n / self.rated_rpm) / omega;
        if let Some(t) = self.max_torque_nm {
            torque = torque.min(t);
        }
        Some(torque * self.overall_ratio(gear) / self.wheel_radius_m)
    }

    /// The gear an ideal driver selects at `speed_mps`: the one giving the most wheel force
    /// within `max_rpm` (ties to the higher gear), with that force; above the top gear's
    /// `max_rpm`, the top gear and `None` (the limiter holds the engine there).
    #[inline]
    pub fn best_gear(&self, speed_mps: f64, power_kw: f64) -> (usize, Option<f64>) {
        let mut best: (usize, Option<f64>) = (self.gears() - 1, None);
        for gear in 0..self.gears() {
            if let Some(f) = self.wheel_force_n(gear, speed_mps, power_kw) {
                if best.1.is_none_or(|b| f >= b) {
                    best = (gear, Some(f));
                }
            }
        }
        best
    }

    /// The top gear's full-load wheel force at `max_rpm`, N: what the limiter can give at
    /// most to hold the speed.
    pub fn limiter_force_n(&self, power_kw: f64) -> f64 {
        let top = self.gears() - 1;
        self.wheel_force_n(top, self.top_speed_in_gear_mps(top), power_kw)
            .unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn five_speed() -> Gearing {
        Gearing::new(five_speed_spec()).unwrap()
    }

    #[test]
    fn engine_speed_is_v_times_ratio_over_radius() {
        // 100 km/h in 4th: 27.778/0.30·0.97·4.0 = 359.26 rad/s = 3430.67 rpm (hand calculation).
        let g = five_speed();
        assert_relative_eq!(
            g.engine_rpm(3, 100.0 / 3.6),
            100.0 / 3.6 / 0.30 * 0.97 * 4.0 * 60.0 / (2.0 * PI),
            max_relative = 1e-15
        );
        assert_relative_eq!(g.engine_rpm(3, 100.0 / 3.6), 3430.67, epsilon = 0.01);
    }

    #[test]
    fn at_rated_speed_the_wheel_power_is_rated_power() {
        // F·v = P_max where n = n_rated, in every gear.
        let g = five_speed();
        for gear in 0..g.gears() {
            let v = 6000.0 * 2.0 * PI / 60.0 * 0.30 / g.overall_ratio(gear);
            let f = g.wheel_force_n(gear, v, 74.0).unwrap();
            assert_relative_eq!(f * v, 74_000.0, max_relative = 1e-12);
        }
    }

    #[test]
    fn launch_holds_the_engine_speed_and_torque_is_capped() {
        let g = five_speed();
        // Below launch rpm the force is that at launch rpm: T(4200)·i/r, constant.
        let a = g.wheel_force_n(0, 0.0, 74.0).unwrap();
        let b = g.wheel_force_n(0, 1.0, 74.0).unwrap();
        assert_eq!(a, b);
        let r: f64 = 0.7;
        let torque = 74_000.0 * (r + r * r - r * r * r) / (4200.0 * 2.0 * PI / 60.0);
        assert_relative_eq!(a, torque * 3.55 * 4.0 / 0.30, max_relative = 1e-12);
        let capped = Gearing::new(GearingSpec {
            max_torque_nm: Some(100.0),
            ..five_speed_spec()
        })
        .unwrap();
        assert_relative_eq!(
            capped.wheel_force_n(0, 0.0, 74.0).unwrap(),
            100.0 * 3.55 * 4.0 / 0.30,
            max_relative = 1e-15
        );
    }

    fn five_speed_spec() -> GearingSpec {
        GearingSpec {
            gear_ratios: vec![3.55, 1.9, 1.31, 0.97, 0.82],
            final_drive: 4.0,
            wheel_radius_m: 0.30,
            rated_rpm: 6000.0,
            max_rpm: 6300.0,
            launch_rpm: 4200.0,
            curve: EngineCurve::Petrol,
            boost_torque_ratio: None,
            max_torque_nm: None,
        }
    }

    #[test]
    fn the_limiter_cuts_the_force() {
        let g = five_speed();
        let v = g.top_speed_in_gear_mps(4);
        assert!(g.wheel_force_n(4, v * 0.999, 74.0).is_some());
        assert!(g.wheel_force_n(4, v * 1.001, 74.0).is_none());
        assert_eq!(g.best_gear(v * 1.001, 74.0), (4, None));
        // At rest first gear gives the most force.
        assert_eq!(g.best_gear(0.0, 74.0).0, 0);
    }

    #[test]
    fn boost_holds_the_torque_then_the_power() {
        let boosted = Gearing::new(GearingSpec {
            boost_torque_ratio: Some(1.3),
            ..five_speed_spec()
        })
        .unwrap();
        let plain = five_speed();
        let t_rated = 74_000.0 / (6000.0 * 2.0 * PI / 60.0);
        // At launch (r = 0.7) the plateau: 1.3 × the rated torque, against the petrol
        // curve's 1 + 0.7 − 0.49 = 1.21 ×.
        let f = boosted.wheel_force_n(0, 0.0, 74.0).unwrap();
        assert_relative_eq!(f, 1.3 * t_rated * 3.55 * 4.0 / 0.30, max_relative = 1e-12);
        let f = plain.wheel_force_n(0, 0.0, 74.0).unwrap();
        assert_relative_eq!(f, 1.21 * t_rated * 3.55 * 4.0 / 0.30, max_relative = 1e-12);
        // From 6000/1.3 = 4615 rpm to rated, P_max: F·v = P in every gear at 5000 rpm.
        for gear in 0..5 {
            let v = 5000.0 * 2.0 * PI / 60.0 * 0.30 / boosted.overall_ratio(gear);
            let f = boosted.wheel_force_n(gear, v, 74.0).unwrap();
            assert_relative_eq!(f * v, 74_000.0, max_relative = 1e-12);
        }
        // Above rated speed the curve alone, boosted or not.
        let v = 6200.0 * 2.0 * PI / 60.0 * 0.30 / boosted.overall_ratio(2);
        assert_eq!(
            boosted.wheel_force_n(2, v, 74.0),
            plain.wheel_force_n(2, v, 74.0)
        );
        let err = Gearing::new(GearingSpec {
            boost_torque_ratio: Some(0.9),
            ..five_speed_spec()
        })
        .unwrap_err();
        assert_eq!(err.field(), "boost_torque_ratio");
    }

    #[test]
    fn ratios_and_speeds_are_checked() {
        let err = Gearing::new(GearingSpec {
            gear_ratios: vec![3.0, 0.0],
            ..five_speed_spec()
        })
        .unwrap_err();
        assert_eq!(err.field(), "gear_ratios/1");
        let err = Gearing::new(GearingSpec {
            max_rpm: 5000.0,
            ..five_speed_spec()
        })
        .unwrap_err();
        assert_eq!(err.field(), "max_rpm");
    }
}
