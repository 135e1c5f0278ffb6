//! Known roots, evaluation counts and the error paths of the three root finders; a property test
//! over polynomials with a bracketed root. Reference values: the closed forms named beside each
//! case (the cubic x³ − 2x − 5 is the example of Brent 1973, ch. 4, root 2.0945514815423265...).

use hyflight_numerics::{brent, brent_from, illinois, secant, RootError, SecantOptions, Tolerance};
use proptest::prelude::*;
use std::cell::Cell;
use std::convert::Infallible;

const CUBIC_ROOT: f64 = 2.094_551_481_542_326_6;

fn counted<'a>(
    calls: &'a Cell<usize>,
    f: impl Fn(f64) -> f64 + 'a,
) -> impl FnMut(f64) -> Result<f64, Infallible> + 'a {
    move |x| {
        calls.set(calls.get() + 1);
        Ok(f(x))
    }
}

fn cubic(x: f64) -> f64 {
    x * x * x - 2.0 * x - 5.0
}

fn increasing_opts(tol: Tolerance) -> SecantOptions {
    SecantOptions::new(tol, 1.0, 1e-6, 1e6)
}

#[test]
fn brent_cubic_closed_form_and_counted_evaluations() {
    let calls = Cell::new(0);
    let r = brent(
        counted(&calls, cubic),
        2.0,
        3.0,
        Tolerance::new(1e-14, 0.0, 100),
    )
    .unwrap();
    assert!((r.x - CUBIC_ROOT).abs() < 1e-13, "{r:?}");
    assert_eq!(r.evaluations, calls.get());
    assert_eq!(r.evaluations, r.iterations + 2);
    // Superlinear: far fewer than the ~47 halvings bisection would need.
    assert!(r.evaluations <= 12, "{r:?}");
    assert_eq!(r.slope, None);
}

#[test]
fn brent_from_known_ends_spends_no_evaluation_on_them() {
    let calls = Cell::new(0);
    let r = brent_from(
        counted(&calls, |x: f64| x.cos() - x),
        (0.0, 1.0),
        (1.0, 1f64.cos() - 1.0),
        Tolerance::new(1e-15, 0.0, 100),
    )
    .unwrap();
    // Dottie number, the fixed point of cos.
    assert!((r.x - 0.739_085_133_215_160_6).abs() < 1e-15, "{r:?}");
    assert_eq!(r.evaluations, calls.get());
    assert_eq!(r.evaluations, r.iterations);
}

#[test]
fn brent_steep_square_root_balance() {
    // The shape of a half-order surface reaction against diffusion; closed form near 0.
    let f = |x: f64| 1e3 * x.sqrt() - (0.01_f64.ln_1p() - x.ln_1p());
    let r = brent(
        counted(&Cell::new(0), f),
        0.0,
        0.01,
        Tolerance::new(1e-300, 0.0, 200),
    )
    .unwrap();
    let x_star = (0.01_f64.ln_1p() / 1e3).powi(2);
    assert!((r.x / x_star - 1.0).abs() < 1e-6, "{r:?}");
    assert!(r.evaluations < 100, "{r:?}");
}

#[test]
fn brent_stops_at_residual_tolerance() {
    let tight = brent(ok(cubic), 2.0, 3.0, Tolerance::new(0.0, 0.0, 100)).unwrap();
    let loose = brent(ok(cubic), 2.0, 3.0, Tolerance::new(0.0, 1e-3, 100)).unwrap();
    assert!(loose.fx.abs() <= 1e-3);
    assert!(loose.evaluations < tight.evaluations, "{loose:?} {tight:?}");
}

fn ok(f: impl Fn(f64) -> f64) -> impl FnMut(f64) -> Result<f64, Infallible> {
    move |x| Ok(f(x))
}

#[test]
fn illinois_cube_root_of_two() {
    let calls = Cell::new(0);
    let r = illinois(
        counted(&calls, |x| x * x * x - 2.0),
        0.0,
        3.0,
        Tolerance::new(1e-14, 1e-14, 200),
    )
    .unwrap();
    assert!((r.x - 2f64.cbrt()).abs() < 1e-12, "{r:?}");
    assert_eq!(r.evaluations, calls.get());
    assert_eq!(r.evaluations, r.iterations + 2);
    // The Illinois halving keeps it superlinear (plain regula falsi needs hundreds here).
    assert!(r.iterations < 30, "{r:?}");
}

#[test]
fn illinois_piecewise_linear_kink() {
    // A kink at the root's left: f = 3(x − 1) below 1.2, 0.6 + 0.1(x − 1.2) above... root 1.
    let f = |x: f64| {
        if x < 1.2 {
            3.0 * (x - 1.0)
        } else {
            0.6 + 0.1 * (x - 1.2)
        }
    };
    let r = illinois(ok(f), -5.0, 50.0, Tolerance::new(1e-12, 1e-13, 200)).unwrap();
    assert!((r.x - 1.0).abs() < 1e-12, "{r:?}");
}

