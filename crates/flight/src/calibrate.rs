//! One-off calibrations by bracketed root-finding: the drag scale k_CD that makes the paper's
//! Appendix A law-(b) flight reach 339.7 km (docs/model.md §8).
//!
//! Method: the Illinois variant of regula falsi on a sign-changing bracket, falling back to
//! bisection when the secant point leaves the bracket; it converges even if the apogee is only
//! piecewise smooth in k_CD (the throttle law switches branches). Stops when the bracket is below
//! `x_tol` or |residual| below `f_tol`.
//!
//! ## Reference
//! Dowell & Jarratt, BIT 11 (1971) 168–174 (Illinois method); the paper Appendix A.

use crate::cases::{fly_appendix_a, PAPER_APOGEE_LAW_B_M};
use crate::control::ControlLaw;
use crate::error::{FlightError, FlightResult};
use hyflight_numerics::{illinois, RootError, Tolerance};

/// A root and how it was found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Root {
    pub x: f64,
    pub residual: f64,
    pub iterations: usize,
    /// (x, residual) of every evaluation, in order.
    pub history: Vec<(f64, f64)>,
}

/// Root of `f` in [lo, hi] (f(lo), f(hi) of opposite signs), by
/// [`hyflight_numerics::illinois`]; every evaluation is kept in [`Root::history`].
pub fn solve_bracketed(
    mut f: impl FnMut(f64) -> FlightResult<f64>,
    lo: f64,
    hi: f64,
    x_tol: f64,
    f_tol: f64,
    max_iter: usize,
) -> FlightResult<Root> {
    let mut history = Vec::new();
    let root = illinois(
        |x| {
            let y = f(x)?;
            history.push((x, y));
            Ok(y)
        },
        lo,
        hi,
        Tolerance::new(x_tol, f_tol, max_iter),
    );
    match root {
        Ok(r) => Ok(Root {
            x: r.x,
            residual: r.fx,
            iterations: r.iterations,
            history,
        }),
        Err(RootError::Eval(e)) => Err(e),
        Err(RootError::NotBracketed { a, fa, b, fb }) => Err(FlightError::Calibration {
            what: "bracket",
            message: format!("f({a}) = {fa} and f({b}) = {fb} have the same sign"),
        }),
        Err(RootError::NotConverged { iterations, x, fx }) => Err(FlightError::Calibration {
            what: "root",
            message: format!(
                "no convergence in {iterations} iterations (bracket [{lo}, {hi}], last x {x}, \
                 residual {fx})"
            ),
        }),
        Err(e @ (RootError::NonFinite { .. } | RootError::InvalidOptions { .. })) => {
            Err(FlightError::Calibration {
                what: "root",
                message: format!("{e} (bracket [{lo}, {hi}])"),
            })
        }
    }
}

/// Fit k_CD so that the Appendix A law-(b) apogee equals `target_m` (the paper: 339.7 km), with
/// k_CD searched in [lo, hi]; apogee to within 1 m.
pub fn fit_appendix_a_k_cd(target_m: f64, lo: f64, hi: f64) -> FlightResult<Root> {
    solve_bracketed(
        |k| Ok(fly_appendix_a(ControlLaw::B, k, false)?.summary.apogee_m - target_m),
        lo,
        hi,
        1e-10,
        1.0,
        100,
    )
}

/// [`fit_appendix_a_k_cd`] with the paper's 339.7 km.
pub fn fit_appendix_a_k_cd_to_paper(lo: f64, hi: f64) -> FlightResult<Root> {
    fit_appendix_a_k_cd(PAPER_APOGEE_LAW_B_M, lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_cubic_root() {
        let r = solve_bracketed(|x| Ok(x * x * x - 2.0), 0.0, 3.0, 1e-14, 1e-14, 200).unwrap();
        assert!((r.x - 2f64.cbrt()).abs() < 1e-12, "{r:?}");
    }

    #[test]
    fn same_sign_bracket_is_an_error() {
        let e = solve_bracketed(|x| Ok(x * x + 1.0), -1.0, 1.0, 1e-9, 1e-9, 10).unwrap_err();
        assert!(e.to_string().contains("have the same sign"), "{e}");
    }

    #[test]
    fn history_holds_every_evaluation() {
        let mut calls = 0;
        let r = solve_bracketed(
            |x| {
                calls += 1;
                Ok(x.exp() - 2.0)
            },
            0.0,
            2.0,
            1e-14,
            1e-13,
            100,
        )
        .unwrap();
        assert!((r.x - 2f64.ln()).abs() < 1e-12, "{r:?}");
        assert_eq!(r.history.len(), calls);
        assert_eq!(r.history.len(), r.iterations + 2);
        assert_eq!(r.history.last().unwrap().0, r.x);
    }
}
