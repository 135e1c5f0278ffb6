//! Liquid–vapour equilibrium of nitrous oxide: at T find ρ′, ρ″ with p(ρ′, T) = p(ρ″, T) and
//! g(ρ′, T) = g(ρ″, T) (equivalently Maxwell's equal-area rule), 182.33 K ≤ T < 309.52 K (SI).
//!
//! In reduced form the two conditions are J(δ′) = J(δ″) and K(δ′) = K(δ″) with
//! J = δ(1 + δαʳ_δ), K = δαʳ_δ + αʳ + ln δ; Newton on (δ′, δ″) started from ancillary
//! equations. The saturation pressure at a given p is found by Newton on T with the
//! Clausius–Clapeyron slope dp_σ/dT = (s″ − s′)/(1/ρ″ − 1/ρ′).
//!
//! ## Reference
//! Newton form: K. Akasaka, "A Reliable and Useful Method to Determine the Saturation State from
//! Helmholtz Energy Equations of State", J. Thermal Sci. Tech. 3 (2008) 442 (Newton on the two
//! reduced densities with the J, K functions above).
//! Ancillary starts: the fits p_σ = p_c exp((T_c/T) Σ n_i θ^t_i), ρ′ = ρ_c (1 + Σ n_i θ^t_i),
//! ρ″ = ρ_c exp((T_c/T) Σ n_i θ^t_i), θ = 1 − T/T_c, coefficients from CoolProp's
//! `NitrousOxide.json` (8.1.0, "ANCILLARIES"); only the starting point depends on them.
//!
//! **Warning**: within about 0.05 K of T_c the two densities merge and the Newton iteration is
//! ill-conditioned; above 309.5 K this module returns an error rather than a doubtful state.

use super::n2o::{self, Props, TauPowers, P_CRIT, RHO_CRIT, T_CRIT, T_TRIPLE};
use crate::error::{MotorError, MotorResult};

/// Highest temperature at which a saturation state is computed (K).
pub const T_SAT_MAX: f64 = 309.5;
/// Saturation pressure at the triple point, p_σ(182.33 K), from this equation of state (Pa).
pub const P_TRIPLE: f64 = 87_837.439_225_918;
/// Saturation pressure at [`T_SAT_MAX`], from this equation of state (Pa).
pub const P_SAT_MAX: f64 = 7_241_504.207_659_338;

const PS_N: [f64; 6] = [
    -24.198485663914695,
    18.980157921169518,
    -0.9915637584760082,
    -3.6052256452535647,
    52.20126113055801,
    -340.2395463889685,
];
const PS_T: [f64; 6] = [1.06, 1.105, 1.754, 4.415, 9.887, 12.55];
const RL_N: [f64; 6] = [
    2.248014962727216,
    1354.8814407985476,
    -227009237.43183637,
    312935961.0720787,
    -139155040.7743576,
    295107831.0429585,
];
const RL_T: [f64; 6] = [0.374, 6.796, 13.027, 13.205, 14.362, 18.638];
const RV_N: [f64; 6] = [
    -3.439484106428665,
    -35.87348642351084,
    98.43310989645504,
    -173.87569213455475,
    30857.724063434925,
    -31916.967231256218,
];
const RV_T: [f64; 6] = [0.428, 2.405, 3.115, 4.433, 8.312, 8.395];

/// Σ n_i θ^t_i, with θ^t = exp(t ln θ) from one logarithm.
fn series(n: &[f64; 6], t: &[f64; 6], ln_theta: f64) -> f64 {
    n.iter()
        .zip(t.iter())
        .map(|(n, t)| n * (t * ln_theta).exp())
        .sum()
}

fn ln_theta(t_k: f64) -> f64 {
    (1.0 - t_k / T_CRIT).max(1e-300).ln()
}

/// Ancillary estimate of the saturation pressure (Pa); within 0.01 % of the EOS.
pub fn p_sat_ancillary(t_k: f64) -> f64 {
    P_CRIT * (T_CRIT / t_k * series(&PS_N, &PS_T, ln_theta(t_k))).exp()
}

