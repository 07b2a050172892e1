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
use super::step::step;
use super::time_to_equilibrium::{equilibrium, Equilibrium, Start};
use super::EquilibriumCriterion;
use crate::cancel;
use crate::error::ModelError;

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

/// [`LANES`] runs, a column each: their factors and state (`x`, `v` of the current row).
struct Lanes {
    f: [Factors; LANES],
    /// Whether a lane holds a run (an idle lane's columns are not read).
    active: [bool; LANES],
    x: [f64; LANES],
    v: [f64; LANES],
    /// Rows are stepped in rounds, one row of every lane a round: a lane's row is the round
    /// less the round its run began (`begun`); `due` is the round of its next bound to check.
    item: [usize; LANES],
    begun: [usize; LANES],
    due: [usize; LANES],
}

impl Lanes {
    /// Lane `i` given run `n` (its factors, its initial speed) from the next round on, or
    /// left idle.
    fn fill(&mut self, i: usize, round: usize, run: Option<(usize, Factors, f64)>) {
        self.active[i] = false;
        self.due[i] = usize::MAX;
        let Some((n, f, v0)) = run else { return };
        (self.f[i], self.active[i]) = (f, true);
        (self.x[i], self.v[i]) = (0.0, v0);
        self.item[i] = n;
        self.begun[i] = round;
        self.due[i] = round + next_check(0, f.max_steps);
    }

    /// Every lane's step (Eq 24–26, 29, 33): the state of the next row, each lane's
    /// acceleration at its current row, and whether a lane's row stops its run.
    #[inline(always)]
    fn step(&self) -> ([f64; LANES], [f64; LANES], [f64; LANES], bool) {
        let (mut x, mut v, mut a) = (self.x, self.v, [0.0; LANES]);
        let mut stop = false;
        for i in 0..LANES {
            let f = &self.f[i];
            a[i] = f.gamma_over_m * f.net.net_n(self.v[i]);
            (x[i], v[i]) = step(self.x[i], self.v[i], a[i], f.dt); // Eq 24–25
            let (cannot, met) = Self::ends(self.v[i], a[i], f.below);
            stop |= self.active[i] & (cannot | met);
        }
        (x, v, a, stop)
    }

    /// Whether a row at speed `v` with acceleration `a` cannot move on, and whether it meets
    /// the criterion (|a| below `below`).
    #[inline(always)]
    fn ends(v: f64, a: f64, below: f64) -> (bool, bool) {
        ((v <= 0.0) & (a <= 0.0), a.abs() < below)
    }
}

/// The next row after `k` where a run of at most `max_steps` steps has a bound to check: a
/// cancellation check (every [`cancel::CHECK_EVERY`] rows, as a single run checks) or the row
/// past the step bound.
fn next_check(k: usize, max_steps: usize) -> usize {
    let c = cancel::CHECK_EVERY;
    let check = k - k % c + c - 1;
    let check = if check > k { check } else { check + c };
    check.min(max_steps + 1)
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
    let Some(&(_, idle, _)) = starts.first() else {
        return out.into_iter().flatten().collect();
    };
    let mut lanes = Lanes {
        f: [idle; LANES],
        active: [false; LANES],
        x: [0.0; LANES],
        v: [0.0; LANES],
        item: [0; LANES],
        begun: [0; LANES],
        due: [usize::MAX; LANES],
    };
    let mut queue = starts
        .iter()
        .enumerate()
        .map(|(n, (_, f, s))| (n, *f, s.scenario.simulation.initial_speed_mps()));
    for i in 0..LANES {
        lanes.fill(i, 0, queue.next());
    }
    let mut round = 0;
    let mut first_due = lanes.due.iter().copied().min().unwrap_or(usize::MAX);
    while lanes.active.iter().any(|&a| a) {
        let (x, v, a, stop) = lanes.step();
        if !stop && round != first_due {
            (lanes.x, lanes.v) = (x, v);
            round += 1;
            continue;
        }
        for i in 0..LANES {
            if !lanes.active[i] {
                continue;
            }
            let (n, k) = (lanes.item[i], round - lanes.begun[i]);
            let f = lanes.f[i];
            // The bounds first, as a single run checks them before its row's step.
            let mut end = None;
            if round == lanes.due[i] {
                if k > f.max_steps {
                    end = Some(Err(step_limit(f.max_steps)));
                } else if starts[n].2.scenario.cancel.is_cancelled() {
                    end = Some(Err(ModelError::Cancelled));
                }
                lanes.due[i] = lanes.begun[i] + next_check(k, f.max_steps);
            }
            let end = end.or_else(|| match Lanes::ends(lanes.v[i], a[i], f.below) {
                (true, _) => Some(Ok(StopReason::CannotMove)),
                (false, true) => Some(Ok(StopReason::Equilibrium)),
                (false, false) => None,
            });
            match end {
                None => (lanes.x[i], lanes.v[i]) = (x[i], v[i]),
                Some(end) => {
                    let (at, _, start) = &starts[n];
                    out[*at] = Some(end.and_then(|end| {
                        start.finish(end, step_time(k, f.dt), lanes.x[i], lanes.v[i])
                    }));
                    lanes.fill(i, round + 1, queue.next());
                }
            }
        }
        first_due = lanes.due.iter().copied().min().unwrap_or(usize::MAX);
        round += 1;
    }
    // Every item has its result: the lanes ran until the queue was empty.
    out.into_iter().flatten().collect()
}
