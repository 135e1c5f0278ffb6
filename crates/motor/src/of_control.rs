//! O/F control by the swirl number (Eq. 34) and the flow split at a given total flow
//! ṁo + ṁf(ṁo, Sg) = ṁ (SI: kg/s, m).
//!
//! O/F-controlled motors (A-SOFT) set Sg so that the regression law of Eq. (2) delivers the
//! target O/F:
//! Sg² = [ r_p^(2 n1 − 1) (ṁo/π)^(1 − n1) / (2 a0 ρ_sf L_sf (O/F)) ]^(1/n2) − 1,
//! with Sg = 0 where Sg² < 0 (the O/F shift is then only reduced) and, optionally, an upper limit
//! of the injector. O/F-uncontrolled motors (SOFT) keep Sg constant, and the total flow asked for
//! is split by solving ṁo + ṁf(ṁo) = ṁ.
//!
//! ## Reference
//! Paper §V.C, Eq. (34); §V.A (constant Sg of the uncontrolled rocket). docs/model.md §11.

use crate::error::{non_negative, positive, MotorError, MotorResult};
use crate::regression::{fuel_flow, Grain, RegressionLaw};
use std::f64::consts::PI;

/// The O/F the controller aims at.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum OfTarget {
    /// The O/F of the propellants left on board (oxidizer mass / fuel mass), as in the paper.
    OnBoard,
    /// A fixed O/F.
    Fixed(f64),
}

/// How the injector swirl is set.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum SwirlMode {
    /// O/F-controlled (Eq. 34), with an optional injector limit on Sg.
    OfControlled {
        target: OfTarget,
        sg_max: Option<f64>,
    },
    /// Constant geometric swirl number.
    Constant { sg: f64 },
    /// O/F-controlled open loop: Sg from Eq. (34) evaluated with the controller's `model`
    /// regression law (not the motor's own, true law), within [0, `sg_max`]. The total flow asked
    /// for is still delivered (as for constant swirl); the chamber O/F is whatever the true law
    /// gives at that Sg, so it drifts from the target when the model is wrong.
    OfControlledByModel {
        target: OfTarget,
        sg_max: Option<f64>,
        model: RegressionLaw,
    },
}

impl SwirlMode {
    /// Check the mode's numbers.
    pub fn validate(&self) -> MotorResult<()> {
        match *self {
            SwirlMode::OfControlled { target, sg_max } => {
                if let OfTarget::Fixed(of) = target {
                    positive("target O/F", of)?;
                }
                if let Some(s) = sg_max {
                    non_negative("maximum swirl number", s)?;
                }
            }
            SwirlMode::Constant { sg } => {
                non_negative("swirl number", sg)?;
            }
            SwirlMode::OfControlledByModel {
                target,
                sg_max,
                model,
            } => {
                SwirlMode::OfControlled { target, sg_max }.validate()?;
                RegressionLaw::new(model.a0_si, model.n1, model.n2)?;
            }
        }
        Ok(())
    }
}

/// Which limit, if any, the swirl number sits on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SwirlLimit {
    /// Sg as asked (constant, or Eq. 34 inside its range).
    None,
    /// Eq. 34 gave Sg² < 0: Sg = 0, chamber O/F differs from the target.
    Zero,
    /// Eq. 34 gave Sg above the injector limit: Sg = sg_max.
    Max,
}

/// Oxidizer and fuel flows at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowSplit {
    pub mdot_o_kg_s: f64,
    pub mdot_f_kg_s: f64,
    /// Geometric swirl number used.
    pub sg: f64,
    /// Regression rate (m/s).
    pub rdot_m_s: f64,
    /// Oxidizer mass flux (kg/(m² s)).
    pub go_kg_m2_s: f64,
    pub limit: SwirlLimit,
}

impl FlowSplit {
    /// Chamber O/F = ṁo/ṁf.
    pub fn of(&self) -> f64 {
        self.mdot_o_kg_s / self.mdot_f_kg_s
    }
    /// Total flow ṁo + ṁf.
    pub fn mdot_kg_s(&self) -> f64 {
        self.mdot_o_kg_s + self.mdot_f_kg_s
    }
}

