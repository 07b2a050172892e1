//! Calibration to observed runs (docs/model.md §12): the parameters of a scenario that make
//! its run closest, in least squares, to observed speeds (or distances) over time — as the
//! paper calibrated η per vehicle from its field runs.
//!
//! The fit is Nelder–Mead (argmin) on the sum of squared residuals at the observed times,
//! within each parameter's physical range. Its uncertainty is the Gauss–Newton one at the
//! optimum: `cov = s²·(JᵀJ)⁻¹`, `s² = SSE/(n − p)`, `J` by central differences. A parameter
//! the observations do not depend on (friction in a run that is power-limited throughout),
//! or two that they cannot tell apart, is refused, not fitted.

use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;

use crate::comparison::fit::{domain_errors, DomainErrors};
use crate::dynamics::extended::Extension;
use crate::dynamics::road::{Road, RoadSpec};
use crate::dynamics::vehicle::Vehicle;
use crate::dynamics::{simulate, Driver, Scenario, Simulation, StopCondition};
use crate::error::ModelError;
use crate::kinematics::Kinematics;
use crate::vocabulary::Words;

crate::vocabulary::words! {
    /// A parameter to fit, by the name of the input it sets.
    #[schema = "ParameterName"]
    pub enum Parameter {
        /// `vehicle.efficiency` η, in [0.05, 1].
        Efficiency = "efficiency",
        /// `road.friction_coefficient` μ, in [0.05, 1.5].
        FrictionCoefficient = "friction_coefficient",
        /// `vehicle.physics.mass_factor` δ_0 of the extended physics, in [1, 2].
        MassFactor = "mass_factor",
        /// `driver.acceleration_factor` γ (Eq 33), in [0.05, 1].
        AccelerationFactor = "acceleration_factor",
    }
}

impl Parameter {
    /// The range it is fitted in.
    pub fn range(self) -> (f64, f64) {
        match self {
            Self::Efficiency | Self::AccelerationFactor => (0.05, 1.0),
            Self::FrictionCoefficient => (0.05, 1.5),
            Self::MassFactor => (1.0, 2.0),
        }
    }

    /// Its value in a scenario.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] for the mass factor of a vehicle under the paper's physics.
    pub fn value(self, s: &Scenario) -> Result<f64, ModelError> {
        Ok(match self {
            Self::Efficiency => s.vehicle.spec().efficiency,
            Self::FrictionCoefficient => s.road.spec().friction_coefficient,
            Self::AccelerationFactor => s.driver.acceleration_factor(),
            Self::MassFactor => s
                .vehicle
                .extension()
                .map(Extension::mass_factor_base)
                .ok_or_else(|| {
                    ModelError::invalid(
                        "mass_factor",
                        "is a parameter of the extended physics: give the vehicle \"physics\": {\"variant\": \"extended\"}",
                    )
                })?,
        })
    }

    fn set(self, s: &mut Scenario, v: f64) -> Result<(), ModelError> {
        match self {
            Self::Efficiency => {
                let mut spec = s.vehicle.spec().clone();
                spec.efficiency = v;
                let mut vehicle = Vehicle::new(spec)?;
                if let Some(e) = s.vehicle.extension() {
                    vehicle = vehicle.with_extension(e.clone());
                }
                s.vehicle = vehicle;
            }
            Self::FrictionCoefficient => {
                s.road = Road::new(RoadSpec {
                    friction_coefficient: v,
                    ..s.road.spec().clone()
                })?;
            }
            Self::AccelerationFactor => {
                s.driver = Driver::new(v, s.driver.smoothing_alpha())?;
            }
            Self::MassFactor => {
                if let Some(e) = s.vehicle.extension() {
                    let e = e.with_mass_factor_base(v)?;
                    let vehicle = Vehicle::new(s.vehicle.spec().clone())?;
                    s.vehicle = vehicle.with_extension(e);
                }
            }
        }
        Ok(())
    }
}

