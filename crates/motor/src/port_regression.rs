//! Fuel regression of one circular port, as a choice of law: ṙ = a G^n L^m (G the oxidizer or the
//! total mass flux) or the paper's swirl law ṙ = a0 Go^n1 (1 + Sg²)^n2 at a fixed swirl number;
//! ṁf = ρ ṙ 2π r_p L (SI: m, m/s, kg/s, kg/(m² s)).
//!
//! With the total flux G = (ṁo + ṁf)/(π r_p²) the fuel flow appears on both sides,
//! ṁf = c (ṁo + ṁf)^n; it is solved by Newton's method on that convex equation (one root for
//! n < 1, since the right side's slope n ṁf/(ṁo + ṁf) < 1 there).
//!
//! ## Reference
//! Marxman, Wooldridge & Muzzy (1964) for the G^n form; Sutton & Biblarz, *Rocket Propulsion
//! Elements*, 9th ed., §16.2 (ṙ = a G_o^n, with the length term L^m of Eq. 16-11).
//! The swirl law is the paper's Eq. (2)–(3) ([`crate::regression`], unchanged).
//!
//! **Warning**: space- and time-averaged laws; a, n and m are fitted to a propellant pair and a
//! range of flux, outside which they do not hold.

use crate::error::{non_negative, positive, MotorError, MotorResult};
use crate::regression::RegressionLaw;
use std::f64::consts::PI;

/// Which mass flux drives a ṙ = a G^n L^m law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FluxBasis {
    /// G = ṁo / A_port.
    Oxidizer,
    /// G = (ṁo + ṁf) / A_port.
    Total,
}

/// A fuel-regression law of a single circular port.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum PortRegression {
    /// ṙ [m/s] = a_si G^n L^m, G in kg/(m² s), L in m.
    Flux {
        a_si: f64,
        n: f64,
        m: f64,
        basis: FluxBasis,
    },
    /// The paper's law ṙ = a0 Go^n1 (1 + Sg²)^n2 at a constant swirl number Sg.
    Swirl { law: RegressionLaw, sg: f64 },
}

/// Fuel flow of one port at one oxidizer flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PortFlow {
    /// Regression rate (m/s).
    pub rdot_m_s: f64,
    /// Fuel mass flow (kg/s).
    pub mdot_f_kg_s: f64,
    /// Oxidizer mass flux ṁo/A_port (kg/(m² s)).
    pub go_kg_m2_s: f64,
}

const FIXED_POINT_TOL: f64 = 1e-13;
const FIXED_POINT_MAX: usize = 200;

impl PortRegression {
    /// ṙ = a G^n L^m; requires a > 0, 0 < n < 1 and a finite m.
    pub fn flux(a_si: f64, n: f64, m: f64, basis: FluxBasis) -> MotorResult<Self> {
        positive("regression a", a_si)?;
        if !(n.is_finite() && n > 0.0 && n < 1.0) {
            return Err(MotorError::OutOfRange {
                field: "regression n",
                value: n,
                bound: "must be in (0, 1)".into(),
            });
        }
        if !m.is_finite() {
            return Err(MotorError::OutOfRange {
                field: "regression m",
                value: m,
                bound: "must be finite".into(),
            });
        }
        Ok(PortRegression::Flux { a_si, n, m, basis })
    }

    /// The paper's swirl law at a constant swirl number `sg` ≥ 0.
    pub fn swirl(law: RegressionLaw, sg: f64) -> MotorResult<Self> {
        non_negative("swirl number sg", sg)?;
        Ok(PortRegression::Swirl { law, sg })
    }

