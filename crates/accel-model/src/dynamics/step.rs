//! The paper's explicit step (Eq 24–25): the one update of speed and position that every run
//! makes — the integrator ([`super::integrate`]), the side-by-side lanes
//! ([`super::side_by_side`]) and the platoon ([`crate::following::platoon`]).

/// Eq 24: `v_n = max(0, v_{n−1} + a_n·Δt)`; the speed never goes below 0.
///
/// ```
/// use accel_model::dynamics::step::next_speed;
/// assert_eq!(next_speed(10.0, 2.0, 0.1), 10.2);
/// assert_eq!(next_speed(0.1, -2.0, 0.1), 0.0);
/// ```
#[inline(always)]
pub fn next_speed(v_mps: f64, a_mps2: f64, dt_s: f64) -> f64 {
    (v_mps + a_mps2 * dt_s).max(0.0)
}

/// The acceleration whose step (Eq 24) lands on `target` exactly: `(target − v)/Δt`, moved by
/// the last bits that the rounding of `v + a·Δt` may need, so that a governed car's speed is
/// its limit to the bit (Eq 13.4) and a run to that speed stops there.
///
/// ```
/// use accel_model::dynamics::step::{landing_accel, next_speed};
/// let limit = 100.0 / 3.6;
/// for v in [0.0, 1.0, 27.5, 27.7, limit - 1e-9] {
///     assert_eq!(next_speed(v, landing_accel(v, limit, 0.1), 0.1), limit);
/// }
/// ```
#[inline]
pub fn landing_accel(v_mps: f64, target_mps: f64, dt_s: f64) -> f64 {
    let mut a = (target_mps - v_mps) / dt_s;
    // Each bit of `a` moves `v + a·Δt` by at most one bit of the target: a few suffice.
    for _ in 0..16 {
        let reached = v_mps + a * dt_s;
        if reached == target_mps {
            break;
        }
        a = next_float(a, reached < target_mps);
    }
    a
}

/// The float after `x` (towards +∞ if `up`, else towards −∞).
fn next_float(x: f64, up: bool) -> f64 {
    if x == 0.0 {
        let tiny = f64::from_bits(1);
        return if up { tiny } else { -tiny };
    }
    let bits = x.to_bits();
    // Away from zero adds one to the magnitude's bits, towards it takes one.
    let away = (x > 0.0) == up;
    f64::from_bits(if away { bits + 1 } else { bits - 1 })
}

/// Eq 25: `x_n = x_{n−1} + v_n·Δt`, with the new speed `v_n` (the paper's order).
///
/// ```
/// use accel_model::dynamics::step::next_position;
/// assert_eq!(next_position(100.0, 10.0, 0.1), 101.0);
/// ```
#[inline(always)]
pub fn next_position(x_m: f64, next_v_mps: f64, dt_s: f64) -> f64 {
    x_m + next_v_mps * dt_s
}

/// Eq 24 then Eq 25: the state `(x_n, v_n)` after one step of acceleration `a_n` from
/// `(x_{n−1}, v_{n−1})`.
///
/// ```
/// use accel_model::dynamics::step::step;
/// // From rest at 2 m/s² for 0.1 s: v = 0.2 m/s, x = 0.02 m (the new speed moves it).
/// let (x, v) = step(0.0, 0.0, 2.0, 0.1);
/// assert_eq!((x, v), (0.2 * 0.1, 0.2));
/// ```
#[inline(always)]
pub fn step(x_m: f64, v_mps: f64, a_mps2: f64, dt_s: f64) -> (f64, f64) {
    let v = next_speed(v_mps, a_mps2, dt_s);
    (next_position(x_m, v, dt_s), v)
}
