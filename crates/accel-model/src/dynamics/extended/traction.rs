//! One step of the extended model (docs/model.md §10.2–10.6): the traction the tyres and the
//! engine allow together, solved exactly, and the equilibrium speed it gives.

use super::motor::FRONT_AXLE_LOAD;
use super::Extension;
use crate::dynamics::forces::{resistances, CannotClimb, Forces, Limit};
use crate::dynamics::propulsion::Propulsion;
use crate::dynamics::road::Road;
use crate::dynamics::vehicle::Vehicle;
use crate::units::G_MPS2;

/// A lower gear is selected only when the gear engaged gives less than this share of the
/// lower gear's force (a kick-down).
pub const KICK_DOWN: f64 = 0.9;

/// The gear engaged and the shift in progress, carried from step to step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShiftState {
    gear: Option<usize>,
    shifting_until_s: f64,
}

impl ShiftState {
    /// The gear engaged (0-based), once the first step chose one.
    pub fn gear(&self) -> Option<usize> {
        self.gear
    }

    /// Whether a shift is in progress at `t_s`.
    #[inline]
    pub fn is_shifting(&self, t_s: f64) -> bool {
        t_s < self.shifting_until_s - 1e-9
    }

    /// Selects the gear for `speed_mps` at `t_s`: the first step engages the best gear at
    /// once; later, a higher best gear starts a shift of `shift_time_s`, a lower one only
    /// when the lower gear runs below [`KICK_DOWN`] of `max_rpm` and either the engine would
    /// lug below `launch_rpm` in the gear engaged or that gear gives less than [`KICK_DOWN`]
    /// of the lower gear's force. The room comes first (hysteresis): the speed lost during an
    /// upshift at the limiter must not shift straight back, not even when the gear step is
    /// wider than `max_rpm/launch_rpm` and the engine lugs after the upshift — each change
    /// back and forth would cut the traction again. Nothing changes during a shift.
    #[inline]
    pub fn select(&mut self, ext: &Extension, power_kw: f64, speed_mps: f64, t_s: f64) {
        let Some(g) = ext.gearing() else { return };
        if self.is_shifting(t_s) {
            return;
        }
        let (best, best_force) = g.best_gear(speed_mps, power_kw);
        match self.gear {
            None => self.gear = Some(best),
            Some(current) if best > current => self.shift_to(best, t_s, ext),
            Some(current) if best < current => {
                // The lower gear must leave room below max_rpm, or the speed lost in an
                // upshift at the limiter would shift straight back.
                let room = g.engine_rpm(best, speed_mps) <= KICK_DOWN * g.max_rpm();
                let lugging = g.engine_rpm(current, speed_mps) < g.launch_rpm();
                let keep = match (g.wheel_force_n(current, speed_mps, power_kw), best_force) {
                    (Some(f), Some(b)) => !room || (!lugging && f >= KICK_DOWN * b),
                    (Some(_), None) => true,
                    (None, _) => false,
                };
                if !keep {
                    self.shift_to(best, t_s, ext);
                }
            }
            Some(_) => {}
        }
    }

    fn shift_to(&mut self, gear: usize, t_s: f64, ext: &Extension) {
        self.gear = Some(gear);
        self.shifting_until_s = t_s + ext.shift_time_s();
    }
}

/// The traction at one state: the forces (the tractive force is the one the tyres and the
/// engine allow together) and the maximum acceleration they give, `(F − R)/(δ·M)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Traction {
    /// Forces, N; `limit` says which bound set the tractive force.
    pub forces: Forces,
    /// The maximum acceleration, m/s² (before the driver factor γ).
    pub accel_mps2: f64,
}

/// The engine's force at the wheels in the gear engaged, N, given the resistance `r_n` (the
/// limiter holds the speed: it gives at most what balances the resistance). `None` during a
/// shift. Without gearing: the paper's power limit `η·β·P/v` (infinite at rest, Eq 26).
#[inline]
fn engine_force_n(
    vehicle: &Vehicle,
    ext: &Extension,
    state: &ShiftState,
    shifting: bool,
    speed_mps: f64,
    r_n: f64,
) -> Option<f64> {
    if shifting {
        return None;
    }
    let spec = vehicle.spec();
    let force = match (ext.gearing(), state.gear(), ext.motor()) {
        (Some(g), Some(gear), _) => {
            let eta = spec.efficiency;
            match g.wheel_force_n(gear, speed_mps, spec.power_kw) {
                Some(f) => eta * f,
                None => (eta * g.limiter_force_n(spec.power_kw)).min(r_n.max(0.0)),
            }
        }
        // Eq 13.1: η·min(T·G/r, P/v).
        (None, _, Some(m)) => spec.efficiency * m.wheel_force_n(speed_mps, spec.power_kw),
        _ => {
            if speed_mps > 0.0 {
                vehicle.power_limit_n(speed_mps)
            } else {
                f64::INFINITY
            }
        }
    };
    // Eq 13.4: at the maker's limit the drive gives no more than the resistance (it holds the
    // speed; above it, nothing).
    Some(if ext.holds_limit(speed_mps) {
        force.min(r_n).max(0.0)
    } else {
        force
    })
}

