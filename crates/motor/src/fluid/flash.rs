//! State solvers for nitrous oxide: ρ from (p, T); T, p and the phase split from (ρ, u) (a closed
//! tank's energy balance); and the (p, h) and (p, s) flashes of the injector models (SI, per kg).
//!
//! Two-phase states are mixtures of saturated liquid and vapour at one T: with quality x,
//! 1/ρ = (1 − x)/ρ′ + x/ρ″, u = (1 − x)u′ + x u″ (likewise h, s). Two-phase (ρ, u) is solved by
//! a joint Newton on (δ′, δ″, τ) (phase equilibrium and the mixture energy), falling back on a
//! safeguarded Newton on T with the slope of the mixture energy along the saturation line
//! (Clausius–Clapeyron for dρ′/dT, dρ″/dT); single-phase (ρ, u) by Newton with
//! (∂u/∂T)_ρ = c_v; (p, h) and (p, s) by Newton on T at fixed p with (∂h/∂T)_p = c_p and
//! (∂s/∂T)_p = c_p/T.
//!
//! ## Reference
//! Mixture rules and derivative identities: Span, *Multiparameter Equations of State* (2000),
//! ch. 3; the equation of state of [`super::n2o`].
//!
//! **Warning**: the equilibrium (homogeneous) two-phase model: no metastable liquid, no
//! stratification; the critical region within 0.02 K of T_c is not resolved.

use super::n2o::{self, Props, TauPowers, P_MAX, RHO_MAX, T_MAX, T_TRIPLE};
use super::saturation::{self, Saturation, T_SAT_MAX};
use crate::error::{MotorError, MotorResult};

/// A state of nitrous oxide that may be two-phase.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FluidState {
    /// Temperature (K).
    pub t_k: f64,
    /// Pressure (Pa).
    pub p_pa: f64,
    /// Bulk density (kg/m³).
    pub rho_kg_m3: f64,
    /// Specific internal energy (J/kg).
    pub u_j_kg: f64,
    /// Specific enthalpy (J/kg).
    pub h_j_kg: f64,
    /// Specific entropy (J/(kg K)).
    pub s_j_kg_k: f64,
    /// Vapour mass fraction; `None` for a single-phase state.
    pub quality: Option<f64>,
    /// The two saturated phases when two-phase; `None` otherwise.
    pub saturation: Option<Saturation>,
    /// The single-phase properties when single-phase; `None` otherwise.
    pub single: Option<Props>,
}

impl FluidState {
    /// A single-phase state.
    pub fn single_phase(p: Props) -> Self {
        FluidState {
            t_k: p.t_k,
            p_pa: p.p_pa,
            rho_kg_m3: p.rho_kg_m3,
            u_j_kg: p.u_j_kg,
            h_j_kg: p.h_j_kg,
            s_j_kg_k: p.s_j_kg_k,
            quality: None,
            saturation: None,
            single: Some(p),
        }
    }

    /// The mixture of quality x (0 ≤ x ≤ 1) of a saturation state.
    pub fn two_phase(sat: Saturation, x: f64) -> Self {
        let (l, v) = (&sat.liquid, &sat.vapour);
        let mix = |a: f64, b: f64| a + x * (b - a);
        FluidState {
            t_k: sat.t_k,
            p_pa: sat.p_pa,
            rho_kg_m3: 1.0 / mix(1.0 / l.rho_kg_m3, 1.0 / v.rho_kg_m3),
            u_j_kg: mix(l.u_j_kg, v.u_j_kg),
            h_j_kg: mix(l.h_j_kg, v.h_j_kg),
            s_j_kg_k: mix(l.s_j_kg_k, v.s_j_kg_k),
            quality: Some(x),
            saturation: Some(sat),
            single: None,
        }
    }
}

/// Which density root to take at (p, T) below the critical temperature.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// The stable phase: liquid if p > p_σ(T), vapour otherwise.
    Stable,
    /// The liquid root (may be metastable, for p < p_σ(T)).
    Liquid,
    /// The vapour root (may be metastable, for p > p_σ(T)).
    Vapour,
}

fn check_p(p_pa: f64) -> MotorResult<f64> {
    if p_pa.is_finite() && p_pa > 0.0 && p_pa <= P_MAX {
        Ok(p_pa)
    } else {
        Err(MotorError::FluidOutOfRange {
            quantity: "pressure (Pa)",
            value: p_pa,
            bound: format!("the N2O equation of state holds for 0 < p ≤ {P_MAX} Pa"),
        })
    }
}

