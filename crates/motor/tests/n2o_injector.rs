//! N2O injector models against an independent CoolProp computation of each model's defining
//! equation (`tests/data/n2o_injector.csv`, see `tests/data/n2o_coolprop.md`) and their limits.

mod fluid_common;

use fluid_common::{assert_rel, Table};
use hyflight_motor::fluid::saturation;
use hyflight_motor::injector::{self, Injector, InjectorModel, Upstream};
use hyflight_motor::tank::{Fill, Tank};

fn upstream(t: &Table, row: &[f64]) -> Upstream {
    let (tk, p1, pv) = (t.get(row, "T1_K"), t.get(row, "p1_Pa"), t.get(row, "pv_Pa"));
    if p1 / pv - 1.0 < 1e-9 {
        Upstream::saturated_liquid(&saturation::at_t(tk).unwrap())
    } else {
        Upstream::compressed_liquid(p1, tk).unwrap()
    }
}

#[test]
fn val_coolprop_injector_spi_hem_dyer() {
    let t = Table::load("n2o_injector.csv");
    let (cd, area) = (0.66, 1e-4);
    for row in &t.rows {
        let up = upstream(&t, row);
        let pc = t.get(row, "pc_Pa");
        let at = format!(
            "T1 = {} K, p1 = {} Pa, pc = {pc} Pa",
            t.get(row, "T1_K"),
            t.get(row, "p1_Pa")
        );
        assert_rel("rho1", up.rho_kg_m3, t.get(row, "rho1"), 1e-6, &at);
        for (model, col) in [
            (InjectorModel::Spi, "G_spi"),
            (InjectorModel::Hem, "G_hem"),
            (InjectorModel::Dyer, "G_dyer"),
        ] {
            let f = Injector::new(cd, area, model)
                .unwrap()
                .flow(&up, pc)
                .unwrap();
            assert_rel(col, f.mass_flux_kg_m2_s, t.get(row, col), 1e-5, &at);
            assert_rel("mdot", f.mdot_kg_s, cd * area * t.get(row, col), 1e-5, &at);
            assert_eq!(f.h_in_j_kg, up.h_j_kg);
            if model == InjectorModel::Hem {
                let p_crit = t.get(row, "p_crit_Pa");
                // The maximum is flat: its location is known to a few 1e-4 of p1 only.
                assert!(
                    (f.p_exit_pa - p_crit).abs() < 2e-3 * t.get(row, "p1_Pa"),
                    "p_exit {} vs {p_crit} at {at}",
                    f.p_exit_pa
                );
                assert_eq!(f.choked, p_crit > pc * 1.001, "choking at {at}");
            }
            if model == InjectorModel::Dyer {
                assert_rel("kappa", f.kappa.unwrap(), t.get(row, "kappa"), 1e-9, &at);
            }
        }
    }
}

/// Strongly subcooled liquid (p_v → p_c, κ → ∞): Dyer → SPI; p_v ≤ p_c: exactly SPI.
#[test]
fn dyer_tends_to_spi_for_subcooled_liquid() {
    let tk = 260.0;
    let pv = saturation::at_t(tk).unwrap().p_pa;
    let up = Upstream::compressed_liquid(6e6, tk).unwrap();
    let mut last = f64::INFINITY;
    for pc in [0.5 * pv, 0.9 * pv, 0.99 * pv, 0.999 * pv] {
        let d = Injector::new(1.0, 1.0, InjectorModel::Dyer)
            .unwrap()
            .flow(&up, pc)
            .unwrap();
        let g_spi = injector::spi_flux(&up, pc);
        let gap = (d.mass_flux_kg_m2_s / g_spi - 1.0).abs();
        assert!(
            gap < last,
            "Dyer approaches SPI as κ grows: {gap} at pc = {pc}"
        );
        last = gap;
    }
    assert!(last < 0.02, "{last}");
    let d = Injector::new(1.0, 1.0, InjectorModel::Dyer)
        .unwrap()
        .flow(&up, 1.01 * pv)
        .unwrap();
    assert_eq!(d.kappa, Some(f64::INFINITY));
    assert_eq!(d.mass_flux_kg_m2_s, injector::spi_flux(&up, 1.01 * pv));
}

/// κ → 0: the blend is HEM; κ = 1 (saturated tank): the mean of SPI and HEM.
#[test]
fn dyer_tends_to_hem_as_kappa_vanishes() {
    let (g_spi, g_hem) = (40_000.0, 15_000.0);
    let mut last = f64::INFINITY;
    for k in [1.0, 0.1, 0.01, 1e-4] {
        let gap = (injector::dyer_blend(k, g_spi, g_hem) - g_hem).abs();
        assert!(gap < last);
        last = gap;
    }
    assert!(last / g_hem < 1e-3);
    assert_eq!(
        injector::dyer_blend(1.0, g_spi, g_hem),
        0.5 * (g_spi + g_hem)
    );
    // κ → 0 when p₁ → p₂ < p_v (metastable upstream); exactly 1 for a saturated upstream.
    assert!(injector::dyer_kappa(2.0e6, 1.999e6, 4e6) < 0.03);
    assert_eq!(injector::dyer_kappa(4e6, 2e6, 4e6), 1.0);
}