/// What was observed at each time.
#[derive(Debug, Clone, PartialEq)]
pub enum Observed {
    /// Speeds, m/s.
    Speed(Vec<f64>),
    /// Distances from the first sample, m.
    Distance(Vec<f64>),
}

/// Why a calibration could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibrationError {
    /// An input or a run of the model failed.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The observations cannot identify a parameter (index into the list), with why.
    #[error("{reason}")]
    Unidentifiable {
        /// Index into the parameter list.
        index: usize,
        /// Why, with the numbers.
        reason: String,
    },
}

/// A fitted parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fitted {
    /// Which.
    pub parameter: Parameter,
    /// The scenario's value.
    pub initial: f64,
    /// The fitted value.
    pub value: f64,
    /// Its standard uncertainty (one standard deviation).
    pub uncertainty: f64,
}

/// A calibration's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// One per parameter, in the order asked.
    pub fitted: Vec<Fitted>,
    /// RMSE of the residuals (km/h for speeds, m for distances) before and after.
    pub residual_rmse_before: f64,
    /// After.
    pub residual_rmse_after: f64,
    /// The paper's five-domain RMSE against the observations, before and after.
    pub domains_before: DomainErrors,
    /// After.
    pub domains_after: DomainErrors,
    /// Model runs done.
    pub evaluations: usize,
    /// The scenario with the fitted values.
    pub scenario: Scenario,
}

#[derive(Clone, Copy)]
struct Problem<'a> {
    base: &'a Scenario,
    parameters: &'a [Parameter],
    t_s: &'a [f64],
    observed: &'a Observed,
}

impl Problem<'_> {
    /// The scenario with `theta`, run to the last observed time.
    fn run(&self, theta: &[f64]) -> Result<Kinematics, ModelError> {
        let mut s = self.base.clone();
        for (p, &v) in self.parameters.iter().zip(theta) {
            p.set(&mut s, v)?;
        }
        let sim = &s.simulation;
        let t_end = self.t_s[self.t_s.len() - 1];
        s.simulation = Simulation::new(
            sim.dt_s(),
            sim.initial_speed_mps() * 3.6,
            StopCondition::Time { t_s: t_end },
            sim.max_steps(),
        )?;
        let run = simulate(&s)?;
        Ok(Kinematics::from_trajectory(&run.trajectory))
    }

    /// Residuals at the observed times: km/h for speeds, m for distances.
    fn residuals(&self, theta: &[f64]) -> Result<Vec<f64>, ModelError> {
        let k = self.run(theta)?;
        Ok(match self.observed {
            Observed::Speed(u) => self
                .t_s
                .iter()
                .zip(u)
                .map(|(&t, &u)| (at(&k.t_s, &k.speed_mps, t) - u) * 3.6)
                .collect(),
            Observed::Distance(x) => self
                .t_s
                .iter()
                .zip(x)
                .map(|(&t, &x)| at(&k.t_s, &k.x_m, t) - x)
                .collect(),
        })
    }

    fn sse(&self, theta: &[f64]) -> f64 {
        let inside = self.parameters.iter().zip(theta).all(|(p, &v)| {
            let (lo, hi) = p.range();
            (lo..=hi).contains(&v)
        });
        if !inside {
            return f64::INFINITY;
        }
        self.residuals(theta)
            .map_or(f64::INFINITY, |r| r.iter().map(|v| v * v).sum())
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, theta: &Self::Param) -> Result<f64, argmin::core::Error> {
        Ok(self.sse(theta))
    }
}

/// Linear interpolation on the run's time grid.
/// A run of one row (it stopped at its start) is that row's value at every time.
fn at(ts: &[f64], ys: &[f64], t: f64) -> f64 {
    if ts.len() < 2 {
        return ys.first().copied().unwrap_or(f64::NAN);
    }
    let i = ts.partition_point(|&v| v <= t).clamp(1, ts.len() - 1);
    let (t0, t1) = (ts[i - 1], ts[i]);
    if t1 <= t0 {
        return ys[i];
    }
    ys[i - 1] + (t - t0) / (t1 - t0) * (ys[i] - ys[i - 1])
}

