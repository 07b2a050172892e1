//! A platoon on one lane: a leader, then followers each driven by the paper's system of
//! equations (Eq 1–4), stepped with the dynamics model's explicit scheme (Eq 24–25).
//!
//! For follower `n+1` behind `n`, with spacing `h(t) = x_n(t) − x_{n+1}(t − Δt)` (front to
//! front; the leader of a step moves first, so `x_n(t)` is known) and the predicted headway
//! `h̃(t) = h(t) − u_{n+1}(t − Δt)·Δt` (the follower's position at `t` predicted from its
//! speed, so that in steady state `h̃` is the spacing itself):
//!
//! 1. car following (Eq 1): `ũ = rule(h̃(t − T))`, the steady-state speed at the predicted
//!    headway of `T` (the perception–reaction time) ago, at most the desired speed;
//! 2. the dynamics cap (Eq 2, with Eq 30–33): `û = u(t − Δt) + γ·(F − R)/M·Δt`, the most the
//!    vehicle can reach in one step from its speed and position (forces as in the dynamics
//!    model, at the previous state); `u = min(ũ, û)`;
//! 3. collision avoidance (Eq 3–4), when the leader is slower (`u_n(t) < u_{n+1}(t − Δt)`):
//!    `ū = u(t − Δt) − (u(t − Δt) − u_n(t))²/(2·(h(t) − h_j))·Δt`, the speed of the constant
//!    deceleration that matches the leader's speed at the jam spacing; and always the spacing
//!    itself: `u ≤ (h(t) − h_j)/Δt`, so that no step ends closer than `h_j`;
//!    `u = min(u, ū)`, and `u ≥ 0`.
//!
//!    *Correction.* The paper prints Eq 4's numerator as `u_n(t)² − u_{n+1}(t − Δt)²`: the
//!    deceleration that stops a follower within the gap behind a point that does not move.
//!    Behind a moving leader it brakes a follower that is barely faster at once and for ever
//!    (measured: a follower starting 200 m behind a 40 km/h leader was 214 m behind after
//!    300 s, never reaching the car-following spacing). The closing speed
//!    `(u_{n+1} − u_n)²` is the same when the leader stands (`u_n = 0`) and the exact
//!    constant-deceleration match behind a leader at constant speed.
//!
//! Then `x(t) = x(t − Δt) + u(t)·Δt` (Eq 25). The constraint that gave `u` is recorded. With
//! the leader far ahead and faster, only the cap binds and a follower's run is the dynamics
//! model's run exactly.

use crate::cancel::Cancel;
use crate::dynamics::extended::steady_traction;
use crate::dynamics::forces::forces;
use crate::dynamics::road::Road;
use crate::dynamics::step::{next_position, next_speed};
use crate::dynamics::vehicle::Vehicle;
use crate::dynamics::{Driver, Scenario};
use crate::error::ModelError;
use crate::numeric::round_half_away;

use super::rule::SteadyState;

crate::vocabulary::words! {
    /// Which rule set a step's speed.
    #[schema = "ConstraintName"]
    pub enum Constraint {
        /// The leader's own motion.
        Leader = "leader",
        /// The steady-state car-following speed (Eq 1).
        CarFollowing = "car_following",
        /// The vehicle's dynamics (Eq 2).
        Dynamics = "dynamics",
        /// Collision avoidance (Eq 3–4, or the jam spacing).
        Collision = "collision",
    }
}

/// A follower's steps by the constraint that set its speed (a leader's are its own).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ConstraintCounts {
    /// Steps set by the steady-state rule (Eq 1).
    pub car_following: usize,
    /// Steps set by the dynamics cap (Eq 2).
    pub dynamics: usize,
    /// Steps set by collision avoidance (Eq 3–4, the jam spacing).
    pub collision: usize,
}

/// A vehicle under the dynamics model: what bounds its acceleration.
#[derive(Debug, Clone, PartialEq)]
pub struct Dynamics {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The road (its grade at the vehicle's position).
    pub road: Road,
    /// The driver (γ, Eq 33).
    pub driver: Driver,
}

impl Dynamics {
    /// From a scenario's vehicle, road and driver.
    pub fn of(s: &Scenario) -> Self {
        Self {
            vehicle: s.vehicle.clone(),
            road: s.road.clone(),
            driver: s.driver,
        }
    }

