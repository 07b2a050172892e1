//! The numerical methods the models share: one line search, one root finder, one rounding.

/// `y.round()` (half away from zero), bit for bit, without the library call that
/// `f64::round` is on x86-64 without SSE4.1 (the integrator rounds each step's time; the
/// call was 6 % of a run): the integer part by truncation to `i64` (exact below 2^52, where
/// every larger float is an integer already), the fraction `y − trunc(y)` (exact) against
/// ±0.5, the sign of `y` kept for a zero.
///
/// ```
/// use accel_model::numeric::round_half_away;
/// assert_eq!(round_half_away(2.5), 3.0);
/// assert_eq!(round_half_away(-2.5), -3.0);
/// assert!(round_half_away(-0.3).is_sign_negative());
/// ```
#[inline]
#[must_use]
pub fn round_half_away(y: f64) -> f64 {
    if y.is_nan() || y.abs() >= 4_503_599_627_370_496.0 {
        return y; // an integer already, ±∞ or NaN: f64::round returns it unchanged
    }
    // |y| < 2^52: the truncation and its conversion back are exact.
    let t = (y as i64) as f64;
    let f = y - t;
    let r = if f >= 0.5 {
        t + 1.0
    } else if f <= -0.5 {
        t - 1.0
    } else {
        t
    };
    r.copysign(y)
}

/// The minimiser of a unimodal `f` on `[a, b]` by golden-section search, after
/// `iterations` reductions of the bracket by the golden ratio (each keeps 61.8 % of it).
/// Returns `a` for an empty or NaN bracket.
///
/// ```
/// use accel_model::numeric::golden_section_min;
/// let x = golden_section_min(|x| (x - 2.0) * (x - 2.0), 0.0, 5.0, 80);
/// assert!((x - 2.0).abs() < 1e-8);
/// ```
pub fn golden_section_min(
    f: impl Fn(f64) -> f64,
    mut a: f64,
    mut b: f64,
    iterations: usize,
) -> f64 {
    if b.is_nan() || a.is_nan() || b <= a {
        return a;
    }
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..iterations {
        let c = b - r * (b - a);
        let d = a + r * (b - a);
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// The root of a continuous `f` in the bracket `[a, b]` with `f(a) = fa > 0 > fb = f(b)`, by
/// regula falsi with the Illinois modification (the retained end's value is halved when the
/// same end is kept twice, which makes the convergence superlinear), to `rel_tol` relative
/// width of the bracket or an exact zero, in at most `max_iterations` steps (then the
/// bracket's midpoint).
///
/// ```
/// use accel_model::numeric::illinois_root;
/// let f = |x: f64| 2.0 - x * x;
/// let r = illinois_root(f, (0.0, f(0.0)), (2.0, f(2.0)), 1e-12, 200);
/// assert!((r - 2f64.sqrt()).abs() < 1e-11);
/// ```
pub fn illinois_root(
    f: impl Fn(f64) -> f64,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    rel_tol: f64,
    max_iterations: usize,
) -> f64 {
    let mut side = 0i8;
    for _ in 0..max_iterations {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c);
        if fc == 0.0 || (b - a).abs() <= rel_tol * c.abs() {
            return c;
        }
        if fc > 0.0 {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        } else {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        }
    }
    0.5 * (a + b)
}

/// One classical Runge–Kutta step of `du/dt = f(u)`, `dx/dt = u` (an acceleration law
/// integrated for speed and distance) of length `h`: the tests' reference integrator for the
/// closed forms of the comparison models.
/// Rounding to a number of decimal places, its power of ten computed once for a column.
#[derive(Debug, Clone, Copy)]
pub struct Rounding(Option<f64>);

impl Rounding {
    /// To `decimals` places (none: values unchanged).
    #[inline]
    pub fn to(decimals: Option<u8>) -> Self {
        Self(decimals.map(|d| 10f64.powi(i32::from(d))))
    }

    /// `v` rounded, half away from zero (`f64::round` without its library call:
    /// [`round_half_away`], the same bits); `v` itself where the scaled value overflows.
    #[inline]
    pub fn of(self, v: f64) -> f64 {
        match self.0 {
            None => v,
            Some(p) => {
                let r = round_half_away(v * p) / p;
                if r.is_finite() {
                    r
                } else {
                    v
                }
            }
        }
    }
}

#[cfg(test)]
pub(crate) fn rk4_step(f: impl Fn(f64) -> f64, x: f64, u: f64, h: f64) -> (f64, f64) {
    let (k1, l1) = (f(u), u);
    let (k2, l2) = (f(u + 0.5 * h * k1), u + 0.5 * h * k1);
    let (k3, l3) = (f(u + 0.5 * h * k2), u + 0.5 * h * k2);
    let (k4, l4) = (f(u + h * k3), u + h * k3);
    (
        x + h / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4),
        u + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4),
    )
}