/// Least squares with fewer than this change per 10 % of a parameter (in the residuals'
/// unit, RMS over the samples) is no information.
const MIN_SENSITIVITY: f64 = 1e-3;
/// Largest condition number of `JᵀJ` (scaled) for parameters to be told apart.
const MAX_CONDITION: f64 = 1e8;

/// Fits `parameters` of `base` to the observations at `t_s` (from 0, the run's start; the
/// run starts at the scenario's initial speed).
///
/// # Errors
/// [`CalibrationError::Model`] for an invalid parameter or observation;
/// [`CalibrationError::Unidentifiable`] as the module says.
pub fn calibrate(
    base: &Scenario,
    parameters: &[Parameter],
    t_s: &[f64],
    observed: &Observed,
    reference: &Kinematics,
) -> Result<Calibration, CalibrationError> {
    let initial: Vec<f64> = parameters
        .iter()
        .enumerate()
        .map(|(i, p)| {
            p.value(base)
                .map_err(|e| e.within(&format!("parameters/{i}")))
        })
        .collect::<Result<_, _>>()?;
    let problem = Problem {
        base,
        parameters,
        t_s,
        observed,
    };
    let before = problem.residuals(&initial)?;
    let n = before.len();
    // Identifiability at the start: each parameter must move the residuals.
    let jac0 = jacobian(&problem, &initial)?;
    for (j, p) in parameters.iter().enumerate() {
        let s = column_rms(&jac0, j) * 0.1 * initial[j];
        if s < MIN_SENSITIVITY {
            return Err(CalibrationError::Unidentifiable {
                index: j,
                reason: format!(
                    "the observations do not depend on {}: a 10 % change moves the run by {s:.2e} (RMS, in the observations' unit) — e.g. friction in a run that is power-limited throughout",
                    p.word()
                ),
            });
        }
    }
    // Nelder–Mead from a simplex of ±10 % steps.
    let mut simplex = vec![initial.clone()];
    for j in 0..parameters.len() {
        let mut v = initial.clone();
        let (lo, hi) = parameters[j].range();
        let step = 0.1 * initial[j];
        v[j] = if initial[j] + step <= hi {
            initial[j] + step
        } else {
            (initial[j] - step).max(lo)
        };
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-14)
        .map_err(|e| ModelError::invalid("parameters", e.to_string()))?;
    let result = Executor::new(problem, solver)
        .configure(|s| s.max_iters(100 * (parameters.len() as u64 + 1)))
        .run()
        .map_err(|e| ModelError::invalid("observations", e.to_string()))?;
    let state = result.state();
    let best = state.get_best_param().cloned().unwrap_or(initial.clone());
    let evaluations: usize = state
        .get_func_counts()
        .values()
        .copied()
        .sum::<u64>()
        .try_into()
        .unwrap_or(usize::MAX);
    let after = problem.residuals(&best)?;
    let sse: f64 = after.iter().map(|v| v * v).sum();
    let jac = jacobian(&problem, &best)?;
    let cov = covariance(
        &jac,
        parameters.len(),
        sse / (n.saturating_sub(parameters.len())).max(1) as f64,
    )
    .map_err(|(a, b)| CalibrationError::Unidentifiable {
        index: b,
        reason: format!(
            "the observations cannot tell {} from {}: changing one can be made up by the other",
            parameters[a].word(),
            parameters[b].word()
        ),
    })?;
    let mut scenario = base.clone();
    for (p, &v) in parameters.iter().zip(&best) {
        p.set(&mut scenario, v)?;
    }
    let rms = |r: &[f64]| (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt();
    let domains = |theta: &[f64]| problem.run(theta).map(|k| domain_errors(&k, reference));
    Ok(Calibration {
        fitted: parameters
            .iter()
            .enumerate()
            .map(|(j, &p)| Fitted {
                parameter: p,
                initial: initial[j],
                value: best[j],
                uncertainty: cov[j * parameters.len() + j].max(0.0).sqrt(),
            })
            .collect(),
        residual_rmse_before: rms(&before),
        residual_rmse_after: rms(&after),
        domains_before: domains(&initial)?,
        domains_after: domains(&best)?,
        // Nelder–Mead's, two Jacobians (2 runs per parameter each), the residuals before
        // and after, and the five-domain runs before and after.
        evaluations: evaluations + 4 * parameters.len() + 4,
        scenario,
    })
}

/// `J[i][j] = ∂r_i/∂θ_j` by central differences (row-major, n × p), steps inside the range.
fn jacobian(problem: &Problem<'_>, theta: &[f64]) -> Result<Vec<Vec<f64>>, ModelError> {
    let mut columns = Vec::with_capacity(theta.len());
    for (j, p) in problem.parameters.iter().enumerate() {
        let (lo, hi) = p.range();
        let h = 1e-4 * theta[j].abs().max(0.01);
        let (a, b) = ((theta[j] - h).max(lo), (theta[j] + h).min(hi));
        let mut ta = theta.to_vec();
        let mut tb = theta.to_vec();
        ta[j] = a;
        tb[j] = b;
        let (ra, rb) = (problem.residuals(&ta)?, problem.residuals(&tb)?);
        columns.push(ra.iter().zip(&rb).map(|(x, y)| (y - x) / (b - a)).collect());
    }
    Ok(columns)
}

fn column_rms(columns: &[Vec<f64>], j: usize) -> f64 {
    let c = &columns[j];
    (c.iter().map(|v| v * v).sum::<f64>() / c.len() as f64).sqrt()
}

/// `s²·(JᵀJ)⁻¹` (row-major p × p) by Gauss–Jordan on the scaled matrix; `Err((a, b))` when
/// column `b` is (nearly) a combination of the others (`a` its strongest partner).
fn covariance(columns: &[Vec<f64>], p: usize, s2: f64) -> Result<Vec<f64>, (usize, usize)> {
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut m = vec![0.0; p * p];
    for a in 0..p {
        for b in 0..p {
            m[a * p + b] = dot(&columns[a], &columns[b]);
        }
    }
    let d: Vec<f64> = (0..p)
        .map(|i| m[i * p + i].sqrt().max(f64::MIN_POSITIVE))
        .collect();
    // Correlation matrix C = D⁻¹ M D⁻¹; invert it.
    let mut c: Vec<f64> = (0..p * p).map(|k| m[k] / (d[k / p] * d[k % p])).collect();
    for a in 0..p {
        for b in 0..a {
            if c[a * p + b].abs() > 1.0 - 1.0 / MAX_CONDITION.sqrt() {
                return Err((b, a));
            }
        }
    }
    let mut inv: Vec<f64> = (0..p * p)
        .map(|k| f64::from(u8::from(k / p == k % p)))
        .collect();
    for col in 0..p {
        let pivot = c[col * p + col];
        if pivot.abs() < 1.0 / MAX_CONDITION {
            return Err((col.saturating_sub(1), col));
        }
        for k in 0..p {
            c[col * p + k] /= pivot;
            inv[col * p + k] /= pivot;
        }
        for row in 0..p {
            if row != col {
                let f = c[row * p + col];
                for k in 0..p {
                    c[row * p + k] -= f * c[col * p + k];
                    inv[row * p + k] -= f * inv[col * p + k];
                }
            }
        }
    }
    Ok((0..p * p)
        .map(|k| s2 * inv[k] / (d[k / p] * d[k % p]))
        .collect())
}