    /// `γ·(F(v) − R(v, G(x)))/M` (Eq 26, 29, 33), the acceleration the dynamics model
    /// applies from speed `v` at position `x`.
    #[inline]
    pub fn max_accel_mps2(&self, v: f64, x: f64) -> f64 {
        let grade = self.road.grade().grade_at(x);
        if let Some(ext) = self.vehicle.extension() {
            // Extended physics (docs/model.md §10): the best gear at v, shifts not modelled.
            return self.driver.acceleration_factor()
                * steady_traction(&self.vehicle, &self.road, ext, v, grade).accel_mps2;
        }
        let f = forces(&self.vehicle, &self.road, v, grade);
        self.driver.acceleration_factor() / self.vehicle.spec().mass_kg * f.net_n()
    }
}

/// How the leader moves.
#[derive(Debug, Clone, PartialEq)]
pub enum Leader {
    /// Accelerates at its maximum (the dynamics model) from its start, up to a desired speed.
    MaxAcceleration {
        /// Its dynamics.
        dynamics: Dynamics,
        /// Speed it does not exceed, m/s.
        desired_speed_mps: f64,
    },
    /// Stands at its start until a time, then accelerates at its maximum.
    Stopped {
        /// Its dynamics once released (none: it stays).
        release: Option<(Dynamics, f64)>,
        /// Time it starts, s.
        until_s: f64,
    },
    /// Speed against time, piecewise linear (held after the last point).
    Profile {
        /// Times, s, increasing from 0.
        t_s: Vec<f64>,
        /// Speeds, m/s.
        speed_mps: Vec<f64>,
    },
}

/// A follower: its dynamics, its car-following rule and reaction time.
#[derive(Debug, Clone, PartialEq)]
pub struct Follower {
    /// Its dynamics (Eq 2).
    pub dynamics: Dynamics,
    /// Its steady-state rule (Eq 1).
    pub rule: SteadyState,
    /// Perception–reaction time `T`, s (Eq 1's lag).
    pub reaction_time_s: f64,
    /// The deceleration at which the driver starts braking for a slower leader, m/s²: Eq 3–4
    /// bind once the deceleration they need reaches it.
    pub braking_mps2: f64,
    /// Spacing behind its predecessor at the start, m (front to front; at least jam).
    pub initial_spacing_m: f64,
    /// The spacing its driver saw before `t = 0` (what Eq 1 reads during the first `T`):
    /// the initial spacing, or at a red signal the jam spacing to the stop line.
    pub seen_spacing_m: f64,
    /// Speed at the start, m/s.
    pub initial_speed_mps: f64,
}

/// One vehicle's columns: row `k` is the state at `t_k`, with the acceleration applied from
/// it and the constraint that set the next speed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Track {
    /// Front position, m.
    pub x_m: Vec<f64>,
    /// Speed, m/s.
    pub speed_mps: Vec<f64>,
    /// Acceleration applied from this row to the next, m/s².
    pub accel_mps2: Vec<f64>,
    /// The constraint that set the next speed.
    pub constraint: Vec<Constraint>,
}

impl Track {
    /// The strongest deceleration of the run, m/s² (0 for one that never brakes).
    pub fn peak_decel_mps2(&self) -> f64 {
        self.accel_mps2.iter().fold(0.0_f64, |m, &a| m.max(-a))
    }

    /// The steps by the constraint that set the speed.
    pub fn steps_by_constraint(&self) -> ConstraintCounts {
        let mut by = ConstraintCounts::default();
        for c in &self.constraint {
            match c {
                Constraint::CarFollowing => by.car_following += 1,
                Constraint::Dynamics => by.dynamics += 1,
                Constraint::Collision => by.collision += 1,
                Constraint::Leader => {}
            }
        }
        by
    }
}

/// A platoon's run.
#[derive(Debug, Clone, PartialEq)]
pub struct PlatoonRun {
    /// Time of each row, s.
    pub t_s: Vec<f64>,
    /// The leader first, then the followers in order.
    pub tracks: Vec<Track>,
}

impl PlatoonRun {
    /// The least front-to-front spacing of track `j` to the one ahead over the run, m; none
    /// for the leader (`j = 0`) or a track that is not there.
    pub fn min_spacing_m(&self, j: usize) -> Option<f64> {
        let (ahead, track) = (self.tracks.get(j.checked_sub(1)?)?, self.tracks.get(j)?);
        Some(
            ahead
                .x_m
                .iter()
                .zip(&track.x_m)
                .map(|(a, b)| a - b)
                .fold(f64::INFINITY, f64::min),
        )
    }
}

