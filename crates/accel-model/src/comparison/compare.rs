//! The paper's Figure 3 procedure: the dynamics model, the polynomial calibrated by the
//! dynamics model's `(u_f, x_f, t_f)`, and dual regime, linear decay and Searle fitted to a
//! reference (the dynamics model's own run, or observed samples), each scored by its RMSE in
//! the five domains.

use super::fit::{domain_errors, fit_all, reference_from_observations, DomainErrors};
use super::polynomial::{Polynomial, PolynomialInputs};
use super::ClosedForm;
use crate::dynamics::{equilibrium, simulate, EquilibriumCriterion, Scenario, StopCondition};
use crate::error::ModelError;
use crate::kinematics::Kinematics;
use crate::units::mps_to_kmh;

/// Observed samples: times (s), speeds (m/s), optionally distances (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observed<'a> {
    /// Times, s.
    pub t_s: &'a [f64],
    /// Speeds, m/s.
    pub speed_mps: &'a [f64],
    /// Distances, m.
    pub distance_m: Option<&'a [f64]>,
}

/// What the models are compared against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceKind {
    /// The dynamics model's own run.
    DynamicsModel,
    /// Observed samples.
    Observations,
}

/// One model of the comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelFit {
    /// `dynamics`, `polynomial`, `dual_regime`, `linear_decay` or `searle`.
    pub model: &'static str,
    /// How it was calibrated.
    pub calibration: String,
    /// Its parameters, units in the names (NaN where a parameter does not exist).
    pub parameters: Vec<(&'static str, f64)>,
    /// Whether the calibration lies in the model's domain.
    pub valid: bool,
    /// Why not, when not valid.
    pub note: Option<String>,
    /// The fit against the reference; none if the model could not be fitted.
    pub fit: Option<DomainErrors>,
    /// The model on the reference's time grid; none if it has none.
    pub trajectory: Option<Kinematics>,
}

/// The five models on one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// What the models are compared against.
    pub reference_kind: ReferenceKind,
    /// The reference.
    pub reference: Kinematics,
    /// dynamics, polynomial, dual_regime, linear_decay, searle, in that order.
    pub models: Vec<ModelFit>,
}

