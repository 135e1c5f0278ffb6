//! N2O injector mass flow, ṁ = C_d A G, with the mass flux G (kg/(m² s)) of one of three models
//! driven by the upstream (tank) state and the chamber pressure p_c (SI: Pa, kg, m², J/kg).
//!
//! - SPI, single-phase incompressible: G = √(2 ρ₁ (p₁ − p₂)).
//! - HEM, homogeneous equilibrium: isentropic expansion to p₂ (s₂ = s₁, two-phase in equilibrium),
//!   G(p₂) = ρ₂ √(2 (h₁ − h₂)), maximised over p_c ≤ p₂ < p₁; a maximum above p_c is the
//!   choked (critical) flow.
//! - Dyer's non-homogeneous non-equilibrium (NHNE) blend:
//!   G = κ/(1 + κ) G_SPI + 1/(1 + κ) G_HEM, κ = √((p₁ − p₂)/(p_v − p₂)), p₂ = p_c, with p_v the
//!   vapour pressure at the upstream temperature and G_HEM the (choked) HEM flux. κ ~ the ratio
//!   of the bubble-growth time to the residence time: strongly subcooled liquid (p_v → p₂,
//!   κ → ∞) gives SPI, κ → 0 (slow flow, long orifices) gives HEM. If p_v ≤ p₂ the liquid
//!   cannot flash and the flow is SPI.
//!
//! The oxidizer enters the chamber with the upstream (stagnation) enthalpy h₁: the injector is
//! adiabatic and the jet's kinetic energy stagnates in the chamber.
//!
//! ## Reference
//! J. Dyer, G. Zilliac, A. Sadhwani, A. Karabeyoglu, B. Cantwell, "Modeling Feed System Flow
//! Physics for Self-Pressurizing Propellants", AIAA 2007-5702 (SPI, HEM and the NHNE blend with
//! κ as above); restated in B. S. Waxman's Stanford PhD thesis on injectors for high vapour
//! pressure propellants (2014). Properties from [`crate::fluid`].
//!
//! **Warning**: C_d is an input, not predicted. For a vapour (dry-tank) upstream only HEM is
//! physical (it is then isentropic compressible gas flow); SPI with gas density is kept as given,
//! and the Dyer blend falls back to HEM. No reverse flow: p_c ≥ p₁ gives ṁ = 0.

use crate::error::{positive, MotorError, MotorResult};
use crate::fluid::flash::{self, FluidState};
use crate::fluid::n2o::T_TRIPLE;
use crate::fluid::saturation::{self, Saturation, T_SAT_MAX};

/// The fluid upstream of the injector.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Upstream {
    /// Pressure (Pa).
    pub p_pa: f64,
    /// Temperature (K).
    pub t_k: f64,
    /// Density (kg/m³).
    pub rho_kg_m3: f64,
    /// Specific enthalpy (J/kg).
    pub h_j_kg: f64,
    /// Specific entropy (J/(kg K)).
    pub s_j_kg_k: f64,
    /// Vapour pressure at the upstream temperature (Pa); `None` above the critical temperature.
    pub p_vap_pa: Option<f64>,
    /// True for a liquid (saturated or compressed) upstream.
    pub liquid: bool,
}

impl Upstream {
    /// Saturated liquid from a self-pressurising tank (p₁ = p_v).
    pub fn saturated_liquid(sat: &Saturation) -> Self {
        let l = &sat.liquid;
        Upstream {
            p_pa: sat.p_pa,
            t_k: sat.t_k,
            rho_kg_m3: l.rho_kg_m3,
            h_j_kg: l.h_j_kg,
            s_j_kg_k: l.s_j_kg_k,
            p_vap_pa: Some(sat.p_pa),
            liquid: true,
        }
    }

    /// Compressed (subcooled) liquid at (p, T), p ≥ p_σ(T) (e.g. a pressurised feed).
    pub fn compressed_liquid(p_pa: f64, t_k: f64) -> MotorResult<Self> {
        let sat = saturation::at_t(t_k)?;
        if p_pa < sat.p_pa {
            return Err(MotorError::OutOfRange {
                field: "injector upstream p_pa",
                value: p_pa,
                bound: format!("compressed liquid needs p ≥ p_σ({t_k} K) = {} Pa", sat.p_pa),
            });
        }
        let rho = flash::density_pt(p_pa, t_k, flash::Phase::Liquid)?;
        let l = crate::fluid::n2o::props(rho, t_k)?;
        Ok(Upstream {
            p_pa,
            t_k,
            rho_kg_m3: l.rho_kg_m3,
            h_j_kg: l.h_j_kg,
            s_j_kg_k: l.s_j_kg_k,
            p_vap_pa: Some(sat.p_pa),
            liquid: true,
        })
    }