/// Newton on p(ρ) = p at fixed T inside the bracket [lo, hi] with p(lo) < p < p(hi), bisecting
/// when a step leaves it.
fn density_in(
    p_pa: f64,
    t_k: f64,
    tp: &TauPowers,
    mut lo: f64,
    mut hi: f64,
    mut rho: f64,
) -> MotorResult<f64> {
    const MAX_IT: usize = 100;
    let mut rel = f64::INFINITY;
    for _ in 0..MAX_IT {
        let r = n2o::residual(rho / n2o::RHO_CRIT, tp);
        let f = n2o::pressure_of(rho, t_k, &r) - p_pa;
        let df = n2o::R * t_k * (1.0 + 2.0 * r.d + r.dd);
        if f == 0.0 {
            return Ok(rho);
        }
        if f < 0.0 {
            lo = rho;
        } else {
            hi = rho;
        }
        let mut next = rho - f / df;
        if !(df > 0.0 && next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        rel = ((next - rho) / rho).abs();
        rho = next;
        if rel < 1e-13 {
            return Ok(rho);
        }
    }
    Err(MotorError::NotConverged {
        what: "N2O density at (p, T)",
        iterations: MAX_IT,
        residual: rel,
        tolerance: 1e-13,
        context: format!("p = {p_pa} Pa, T = {t_k} K, bracket [{lo}, {hi}] kg/m³"),
    })
}

/// Density (kg/m³) at (p, T): the stable root, or the requested (possibly metastable) one.
pub fn density_pt(p_pa: f64, t_k: f64, phase: Phase) -> MotorResult<f64> {
    check_p(p_pa)?;
    n2o::check_t(t_k)?;
    let tp = TauPowers::new(t_k);
    let ideal = p_pa / (n2o::R * t_k);
    if t_k > T_SAT_MAX {
        return density_in(p_pa, t_k, &tp, 0.0, RHO_MAX, ideal.min(RHO_MAX * 0.5));
    }
    let sat = saturation::at_t(t_k)?;
    let liquid = match phase {
        Phase::Stable => p_pa > sat.p_pa,
        Phase::Liquid => true,
        Phase::Vapour => false,
    };
    if liquid {
        let lo = if p_pa >= sat.p_pa {
            sat.liquid.rho_kg_m3
        } else {
            sat.liquid.rho_kg_m3 * 0.9
        };
        density_in(p_pa, t_k, &tp, lo, RHO_MAX, sat.liquid.rho_kg_m3)
    } else {
        let hi = if p_pa <= sat.p_pa {
            sat.vapour.rho_kg_m3
        } else {
            sat.vapour.rho_kg_m3 * 1.5
        };
        density_in(
            p_pa,
            t_k,
            &tp,
            0.0,
            hi,
            (sat.vapour.rho_kg_m3 * p_pa / sat.p_pa).min(hi),
        )
    }
}

/// Single-phase properties at (p, T), stable phase.
pub fn props_pt(p_pa: f64, t_k: f64) -> MotorResult<Props> {
    let rho = density_pt(p_pa, t_k, Phase::Stable)?;
    n2o::props(rho, t_k)
}

/// The state with bulk density ρ and specific internal energy u, two-phase aware.
///
/// `t_guess` (K) warm-starts the iteration (a tank passes its previous temperature).
pub fn from_rho_u(rho_kg_m3: f64, u_j_kg: f64, t_guess: Option<f64>) -> MotorResult<FluidState> {
    if !(rho_kg_m3.is_finite() && rho_kg_m3 > 0.0 && rho_kg_m3 <= RHO_MAX && u_j_kg.is_finite()) {
        return Err(MotorError::FluidOutOfRange {
            quantity: "density (kg/m³)",
            value: rho_kg_m3,
            bound: format!(
                "(ρ, u) needs 0 < ρ ≤ {RHO_MAX} kg/m³ and a finite u (u = {u_j_kg} J/kg)"
            ),
        });
    }
    let t0 = t_guess.unwrap_or(270.0).clamp(T_TRIPLE, T_SAT_MAX);
    let t1 = t_guess.unwrap_or(300.0).clamp(T_TRIPLE, T_MAX);
    // The joint Newton starts from the ancillary densities at t0; the safeguarded iteration, if
    // needed, from the saturation state there.
    let (rl, rv) = saturation::densities_ancillary(t0);
    match two_phase_joint(rho_kg_m3, u_j_kg, rl, rv, t0) {
        Joint::TwoPhase(s) => return Ok(s),
        Joint::NotTwoPhase => {
            if let Ok(s) = single_rho_u(rho_kg_m3, u_j_kg, t1) {
                return Ok(s);
            }
        }
        Joint::Failed => {}
    }
    rho_u_from(rho_kg_m3, u_j_kg, saturation::at_t(t0)?, t1)
}

/// Two-phase first (the joint Newton, then the safeguarded one), else single-phase from `t1`.
fn rho_u_from(rho: f64, u: f64, start: Saturation, t1: f64) -> MotorResult<FluidState> {
    let (rl, rv) = (start.liquid.rho_kg_m3, start.vapour.rho_kg_m3);
    match two_phase_joint(rho, u, rl, rv, start.t_k) {
        Joint::TwoPhase(s) => return Ok(s),
        Joint::NotTwoPhase => {
            if let Ok(s) = single_rho_u(rho, u, t1) {
                return Ok(s);
            }
        }
        Joint::Failed => {}
    }
    if let Some(s) = two_phase_rho_u(rho, u, start)? {
        return Ok(s);
    }
    single_rho_u(rho, u, t1)
}

/// Outcome of the joint Newton iteration.
// A return value that is matched at once, never stored: boxing would only add an allocation.
#[allow(clippy::large_enum_variant)]
enum Joint {
    TwoPhase(FluidState),
    /// Converged with the quality outside [0, 1]: a single-phase state.
    NotTwoPhase,
    Failed,
}

/// Joint Newton on (δ′, δ″, τ): J(δ′) = J(δ″), K(δ′) = K(δ″) (phase equilibrium) and
/// u′ + x(u″ − u′) = u with x from the bulk density, with the analytic 3 × 3 Jacobian
/// (∂u/∂δ = RT_c αʳ_δτ, ∂u/∂τ = RT_c(α⁰_ττ + αʳ_ττ), ∂J/∂τ = δ²αʳ_δτ, ∂K/∂τ = δαʳ_δτ + αʳ_τ).
/// Fast from a nearby saturation state; `Failed` hands over to the safeguarded iteration.
fn two_phase_joint(rho: f64, u: f64, rho_l: f64, rho_v: f64, t0: f64) -> Joint {
    let v = 1.0 / rho;
    let rtc = n2o::R * n2o::T_CRIT;
    let (mut dl, mut dv) = (rho_l / n2o::RHO_CRIT, rho_v / n2o::RHO_CRIT);
    let mut tau = n2o::T_CRIT / t0;
    for _ in 0..12 {
        let t_k = n2o::T_CRIT / tau;
        if !(dl > dv && dv > 0.0 && (T_TRIPLE..=T_SAT_MAX).contains(&t_k)) {
            return Joint::Failed;
        }
        let tp = TauPowers::new(t_k);
        let (_, a0t, a0tt) = n2o::ideal(tau);
        let (rl, rv) = (n2o::residual(dl, &tp), n2o::residual(dv, &tp));
        let (jl_d, jv_d) = (1.0 + 2.0 * rl.d + rl.dd, 1.0 + 2.0 * rv.d + rv.dd);
        let f1 = dv * (1.0 + rv.d) - dl * (1.0 + rl.d);
        let f2 = rv.d + rv.a + dv.ln() - (rl.d + rl.a + dl.ln());
        let (ul, uv) = (rtc * (a0t + rl.t) / tau, rtc * (a0t + rv.t) / tau);
        let (vl, vv) = (1.0 / (n2o::RHO_CRIT * dl), 1.0 / (n2o::RHO_CRIT * dv));
        let x = (v - vl) / (vv - vl);
        let f3 = ul + x * (uv - ul) - u;
        let (x_dl, x_dv) = ((1.0 - x) * vl / (dl * (vv - vl)), x * vv / (dv * (vv - vl)));
        let (ul_d, uv_d) = (rtc * rl.dt / (dl * tau), rtc * rv.dt / (dv * tau));
        let (ul_t, uv_t) = (
            rtc * (a0tt + rl.tt) / (tau * tau),
            rtc * (a0tt + rv.tt) / (tau * tau),
        );
        let a = [
            [-jl_d, jv_d, (dv * rv.dt - dl * rl.dt) / tau],
            [-jl_d / dl, jv_d / dv, (rv.dt + rv.t - rl.dt - rl.t) / tau],
            [
                (1.0 - x) * ul_d + (uv - ul) * x_dl,
                x * uv_d + (uv - ul) * x_dv,
                (1.0 - x) * ul_t + x * uv_t,
            ],
        ];
        let Some([sl, sv, st]) = solve3(a, [-f1, -f2, -f3]) else {
            return Joint::Failed;
        };
        dl += sl;
        dv += sv;
        tau += st;
        let step = (sl / dl).abs().max((sv / dv).abs()).max((st / tau).abs());
        if !step.is_finite() {
            return Joint::Failed;
        }
        if step < 1e-9 {
            // Quadratic convergence: the error after this step is ~1e-18.
            let t_k = n2o::T_CRIT / tau;
            if !(dl > dv * (1.0 + 1e-6) && (T_TRIPLE..=T_SAT_MAX).contains(&t_k)) {
                return Joint::Failed;
            }
            let tp = TauPowers::new(t_k);
            let ideal = n2o::ideal(tau);
            let liquid = n2o::props_with_ideal(dl * n2o::RHO_CRIT, &tp, t_k, ideal);
            let vapour = n2o::props_with_ideal(dv * n2o::RHO_CRIT, &tp, t_k, ideal);
            let (vl, vv) = (1.0 / liquid.rho_kg_m3, 1.0 / vapour.rho_kg_m3);
            let x = (v - vl) / (vv - vl);
            if !(-1e-9..=1.0 + 1e-9).contains(&x) {
                return Joint::NotTwoPhase;
            }
            let sat = Saturation {
                t_k,
                p_pa: liquid.p_pa,
                liquid,
                vapour,
            };
            return Joint::TwoPhase(FluidState::two_phase(sat, x.clamp(0.0, 1.0)));
        }
    }
    Joint::Failed
}

/// Solve the 3 × 3 system a·z = b by Cramer's rule; `None` if singular.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&a);
    if !(d.is_finite() && d != 0.0) {
        return None;
    }
    let mut z = [0.0; 3];
    for (j, zj) in z.iter_mut().enumerate() {
        let mut m = a;
        for i in 0..3 {
            m[i][j] = b[i];
        }
        *zj = det(&m) / d;
    }
    Some(z)
}

