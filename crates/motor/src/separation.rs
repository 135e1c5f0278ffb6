//! Nozzle flow-separation limit of Kalt & Badal: the flow separates when
//! p_e/p_a < (2/3)(p_c/p_a)^(−0.2) (Eq. 33) (SI: Pa).
//!
//! The throttle's lower bound ṁ_min is the flow at which the nozzle sits on this limit
//! ([`crate::motor::Motor::mdot_min`] finds it); above ṁ_min the nozzle runs attached.
//!
//! ## Reference
//! Paper §V.C, Eq. (33); Kalt & Badal, "Conical rocket nozzle performance under flow-separated
//! conditions", J. Spacecraft Rockets 2 (1965). docs/model.md §10.
//!
//! **Warning**: an empirical criterion for conical nozzles; it ignores the nozzle contour and
//! the gas's γ.

/// p_e/p_a at which the flow separates, for chamber-to-ambient pressure ratio `pc_over_pa`.
#[inline]
pub fn kalt_badal_pe_over_pa(pc_over_pa: f64) -> f64 {
    (2.0 / 3.0) * pc_over_pa.powf(-0.2)
}

/// ln(p_e/p_a) − ln(Kalt–Badal limit): positive when attached, zero on the limit,
/// negative when separated. Requires positive pressures; `+∞` in vacuum (p_a = 0).
#[inline]
pub fn separation_margin(pc_pa: f64, pe_pa: f64, pa_pa: f64) -> f64 {
    if pa_pa <= 0.0 {
        return f64::INFINITY;
    }
    (pe_pa / pa_pa).ln() - kalt_badal_pe_over_pa(pc_pa / pa_pa).ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limit_values() {
        // pc/pa = 30: p_e/p_a = (2/3) 30^-0.2 = 0.33766.
        assert!((kalt_badal_pe_over_pa(30.0) - 0.337_664).abs() < 1e-6);
        assert!(separation_margin(3e6, 0.5e5, 1e5) > 0.0);
        assert!(separation_margin(3e6, 0.2e5, 1e5) < 0.0);
        assert_eq!(separation_margin(3e6, 0.2e5, 0.0), f64::INFINITY);
    }
}