impl ModelFit {
    fn fitted(
        model: &'static str,
        calibration: &str,
        parameters: Vec<(&'static str, f64)>,
        k: Kinematics,
        reference: &Kinematics,
    ) -> Self {
        Self {
            model,
            calibration: calibration.into(),
            parameters,
            valid: true,
            note: None,
            fit: Some(domain_errors(&k, reference)),
            trajectory: Some(k),
        }
    }

    fn failed(model: &'static str, calibration: &str, e: &ModelError) -> Self {
        Self {
            model,
            calibration: calibration.into(),
            parameters: Vec::new(),
            valid: false,
            note: Some(e.to_string()),
            fit: None,
            trajectory: None,
        }
    }
}

/// Compares the five models on `scenario` (the paper's Figure 3). The polynomial's
/// `(u_f, x_f, t_f)` come from the dynamics model under `criterion`; with `observed`, the
/// reference is those samples and the dynamics model runs as long as they last.
///
/// # Errors
/// [`ModelError`] naming its field from the scenario's root (`road/grade`, `simulation`,
/// `simulation/until`, `observations/...`), or the polynomial's inputs.
pub fn compare(
    scenario: &Scenario,
    criterion: EquilibriumCriterion,
    observed: Option<Observed<'_>>,
) -> Result<Comparison, ModelError> {
    let s = scenario;
    // The polynomial: (u_f, x_f, t_f) from the dynamics model (the paper's calibration).
    let eq = equilibrium(s, criterion)?;
    let poly = Polynomial::calibrate(PolynomialInputs {
        uf_mps: eq.speed_mps,
        xf_m: eq.distance_m,
        tf_s: eq.time_s,
        u0_mps: s.simulation.initial_speed_mps(),
    })?;

    let (reference, run, reference_kind) = match observed {
        Some(o) => {
            let r = reference_from_observations(o.t_s, o.speed_mps, o.distance_m)?;
            let t_end = *r.t_s.last().unwrap_or(&0.0);
            let sim = s
                .simulation
                .with_until(StopCondition::Time {
                    t_s: t_end.max(s.simulation.dt_s()),
                })
                .map_err(|e| e.within("simulation"))?;
            let run = simulate(&Scenario {
                simulation: sim,
                ..s.clone()
            })?;
            (r, run, ReferenceKind::Observations)
        }
        None => {
            let run = simulate(s)?;
            (
                Kinematics::from_trajectory(&run.trajectory),
                run,
                ReferenceKind::DynamicsModel,
            )
        }
    };
    if reference.len() < 4 {
        return Err(ModelError::invalid(
            "simulation/until",
            "the reference run has fewer than 4 steps: nothing to fit (ask for a longer run)",
        ));
    }
    let dt = s.simulation.dt_s();
    let t_end = *reference.t_s.last().unwrap_or(&0.0);
    let fits = fit_all(&reference);
    let dynamics = Kinematics::from_trajectory(&run.trajectory);
    let v = s.vehicle.spec();
    let mut models = vec![ModelFit {
        model: "dynamics",
        calibration: "the vehicle's own parameters (Rakha–Lucic, Eq 20–35)".into(),
        parameters: vec![
            ("power_kw", v.power_kw),
            ("efficiency", v.efficiency),
            ("mass_kg", v.mass_kg),
            ("equilibrium_speed_kmh", mps_to_kmh(eq.speed_mps)),
        ],
        valid: true,
        note: None,
        fit: Some(domain_errors(&dynamics, &reference)),
        trajectory: Some(dynamics),
    }];
    let poly_traj = poly.trajectory(dt, t_end);
    models.push(ModelFit {
        model: "polynomial",
        calibration: format!(
            "(u_f, x_f, t_f) of the dynamics model, {}",
            criterion.describe()
        ),
        parameters: vec![
            ("uf_kmh", mps_to_kmh(poly.inputs.uf_mps)),
            ("xf_m", poly.inputs.xf_m),
            ("tf_s", poly.inputs.tf_s),
            ("rho", poly.rho),
            ("m", poly.m),
            ("b_mps2", poly.b_mps2.unwrap_or(f64::NAN)),
            ("theta_m", poly.theta_m.unwrap_or(f64::NAN)),
        ],
        valid: poly.valid,
        note: poly.invalid_reason.clone(),
        fit: poly_traj.as_ref().map(|k| domain_errors(k, &reference)),
        trajectory: poly_traj,
    });
    let scored =
        |model, calibration, fitted: Result<(Vec<_>, Kinematics), &ModelError>| match fitted {
            Ok((parameters, k)) => ModelFit::fitted(model, calibration, parameters, k, &reference),
            Err(e) => ModelFit::failed(model, calibration, e),
        };
    models.push(scored(
        "dual_regime",
        "least squares in speed–time over its four parameters",
        fits.dual_regime.as_ref().map(|m| {
            let parameters = vec![
                ("breakpoint_speed_kmh", mps_to_kmh(m.breakpoint_speed_mps)),
                ("breakpoint_time_s", m.breakpoint_time_s),
                ("final_speed_kmh", mps_to_kmh(m.final_speed_mps)),
                ("total_time_s", m.total_time_s),
                ("a1_mps2", m.a1_mps2()),
                ("a2_mps2", m.a2_mps2()),
            ];
            (parameters, m.trajectory(dt, t_end))
        }),
    ));
    models.push(scored(
        "linear_decay",
        "linear regression of acceleration on speed",
        fits.linear_decay.as_ref().map(|m| {
            let parameters = vec![("am_mps2", m.am_mps2), ("ue_kmh", mps_to_kmh(m.ue_mps))];
            (parameters, m.trajectory(dt, t_end))
        }),
    ));
    models.push(scored(
        "searle",
        "least squares in speed–time (closed form from rest)",
        fits.searle.as_ref().map(|m| {
            // η_a = k·M/P, the inverse of `Searle::k_from_power`.
            let eta_a = m.k_m2ps3 * v.mass_kg / (v.power_kw * 1000.0);
            (
                vec![("k_m2ps3", m.k_m2ps3), ("eta_a", eta_a)],
                m.trajectory(dt, t_end),
            )
        }),
    ));
    Ok(Comparison {
        reference_kind,
        reference,
        models,
    })
}