/// Sg² of Eq. (34) that makes the regression law deliver `of` at oxidizer flow `mdot_o_kg_s`.
/// May be negative (the target cannot be reached with swirl alone).
pub fn sg_squared_for_of(law: &RegressionLaw, grain: &Grain, mdot_o_kg_s: f64, of: f64) -> f64 {
    let base = grain.r_port_m.powf(2.0 * law.n1 - 1.0) * (mdot_o_kg_s / PI).powf(1.0 - law.n1)
        / (2.0 * law.a0_si * grain.density_kg_m3 * grain.length_m * of);
    base.powf(1.0 / law.n2) - 1.0
}

/// Sg that the controller's `model` law says gives `of` at `mdot_o_kg_s` (Eq. 34), held in
/// [0, `sg_max`], with the limit it sits on.
fn model_swirl(
    model: &RegressionLaw,
    grain: &Grain,
    mdot_o_kg_s: f64,
    of: f64,
    sg_max: Option<f64>,
) -> MotorResult<(f64, SwirlLimit)> {
    let sg2 = sg_squared_for_of(model, grain, mdot_o_kg_s, of);
    if !sg2.is_finite() {
        return Err(MotorError::NoSolution {
            what: "swirl number for O/F control (controller's model)",
            context: format!(
                "Eq. 34 gave Sg² = {sg2} at oxidizer flow {mdot_o_kg_s} kg/s, O/F {of}"
            ),
        });
    }
    if sg2 < 0.0 {
        return Ok((0.0, SwirlLimit::Zero));
    }
    let sg = sg2.sqrt();
    match sg_max {
        Some(max) if sg > max => Ok((max, SwirlLimit::Max)),
        _ => Ok((sg, SwirlLimit::None)),
    }
}

/// Oxidizer flow that, with constant swirl `sg`, gives the total flow `mdot_kg_s`:
/// solves ṁo + k ṁo^n1 = ṁ (k from Eq. 2) by Newton's method on ln ṁo, which is globally
/// convergent here (the function of ln ṁo is increasing and convex, slope in [n1, 1]).
/// `guess` (an oxidizer flow, e.g. the previous step's) speeds it up.
pub fn oxidizer_for_total(
    law: &RegressionLaw,
    grain: &Grain,
    mdot_kg_s: f64,
    sg: f64,
    guess: Option<f64>,
) -> MotorResult<f64> {
    positive("total mass flow", mdot_kg_s)?;
    non_negative("swirl number", sg)?;
    // ṁf = k ṁo^n1
    let k = grain.burning_mass_per_length()
        * law.a0_si
        * (1.0 / grain.port_area_m2()).powf(law.n1)
        * (1.0 + sg * sg).powf(law.n2);
    let ln_m = mdot_kg_s.ln();
    let mut t = match guess {
        Some(g) if g.is_finite() && g > 0.0 && g < mdot_kg_s => g.ln(),
        _ => (0.5 * mdot_kg_s).ln(),
    };
    const MAX_ITER: usize = 60;
    let mut g_res = f64::INFINITY;
    for _ in 0..MAX_ITER {
        let x = t.exp();
        let fuel = k * (law.n1 * t).exp();
        let total = x + fuel;
        g_res = total.ln() - ln_m;
        let slope = (x + law.n1 * fuel) / total;
        let step = g_res / slope;
        t -= step;
        if step.abs() < 1e-15 * t.abs().max(1.0) {
            return Ok(t.exp());
        }
    }
    Err(MotorError::NotConverged {
        what: "oxidizer/fuel flow split at constant swirl",
        iterations: MAX_ITER,
        residual: g_res,
        tolerance: 1e-15,
        context: format!("total flow {mdot_kg_s} kg/s, Sg {sg}"),
    })
}