#[test]
fn secant_from_a_warm_start() {
    let calls = Cell::new(0);
    let opts = increasing_opts(Tolerance::new(0.0, 1e-13, 50));
    let r = secant(
        counted(&calls, cubic),
        2.1,
        f64::NEG_INFINITY,
        f64::INFINITY,
        &opts,
    )
    .unwrap();
    assert!((r.x - CUBIC_ROOT).abs() < 1e-13, "{r:?}");
    assert_eq!(r.evaluations, calls.get());
    assert!(r.evaluations <= 7, "{r:?}");
    // The returned slope is the last secant slope: close to f'(root) = 3x² − 2.
    let d = 3.0 * CUBIC_ROOT * CUBIC_ROOT - 2.0;
    assert!((r.slope.unwrap() / d - 1.0).abs() < 1e-6, "{r:?}");
}

#[test]
fn secant_bisects_when_a_step_leaves_the_bracket() {
    // A slope guess 100× too large and one too small: steps overshoot, the bracket catches them.
    for guess in [1e-2, 1e2] {
        let mut xs = Vec::new();
        let f = |x: f64| {
            xs.push(x);
            Ok::<_, Infallible>((x - 0.3).powi(3) + 0.01 * (x - 0.3))
        };
        let opts = SecantOptions {
            slope_guess: guess,
            ..SecantOptions::new(Tolerance::new(1e-14, 1e-15, 200), guess, 1e-9, 1e9)
        };
        let r = secant(f, 0.9, 0.0, 1.0, &opts).unwrap();
        assert!((r.x - 0.3).abs() < 1e-12, "{guess}: {r:?}");
        assert!(xs.iter().all(|&x| (0.0..=1.0).contains(&x)), "{xs:?}");
        assert_eq!(
            *xs.last().unwrap(),
            r.x,
            "the root is the last point evaluated"
        );
    }
}

#[test]
fn secant_converges_by_bracket_at_a_jump() {
    // f jumps over zero at x = 1: no residual below f_abs, the bracket closes instead.
    let f = |x: f64| if x < 1.0 { x - 2.0 } else { x + 1.0 };
    let opts = increasing_opts(Tolerance::new(1e-10, 1e-12, 200));
    let r = secant(ok(f), 0.5, f64::NEG_INFINITY, f64::INFINITY, &opts).unwrap();
    assert!((r.x - 1.0).abs() <= 1e-10, "{r:?}");
    assert!(r.fx.abs() >= 1.0);
}

#[test]
fn secant_decreasing_function() {
    let opts = SecantOptions::new(Tolerance::new(0.0, 1e-14, 60), -1.0, -1e6, -1e-6);
    let r = secant(
        ok(|x: f64| 2.0 - x.exp()),
        0.0,
        f64::NEG_INFINITY,
        10.0,
        &opts,
    )
    .unwrap();
    assert!((r.x - 2f64.ln()).abs() < 1e-14, "{r:?}");
}

