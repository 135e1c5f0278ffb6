//! Bracketed scalar root finding: find x with f(x) = 0 (no units; the caller's x and f).
//!
//! Three methods, one contract: `f: FnMut(f64) -> Result<f64, E>`; a failed evaluation comes
//! back as [`RootError::Eval`], a non-finite value as [`RootError::NonFinite`] (never a NaN
//! root); the result says where the root is, its residual and the evaluations spent.
//!
//! ## Reference
//! - R. P. Brent, *Algorithms for Minimization without Derivatives*, Prentice-Hall, 1973, ch. 4
//!   (Brent's method, written here from the algorithm's description).
//! - M. Dowell & P. Jarratt, "A modified regula falsi method for computing the root of an
//!   equation", BIT 11 (1971) 168–174 (the Illinois method).
//! - The safeguarded secant keeps every secant step inside the bracket that the evaluations so
//!   far have established and bisects it otherwise (the safeguard of Brent's ch. 4, applied to a
//!   plain secant from a warm start).

// `!(a < b)` is meant: it is also true when a comparison involves NaN, which must fail the test.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

/// A root and what it cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The root's estimate.
    pub x: f64,
    /// f(x).
    pub fx: f64,
    /// Iterations of the method (evaluations after the starting ones: the bracket's ends for
    /// Brent and Illinois, the starting point for the secant).
    pub iterations: usize,
    /// Evaluations of f made by this call.
    pub evaluations: usize,
    /// The secant's last trusted slope df/dx, updated with the last evaluation (the warm start
    /// of the next solve); `None` for Brent and Illinois.
    pub slope: Option<f64>,
}

/// Why a root search failed; `E` is the error of the caller's function.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum RootError<E> {
    /// f(a) and f(b) have the same sign: no root is known to lie between them.
    #[error("root not bracketed: f({a}) = {fa} and f({b}) = {fb} have the same sign")]
    NotBracketed { a: f64, fa: f64, b: f64, fb: f64 },
    /// The iteration limit was reached; the best estimate and its residual.
    #[error("no convergence in {iterations} iterations (last x = {x}, f(x) = {fx})")]
    NotConverged { iterations: usize, x: f64, fx: f64 },
    /// f returned a non-finite value at x.
    #[error("f is not finite at x = {x}")]
    NonFinite { x: f64 },
    /// The solver's options are inconsistent (a programming error of the caller).
    #[error("invalid root-finder option {what} = {value}")]
    InvalidOptions { what: &'static str, value: f64 },
    /// The caller's function failed.
    #[error("the function's evaluation failed")]
    Eval(#[source] E),
}

/// When to stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Converged when the root is known to within this (absolute, in x): Brent and the secant
    /// stop when the sign-changing bracket is this narrow (Brent: half of it plus 2ε|x|),
    /// Illinois when the bracket before the last step was.
    pub x_abs: f64,
    /// Converged when |f(x)| ≤ f_abs (0: only at an exact zero).
    pub f_abs: f64,
    /// Most iterations allowed (see [`Root::iterations`]; for the secant, evaluations).
    pub max_iterations: usize,
}

impl Tolerance {
    pub const fn new(x_abs: f64, f_abs: f64, max_iterations: usize) -> Self {
        Tolerance {
            x_abs,
            f_abs,
            max_iterations,
        }
    }
}

#[inline]
fn eval<E>(f: &mut impl FnMut(f64) -> Result<f64, E>, x: f64) -> Result<f64, RootError<E>> {
    let y = f(x).map_err(RootError::Eval)?;
    if y.is_finite() {
        Ok(y)
    } else {
        Err(RootError::NonFinite { x })
    }
}

/// Brent's method on [a, b]: evaluates f at both ends, then [`brent_from`].
pub fn brent<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    a: f64,
    b: f64,
    tol: Tolerance,
) -> Result<Root, RootError<E>> {
    let fa = eval(&mut f, a)?;
    let fb = eval(&mut f, b)?;
    let mut root = brent_from(f, (a, fa), (b, fb), tol)?;
    root.evaluations += 2;
    Ok(root)
}