    /// Any state of the tank contents (vapour, or a mixture once the tank is dry).
    pub fn from_state(s: &FluidState) -> Self {
        let p_vap_pa = if s.t_k <= T_SAT_MAX {
            s.saturation
                .map(|sat| sat.p_pa)
                .or_else(|| saturation::at_t(s.t_k).ok().map(|x| x.p_pa))
        } else {
            None
        };
        Upstream {
            p_pa: s.p_pa,
            t_k: s.t_k,
            rho_kg_m3: s.rho_kg_m3,
            h_j_kg: s.h_j_kg,
            s_j_kg_k: s.s_j_kg_k,
            p_vap_pa,
            liquid: s.quality == Some(0.0),
        }
    }
}

/// Which mass-flux model the injector uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum InjectorModel {
    /// Single-phase incompressible.
    Spi,
    /// Homogeneous equilibrium, choked when the flux peaks above p_c.
    Hem,
    /// Dyer's NHNE blend of SPI and HEM.
    Dyer,
}

/// The flow through the injector at one upstream state and chamber pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InjectorFlow {
    /// Mass flow (kg/s).
    pub mdot_kg_s: f64,
    /// Specific enthalpy of the oxidizer entering the chamber (J/kg), = h₁.
    pub h_in_j_kg: f64,
    /// Mass flux per unit C_d A (kg/(m² s)).
    pub mass_flux_kg_m2_s: f64,
    /// Exit pressure of the HEM expansion (Pa): the critical pressure if choked, else p_c.
    pub p_exit_pa: f64,
    /// True if the HEM part is choked (its exit pressure is above p_c).
    pub choked: bool,
    /// Dyer's κ (`None` for SPI and HEM, +∞ when p_v ≤ p_c).
    pub kappa: Option<f64>,
}

/// An injector: discharge coefficient, flow area and model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Injector {
    /// Discharge coefficient C_d (0, 1].
    pub cd: f64,
    /// Total orifice area (m²).
    pub area_m2: f64,
    /// Mass-flux model.
    pub model: InjectorModel,
}

/// Single-phase incompressible flux √(2 ρ₁ (p₁ − p₂)) (kg/(m² s)).
pub fn spi_flux(up: &Upstream, p2_pa: f64) -> f64 {
    (2.0 * up.rho_kg_m3 * (up.p_pa - p2_pa).max(0.0)).sqrt()
}

/// HEM flux ρ₂ √(2 (h₁ − h₂)) at exit pressure p₂ after an isentropic expansion (kg/(m² s)).
pub fn hem_flux(up: &Upstream, p2_pa: f64) -> MotorResult<f64> {
    if p2_pa >= up.p_pa {
        return Ok(0.0);
    }
    let s2 = flash::from_p_s(p2_pa, up.s_j_kg_k)?;
    Ok(s2.rho_kg_m3 * (2.0 * (up.h_j_kg - s2.h_j_kg)).max(0.0).sqrt())
}