/// [`from_rho_u`] warm-started from a nearby state `prev` (a tank's previous step): its
/// saturation densities start the iteration, so a small change costs two or three saturation
/// Newton steps.
pub fn from_rho_u_near(rho_kg_m3: f64, u_j_kg: f64, prev: &FluidState) -> MotorResult<FluidState> {
    match &prev.saturation {
        Some(sat)
            if rho_kg_m3.is_finite()
                && rho_kg_m3 > 0.0
                && rho_kg_m3 <= RHO_MAX
                && u_j_kg.is_finite() =>
        {
            rho_u_from(rho_kg_m3, u_j_kg, *sat, prev.t_k)
        }
        _ => from_rho_u(rho_kg_m3, u_j_kg, Some(prev.t_k)),
    }
}

/// Newton on T for the mixture energy at fixed bulk density; `Ok(None)` if the state is not
/// two-phase (quality outside [0, 1] or above the saturation range).
fn two_phase_rho_u(rho: f64, u: f64, start: Saturation) -> MotorResult<Option<FluidState>> {
    let v = 1.0 / rho;
    let mut t = start.t_k;
    let mut sat = start;
    let (mut lo, mut hi) = (T_TRIPLE, T_SAT_MAX);
    for _ in 0..60 {
        let (l, g) = (&sat.liquid, &sat.vapour);
        let (vl, vv) = (1.0 / l.rho_kg_m3, 1.0 / g.rho_kg_m3);
        let x = (v - vl) / (vv - vl);
        let f = l.u_j_kg + x * (g.u_j_kg - l.u_j_kg) - u;
        let (drl, drv) = sat.drho_dt();
        let (dvl, dvv) = (-drl * vl * vl, -drv * vv * vv);
        let dul = l.cv_j_kg_k + l.du_drho_t() * drl;
        let duv = g.cv_j_kg_k + g.du_drho_t() * drv;
        let dx = (-dvl * (vv - vl) - (v - vl) * (dvv - dvl)) / ((vv - vl) * (vv - vl));
        let df = dul + dx * (g.u_j_kg - l.u_j_kg) + x * (duv - dul);
        if f > 0.0 {
            hi = t;
        } else {
            lo = t;
        }
        let newton = t - f / df;
        let t_new = if df > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        let dt = t_new - t;
        if (newton - t).abs() < 1e-6 * t {
            // Quadratic convergence: after this step the error in T is ~1e-12 T. One more
            // saturation solve, warm-started by the slopes (one or two Newton steps).
            let sat = saturation::at_t_from(t_new, l.rho_kg_m3 + drl * dt, g.rho_kg_m3 + drv * dt)?;
            let (vl, vv) = (1.0 / sat.liquid.rho_kg_m3, 1.0 / sat.vapour.rho_kg_m3);
            let x = (v - vl) / (vv - vl);
            if !(-1e-9..=1.0 + 1e-9).contains(&x) {
                return Ok(None);
            }
            return Ok(Some(FluidState::two_phase(sat, x.clamp(0.0, 1.0))));
        }
        if hi - lo < 1e-10 * t {
            // Bracket collapsed onto an end of the saturation range without a root.
            return Ok(None);
        }
        let (rl0, rv0) = (l.rho_kg_m3 + drl * dt, g.rho_kg_m3 + drv * dt);
        t = t_new;
        // The first-order prediction is a good start for small steps only.
        sat = if dt.abs() < 2.0 {
            saturation::at_t_from(t, rl0, rv0)?
        } else {
            saturation::at_t(t)?
        };
    }
    // The mixture energy at T_SAT_MAX is still below u: not two-phase below the critical point.
    if lo >= T_SAT_MAX - 1e-6 {
        return Ok(None);
    }
    Err(MotorError::NotConverged {
        what: "N2O two-phase (ρ, u) solve",
        iterations: 60,
        residual: hi - lo,
        tolerance: 1e-10 * t,
        context: format!("ρ = {rho} kg/m³, u = {u} J/kg, last T = {t} K"),
    })
}