#[test]
fn secant_root_outside_a_priori_bracket_is_not_bracketed() {
    // Root at 25, bracket [0, 20]: the iteration closes onto 20 and says so.
    let opts = SecantOptions {
        max_step: 2.0,
        ..increasing_opts(Tolerance::new(1e-9, 1e-12, 200))
    };
    let e = secant(ok(|x| x - 25.0), 3.0, 0.0, 20.0, &opts).unwrap_err();
    match e {
        RootError::NotBracketed { b, fb, .. } => {
            assert_eq!(b, 20.0);
            assert_eq!(fb, -5.0);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn secant_min_first_step_and_max_step() {
    let mut xs = Vec::new();
    let opts = SecantOptions {
        min_first_step: 0.05,
        max_step: 2.0,
        ..increasing_opts(Tolerance::new(0.0, 1e-12, 60))
    };
    let r = secant(
        |x: f64| {
            xs.push(x);
            Ok::<_, Infallible>(x - 1.001)
        },
        1.0,
        0.0,
        20.0,
        &opts,
    )
    .unwrap();
    assert!((xs[1] - 1.05).abs() < 1e-15, "{xs:?}");
    assert!((r.x - 1.001).abs() < 1e-12);
    let mut xs = Vec::new();
    let _ = secant(
        |x: f64| {
            xs.push(x);
            Ok::<_, Infallible>(x - 10.0)
        },
        1.0,
        f64::NEG_INFINITY,
        f64::INFINITY,
        &opts,
    )
    .unwrap();
    assert!((xs[1] - 3.0).abs() < 1e-15, "{xs:?}");
}

#[test]
fn non_finite_values_are_errors() {
    let tol = Tolerance::new(1e-12, 0.0, 100);
    // NaN at an end.
    let e = brent(
        ok(|x: f64| if x > 0.5 { f64::NAN } else { x - 0.7 }),
        0.0,
        1.0,
        tol,
    )
    .unwrap_err();
    assert_eq!(e, RootError::NonFinite { x: 1.0 });
    // NaN inside the bracket, where an iterate lands (bisection of [0, 2] first hits 1).
    let f = |x: f64| {
        if (x - 1.0).abs() < 0.3 {
            f64::INFINITY
        } else {
            x - 1.0
        }
    };
    let e = illinois(ok(f), 0.0, 2.0, tol).unwrap_err();
    assert!(
        matches!(e, RootError::NonFinite { x } if (x - 1.0).abs() < 0.3),
        "{e:?}"
    );
    // A slope guess 5× too small throws the first step below x = 3, where ln is undefined.
    let opts = SecantOptions::new(tol, 0.2, 1e-6, 1e6);
    let e = secant(ok(|x: f64| (x - 3.0).ln()), 10.0, 0.0, 10.0, &opts).unwrap_err();
    assert!(matches!(e, RootError::NonFinite { x } if x <= 3.0), "{e:?}");
}

#[test]
fn not_bracketed_says_where() {
    let tol = Tolerance::new(1e-12, 0.0, 50);
    let e = brent(ok(|x| x * x + 1.0), -1.0, 1.0, tol).unwrap_err();
    assert_eq!(
        e,
        RootError::NotBracketed {
            a: -1.0,
            fa: 2.0,
            b: 1.0,
            fb: 2.0
        }
    );
    assert!(e.to_string().contains("same sign"), "{e}");
    let e = illinois(ok(|x| x * x + 1.0), -1.0, 1.0, tol).unwrap_err();
    assert!(matches!(e, RootError::NotBracketed { .. }), "{e:?}");
}

#[test]
fn not_converged_reports_the_last_iterate() {
    let e = brent(ok(cubic), 2.0, 3.0, Tolerance::new(0.0, 0.0, 3)).unwrap_err();
    match e {
        RootError::NotConverged { iterations, x, fx } => {
            assert_eq!(iterations, 3);
            assert!((2.0..=3.0).contains(&x));
            assert_eq!(fx, cubic(x));
        }
        other => panic!("{other:?}"),
    }
    let e = secant(
        ok(cubic),
        2.5,
        f64::NEG_INFINITY,
        f64::INFINITY,
        &increasing_opts(Tolerance::new(0.0, 0.0, 2)),
    )
    .unwrap_err();
    assert!(
        matches!(e, RootError::NotConverged { iterations: 2, .. }),
        "{e:?}"
    );
}

#[derive(Debug, PartialEq, thiserror::Error)]
#[error("model failed at {0}")]
struct ModelError(f64);

#[test]
fn the_callers_error_comes_back_untouched() {
    let f = |x: f64| {
        if x > 2.4 {
            Err(ModelError(x))
        } else {
            Ok(cubic(x))
        }
    };
    let e = brent(f, 2.0, 2.5, Tolerance::new(1e-12, 0.0, 50)).unwrap_err();
    assert_eq!(e, RootError::Eval(ModelError(2.5)));
    let source = std::error::Error::source(&e).unwrap().to_string();
    assert_eq!(source, "model failed at 2.5");
}

proptest! {
    /// p(x) = (x − r)(c0 + c1 (x − r)² + c2 (x − r)⁴), c0 > 0: one real root r, increasing.
    #[test]
    fn prop_polynomials_with_a_bracketed_root(
        r in -10.0..10.0f64,
        c0 in 0.01..10.0f64,
        c1 in 0.0..10.0f64,
        c2 in 0.0..1.0f64,
        left in 0.01..20.0f64,
        right in 0.01..20.0f64,
        start in 0.0..1.0f64,
    ) {
        let p = |x: f64| {
            let u = x - r;
            u * (c0 + c1 * u * u + c2 * u * u * u * u)
        };
        let (a, b) = (r - left, r + right);
        // |x − r| ≤ |p(x)|/c0, so a residual tolerance bounds the error in x.
        let tol = Tolerance::new(1e-12, 1e-12 * c0, 300);
        for (name, root) in [
            ("brent", brent(ok(p), a, b, tol)),
            ("illinois", illinois(ok(p), a, b, tol)),
            (
                "secant",
                secant(ok(p), a + start * (b - a), a, b, &SecantOptions::new(tol, 1.0, 1e-3 * c0, 1e12)),
            ),
        ] {
            let root = root.unwrap();
            prop_assert!((a..=b).contains(&root.x), "{name}: {root:?}");
            prop_assert!((root.x - r).abs() <= 2e-12 * (1.0 + r.abs()) + 1e-11, "{name}: r = {r}, {root:?}");
        }
    }
}