/// Brent's method on [a, b] with f(a) and f(b) already known (of opposite signs; either may be
/// zero). At most `tol.max_iterations` further evaluations.
pub fn brent_from<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    tol: Tolerance,
) -> Result<Root, RootError<E>> {
    if !fa.is_finite() {
        return Err(RootError::NonFinite { x: a });
    }
    if !fb.is_finite() {
        return Err(RootError::NonFinite { x: b });
    }
    let found = |x: f64, fx: f64, n: usize| Root {
        x,
        fx,
        iterations: n,
        evaluations: n,
        slope: None,
    };
    if fa.abs() <= tol.f_abs {
        return Ok(found(a, fa, 0));
    }
    if fb.abs() <= tol.f_abs {
        return Ok(found(b, fb, 0));
    }
    if fa.signum() == fb.signum() {
        return Err(RootError::NotBracketed { a, fa, b, fb });
    }
    // b: best estimate, a: previous b, c: the point with f of opposite sign to f(b).
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    let mut n = 0;
    loop {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let t = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol.x_abs;
        let m = 0.5 * (c - b);
        if m.abs() <= t || fb.abs() <= tol.f_abs {
            return Ok(found(b, fb, n));
        }
        if n >= tol.max_iterations {
            return Err(RootError::NotConverged {
                iterations: n,
                x: b,
                fx: fb,
            });
        }
        if e.abs() >= t && fa.abs() > fb.abs() {
            // Interpolate: secant if only two points, otherwise inverse quadratic.
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0)),
                    (qa - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            // Accept the interpolation only if it stays well inside the bracket and shrinks
            // faster than bisection would; otherwise bisect.
            if 2.0 * p < (3.0 * m * q - (t * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > t { d } else { t.copysign(m) };
        fb = eval(&mut f, b)?;
        n += 1;
    }
}

/// Regula falsi with the Illinois modification on [lo, hi] (f(lo), f(hi) of opposite signs):
/// each step is the secant point of the bracket (bisection if it falls outside), and an end
/// kept twice in a row has its f halved, so that the bracket also shrinks from that side.
/// Converges even where f is only piecewise smooth. Stops at |f(c)| ≤ `tol.f_abs` or when the
/// bracket was at most `tol.x_abs` wide before the step to c; returns c.
pub fn illinois<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    lo: f64,
    hi: f64,
    tol: Tolerance,
) -> Result<Root, RootError<E>> {
    let (mut a, mut b) = (lo, hi);
    let mut fa = eval(&mut f, a)?;
    let mut fb = eval(&mut f, b)?;
    let found = |x: f64, fx: f64, n: usize| Root {
        x,
        fx,
        iterations: n,
        evaluations: n + 2,
        slope: None,
    };
    if fa.abs() <= tol.f_abs {
        return Ok(found(a, fa, 0));
    }
    if fb.abs() <= tol.f_abs {
        return Ok(found(b, fb, 0));
    }
    if fa.signum() == fb.signum() {
        return Err(RootError::NotBracketed { a, fa, b, fb });
    }
    // Which end the last step replaced: -1 when b was replaced by a point of its own sign.
    let mut side = 0;
    for n in 1..=tol.max_iterations {
        let mut c = b - fb * (b - a) / (fb - fa);
        let (l, h) = if a < b { (a, b) } else { (b, a) };
        if !(c > l && c < h) {
            c = 0.5 * (a + b);
        }
        let fc = eval(&mut f, c)?;
        if fc.abs() <= tol.f_abs || (b - a).abs() <= tol.x_abs {
            return Ok(found(c, fc, n));
        }
        if fc.signum() == fb.signum() {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = b;
            fa = fb;
            b = c;
            fb = fc;
            side = 1;
        }
    }
    Err(RootError::NotConverged {
        iterations: tol.max_iterations,
        x: b,
        fx: fb,
    })
}

/// Options of the safeguarded [`secant`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecantOptions {
    pub tol: Tolerance,
    /// Expected slope df/dx: the first step is −f(x0)/slope_guess (clamped into the trusted
    /// range below). A warm start passes the last solve's slope.
    pub slope_guess: f64,
    /// Secant slopes outside [slope_min, slope_max] are not trusted: the previous slope is kept.
    /// Both bounds have one sign, which is the sign of f's slope the solver assumes (f
    /// increasing for positive bounds): it tells on which side of an evaluated point the root is.
    pub slope_min: f64,
    pub slope_max: f64,
    /// Secant slopes from steps shorter than this are taken as round-off (the previous slope is
    /// kept).
    pub min_secant_step: f64,
    /// Largest secant step |Δx| (bisection steps are not limited).
    pub max_step: f64,
    /// The first step is at least this long (so that the first secant slope stands above the
    /// noise of f); 0 for none.
    pub min_first_step: f64,
    /// Once this many evaluations are spent, bisect the bracket whenever both its ends are
    /// known (a secant converging slowly, e.g. at a kink); `usize::MAX` for never.
    pub bisect_after: usize,
}

impl SecantOptions {
    /// Options with the given tolerance and slope range, the first step from `slope_guess`, no
    /// step limits and no forced bisection.
    pub fn new(tol: Tolerance, slope_guess: f64, slope_min: f64, slope_max: f64) -> Self {
        SecantOptions {
            tol,
            slope_guess,
            slope_min,
            slope_max,
            min_secant_step: 0.0,
            max_step: f64::INFINITY,
            min_first_step: 0.0,
            bisect_after: usize::MAX,
        }
    }

    fn validate<E>(&self, lo: f64, hi: f64) -> Result<(), RootError<E>> {
        let bad = |what, value| Err(RootError::InvalidOptions { what, value });
        if !(self.slope_min <= self.slope_max) {
            return bad("slope_min (must be <= slope_max)", self.slope_min);
        }
        if !(self.slope_min > 0.0 || self.slope_max < 0.0) {
            return bad(
                "slope_min (slope_min and slope_max must be nonzero and of one sign)",
                self.slope_min,
            );
        }
        if !(self.slope_guess.is_finite() && self.slope_guess != 0.0) {
            return bad("slope_guess (must be finite and nonzero)", self.slope_guess);
        }
        if !(self.max_step > 0.0) {
            return bad("max_step (must be > 0)", self.max_step);
        }
        if !(self.min_first_step >= 0.0 && self.min_first_step <= self.max_step) {
            return bad(
                "min_first_step (must be in [0, max_step])",
                self.min_first_step,
            );
        }
        if !(lo <= hi) {
            return bad("lo (the bracket must have lo <= hi)", lo);
        }
        Ok(())
    }
}

