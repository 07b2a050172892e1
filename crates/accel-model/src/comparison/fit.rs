//! Calibration of the comparison models and the five-domain goodness of fit (§6, the
//! paper's Figure 3).

use super::dual_regime::DualRegime;
use super::linear_decay::LinearDecay;
use super::searle::Searle;
use crate::error::ModelError;
use crate::kinematics::Kinematics;

/// Most observed samples accepted.
pub const MAX_OBSERVATIONS: usize = 100_000;

/// Observed samples as a reference: time and speed, optionally distance. Times are taken
/// from the first sample (which becomes t = 0, its speed the models' initial speed), and
/// distances from the first sample's distance. Acceleration is
/// taken by central differences (one-sided at the ends); a missing distance by the
/// trapezoidal rule from 0.
///
/// # Errors
/// [`ModelError::Invalid`] naming `observations` (3 to 100 000 samples, columns of one
/// length) or `observations/t_s/{i}` (finite, strictly increasing, ≥ 0),
/// `observations/speed_kmh/{i}` (finite, in [0, 500]), `observations/distance_m/{i}`
/// (finite, non-decreasing).
pub fn reference_from_observations(
    t_s: &[f64],
    speed_mps: &[f64],
    distance_m: Option<&[f64]>,
) -> Result<Kinematics, ModelError> {
    let n = t_s.len();
    if !(3..=MAX_OBSERVATIONS).contains(&n)
        || speed_mps.len() != n
        || distance_m.is_some_and(|d| d.len() != n)
    {
        return Err(ModelError::invalid(
            "observations",
            format!("needs between 3 and {MAX_OBSERVATIONS} samples (got {n})"),
        ));
    }
    for i in 0..n {
        if !(t_s[i].is_finite() && t_s[i] >= 0.0) || (i > 0 && t_s[i] <= t_s[i - 1]) {
            return Err(ModelError::invalid(
                format!("observations/t_s/{i}"),
                "times must be finite, non-negative and strictly increasing",
            ));
        }
        if !(speed_mps[i].is_finite() && speed_mps[i] >= 0.0 && speed_mps[i] * 3.6 <= 500.0) {
            return Err(ModelError::invalid(
                format!("observations/speed_kmh/{i}"),
                "must be a finite number in [0, 500]",
            ));
        }
        if let Some(d) = distance_m {
            if !d[i].is_finite() || (i > 0 && d[i] < d[i - 1]) {
                return Err(ModelError::invalid(
                    format!("observations/distance_m/{i}"),
                    "distances must be finite and non-decreasing",
                ));
            }
        }
    }
    let x_m = match distance_m {
        Some(d) => d.to_vec(),
        None => {
            let mut x = Vec::with_capacity(n);
            x.push(0.0);
            for i in 1..n {
                x.push(x[i - 1] + 0.5 * (speed_mps[i] + speed_mps[i - 1]) * (t_s[i] - t_s[i - 1]));
            }
            x
        }
    };
    let accel_mps2 = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            (speed_mps[b] - speed_mps[a]) / (t_s[b] - t_s[a])
        })
        .collect();
    let (t0, x0) = (t_s[0], x_m[0]);
    Ok(Kinematics {
        t_s: t_s.iter().map(|t| t - t0).collect(),
        x_m: x_m.iter().map(|x| x - x0).collect(),
        speed_mps: speed_mps.to_vec(),
        accel_mps2,
    })
}

/// RMSE of a model against the reference in the paper's five domains (§6), evaluated at the
/// reference's samples. Speeds in km/h, accelerations in m/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DomainErrors {
    /// Speed against distance, km/h.
    pub speed_distance_kmh: f64,
    /// Speed against time, km/h.
    pub speed_time_kmh: f64,
    /// Acceleration against speed, m/s².
    pub accel_speed_mps2: f64,
    /// Acceleration against time, m/s².
    pub accel_time_mps2: f64,
    /// Acceleration against distance, m/s².
    pub accel_distance_mps2: f64,
    /// Reference samples at which the model's values were finite in every domain
    /// (Searle's and an out-of-domain polynomial's accelerations are infinite at rest).
    pub points: usize,
}

/// Linear interpolation of `ys` over non-decreasing `xs` at `x`, held at the ends.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs.partition_point(|&v| v <= x).clamp(1, n - 1);
    let (x0, x1) = (xs[i - 1], xs[i]);
    if x1 <= x0 {
        return ys[i];
    }
    let w = (x - x0) / (x1 - x0);
    ys[i - 1] + w * (ys[i] - ys[i - 1])
}