/// Where a run stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Until {
    /// After this many steps.
    Steps(usize),
    /// When every follower's front has passed `x_m` (or after `max_steps`).
    AllPast {
        /// The line, m.
        x_m: f64,
        /// The bound.
        max_steps: usize,
    },
}

fn profile_speed(t_s: &[f64], v: &[f64], t: f64) -> f64 {
    // The first point after t, by bisection (a profile may hold 10 000 points).
    match t_s.partition_point(|&ti| ti <= t) {
        i if i >= t_s.len() => *v.last().unwrap_or(&0.0),
        0 => v[0],
        i => {
            let w = (t - t_s[i - 1]) / (t_s[i] - t_s[i - 1]);
            v[i - 1] + w * (v[i] - v[i - 1])
        }
    }
}

/// Runs the platoon from `leader_x_m` (the leader's front at `t = 0`), stepping `dt`.
///
/// # Errors
/// [`ModelError::Cancelled`] once `cancel` is set (it is looked at every
/// [`CHECK_EVERY`](crate::cancel::CHECK_EVERY) steps).
pub fn run_platoon(
    leader: &Leader,
    leader_x_m: f64,
    followers: &[Follower],
    dt: f64,
    until: Until,
    cancel: &Cancel,
) -> Result<PlatoonRun, ModelError> {
    let n = followers.len() + 1;
    let max_steps = match until {
        Until::Steps(s) => s,
        Until::AllPast { max_steps, .. } => max_steps,
    };
    let cap = max_steps.min(1 << 16) + 1;
    let mut t_col = Vec::with_capacity(cap);
    let mut tracks: Vec<Track> = (0..n)
        .map(|_| Track {
            x_m: Vec::with_capacity(cap),
            speed_mps: Vec::with_capacity(cap),
            accel_mps2: Vec::with_capacity(cap),
            constraint: Vec::with_capacity(cap),
        })
        .collect();
    // State: position and speed of each vehicle.
    let mut x = vec![0.0; n];
    let mut v = vec![0.0; n];
    x[0] = leader_x_m;
    v[0] = match leader {
        Leader::Profile { t_s, speed_mps } => profile_speed(t_s, speed_mps, 0.0),
        _ => 0.0,
    };
    for (i, f) in followers.iter().enumerate() {
        x[i + 1] = x[i] - f.initial_spacing_m;
        v[i + 1] = f.initial_speed_mps;
    }
    // Each follower's spacings h(t_k), for the reaction lag.
    let lags: Vec<usize> = followers
        .iter()
        .map(|f| (f.reaction_time_s / dt).round() as usize)
        .collect();
    let mut spacing_history: Vec<Vec<f64>> = followers
        .iter()
        .enumerate()
        .map(|(i, f)| vec![f.seen_spacing_m; lags[i] + 1])
        .collect();
    let mut next_x = vec![0.0; n];
    let mut next_v = vec![0.0; n];
    let mut accel = vec![0.0; n];
    let mut constraints = vec![Constraint::Leader; n];
    let mut t = 0.0_f64;
    for k in 0..=max_steps {
        if cancel.stops_at(k) {
            return Err(ModelError::Cancelled);
        }
        // The leader's next state (Eq 24–25 when it moves under its dynamics).
        let t_next = round_half_away((k + 1) as f64 * dt * 1e9) / 1e9;
        let under_dynamics = |d: &Dynamics, desired: f64| {
            let a = d.max_accel_mps2(v[0], x[0]);
            let u = next_speed(v[0], a, dt); // Eq 24
            if u > desired {
                (desired, (desired - v[0]) / dt)
            } else {
                (u, a)
            }
        };
        let (lv, la) = match leader {
            Leader::MaxAcceleration {
                dynamics,
                desired_speed_mps,
            } => under_dynamics(dynamics, *desired_speed_mps),
            Leader::Stopped { release, until_s } => match release {
                Some((dynamics, desired)) if t_next > *until_s => {
                    under_dynamics(dynamics, *desired)
                }
                _ => (0.0, 0.0),
            },
            Leader::Profile { t_s, speed_mps } => {
                let u = profile_speed(t_s, speed_mps, t_next);
                (u, (u - v[0]) / dt)
            }
        };
        next_v[0] = lv;
        next_x[0] = next_position(x[0], lv, dt); // Eq 25
        accel[0] = la;
        constraints[0] = Constraint::Leader;
        for (i, f) in followers.iter().enumerate() {
            let me = i + 1;
            let (u_prev, x_prev) = (v[me], x[me]);
            let h = next_x[i] - x_prev; // x_n(t) − x_{n+1}(t − Δt)
                                        // Eq 1's predicted headway at t: the follower's position predicted from its speed.
            let predicted = h - u_prev * dt;
            let hist = &mut spacing_history[i];
            hist.rotate_left(1);
            *hist.last_mut().expect("at least one") = predicted;
            let h_lagged = hist[0];
            let hj = f.rule.jam_spacing_m();
            // Eq 1, then the cap of Eq 2.
            let u_cf = f.rule.speed_at(h_lagged);
            let a_dyn = f.dynamics.max_accel_mps2(u_prev, x_prev);
            let u_dyn = u_prev + a_dyn * dt;
            let (mut u, mut c) = if u_dyn < u_cf {
                (u_dyn, Constraint::Dynamics)
            } else {
                (u_cf, Constraint::CarFollowing)
            };
            // Eq 3–4 when the leader is slower, and never within the jam spacing.
            let mut u_safe = (h - hj) / dt;
            if next_v[i] < u_prev {
                let gap = h - hj;
                let closing = u_prev - next_v[i];
                let needed = if gap > 0.0 {
                    closing * closing / (2.0 * gap)
                } else {
                    f64::INFINITY
                };
                // Eq 3: brake at the rate Eq 4 needs once it reaches the driver's threshold.
                if needed >= f.braking_mps2 {
                    u_safe = u_safe.min(u_prev - needed * dt);
                }
            }
            if u_safe < u {
                u = u_safe;
                c = Constraint::Collision;
            }
            next_v[me] = u.max(0.0);
            next_x[me] = next_position(x_prev, next_v[me], dt); // Eq 25
            constraints[me] = c;
            // As the dynamics model reports it when the cap binds (Eq 24's a_n).
            accel[me] = if c == Constraint::Dynamics {
                a_dyn
            } else {
                (next_v[me] - u_prev) / dt
            };
        }
        t_col.push(t);
        for (j, tr) in tracks.iter_mut().enumerate() {
            tr.x_m.push(x[j]);
            tr.speed_mps.push(v[j]);
            tr.accel_mps2.push(accel[j]);
            tr.constraint.push(constraints[j]);
        }
        let done = match until {
            Until::Steps(s) => k >= s,
            Until::AllPast { x_m, .. } => x[1..].iter().all(|&xi| xi >= x_m) || k >= max_steps,
        };
        if done {
            break;
        }
        std::mem::swap(&mut x, &mut next_x);
        std::mem::swap(&mut v, &mut next_v);
        t = t_next;
    }
    Ok(PlatoonRun { t_s: t_col, tracks })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_runs_metrics_by_hand() {
        let track = |x: [f64; 3], a: [f64; 3], c: [Constraint; 3]| Track {
            x_m: x.to_vec(),
            speed_mps: vec![0.0; 3],
            accel_mps2: a.to_vec(),
            constraint: c.to_vec(),
        };
        use Constraint::{CarFollowing as F, Collision as C, Dynamics as D, Leader as L};
        let run = PlatoonRun {
            t_s: vec![0.0, 0.1, 0.2],
            tracks: vec![
                track([20.0, 21.0, 23.0], [1.0, 2.0, 0.0], [L, L, L]),
                track([0.0, 4.0, 15.5], [3.0, -2.5, -0.5], [D, F, C]),
            ],
        };
        // Spacings 20, 17, 7.5 m: the least is 7.5; none for the leader or a missing track.
        assert_eq!(run.min_spacing_m(1), Some(7.5));
        assert_eq!((run.min_spacing_m(0), run.min_spacing_m(2)), (None, None));
        assert_eq!(run.tracks[1].peak_decel_mps2(), 2.5);
        assert_eq!(run.tracks[0].peak_decel_mps2(), 0.0);
        let by = run.tracks[1].steps_by_constraint();
        assert_eq!((by.car_following, by.dynamics, by.collision), (1, 1, 1));
        assert_eq!(
            run.tracks[0].steps_by_constraint(),
            ConstraintCounts::default()
        );
    }
}