/// HEM chokes: below the critical pressure the flux no longer grows with a lower p_c.
#[test]
fn hem_choked_flux_is_independent_of_chamber_pressure() {
    let up = Upstream::saturated_liquid(&saturation::at_t(285.0).unwrap());
    let hem = Injector::new(1.0, 1.0, InjectorModel::Hem).unwrap();
    let a = hem.flow(&up, 0.3 * up.p_pa).unwrap();
    let b = hem.flow(&up, 0.5 * up.p_pa).unwrap();
    assert!(a.choked && b.choked);
    assert!((a.mass_flux_kg_m2_s / b.mass_flux_kg_m2_s - 1.0).abs() < 1e-9);
    // The flux at any exit pressure is below the maximum.
    for f in [0.55, 0.7, 0.9] {
        assert!(
            injector::hem_flux(&up, f * up.p_pa).unwrap() <= a.mass_flux_kg_m2_s * (1.0 + 1e-12)
        );
    }
    // No flow without a pressure drop.
    let z = hem.flow(&up, up.p_pa * 1.01).unwrap();
    assert_eq!(z.mdot_kg_s, 0.0);
}

/// The tank's outlet drives the injector: saturated liquid, then vapour (HEM) once dry.
#[test]
fn tank_outlet_drives_injector() {
    let tank = Tank::new(
        0.010,
        Fill::MassTemperature {
            mass_kg: 6.0,
            t_k: 293.15,
        },
    )
    .unwrap();
    let up = tank.state().outlet();
    assert!(up.liquid && up.p_vap_pa == Some(up.p_pa));
    let dyer = Injector::new(0.7, 2e-5, InjectorModel::Dyer).unwrap();
    let f = dyer.flow(&up, 2.5e6).unwrap();
    assert_eq!(f.kappa, Some(1.0));
    assert!(f.mdot_kg_s > 0.1 && f.mdot_kg_s < 2.0, "{}", f.mdot_kg_s);
    let gas = Tank::new(
        0.010,
        Fill::MassTemperature {
            mass_kg: 0.5,
            t_k: 300.0,
        },
    )
    .unwrap();
    let g = dyer.flow(&gas.state().outlet(), 1e6).unwrap();
    let h = Injector::new(0.7, 2e-5, InjectorModel::Hem)
        .unwrap()
        .flow(&gas.state().outlet(), 1e6)
        .unwrap();
    assert_eq!(g.mdot_kg_s, h.mdot_kg_s);
    assert!(g.choked, "gas at 4+ MPa into 1 MPa is choked");
}

#[test]
fn injector_constructor_checks_ranges() {
    let e = Injector::new(1.5, 1e-5, InjectorModel::Spi).unwrap_err();
    assert!(e.to_string().contains("injector cd"), "{e}");
    let e = Injector::new(0.6, 0.0, InjectorModel::Spi).unwrap_err();
    assert!(e.to_string().contains("injector area_m2"), "{e}");
}

/// Without flashing (p_c above the onset pressure of a compressed liquid) the isentropic
/// expansion stays liquid and HEM is the incompressible flux to within the liquid's
/// isentropic compressibility.
#[test]
fn hem_is_spi_without_flashing() {
    let up = Upstream::compressed_liquid(6e6, 260.0).unwrap();
    let pv = saturation::at_t(260.0).unwrap().p_pa;
    let pc = 1.2 * pv;
    let hem = Injector::new(1.0, 1.0, InjectorModel::Hem)
        .unwrap()
        .flow(&up, pc)
        .unwrap();
    assert!(!hem.choked);
    let spi = injector::spi_flux(&up, pc);
    // The exit density is lower by about Δp/(ρ w²) (isentropic compressibility), which lowers
    // the HEM flux by less than that.
    let w = hyflight_motor::fluid::flash::props_pt(6e6, 260.0)
        .unwrap()
        .w_m_s;
    let compress = (up.p_pa - pc) / (up.rho_kg_m3 * w * w);
    let ratio = hem.mass_flux_kg_m2_s / spi;
    assert!(
        ratio < 1.0 && 1.0 - ratio < compress,
        "{ratio}, Δp/(ρw²) = {compress}"
    );
    assert!(
        1.0 - ratio > 0.1 * compress,
        "{ratio}, Δp/(ρw²) = {compress}"
    );
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The choked HEM flux is the maximum over exit pressures; Dyer lies between SPI and HEM.
        #[test]
        fn hem_is_the_maximum_and_dyer_between(
            t_k in 240.0f64..300.0,
            sub in 1.0f64..2.0,
            pc_frac in 0.2f64..0.95,
            probe in 0.0f64..1.0,
        ) {
            let pv = saturation::at_t(t_k).unwrap().p_pa;
            let up = if sub < 1.05 {
                Upstream::saturated_liquid(&saturation::at_t(t_k).unwrap())
            } else {
                Upstream::compressed_liquid(sub * pv, t_k).unwrap()
            };
            let pc = pc_frac * pv;
            let (g_max, p_star) = injector::hem_choked_flux(&up, pc).unwrap();
            prop_assert!(p_star >= pc && p_star <= up.p_pa);
            let p2 = pc + probe * (up.p_pa - pc);
            prop_assert!(injector::hem_flux(&up, p2).unwrap() <= g_max * (1.0 + 1e-9));
            let d = Injector::new(1.0, 1.0, InjectorModel::Dyer).unwrap().flow(&up, pc).unwrap();
            let g_spi = injector::spi_flux(&up, pc);
            prop_assert!(d.mass_flux_kg_m2_s <= g_spi.max(g_max) * (1.0 + 1e-12));
            prop_assert!(d.mass_flux_kg_m2_s >= g_spi.min(g_max) * (1.0 - 1e-12));
        }
    }
}
