//! Many equilibria stepped side by side: the runs of [`equilibrium`] for a batch of scenarios,
//! a few at once in one loop, so that the processor overlaps their steps.
//!
//! A step of the paper's model (Eq 24–26, 29, 33, 35) is a chain of dependent floating-point
//! operations around one division: alone, a run waits on that chain at every step. The steps
//! of independent runs do not depend on each other; interleaved, the processor works on one
//! run's step while another's waits. Each run takes the very steps, in the very order of
//! operations, of [`equilibrium`]: the same bits (a test holds them equal).

use super::forces::NetForce;
use super::grade::GradeProfile;
use super::integrate::{step_limit, Scenario};
use super::run::{step_time, StopReason};
use super::time_to_equilibrium::{equilibrium, Equilibrium, Start};
use super::EquilibriumCriterion;
use crate::model::cancel;
use crate::model::error::ModelError;

/// Runs stepped at once.
pub const LANES: usize = 8;

/// What a lane's steps read: the net force's factors (Eq 26, 29) and the integration.
#[derive(Clone, Copy)]
struct Factors {
    net: NetForce,
    gamma_over_m: f64,
    dt: f64,
    /// The criterion's threshold, m/s² (acceleration below it).
    below: f64,
    max_steps: usize,
}

/// A run the lanes can take, with its factors: the paper's model (no extended physics, no
/// smoothing, β constant) on a constant grade, to an acceleration threshold. Others run alone.
fn factors(start: &Start) -> Option<Factors> {
    let s = &start.scenario;
    let EquilibriumCriterion::AccelBelow { accel_mps2 } = start.criterion else {
        return None;
    };
    let GradeProfile::Constant(grade) = s.road.grade() else {
        return None;
    };
    if s.vehicle.extension().is_some() || s.driver.smoothing_alpha().is_some() {
        return None;
    }
    Some(Factors {
        net: NetForce::of(&s.vehicle, &s.road, *grade)?,
        gamma_over_m: s.driver.acceleration_factor() / s.vehicle.spec().mass_kg,
        dt: s.simulation.dt_s(),
        below: accel_mps2,
        max_steps: s.simulation.max_steps(),
    })
}

/// [`LANES`] runs, a column each: their factors, their state (row `k` at `x`, `v`).
struct Lanes {
    f: [Factors; LANES],
    /// The run in each lane (an index into the caller's items), none for an idle lane.
    item: [Option<usize>; LANES],
    k: [usize; LANES],
    x: [f64; LANES],
    v: [f64; LANES],
}

impl Lanes {
    /// Every lane's step of row `k` (Eq 24–26, 29, 33) without the bounds: the new state
    /// where it goes on, and whether the row stops the run, where it does.
    #[inline(always)]
    fn step(&self) -> ([f64; LANES], [f64; LANES], [bool; LANES], [bool; LANES]) {
        let (mut x, mut v) = (self.x, self.v);
        let (mut cannot, mut met) = ([false; LANES], [false; LANES]);
        for i in 0..LANES {
            let f = &self.f[i];
            let a = f.gamma_over_m * f.net.net_n(self.v[i]);
            cannot[i] = self.v[i] <= 0.0 && a <= 0.0;
            met[i] = a.abs() < f.below;
            let next = (self.v[i] + a * f.dt).max(0.0); // Eq 24
            v[i] = next;
            x[i] = self.x[i] + next * f.dt; // Eq 25
        }
        (x, v, cannot, met)
    }
}

/// What [`equilibrium`] gives for each of `items` (a scenario and its criterion), in order:
/// the runs of the paper's model to an acceleration threshold on a constant grade [`LANES`]
/// at a time, side by side; the others one after the other.
pub fn equilibria(
    items: &[(&Scenario, EquilibriumCriterion)],
) -> Vec<Result<Equilibrium, ModelError>> {
    let mut out: Vec<Option<Result<Equilibrium, ModelError>>> = Vec::with_capacity(items.len());
    let mut starts = Vec::with_capacity(items.len());
    for (i, (scenario, criterion)) in items.iter().enumerate() {
        let laned = Start::of(scenario, *criterion).map(|s| (factors(&s), s));
        match laned {
            Ok((Some(f), start)) => {
                starts.push((i, f, start));
                out.push(None);
            }
            _ => out.push(Some(equilibrium(scenario, *criterion))),
        }
    }
    let mut queue = starts.iter().enumerate();
    let idle = starts.first().map(|(_, f, _)| *f);
    let Some(idle) = idle else {
        return out.into_iter().flatten().collect();
    };
    let mut lanes = Lanes {
        f: [idle; LANES],
        item: [None; LANES],
        k: [0; LANES],
        x: [0.0; LANES],
        v: [0.0; LANES],
    };
    let fill = |lanes: &mut Lanes, i: usize, queue: &mut dyn Iterator<Item = _>| {
        let next: Option<(usize, &(usize, Factors, Start))> = queue.next();
        lanes.item[i] = next.map(|(n, _)| n);
        if let Some((_, (_, f, start))) = next {
            lanes.f[i] = *f;
            (lanes.k[i], lanes.x[i]) = (0, 0.0);
            lanes.v[i] = start.scenario.simulation.initial_speed_mps();
        }
    };
    for i in 0..LANES {
        fill(&mut lanes, i, &mut queue);
    }
    while lanes.item.iter().any(Option::is_some) {
        let (x, v, cannot, met) = lanes.step();
        // The bounds of each row: the step bound, a cancellation check every CHECK_EVERY rows.
        let checks = std::array::from_fn::<bool, LANES, _>(|i| {
            lanes.k[i] > lanes.f[i].max_steps
                || lanes.k[i] % cancel::CHECK_EVERY == cancel::CHECK_EVERY - 1
        });
        let stops =
            (0..LANES).any(|i| lanes.item[i].is_some() && (cannot[i] || met[i] || checks[i]));
        if !stops {
            (lanes.x, lanes.v) = (x, v);
            for k in &mut lanes.k {
                *k += 1;
            }
            continue;
        }
        for i in 0..LANES {
            let Some(n) = lanes.item[i] else { continue };
            let (k, f) = (lanes.k[i], lanes.f[i]);
            let stop = if k > f.max_steps {
                Some(Err(step_limit(f.max_steps)))
            } else if checks[i] && cancel::is_cancelled() {
                Some(Err(ModelError::Cancelled))
            } else if cannot[i] {
                Some(Ok(StopReason::CannotMove))
            } else if met[i] {
                Some(Ok(StopReason::Equilibrium))
            } else {
                None
            };
            match stop {
                None => {
                    (lanes.x[i], lanes.v[i], lanes.k[i]) = (x[i], v[i], k + 1);
                }
                Some(stop) => {
                    let (item, _, start) = &starts[n];
                    out[*item] = Some(stop.and_then(|stop| {
                        start.finish(stop, step_time(k, f.dt), lanes.x[i], lanes.v[i])
                    }));
                    fill(&mut lanes, i, &mut queue);
                }
            }
        }
    }
    // Every item has its result: the lanes ran until the queue was empty.
    out.into_iter().flatten().collect()
}