/// The acceleration at the friction limit, m/s², and the tractive force there, N (§10.2).
/// The driven axle carries `φ(a) = f_ta + s·(h/L)·(a/g + G)` of the weight (clamped to
/// [0, 1]), so `F = μ·g·M·φ(a)` and `δ·M·a = F − R`, linear in `a`:
/// `a = (μ·g·M·(f_ta + s·(h/L)·G) − R) / (δ·M − s·μ·M·(h/L))`. The denominator is positive
/// (`μ·h/L ≤ 0.75 < 1 ≤ δ`); if that `a` puts `φ` outside [0, 1], the load is clamped and
/// `a = (μ·g·M·φ − R)/(δ·M)`.
#[inline]
fn friction_accel(
    vehicle: &Vehicle,
    road: &Road,
    ext: &Extension,
    delta: f64,
    grade: f64,
    r_n: f64,
) -> (f64, f64) {
    let spec = vehicle.spec();
    let (m, f_ta) = (spec.mass_kg, spec.tractive_axle_fraction);
    let mu = road.spec().friction_coefficient;
    let s = ext.axle().transfer_sign();
    let hl = ext.cg_height_to_wheelbase();
    let a = (mu * G_MPS2 * m * (f_ta + s * hl * grade) - r_n) / (delta * m - s * mu * m * hl);
    let phi = f_ta + s * hl * (a / G_MPS2 + grade);
    if (0.0..=1.0).contains(&phi) {
        (a, mu * G_MPS2 * m * phi)
    } else {
        let phi = phi.clamp(0.0, 1.0);
        let f = mu * G_MPS2 * m * phi;
        ((f - r_n) / (delta * m), f)
    }
}

/// Eq 13.5, an all-wheel electric drive split by axle: the front axle's motors give the share
/// `s` of the drive's force `F_e`, the rear's `1 − s`, and each axle's force is capped by its
/// own tyres, `μ·g·M·φ_f(a)` with `φ_f(a) = φ_0 − (h/L)·(a/g + G)` in front (`φ_0` =
/// [`FRONT_AXLE_LOAD`]) and `1 − φ_f(a)` at the rear. With
/// `F(a) = min(s·F_e, μ·g·M·φ_f(a)) + min((1 − s)·F_e, μ·g·M·(1 − φ_f(a)))` the step solves
/// `δ·M·a = F(a) − R`. `δ·M·a − F(a) + R` is the greatest of four lines in `a`, each rising
/// (`δ ≥ 1 > μ·h/L`), so its root is the least of their four roots: both axles at their
/// motors' force, either at its tyres, both at their tyres. If that `a` puts `φ_f` outside
/// [0, 1], the load is clamped and `a = (F − R)/(δ·M)` at the clamped loads. Takes the two
/// axles' motor forces `(s·F_e, (1 − s)·F_e)`; returns the acceleration, the force, and
/// whether an axle is at its tyres' limit.
///
/// With `h/L = 0` and `s = φ_0` this is the whole car's `min(F_e, μ·g·M)` (a test holds it).
#[inline]
fn split_accel(
    vehicle: &Vehicle,
    road: &Road,
    ext: &Extension,
    (front, rear): (f64, f64),
    delta: f64,
    grade: f64,
    r_n: f64,
) -> (f64, f64, bool) {
    let m = vehicle.spec().mass_kg;
    let mu_w = road.spec().friction_coefficient * G_MPS2 * m;
    let hl = ext.cg_height_to_wheelbase();
    let phi0 = FRONT_AXLE_LOAD - hl * grade;
    // The four roots: (front, rear) at (motor, motor), (tyres, motor), (motor, tyres), (tyres, tyres).
    let dm = delta * m;
    let k = mu_w * hl / G_MPS2; // the tyres' force moved per m/s² of acceleration
    let roots = [
        ((front + rear - r_n) / dm, false),
        ((mu_w * phi0 + rear - r_n) / (dm + k), true),
        ((front + mu_w * (1.0 - phi0) - r_n) / (dm - k), true),
        ((mu_w - r_n) / dm, true),
    ];
    let (mut a, mut tyres) = roots[0];
    for &(root, at_tyres) in &roots[1..] {
        if root < a {
            (a, tyres) = (root, at_tyres);
        }
    }
    let phi_f = phi0 - hl * a / G_MPS2;
    if (0.0..=1.0).contains(&phi_f) {
        (a, dm * a + r_n, tyres)
    } else {
        let f = axle_forces_n((front, rear), mu_w, phi_f.clamp(0.0, 1.0));
        ((f - r_n) / dm, f, f < front + rear)
    }
}