/// Five-domain RMSE of `model` (sampled densely enough to interpolate) against `reference`.
/// Where the reference goes beyond the model's range (a distance or speed the model never
/// reaches), the model's last value is held.
pub fn domain_errors(model: &Kinematics, reference: &Kinematics) -> DomainErrors {
    // Speed as an abscissa must be non-decreasing: use the running maximum.
    let mut speed_axis = model.speed_mps.clone();
    for i in 1..speed_axis.len() {
        speed_axis[i] = speed_axis[i].max(speed_axis[i - 1]);
    }
    let mut sums = [0.0f64; 5];
    let mut points = 0usize;
    for i in 0..reference.len() {
        let (t, x, u, a) = (
            reference.t_s[i],
            reference.x_m[i],
            reference.speed_mps[i],
            reference.accel_mps2[i],
        );
        let d = [
            (interpolate(&model.x_m, &model.speed_mps, x) - u) * 3.6,
            (interpolate(&model.t_s, &model.speed_mps, t) - u) * 3.6,
            interpolate(&speed_axis, &model.accel_mps2, u) - a,
            interpolate(&model.t_s, &model.accel_mps2, t) - a,
            interpolate(&model.x_m, &model.accel_mps2, x) - a,
        ];
        if d.iter().all(|v| v.is_finite()) {
            points += 1;
            for (s, v) in sums.iter_mut().zip(d) {
                *s += v * v;
            }
        }
    }
    let rmse = |s: f64| {
        if points == 0 {
            f64::NAN
        } else {
            (s / points as f64).sqrt()
        }
    };
    DomainErrors {
        speed_distance_kmh: rmse(sums[0]),
        speed_time_kmh: rmse(sums[1]),
        accel_speed_mps2: rmse(sums[2]),
        accel_time_mps2: rmse(sums[3]),
        accel_distance_mps2: rmse(sums[4]),
        points,
    }
}

/// The three comparison models fitted to a reference as the paper fits them (§6); the
/// polynomial is calibrated separately from the dynamics model's `(u_f, x_f, t_f)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Fits {
    /// Linear decay, least squares in acceleration–speed.
    pub linear_decay: Result<LinearDecay, ModelError>,
    /// Dual regime, least squares in speed–time.
    pub dual_regime: Result<DualRegime, ModelError>,
    /// Searle, least squares in speed–time.
    pub searle: Result<Searle, ModelError>,
}

/// Fits linear decay, dual regime and Searle to `reference`, each from the reference's
/// initial speed.
pub fn fit_all(reference: &Kinematics) -> Fits {
    let u0 = reference.speed_mps[0];
    Fits {
        linear_decay: LinearDecay::fit(&reference.speed_mps, &reference.accel_mps2, u0),
        dual_regime: DualRegime::fit(&reference.t_s, &reference.speed_mps, u0),
        searle: Searle::fit(&reference.t_s, &reference.speed_mps, u0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::comparison::ClosedForm;
    use approx::assert_relative_eq;

    #[test]
    fn a_model_against_itself_has_no_error() {
        let m = LinearDecay::new(2.0, 40.0, 0.0).unwrap();
        let k = m.trajectory(0.1, 60.0);
        let e = domain_errors(&k, &k);
        assert_eq!(e.points, k.len());
        for v in [
            e.speed_distance_kmh,
            e.speed_time_kmh,
            e.accel_speed_mps2,
            e.accel_time_mps2,
            e.accel_distance_mps2,
        ] {
            assert!(v.abs() < 1e-12, "{e:?}");
        }
    }

    #[test]
    fn a_constant_offset_gives_that_rmse() {
        // Reference speed 1 m/s above a constant-speed model everywhere: 3.6 km/h in
        // speed–time; the accelerations agree (0).
        let model = Kinematics::sample(0.1, 10.0, |t| (10.0 * t, 10.0, 0.0));
        let reference = Kinematics::sample(1.0, 10.0, |t| (10.0 * t, 11.0, 0.0));
        let e = domain_errors(&model, &reference);
        assert_relative_eq!(e.speed_time_kmh, 3.6, max_relative = 1e-12);
        assert_relative_eq!(e.speed_distance_kmh, 3.6, max_relative = 1e-12);
        assert_eq!(e.accel_time_mps2, 0.0);
    }

    #[test]
    fn observations_get_differences_and_trapezoids() {
        // u = 2t: central differences give a = 2 exactly; the trapezoid gives x = t².
        let t = [0.0, 1.0, 2.0, 3.0];
        let u = [0.0, 2.0, 4.0, 6.0];
        let r = reference_from_observations(&t, &u, None).unwrap();
        assert_eq!(r.accel_mps2, vec![2.0; 4]);
        assert_eq!(r.x_m, vec![0.0, 1.0, 4.0, 9.0]);
        let e = reference_from_observations(&[0.0, 1.0, 1.0], &u[..3], None).unwrap_err();
        assert_eq!(e.field(), "observations/t_s/2");
    }
}
