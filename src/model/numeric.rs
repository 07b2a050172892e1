//! The numerical methods the models share: one line search, one root finder.

/// The minimiser of a unimodal `f` on `[a, b]` by golden-section search, after
/// `iterations` reductions of the bracket by the golden ratio (each keeps 61.8 % of it).
/// Returns `a` for an empty or NaN bracket.
///
/// ```
/// use accel_profiles::model::numeric::golden_section_min;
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
/// use accel_profiles::model::numeric::illinois_root;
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