/// Split a total flow `mdot_kg_s` into oxidizer and fuel.
/// For O/F control, `target_of` is the O/F aimed at (already resolved from [`OfTarget`]).
pub fn split_total(
    law: &RegressionLaw,
    grain: &Grain,
    mdot_kg_s: f64,
    mode: &SwirlMode,
    target_of: f64,
    guess_mdot_o: Option<f64>,
) -> MotorResult<FlowSplit> {
    positive("total mass flow", mdot_kg_s)?;
    let constant = |sg: f64, limit: SwirlLimit| -> MotorResult<FlowSplit> {
        let mo = oxidizer_for_total(law, grain, mdot_kg_s, sg, guess_mdot_o)?;
        let f = fuel_flow(law, grain, mo, sg)?;
        Ok(FlowSplit {
            mdot_o_kg_s: mo,
            mdot_f_kg_s: f.mdot_f_kg_s,
            sg,
            rdot_m_s: f.rdot_m_s,
            go_kg_m2_s: f.go_kg_m2_s,
            limit,
        })
    };
    match *mode {
        SwirlMode::Constant { sg } => constant(sg, SwirlLimit::None),
        SwirlMode::OfControlledByModel { sg_max, model, .. } => {
            positive("target O/F", target_of)?;
            // The oxidizer flow the model expects at the target O/F sets Sg; the true law then
            // splits the total flow at that Sg.
            let mo_model = mdot_kg_s * target_of / (1.0 + target_of);
            let (sg, limit) = model_swirl(&model, grain, mo_model, target_of, sg_max)?;
            constant(sg, limit)
        }
        SwirlMode::OfControlled { sg_max, .. } => {
            positive("target O/F", target_of)?;
            let mo = mdot_kg_s * target_of / (1.0 + target_of);
            let sg2 = sg_squared_for_of(law, grain, mo, target_of);
            if !sg2.is_finite() {
                return Err(MotorError::NoSolution {
                    what: "swirl number for O/F control",
                    context: format!(
                        "Eq. 34 gave Sg² = {sg2} at oxidizer flow {mo} kg/s, O/F {target_of}"
                    ),
                });
            }
            if sg2 < 0.0 {
                return constant(0.0, SwirlLimit::Zero);
            }
            let sg = sg2.sqrt();
            if let Some(max) = sg_max {
                if sg > max {
                    return constant(max, SwirlLimit::Max);
                }
            }
            let f = fuel_flow(law, grain, mo, sg)?;
            Ok(FlowSplit {
                mdot_o_kg_s: mo,
                mdot_f_kg_s: f.mdot_f_kg_s,
                sg,
                rdot_m_s: f.rdot_m_s,
                go_kg_m2_s: f.go_kg_m2_s,
                limit: SwirlLimit::None,
            })
        }
    }
}