/// Eq 13.5's force at given loads, N: each axle's motor force at most its tyres',
/// `min(front, μ·g·M·φ_f) + min(rear, μ·g·M·(1 − φ_f))` (`mu_w` = μ·g·M).
#[inline]
fn axle_forces_n((front, rear): (f64, f64), mu_w: f64, phi_f: f64) -> f64 {
    front.min(mu_w * phi_f) + rear.min(mu_w * (1.0 - phi_f))
}

/// The two axles' shares of the drive's force `fe` (Eq 13.5), front first.
#[inline]
fn axles(share: f64, fe: f64) -> (f64, f64) {
    (share * fe, (1.0 - share) * fe)
}

/// The traction of a vehicle with an extension at `speed_mps` on `grade`, in the state's
/// gear; `shifting` cuts the engine off (§10.5). The acceleration is the least of the
/// engine's `(F_e − R)/(δ·M)` and the friction limit's (both are the roots of a decreasing
/// function of `a`, so the lesser is the root of their minimum: the step is exact).
///
/// With a neutral extension (no transfer, `δ = 1`, no gearing) this is Eq 26 and 29:
/// `a = (min(η·β·P/v, μ·g·f_ta·M) − R)/M`.
#[inline]
pub fn traction(
    vehicle: &Vehicle,
    road: &Road,
    ext: &Extension,
    state: &ShiftState,
    shifting: bool,
    speed_mps: f64,
    grade: f64,
) -> Traction {
    let (aero_n, rolling_n, grade_n) = resistances(vehicle, road, speed_mps, grade);
    let r_n = aero_n + rolling_n + grade_n;
    let m = vehicle.spec().mass_kg;
    let delta = ext.mass_factor(state.gear());
    let (af, ff) = friction_accel(vehicle, road, ext, delta, grade, r_n);
    let (tractive_n, limit, accel) = match (
        engine_force_n(vehicle, ext, state, shifting, speed_mps, r_n),
        ext.axle_split(),
    ) {
        (None, _) => (0.0, Limit::Shift, -r_n / (delta * m)),
        (Some(fe), Some(share)) => {
            let split = axles(share, fe);
            let (a, f, tyres) = split_accel(vehicle, road, ext, split, delta, grade, r_n);
            let limit = match (tyres, ext.holds_limit(speed_mps)) {
                (true, _) => Limit::Friction,
                (false, true) => Limit::SpeedLimit,
                (false, false) => Limit::Power,
            };
            (f, limit, a)
        }
        (Some(fe), None) => {
            let ae = (fe - r_n) / (delta * m);
            if ae < af {
                let limit = if ext.holds_limit(speed_mps) {
                    Limit::SpeedLimit
                } else {
                    Limit::Power
                };
                (fe, limit, ae)
            } else {
                (ff, Limit::Friction, af)
            }
        }
    };
    Traction {
        forces: Forces {
            tractive_n,
            limit,
            aero_n,
            rolling_n,
            grade_n,
        },
        accel_mps2: accel,
    }
}

/// The traction at `speed_mps` on `grade` in the best gear for that speed, no shift in
/// progress: what a stateless caller (the car-following cap, the SUMO profile) uses.
#[inline]
pub fn steady_traction(
    vehicle: &Vehicle,
    road: &Road,
    ext: &Extension,
    speed_mps: f64,
    grade: f64,
) -> Traction {
    let mut state = ShiftState::default();
    state.select(ext, vehicle.spec().power_kw, speed_mps, 0.0);
    traction(vehicle, road, ext, &state, false, speed_mps, grade)
}