/// Ancillary estimates of (ρ′, ρ″) (kg/m³); within about 1 % of the EOS.
pub fn densities_ancillary(t_k: f64) -> (f64, f64) {
    let lt = ln_theta(t_k);
    let rl = RHO_CRIT * (1.0 + series(&RL_N, &RL_T, lt));
    let rv = RHO_CRIT * (T_CRIT / t_k * series(&RV_N, &RV_T, lt)).exp();
    (rl, rv)
}

/// A saturation state: both phases at one temperature and pressure.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Saturation {
    /// Temperature (K).
    pub t_k: f64,
    /// Saturation pressure (Pa).
    pub p_pa: f64,
    /// Saturated liquid.
    pub liquid: Props,
    /// Saturated vapour.
    pub vapour: Props,
}

impl Saturation {
    /// Clausius–Clapeyron slope dp_σ/dT = (s″ − s′)/(1/ρ″ − 1/ρ′) (Pa/K).
    pub fn dp_dt(&self) -> f64 {
        (self.vapour.s_j_kg_k - self.liquid.s_j_kg_k)
            / (1.0 / self.vapour.rho_kg_m3 - 1.0 / self.liquid.rho_kg_m3)
    }

    /// Latent heat h″ − h′ (J/kg).
    pub fn h_lv(&self) -> f64 {
        self.vapour.h_j_kg - self.liquid.h_j_kg
    }

    /// Rates of change of (ρ′, ρ″) along the saturation line (kg/(m³ K)):
    /// dρ/dT = (dp_σ/dT − (∂p/∂T)_ρ)/(∂p/∂ρ)_T for each phase.
    pub fn drho_dt(&self) -> (f64, f64) {
        let dps = self.dp_dt();
        let f = |p: &Props| (dps - p.dp_dt_rho) / p.dp_drho_t;
        (f(&self.liquid), f(&self.vapour))
    }
}

fn range_error(t_k: f64) -> MotorError {
    MotorError::FluidOutOfRange {
        quantity: "saturation temperature (K)",
        value: t_k,
        bound: format!("saturation is computed for {T_TRIPLE} K ≤ T ≤ {T_SAT_MAX} K"),
    }
}

/// The saturation state at T, started from the ancillary equations.
pub fn at_t(t_k: f64) -> MotorResult<Saturation> {
    if !(t_k.is_finite() && (T_TRIPLE..=T_SAT_MAX).contains(&t_k)) {
        return Err(range_error(t_k));
    }
    let (rl, rv) = densities_ancillary(t_k);
    solve(t_k, rl, rv)
}

/// The saturation state at T started from the given densities (a warm start), for solvers that
/// step along the saturation line.
pub fn at_t_from(t_k: f64, rho_l: f64, rho_v: f64) -> MotorResult<Saturation> {
    if !(t_k.is_finite() && (T_TRIPLE..=T_SAT_MAX).contains(&t_k)) {
        return Err(range_error(t_k));
    }
    // Fall back on the ancillary start if the guess is not a plausible pair.
    let ok = rho_l.is_finite() && rho_v.is_finite() && rho_v > 0.0 && rho_l > 1.05 * rho_v;
    if ok {
        if let Ok(s) = solve(t_k, rho_l, rho_v) {
            return Ok(s);
        }
    }
    let (rl, rv) = densities_ancillary(t_k);
    solve(t_k, rl, rv)
}