/// Fuel flow and swirl for a given oxidizer flow `mdot_o_kg_s`.
pub fn split_oxidizer(
    law: &RegressionLaw,
    grain: &Grain,
    mdot_o_kg_s: f64,
    mode: &SwirlMode,
    target_of: f64,
) -> MotorResult<FlowSplit> {
    positive("oxidizer mass flow", mdot_o_kg_s)?;
    let (sg, limit) = match *mode {
        SwirlMode::Constant { sg } => (sg, SwirlLimit::None),
        SwirlMode::OfControlledByModel { sg_max, model, .. } => {
            positive("target O/F", target_of)?;
            model_swirl(&model, grain, mdot_o_kg_s, target_of, sg_max)?
        }
        SwirlMode::OfControlled { sg_max, .. } => {
            positive("target O/F", target_of)?;
            let sg2 = sg_squared_for_of(law, grain, mdot_o_kg_s, target_of);
            if sg2 < 0.0 {
                (0.0, SwirlLimit::Zero)
            } else {
                let sg = sg2.sqrt();
                match sg_max {
                    Some(max) if sg > max => (max, SwirlLimit::Max),
                    _ => (sg, SwirlLimit::None),
                }
            }
        }
    };
    let f = fuel_flow(law, grain, mdot_o_kg_s, sg)?;
    Ok(FlowSplit {
        mdot_o_kg_s,
        mdot_f_kg_s: f.mdot_f_kg_s,
        sg,
        rdot_m_s: f.rdot_m_s,
        go_kg_m2_s: f.go_kg_m2_s,
        limit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> (RegressionLaw, Grain) {
        (RegressionLaw::paper(), Grain::new(0.1, 2.5, 900.0).unwrap())
    }

    #[test]
    fn eq34_gives_the_target_of() {
        let (law, grain) = setup();
        for &of in &[1.6, 1.9, 2.1, 2.6] {
            for &mo in &[2.0, 8.0, 20.0] {
                let sg2 = sg_squared_for_of(&law, &grain, mo, of);
                if sg2 >= 0.0 {
                    let f = fuel_flow(&law, &grain, mo, sg2.sqrt()).unwrap();
                    assert!((mo / f.mdot_f_kg_s / of - 1.0).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn constant_swirl_split_sums_to_total() {
        let (law, grain) = setup();
        for &m in &[0.01, 1.0, 30.0, 500.0] {
            for &sg in &[0.0, 3.69, 20.0] {
                let s =
                    split_total(&law, &grain, m, &SwirlMode::Constant { sg }, 0.0, None).unwrap();
                assert!((s.mdot_kg_s() / m - 1.0).abs() < 1e-13, "{m} {sg} {s:?}");
            }
        }
    }

    #[test]
    fn negative_sg2_falls_back_to_axial() {
        let (law, grain) = setup();
        // A huge O/F target needs Sg² < 0.
        let mode = SwirlMode::OfControlled {
            target: OfTarget::Fixed(50.0),
            sg_max: None,
        };
        let s = split_total(&law, &grain, 10.0, &mode, 50.0, None).unwrap();
        assert_eq!(s.limit, SwirlLimit::Zero);
        assert_eq!(s.sg, 0.0);
        assert!((s.mdot_kg_s() / 10.0 - 1.0).abs() < 1e-13);
    }

    /// With the true law as its model, the open-loop controller is Eq. 34 itself; with a model
    /// whose a0 is 10 % low it asks for more swirl, and the true (nominal) law then burns more
    /// fuel than the target: O/F below the target, by the ratio of the regression rates.
    #[test]
    fn model_control_equals_eq34_with_the_true_law_and_drifts_with_a_wrong_one() {
        let (law, grain) = setup();
        let of = 1.9;
        let exact = SwirlMode::OfControlled {
            target: OfTarget::Fixed(of),
            sg_max: None,
        };
        let same = SwirlMode::OfControlledByModel {
            target: OfTarget::Fixed(of),
            sg_max: None,
            model: law,
        };
        let a = split_total(&law, &grain, 100.0, &exact, of, None).unwrap();
        let b = split_total(&law, &grain, 100.0, &same, of, None).unwrap();
        assert_eq!(a.limit, SwirlLimit::None);
        assert!((a.sg - b.sg).abs() < 1e-12 && (b.of() / of - 1.0).abs() < 1e-12);
        let low = RegressionLaw {
            a0_si: 0.9 * law.a0_si,
            ..law
        };
        let wrong = SwirlMode::OfControlledByModel {
            target: OfTarget::Fixed(of),
            sg_max: None,
            model: low,
        };
        let c = split_oxidizer(&law, &grain, 60.0, &wrong, of).unwrap();
        assert!(c.sg > a.sg);
        assert!((c.of() / of - 0.9).abs() < 1e-12, "{}", c.of());
        let t = split_total(&law, &grain, 100.0, &wrong, of, None).unwrap();
        assert!((t.mdot_kg_s() / 100.0 - 1.0).abs() < 1e-13 && t.of() < of);
    }

    #[test]
    fn sg_limit_is_respected() {
        let (law, grain) = setup();
        let mode = SwirlMode::OfControlled {
            target: OfTarget::Fixed(0.5),
            sg_max: Some(2.0),
        };
        let s = split_total(&law, &grain, 10.0, &mode, 0.5, None).unwrap();
        assert_eq!(s.limit, SwirlLimit::Max);
        assert_eq!(s.sg, 2.0);
    }
}