/// The net force at `speed_mps` on `grade` with no acceleration (so the axle load has no
/// transfer from it), in the best gear, N: `min(F_e, μ·g·M·φ(0)) − R`.
fn steady_net_n(
    vehicle: &Vehicle,
    road: &Road,
    ext: &Extension,
    speed_mps: f64,
    grade: f64,
) -> f64 {
    let spec = vehicle.spec();
    let mut state = ShiftState::default();
    state.select(ext, spec.power_kw, speed_mps, 0.0);
    let (aero, rolling, grade_n) = resistances(vehicle, road, speed_mps, grade);
    let r_n = aero + rolling + grade_n;
    let phi = (spec.tractive_axle_fraction
        + ext.axle().transfer_sign() * ext.cg_height_to_wheelbase() * grade)
        .clamp(0.0, 1.0);
    let friction = road.spec().friction_coefficient * G_MPS2 * spec.mass_kg * phi;
    let engine = engine_force_n(vehicle, ext, &state, false, speed_mps, r_n).unwrap_or(0.0);
    if let Some(share) = ext.axle_split() {
        // Eq 13.5 at no acceleration: each axle's share at most its own tyres'.
        let mu_w = road.spec().friction_coefficient * G_MPS2 * spec.mass_kg;
        let phi_f = (FRONT_AXLE_LOAD - ext.cg_height_to_wheelbase() * grade).clamp(0.0, 1.0);
        return axle_forces_n(axles(share, engine), mu_w, phi_f) - r_n;
    }
    engine.min(friction) - r_n
}

/// The equilibrium speed of the extended model on a constant `grade` (§10.6), m/s: the
/// lowest speed above rest where the steady net force is no longer positive (with gearing
/// the force is not monotone in speed, so the first sign change from rest is what a run
/// from rest reaches), found by a scan in 0.25 m/s steps and bisection to 1e-12 relative.
///
/// # Errors
/// [`CannotClimb`] when the net force at rest is not positive.
pub fn extended_equilibrium_speed_mps(
    vehicle: &Vehicle,
    road: &Road,
    ext: &Extension,
    grade: f64,
) -> Result<f64, CannotClimb> {
    let net = |v: f64| steady_net_n(vehicle, road, ext, v, grade);
    let mut state = ShiftState::default();
    state.select(ext, vehicle.spec().power_kw, 0.0, 0.0);
    let rest = traction(vehicle, road, ext, &state, false, 0.0, grade);
    if rest.forces.net_n() <= 0.0 {
        return Err(CannotClimb {
            grade_percent: grade * 100.0,
            tractive_n: rest.forces.tractive_n,
            resistance_n: rest.forces.resistance_n(),
        });
    }
    let (mut lo, mut hi) = (0.0, 0.25);
    while net(hi) > 0.0 {
        lo = hi;
        hi += if hi < 200.0 { 0.25 } else { hi };
        if hi > 1.0e4 {
            return Ok(hi);
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if net(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    // Above the maker's limit the drive gives no more than the resistance (Eq 13.4): the root
    // is the limit where the physics' own top speed is higher; never above it.
    Ok(ext.top_speed_limit_mps().map_or(hi, |limit| hi.min(limit)))
}

/// The extended physics as a run steps it: the gear chosen and the shift carried from step to
/// step, the traction of [`traction`], `γ` applied.
pub(crate) struct Geared<'a> {
    /// The vehicle.
    pub vehicle: &'a Vehicle,
    /// The road.
    pub road: &'a Road,
    /// Its extension.
    pub ext: &'a Extension,
    /// The driver factor γ (Eq 33).
    pub gamma: f64,
    /// The gear engaged and the shift in progress.
    pub shift: ShiftState,
    /// The step, s: the drive reaches the maker's limit in it, not past it.
    pub dt: f64,
}

impl Propulsion for Geared<'_> {
    const READS_TIME: bool = true;

    #[inline(always)]
    fn at(&mut self, v: f64, grade: f64, t: f64) -> (Forces, f64, bool) {
        let (vehicle, ext) = (self.vehicle, self.ext);
        self.shift.select(ext, vehicle.spec().power_kw, v, t);
        let shifting = self.shift.is_shifting(t);
        let step = traction(vehicle, self.road, ext, &self.shift, shifting, v, grade);
        let (mut forces, mut a) = (step.forces, self.gamma * step.accel_mps2);
        // Eq 13.4: the step that would pass the limit ends at it (v + a·Δt = v_max); down a
        // grade steep enough to pass it coasting, the drive holds it too (recuperating).
        if let Some(limit) = ext.top_speed_limit_mps() {
            let room = (limit - v) / self.dt;
            if a > room {
                a = crate::dynamics::step::landing_accel(v, limit, self.dt);
                let delta = ext.mass_factor(self.shift.gear());
                forces.tractive_n =
                    forces.resistance_n() + delta * vehicle.spec().mass_kg * a / self.gamma;
                forces.limit = Limit::SpeedLimit;
            }
        }
        (forces, a, shifting)
    }
}