fn solve(t_k: f64, rho_l0: f64, rho_v0: f64) -> MotorResult<Saturation> {
    const MAX_IT: usize = 50;
    let tp = TauPowers::new(t_k);
    let (mut dl, mut dv) = (rho_l0 / RHO_CRIT, rho_v0 / RHO_CRIT);
    let mut last = f64::INFINITY;
    for _ in 0..MAX_IT {
        let rl = n2o::residual(dl, &tp);
        let rv = n2o::residual(dv, &tp);
        let (jl, jv) = (dl * (1.0 + rl.d), dv * (1.0 + rv.d));
        let (kl, kv) = (rl.d + rl.a + dl.ln(), rv.d + rv.a + dv.ln());
        let (jl_d, jv_d) = (1.0 + 2.0 * rl.d + rl.dd, 1.0 + 2.0 * rv.d + rv.dd);
        let (kl_d, kv_d) = (
            (2.0 * rl.d + rl.dd + 1.0) / dl,
            (2.0 * rv.d + rv.dd + 1.0) / dv,
        );
        let det = jv_d * kl_d - jl_d * kv_d;
        let step_l = ((kv - kl) * jv_d - (jv - jl) * kv_d) / det;
        let step_v = ((kv - kl) * jl_d - (jv - jl) * kl_d) / det;
        if !(step_l.is_finite() && step_v.is_finite()) {
            break;
        }
        // Damp steps that would leave the physical branches.
        let mut lam = 1.0;
        while (dl + lam * step_l <= dv + lam * step_v || dv + lam * step_v <= 0.0) && lam > 1e-3 {
            lam *= 0.5;
        }
        dl += lam * step_l;
        dv += lam * step_v;
        last = (step_l / dl).abs().max((step_v / dv).abs());
        // Quadratic convergence: after a relative step below 1e-8 the error is ~1e-16.
        if last < 1e-8 && lam == 1.0 {
            let ideal = n2o::ideal(tp.tau);
            let liquid = n2o::props_with_ideal(dl * RHO_CRIT, &tp, t_k, ideal);
            let vapour = n2o::props_with_ideal(dv * RHO_CRIT, &tp, t_k, ideal);
            if (dl / dv - 1.0).abs() < 1e-6 {
                break; // collapsed onto the trivial solution
            }
            return Ok(Saturation {
                t_k,
                p_pa: liquid.p_pa,
                liquid,
                vapour,
            });
        }
    }
    Err(MotorError::NotConverged {
        what: "N2O saturation (equal p and g)",
        iterations: MAX_IT,
        residual: last,
        tolerance: 1e-10,
        context: format!("T = {t_k} K, started from ρ′ = {rho_l0} kg/m³, ρ″ = {rho_v0} kg/m³"),
    })
}

/// The saturation state at pressure p (Pa), p_σ(182.33 K) ≤ p ≤ p_σ(309.5 K).
pub fn at_p(p_pa: f64) -> MotorResult<Saturation> {
    let (p_lo, p_hi) = (P_TRIPLE * (1.0 - 1e-12), P_SAT_MAX * (1.0 + 1e-12));
    if !(p_pa.is_finite() && p_pa >= p_lo && p_pa <= p_hi) {
        return Err(MotorError::FluidOutOfRange {
            quantity: "saturation pressure (Pa)",
            value: p_pa,
            bound: format!("saturation is computed for {P_TRIPLE:.0} Pa ≤ p ≤ {P_SAT_MAX:.0} Pa"),
        });
    }
    // Start: invert the ancillary p_σ(T) by Newton with a finite-difference slope.
    let mut t = T_CRIT / (1.0 + (P_CRIT / p_pa).ln() / 7.0);
    t = t.clamp(T_TRIPLE, T_SAT_MAX);
    for _ in 0..20 {
        let f = p_sat_ancillary(t).ln() - p_pa.ln();
        let df = (p_sat_ancillary(t + 1e-3).ln() - p_sat_ancillary(t - 1e-3).ln()) / 2e-3;
        let dt = f / df;
        t = (t - dt).clamp(T_TRIPLE, T_SAT_MAX);
        if dt.abs() < 1e-6 {
            break;
        }
    }
    let mut sat = at_t(t)?;
    for _ in 0..20 {
        let f = sat.p_pa - p_pa;
        let dt = f / sat.dp_dt();
        let t_new = (t - dt).clamp(T_TRIPLE, T_SAT_MAX);
        let (dl, dv) = sat.drho_dt();
        let dtt = t_new - t;
        t = t_new;
        sat = at_t_from(
            t,
            sat.liquid.rho_kg_m3 + dl * dtt,
            sat.vapour.rho_kg_m3 + dv * dtt,
        )?;
        let at_end = (t == T_TRIPLE || t == T_SAT_MAX) && (sat.p_pa / p_pa - 1.0).abs() < 1e-9;
        if (sat.p_pa / p_pa - 1.0).abs() < 1e-12 || dt.abs() < 1e-11 * t || at_end {
            return Ok(sat);
        }
    }
    Err(MotorError::NotConverged {
        what: "N2O saturation temperature at p",
        iterations: 20,
        residual: (sat.p_pa / p_pa - 1.0).abs(),
        tolerance: 1e-12,
        context: format!("p = {p_pa} Pa, last T = {t} K"),
    })
}