/// Newton on T with (∂u/∂T)_ρ = c_v at fixed ρ, then a check that the state is outside the dome.
fn single_rho_u(rho: f64, u: f64, t0: f64) -> MotorResult<FluidState> {
    let (mut lo, mut hi) = (T_TRIPLE, T_MAX);
    let mut t = t0;
    for _ in 0..100 {
        let p = n2o::props_unchecked(rho, &TauPowers::new(t), t);
        let f = p.u_j_kg - u;
        if f > 0.0 {
            hi = t;
        } else {
            lo = t;
        }
        let mut t_new = t - f / p.cv_j_kg_k;
        if !(p.cv_j_kg_k > 0.0 && t_new > lo && t_new < hi) {
            t_new = 0.5 * (lo + hi);
        }
        if (t_new - t).abs() < 1e-11 * t {
            let p = n2o::props_unchecked(rho, &TauPowers::new(t_new), t_new);
            if t_new <= T_TRIPLE * (1.0 + 1e-9) || t_new >= T_MAX * (1.0 - 1e-9) {
                break;
            }
            if t_new < T_SAT_MAX {
                let sat = saturation::at_t(t_new)?;
                let margin = 1e-9;
                if rho < sat.liquid.rho_kg_m3 * (1.0 - margin)
                    && rho > sat.vapour.rho_kg_m3 * (1.0 + margin)
                {
                    break; // inside the dome: not a single-phase state
                }
            }
            return Ok(FluidState::single_phase(p));
        }
        t = t_new;
    }
    Err(MotorError::FluidOutOfRange {
        quantity: "specific internal energy (J/kg)",
        value: u,
        bound: format!(
            "no N2O state with ρ = {rho} kg/m³ and this u between {T_TRIPLE} K and {T_MAX} K"
        ),
    })
}