/// Safeguarded secant iteration from `x0` for a monotone f, with the root known to lie in
/// [lo, hi] (either end may be infinite; the ends are not evaluated).
///
/// Every evaluation narrows the bracket (the sign of f says on which side the root is, given
/// the slope's sign in `opts`); a secant step that would leave the bracket is replaced by its
/// bisection (or, while one end is still unbounded, by half the way to the finite end).
/// Converged when |f(x)| ≤ `tol.f_abs`, or when the bracket between two evaluated points of
/// opposite sign is at most `tol.x_abs` wide (this also ends the iteration at a kink or a jump
/// of f). If the bracket closes onto an a-priori end instead, that end is evaluated:
/// [`RootError::NotBracketed`] if f has no sign change there.
///
/// The root returned is always the **last point evaluated**, so that a caller keeping the state
/// of its last evaluation holds the state of the root.
pub fn secant<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    x0: f64,
    lo: f64,
    hi: f64,
    opts: &SecantOptions,
) -> Result<Root, RootError<E>> {
    opts.validate(lo, hi)?;
    let increasing = opts.slope_min > 0.0;
    let (mut lo, mut hi) = (lo, hi);
    // Whether each end is an evaluated point (rather than an a-priori bound).
    let (mut lo_seen, mut hi_seen) = (false, false);
    let mut x = x0.clamp(lo, hi);
    let mut fx = eval(&mut f, x)?;
    let mut n = 1;
    let mut slope = opts.slope_guess.clamp(opts.slope_min, opts.slope_max);
    let mut prev: Option<(f64, f64)> = None;
    let done = |x: f64, fx: f64, n: usize, slope: f64| Root {
        x,
        fx,
        iterations: n,
        evaluations: n,
        slope: Some(slope),
    };
    loop {
        if let Some((xp, fp)) = prev {
            if (x - xp).abs() > opts.min_secant_step {
                let s = (fx - fp) / (x - xp);
                if s >= opts.slope_min && s <= opts.slope_max {
                    slope = s;
                }
            }
        }
        if fx.abs() <= opts.tol.f_abs {
            return Ok(done(x, fx, n, slope));
        }
        if (fx < 0.0) == increasing {
            lo = lo.max(x);
            lo_seen = true;
        } else {
            hi = hi.min(x);
            hi_seen = true;
        }
        if hi - lo <= opts.tol.x_abs {
            if lo_seen && hi_seen {
                return Ok(done(x, fx, n, slope));
            }
            // Closed onto an a-priori end: is the root there?
            let end = if lo_seen { hi } else { lo };
            let fe = eval(&mut f, end)?;
            n += 1;
            let sign_change = fe.abs() <= opts.tol.f_abs || fe.signum() != fx.signum();
            return if sign_change {
                Ok(done(end, fe, n, slope))
            } else {
                Err(RootError::NotBracketed {
                    a: x,
                    fa: fx,
                    b: end,
                    fb: fe,
                })
            };
        }
        if n >= opts.tol.max_iterations {
            return Err(RootError::NotConverged {
                iterations: n,
                x,
                fx,
            });
        }
        let mut step = (-fx / slope).clamp(-opts.max_step, opts.max_step);
        if prev.is_none() && step.abs() < opts.min_first_step {
            step = opts.min_first_step.copysign(step);
        }
        prev = Some((x, fx));
        let mut next = x + step;
        if lo.is_finite() && hi.is_finite() {
            if !(next > lo && next < hi) || n >= opts.bisect_after {
                next = 0.5 * (lo + hi);
            }
        } else if lo.is_finite() && !(next > lo) {
            next = 0.5 * (x + lo);
        } else if hi.is_finite() && !(next < hi) {
            next = 0.5 * (x + hi);
        }
        x = next;
        fx = eval(&mut f, x)?;
        n += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    fn ok(f: impl Fn(f64) -> f64) -> impl FnMut(f64) -> Result<f64, Infallible> {
        move |x| Ok(f(x))
    }

    #[test]
    fn secant_options_are_checked() {
        let mut o = SecantOptions::new(Tolerance::new(0.0, 1e-12, 50), 1.0, -1.0, 2.0);
        let e = secant(ok(|x| x), 1.0, -5.0, 5.0, &o).unwrap_err();
        assert!(e.to_string().contains("of one sign"), "{e}");
        o.slope_min = 0.5;
        o.max_step = 0.0;
        let e = secant(ok(|x| x), 1.0, -5.0, 5.0, &o).unwrap_err();
        assert!(e.to_string().contains("max_step"), "{e}");
    }
}