    /// Regression rate and fuel flow of a port of radius `r_port_m` and length `length_m` in a
    /// fuel of density `rho_f` at oxidizer flow `mdot_o_kg_s` ≥ 0.
    pub fn fuel_flow(
        &self,
        mdot_o_kg_s: f64,
        r_port_m: f64,
        length_m: f64,
        rho_f_kg_m3: f64,
    ) -> MotorResult<PortFlow> {
        let mdot_o = non_negative("oxidizer mass flow", mdot_o_kg_s)?;
        let r = positive("port radius", r_port_m)?;
        let l = positive("grain length", length_m)?;
        let rho = positive("fuel density", rho_f_kg_m3)?;
        let area = PI * r * r;
        let burn = rho * 2.0 * PI * r * l; // kg/s per m/s of regression
        let go = mdot_o / area;
        let rdot = match *self {
            PortRegression::Swirl { law, sg } => law.rate_m_s(go, sg),
            PortRegression::Flux {
                a_si,
                n,
                m,
                basis: FluxBasis::Oxidizer,
            } => a_si * go.powf(n) * l.powf(m),
            PortRegression::Flux {
                a_si,
                n,
                m,
                basis: FluxBasis::Total,
            } => {
                // ṁf = c (ṁo + ṁf)^n, c = burn a L^m / A^n: Newton on the convex, increasing
                // F(x) = x − c (ṁo + x)^n from x₀ = max(ṁo, (c 2^n)^(1/(1−n))), where
                // F(x₀) ≥ 0 (c (ṁo + x₀)^n ≤ c (2 x₀)^n ≤ x₀): the iterates fall monotonically
                // onto the root.
                let c = burn * a_si * l.powf(m) / area.powf(n);
                let mut mf = mdot_o.max((c * 2f64.powf(n)).powf(1.0 / (1.0 - n)));
                let mut done = mdot_o == 0.0;
                let mut resid = f64::NAN;
                for _ in 0..FIXED_POINT_MAX {
                    if done {
                        break;
                    }
                    let g = c * (mdot_o + mf).powf(n);
                    let dg = n * g / (mdot_o + mf);
                    let next = mf - (mf - g) / (1.0 - dg);
                    resid = (next - mf).abs();
                    mf = next;
                    done = resid <= FIXED_POINT_TOL * mf.abs().max(1e-300);
                }
                if !done || !mf.is_finite() || mf < 0.0 {
                    return Err(MotorError::NotConverged {
                        what: "total-flux regression (Newton on ṁf)",
                        iterations: FIXED_POINT_MAX,
                        residual: resid,
                        tolerance: FIXED_POINT_TOL,
                        context: format!("ṁo {mdot_o} kg/s, port radius {r} m, length {l} m"),
                    });
                }
                mf / burn
            }
        };
        Ok(PortFlow {
            rdot_m_s: rdot,
            mdot_f_kg_s: burn * rdot,
            go_kg_m2_s: go,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oxidizer_flux_law_by_hand() {
        // a = 1e-4, n = 0.5, G = 1 kg/s / (π 0.01²) = 3183.1 → ṙ = 1e-4 √3183.1 = 5.642e-3 m/s.
        let law = PortRegression::flux(1e-4, 0.5, 0.0, FluxBasis::Oxidizer).unwrap();
        let f = law.fuel_flow(1.0, 0.01, 0.2, 900.0).unwrap();
        let g = 1.0 / (PI * 1e-4);
        assert!((f.rdot_m_s - 1e-4 * g.sqrt()).abs() < 1e-15);
        let mf = 900.0 * 2.0 * PI * 0.01 * 0.2 * f.rdot_m_s;
        assert!((f.mdot_f_kg_s - mf).abs() < 1e-14);
    }

    #[test]
    fn total_flux_satisfies_its_implicit_equation() {
        let law = PortRegression::flux(2e-4, 0.62, 0.1, FluxBasis::Total).unwrap();
        let (mo, r, l, rho) = (0.8, 0.02, 0.3, 920.0);
        let f = law.fuel_flow(mo, r, l, rho).unwrap();
        let g = (mo + f.mdot_f_kg_s) / (PI * r * r);
        let rdot = 2e-4 * g.powf(0.62) * l.powf(0.1);
        assert!((f.rdot_m_s - rdot).abs() < 1e-12 * rdot);
        // and it burns faster than the oxidizer-flux law with the same coefficients
        let ox = PortRegression::flux(2e-4, 0.62, 0.1, FluxBasis::Oxidizer).unwrap();
        assert!(f.rdot_m_s > ox.fuel_flow(mo, r, l, rho).unwrap().rdot_m_s);
    }

    #[test]
    fn swirl_choice_is_the_paper_law() {
        let law = RegressionLaw::paper();
        let s = PortRegression::swirl(law, 2.0).unwrap();
        let f = s.fuel_flow(0.3, 0.015, 0.4, 930.0).unwrap();
        let go = 0.3 / (PI * 0.015 * 0.015);
        assert_eq!(f.rdot_m_s, law.rate_m_s(go, 2.0));
    }

    #[test]
    fn constructor_names_the_bound() {
        let e = PortRegression::flux(1e-4, 1.2, 0.0, FluxBasis::Oxidizer).unwrap_err();
        assert!(e.to_string().contains("regression n = 1.2"), "{e}");
        let e = PortRegression::swirl(RegressionLaw::paper(), -1.0).unwrap_err();
        assert!(e.to_string().contains("swirl number sg"), "{e}");
    }
}