/// Newton on T at fixed p for `target` = h (or s) with slope c_p (or c_p/T), single phase in
/// [lo, hi].
fn single_p_x(
    p_pa: f64,
    target: f64,
    entropy: bool,
    mut lo: f64,
    mut hi: f64,
) -> MotorResult<FluidState> {
    let mut t = 0.5 * (lo + hi);
    let mut last = f64::INFINITY;
    for _ in 0..100 {
        let p = props_pt(p_pa, t)?;
        let (val, slope) = if entropy {
            (p.s_j_kg_k, p.cp_j_kg_k / t)
        } else {
            (p.h_j_kg, p.cp_j_kg_k)
        };
        let f = val - target;
        if f > 0.0 {
            hi = t;
        } else {
            lo = t;
        }
        let mut t_new = t - f / slope;
        if !(slope > 0.0 && t_new > lo && t_new < hi) {
            t_new = 0.5 * (lo + hi);
        }
        last = (t_new - t).abs();
        if last < 1e-10 * t {
            return Ok(FluidState::single_phase(props_pt(p_pa, t_new)?));
        }
        t = t_new;
    }
    Err(MotorError::NotConverged {
        what: if entropy {
            "N2O (p, s) flash"
        } else {
            "N2O (p, h) flash"
        },
        iterations: 100,
        residual: last,
        tolerance: 1e-10 * t,
        context: format!("p = {p_pa} Pa, target = {target}, bracket [{lo}, {hi}] K"),
    })
}