/// Integrates the law `du/dt = law(u)`, `dx/dt = u` from `(0, u0)` by RK4 with `h = 1 ms`
/// for `steps` steps, and checks the closed form `at(t) = (x, u, a)` every `every` steps to
/// `tol` relative (absolute below 1): the tests' check of a model's closed form.
#[cfg(test)]
pub(crate) fn check_against_rk4(
    at: impl Fn(f64) -> (f64, f64, f64),
    law: impl Fn(f64) -> f64,
    u0: f64,
    steps: u32,
    every: u32,
    tol: f64,
) {
    let close = |a: f64, b: f64| (a - b).abs() <= tol * b.abs().max(1.0);
    let (mut x, mut u, h) = (0.0, u0, 1e-3);
    for step in 1..=steps {
        (x, u) = rk4_step(&law, x, u, h);
        if step % every == 0 {
            let (xe, ue, ae) = at(f64::from(step) * h);
            assert!(
                close(u, ue) && close(x, xe) && close(law(u), ae),
                "at step {step}: ({x}, {u}) vs ({xe}, {ue}, {ae})"
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_brackets_shrink_by_the_golden_ratio() {
        // After n reductions the bracket is 0.618^n of the start: the minimiser of |x − 1/3|
        // on [0, 1] is found to within that width.
        for n in [10, 20, 40] {
            let x = golden_section_min(|x| (x - 1.0 / 3.0).abs(), 0.0, 1.0, n);
            let width = (0.5 * (5f64.sqrt() - 1.0)).powi(n as i32);
            assert!((x - 1.0 / 3.0).abs() <= width, "n = {n}: {x}");
        }
        assert_eq!(golden_section_min(|x| x, 1.0, 1.0, 10), 1.0);
        assert_eq!(golden_section_min(|x| x, 1.0, f64::NAN, 10), 1.0);
    }

    #[test]
    fn illinois_finds_a_cube_root_and_an_exact_zero() {
        let f = |x: f64| 27.0 - x * x * x;
        let r = illinois_root(f, (0.0, f(0.0)), (10.0, f(10.0)), 1e-14, 200);
        assert!((r - 3.0).abs() < 1e-12);
        // A linear function: the first secant is the root.
        let g = |x: f64| 1.0 - x;
        assert_eq!(illinois_root(g, (0.0, 1.0), (4.0, -3.0), 1e-12, 200), 1.0);
    }
}

#[cfg(test)]
mod rounding {
    use super::round_half_away;

    #[test]
    fn round_half_away_is_f64_round_bit_for_bit() {
        let mut special = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.5,
            -1.5,
            2.5,
            0.499_999_999_999_999_94,
            -0.499_999_999_999_999_94,
            4_503_599_627_370_495.5,
            4_503_599_627_370_496.0,
            -4_503_599_627_370_495.5,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
        ];
        // The integrator's values: k·Δt·1e9 for the step sizes a scenario allows.
        for dt in [0.1, 0.01, 0.001, 0.05, 0.3, 1.0 / 3.0] {
            special.extend((0..20_000).map(|k| f64::from(k) * dt * 1e9));
        }
        // And a spread of magnitudes and fractions (a fixed LCG, no dependency).
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..200_000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            let bits = (state >> 12) | 0x3ff0_0000_0000_0000;
            let unit = f64::from_bits(bits) - 1.0;
            let scale = 10f64.powi(((state >> 4) % 18) as i32 - 3);
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            special.push(sign * unit * scale);
            special.push(sign * ((unit * scale).floor() + 0.5));
        }
        for y in special {
            assert_eq!(round_half_away(y).to_bits(), y.round().to_bits(), "{y:e}");
        }
        assert!(round_half_away(f64::NAN).is_nan());
    }
}