/// The HEM flux maximised over p_c ≤ p₂ < p₁: (G, p₂ at the maximum).
///
/// For a liquid upstream the expansion stays liquid (G grows as p₂ falls) down to the onset
/// pressure p_σ(T_on), s′(T_on) = s₁, so the maximum lies on the two-phase part: a
/// golden-section search over the exit temperature T₂ ∈ [T_σ(p_c), T_on], each point one
/// warm-started saturation solve. For a vapour upstream, golden-section search over p₂ with
/// (p, s) flashes.
pub fn hem_choked_flux(up: &Upstream, p_c_pa: f64) -> MotorResult<(f64, f64)> {
    if !up.liquid || up.t_k > T_SAT_MAX {
        return hem_choked_flux_p(up, p_c_pa);
    }
    let on = onset(up)?;
    if p_c_pa >= on.p_pa {
        // No flashing down to p_c: single-phase liquid all the way, peak at p_c.
        return Ok((hem_flux(up, p_c_pa)?, p_c_pa));
    }
    let end = saturation::at_p(p_c_pa)?;
    let mut prev = on;
    let mut flux = |t_k: f64| -> MotorResult<(f64, f64)> {
        let sat = saturation::at_t_from(t_k, prev.liquid.rho_kg_m3, prev.vapour.rho_kg_m3)?;
        prev = sat;
        Ok((hem_flux_sat(up, &sat), sat.p_pa))
    };
    let (mut a, mut b) = (end.t_k, on.t_k);
    let mut c = b - GOLDEN * (b - a);
    let mut d = a + GOLDEN * (b - a);
    let (mut fc, mut fd) = (flux(c)?, flux(d)?);
    while b - a > 1e-6 * on.t_k {
        if fc.0 > fd.0 {
            b = d;
            d = c;
            fd = fc;
            c = b - GOLDEN * (b - a);
            fc = flux(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + GOLDEN * (b - a);
            fd = flux(d)?;
        }
    }
    // The ends are candidates too: p_c (unchoked) and the flashing onset, where a subcooled
    // upstream's flux has a cusp (the mixture's sound speed drops there).
    let g_end = hem_flux_sat(up, &end);
    let g_on = hem_flux_sat(up, &on);
    let mut best = if fc.0 > fd.0 { fc } else { fd };
    if g_on > best.0 {
        best = (g_on, on.p_pa);
    }
    // The saturation pressure of the onset state can exceed the upstream's by rounding (a
    // saturated upstream is its own onset): the choking pressure lies in [p_c, p_1].
    Ok(if g_end >= best.0 {
        (g_end, p_c_pa)
    } else {
        (best.0, best.1.clamp(p_c_pa, up.p_pa.max(p_c_pa)))
    })
}

const GOLDEN: f64 = 0.618_033_988_749_894_8;

/// HEM flux at the saturation state `sat` on the isentrope s = s₁ (quality from s).
fn hem_flux_sat(up: &Upstream, sat: &Saturation) -> f64 {
    let (l, v) = (&sat.liquid, &sat.vapour);
    let x = ((up.s_j_kg_k - l.s_j_kg_k) / (v.s_j_kg_k - l.s_j_kg_k)).clamp(0.0, 1.0);
    let h2 = l.h_j_kg + x * (v.h_j_kg - l.h_j_kg);
    let rho2 = 1.0 / (1.0 / l.rho_kg_m3 + x * (1.0 / v.rho_kg_m3 - 1.0 / l.rho_kg_m3));
    rho2 * (2.0 * (up.h_j_kg - h2)).max(0.0).sqrt()
}

/// The saturation state where the isentrope s = s₁ of a liquid upstream meets the saturated
/// liquid line: Newton on s′(T) = s₁ with ds′/dT = c_v/T − (∂p/∂T)_ρ (dρ′/dT)/ρ′².
fn onset(up: &Upstream) -> MotorResult<Saturation> {
    let mut sat = saturation::at_t(up.t_k)?;
    if up.p_vap_pa == Some(up.p_pa) {
        return Ok(sat); // saturated upstream: flashing starts at once
    }
    for _ in 0..30 {
        let l = &sat.liquid;
        let (drl, _) = sat.drho_dt();
        let ds = l.cv_j_kg_k / l.t_k - l.dp_dt_rho * drl / (l.rho_kg_m3 * l.rho_kg_m3);
        let dt = (l.s_j_kg_k - up.s_j_kg_k) / ds;
        let t = (sat.t_k - dt).clamp(T_TRIPLE, T_SAT_MAX);
        sat = saturation::at_t_from(t, l.rho_kg_m3 + drl * (t - sat.t_k), sat.vapour.rho_kg_m3)?;
        if dt.abs() < 1e-9 * t {
            return Ok(sat);
        }
    }
    Err(MotorError::NotConverged {
        what: "HEM flashing onset s′(T) = s₁",
        iterations: 30,
        residual: (sat.liquid.s_j_kg_k - up.s_j_kg_k).abs(),
        tolerance: 1e-9,
        context: format!("upstream p = {} Pa, T = {} K", up.p_pa, up.t_k),
    })
}

/// Golden-section search of the HEM flux over p₂ ∈ [p_c, p₁) with (p, s) flashes.
fn hem_choked_flux_p(up: &Upstream, p_c_pa: f64) -> MotorResult<(f64, f64)> {
    let (mut a, mut b) = (p_c_pa, up.p_pa);
    let mut c = b - GOLDEN * (b - a);
    let mut d = a + GOLDEN * (b - a);
    let (mut gc, mut gd) = (hem_flux(up, c)?, hem_flux(up, d)?);
    while b - a > 1e-7 * up.p_pa {
        if gc > gd {
            b = d;
            d = c;
            gd = gc;
            c = b - GOLDEN * (b - a);
            gc = hem_flux(up, c)?;
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + GOLDEN * (b - a);
            gd = hem_flux(up, d)?;
        }
    }
    // The end point p_c is a candidate too (unchoked flow peaks there).
    let g_end = hem_flux(up, p_c_pa)?;
    let (g_mid, p_mid) = if gc > gd { (gc, c) } else { (gd, d) };
    Ok(if g_end >= g_mid {
        (g_end, p_c_pa)
    } else {
        (g_mid, p_mid)
    })
}

/// Dyer's κ = √((p₁ − p₂)/(p_v − p₂)); +∞ when p_v ≤ p₂ (no flashing).
pub fn dyer_kappa(p1_pa: f64, p2_pa: f64, p_vap_pa: f64) -> f64 {
    if p_vap_pa <= p2_pa {
        f64::INFINITY
    } else {
        ((p1_pa - p2_pa).max(0.0) / (p_vap_pa - p2_pa)).sqrt()
    }
}

/// Dyer's blend κ/(1 + κ) G_SPI + 1/(1 + κ) G_HEM (κ = +∞ gives G_SPI).
pub fn dyer_blend(kappa: f64, g_spi: f64, g_hem: f64) -> f64 {
    if kappa.is_infinite() {
        g_spi
    } else {
        (kappa * g_spi + g_hem) / (1.0 + kappa)
    }
}

impl Injector {
    /// An injector with 0 < C_d ≤ 1 and a positive area.
    pub fn new(cd: f64, area_m2: f64, model: InjectorModel) -> MotorResult<Injector> {
        let cd = positive("injector cd", cd)?;
        if cd > 1.0 {
            return Err(MotorError::OutOfRange {
                field: "injector cd",
                value: cd,
                bound: "must be in (0, 1]".into(),
            });
        }
        Ok(Injector {
            cd,
            area_m2: positive("injector area_m2", area_m2)?,
            model,
        })
    }

    /// The flow from `up` into a chamber at `p_c_pa`.
    pub fn flow(&self, up: &Upstream, p_c_pa: f64) -> MotorResult<InjectorFlow> {
        let p_c = positive("chamber p_c_pa", p_c_pa)?;
        let mut out = InjectorFlow {
            mdot_kg_s: 0.0,
            h_in_j_kg: up.h_j_kg,
            mass_flux_kg_m2_s: 0.0,
            p_exit_pa: p_c,
            choked: false,
            kappa: None,
        };
        if p_c >= up.p_pa {
            return Ok(out); // no reverse flow
        }
        let hem = |out: &mut InjectorFlow| -> MotorResult<f64> {
            let (g, p2) = hem_choked_flux(up, p_c)?;
            out.p_exit_pa = p2;
            out.choked = p2 > p_c * (1.0 + 1e-6);
            Ok(g)
        };
        let g = match self.model {
            InjectorModel::Spi => spi_flux(up, p_c),
            InjectorModel::Hem => hem(&mut out)?,
            InjectorModel::Dyer => match (up.liquid, up.p_vap_pa) {
                (true, Some(pv)) => {
                    let kappa = dyer_kappa(up.p_pa, p_c, pv);
                    out.kappa = Some(kappa);
                    let g_hem = if kappa.is_infinite() {
                        0.0
                    } else {
                        hem(&mut out)?
                    };
                    dyer_blend(kappa, spi_flux(up, p_c), g_hem)
                }
                _ => hem(&mut out)?,
            },
        };
        out.mass_flux_kg_m2_s = g;
        out.mdot_kg_s = self.cd * self.area_m2 * g;
        Ok(out)
    }
}