fn flash_p(p_pa: f64, target: f64, entropy: bool) -> MotorResult<FluidState> {
    check_p(p_pa)?;
    let pick = |pr: &Props| if entropy { pr.s_j_kg_k } else { pr.h_j_kg };
    let range_err = |bound: String| MotorError::FluidOutOfRange {
        quantity: if entropy {
            "specific entropy (J/(kg K))"
        } else {
            "specific enthalpy (J/kg)"
        },
        value: target,
        bound,
    };
    let edge = |t_k: f64| props_pt(p_pa, t_k).map(|pr| pick(&pr));
    if p_pa < saturation::P_SAT_MAX {
        let sat = saturation::at_p(p_pa)?;
        let (yl, yv) = (pick(&sat.liquid), pick(&sat.vapour));
        if (yl..=yv).contains(&target) {
            return Ok(FluidState::two_phase(sat, (target - yl) / (yv - yl)));
        }
        let ts = sat.t_k;
        if target < yl {
            let y0 = edge(T_TRIPLE)?;
            if target < y0 {
                return Err(range_err(format!(
                    "below the liquid at {T_TRIPLE} K and p = {p_pa} Pa ({y0})"
                )));
            }
            return single_p_x(p_pa, target, entropy, T_TRIPLE, ts * (1.0 - 1e-12));
        }
        let y1 = edge(T_MAX)?;
        if target > y1 {
            return Err(range_err(format!(
                "above the gas at {T_MAX} K and p = {p_pa} Pa ({y1})"
            )));
        }
        return single_p_x(p_pa, target, entropy, ts * (1.0 + 1e-12), T_MAX);
    }
    let (y0, y1) = (edge(T_TRIPLE)?, edge(T_MAX)?);
    if !(y0..=y1).contains(&target) {
        return Err(range_err(format!(
            "outside [{y0}, {y1}] at p = {p_pa} Pa, {T_TRIPLE}–{T_MAX} K"
        )));
    }
    single_p_x(p_pa, target, entropy, T_TRIPLE, T_MAX)
}

/// The state at pressure p (Pa) and specific enthalpy h (J/kg).
pub fn from_p_h(p_pa: f64, h_j_kg: f64) -> MotorResult<FluidState> {
    flash_p(p_pa, h_j_kg, false)
}

/// The state at pressure p (Pa) and specific entropy s (J/(kg K)).
pub fn from_p_s(p_pa: f64, s_j_kg_k: f64) -> MotorResult<FluidState> {
    flash_p(p_pa, s_j_kg_k, true)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The joint Newton and the safeguarded iteration (its fallback) find the same state.
    #[test]
    fn joint_and_safeguarded_two_phase_agree() {
        for tk in [183.0, 200.0, 240.0, 280.0, 300.0, 308.0, 309.3] {
            for x in [0.0, 0.02, 0.5, 0.97, 1.0] {
                let st = FluidState::two_phase(saturation::at_t(tk).unwrap(), x);
                let t0 = (tk + 4.0).min(T_SAT_MAX);
                let start = saturation::at_t(t0).unwrap();
                let (rl, rv) = (start.liquid.rho_kg_m3, start.vapour.rho_kg_m3);
                let robust = two_phase_rho_u(st.rho_kg_m3, st.u_j_kg, start)
                    .unwrap()
                    .expect("two-phase");
                assert!(
                    (robust.t_k - tk).abs() < 1e-7 * tk,
                    "safeguarded at {tk}, {x}"
                );
                match two_phase_joint(st.rho_kg_m3, st.u_j_kg, rl, rv, t0) {
                    Joint::TwoPhase(j) => {
                        assert!((j.t_k - robust.t_k).abs() < 1e-7 * tk, "joint at {tk}, {x}");
                        assert!((j.quality.unwrap() - x).abs() < 1e-7);
                    }
                    // Near the critical point the joint iteration may hand over; elsewhere not.
                    _ => assert!(tk > 305.0, "joint Newton failed at {tk} K, x = {x}"),
                }
            }
        }
    }
}
