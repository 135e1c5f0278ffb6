//! The N2O equation of state, saturation and flashes against CoolProp 8.1.0 (HEOS backend, same
//! equation and reference state; tables made by `tools/coolprop/make_n2o_reference.py`, see
//! `tests/data/n2o_coolprop.md`), and the thermodynamic identities the model must satisfy.

mod fluid_common;

use fluid_common::{assert_rel, Table};
use hyflight_motor::fluid::{flash, n2o, saturation};
use hyflight_motor::MotorError;
use proptest::prelude::*;

/// Enthalpy, entropy and energy are compared as differences from a table's first state so that a
/// reference-state offset could not hide (nor fake) agreement; the offsets are checked too.
const TOL_P_RHO_H: f64 = 1e-5;
const TOL_CALORIC: f64 = 1e-4;

#[test]
fn val_coolprop_saturation() {
    let t = Table::load("n2o_saturation.csv");
    let first = saturation::at_t(t.get(&t.rows[0], "T_K")).unwrap();
    let (h0, s0) = (t.get(&t.rows[0], "h_l"), t.get(&t.rows[0], "s_l"));
    for row in &t.rows {
        let tk = t.get(row, "T_K");
        let sat = saturation::at_t(tk).unwrap();
        let at = format!("T = {tk} K");
        assert_rel("p_sat", sat.p_pa, t.get(row, "p_Pa"), TOL_P_RHO_H, &at);
        for (ph, pr) in [("l", &sat.liquid), ("v", &sat.vapour)] {
            let c = |k: &str| t.get(row, &format!("{k}_{ph}"));
            assert_rel(
                &format!("rho_{ph}"),
                pr.rho_kg_m3,
                c("rho"),
                TOL_P_RHO_H,
                &at,
            );
            let (dh, dh_ref) = (pr.h_j_kg - first.liquid.h_j_kg, c("h") - h0);
            let (ds, ds_ref) = (pr.s_j_kg_k - first.liquid.s_j_kg_k, c("s") - s0);
            if dh_ref != 0.0 {
                assert_rel(
                    &format!("h_{ph} - h_l(185 K)"),
                    dh,
                    dh_ref,
                    TOL_P_RHO_H,
                    &at,
                );
                assert_rel(
                    &format!("s_{ph} - s_l(185 K)"),
                    ds,
                    ds_ref,
                    TOL_P_RHO_H,
                    &at,
                );
            } else {
                assert!(
                    dh.abs() < 1e-9 && ds.abs() < 1e-12,
                    "first row differs from itself"
                );
            }
            assert_rel(&format!("cp_{ph}"), pr.cp_j_kg_k, c("cp"), TOL_CALORIC, &at);
            assert_rel(&format!("cv_{ph}"), pr.cv_j_kg_k, c("cv"), TOL_CALORIC, &at);
            assert_rel(&format!("w_{ph}"), pr.w_m_s, c("w"), TOL_CALORIC, &at);
        }
    }
    // Same reference state as CoolProp's default: absolute h and s agree too.
    assert!(
        (first.liquid.h_j_kg - h0).abs() < 1e-3,
        "h offset {}",
        first.liquid.h_j_kg - h0
    );
    assert!((first.liquid.s_j_kg_k - s0).abs() < 1e-6);
}

#[test]
fn val_coolprop_single_phase_pt() {
    let t = Table::load("n2o_single_phase.csv");
    let r0 = &t.rows[0];
    let p0 = flash::props_pt(t.get(r0, "p_Pa"), t.get(r0, "T_K")).unwrap();
    for row in &t.rows {
        let (tk, p) = (t.get(row, "T_K"), t.get(row, "p_Pa"));
        let at = format!("T = {tk} K, p = {p} Pa");
        let pr = flash::props_pt(p, tk).unwrap();
        assert_rel("rho", pr.rho_kg_m3, t.get(row, "rho"), TOL_P_RHO_H, &at);
        assert_rel("p(rho, T)", pr.p_pa, p, 1e-9, &at);
        if row != r0 {
            assert_rel(
                "h - h0",
                pr.h_j_kg - p0.h_j_kg,
                t.get(row, "h") - t.get(r0, "h"),
                TOL_P_RHO_H,
                &at,
            );
            assert_rel(
                "s - s0",
                pr.s_j_kg_k - p0.s_j_kg_k,
                t.get(row, "s") - t.get(r0, "s"),
                TOL_P_RHO_H,
                &at,
            );
        }
        assert_rel("u", pr.u_j_kg, t.get(row, "u"), TOL_CALORIC, &at);
        assert_rel("cp", pr.cp_j_kg_k, t.get(row, "cp"), TOL_CALORIC, &at);
        assert_rel("cv", pr.cv_j_kg_k, t.get(row, "cv"), TOL_CALORIC, &at);
        assert_rel("w", pr.w_m_s, t.get(row, "w"), TOL_CALORIC, &at);
        let liquid = t.get(row, "liquid") > 0.5;
        if tk < n2o::T_CRIT {
            let sat = saturation::at_t(tk).unwrap();
            assert_eq!(
                pr.rho_kg_m3 >= sat.liquid.rho_kg_m3,
                liquid,
                "phase at {at}"
            );
        }
    }
}

#[test]
fn val_coolprop_rho_u_tank_states() {
    let t = Table::load("n2o_rho_u.csv");
    for row in &t.rows {
        let (rho, u) = (t.get(row, "rho"), t.get(row, "u"));
        let at = format!("rho = {rho}, u = {u}");
        for guess in [None, Some(t.get(row, "T_K") + 3.0)] {
            let s = flash::from_rho_u(rho, u, guess).unwrap();
            assert_rel("T", s.t_k, t.get(row, "T_K"), 1e-7, &at);
            assert_rel("p", s.p_pa, t.get(row, "p_Pa"), TOL_P_RHO_H, &at);
            let q = t.get(row, "quality");
            match s.quality {
                Some(x) => assert!((x - q).abs() < 1e-7, "quality {x} vs {q} at {at}"),
                None => assert!(
                    q <= 0.0 || q == 1.0,
                    "single phase at {at}, CoolProp q = {q}"
                ),
            }
        }
    }
}

#[test]
fn val_coolprop_flash_ps_ph() {
    let t = Table::load("n2o_flash.csv");
    for row in &t.rows {
        let p = t.get(row, "p_Pa");
        let at = format!("p = {p} Pa");
        let s = flash::from_p_s(p, t.get(row, "s")).unwrap();
        assert_rel("h(p, s)", s.h_j_kg, t.get(row, "h_at_ps"), TOL_P_RHO_H, &at);
        assert_rel(
            "rho(p, s)",
            s.rho_kg_m3,
            t.get(row, "rho_at_ps"),
            TOL_P_RHO_H,
            &at,
        );
        assert!((s.quality.unwrap() - t.get(row, "q_at_ps")).abs() < 1e-6);
        let h = flash::from_p_h(p, t.get(row, "h")).unwrap();
        assert_rel("T(p, h)", h.t_k, t.get(row, "T_at_ph"), 1e-7, &at);
        assert_rel(
            "rho(p, h)",
            h.rho_kg_m3,
            t.get(row, "rho_at_ph"),
            TOL_P_RHO_H,
            &at,
        );
    }
}

/// c_p = (∂h/∂T)_p by central differences of h at fixed p, liquid, vapour and supercritical.
#[test]
fn cp_eq_dhdt_at_constant_p() {
    for (p, tk) in [
        (5e6, 250.0),
        (1e6, 300.0),
        (2e7, 320.0),
        (1e5, 200.0),
        (8e6, 400.0),
    ] {
        let dt = 1e-3;
        let hp = flash::props_pt(p, tk + dt).unwrap().h_j_kg;
        let hm = flash::props_pt(p, tk - dt).unwrap().h_j_kg;
        let cp = flash::props_pt(p, tk).unwrap().cp_j_kg_k;
        let fd = (hp - hm) / (2.0 * dt);
        assert!(
            (fd / cp - 1.0).abs() < 1e-6,
            "p = {p}, T = {tk}: {fd} vs {cp}"
        );
    }
}

/// c_v = (∂u/∂T)_ρ and (∂p/∂ρ)_T, (∂p/∂T)_ρ against central differences of the EOS.
#[test]
fn cv_eq_dudt_at_constant_rho() {
    for (rho, tk) in [
        (1000.0, 260.0),
        (20.0, 280.0),
        (600.0, 320.0),
        (300.0, 450.0),
    ] {
        let (e, d) = (1e-3, 1e-4 * rho);
        let pr = n2o::props(rho, tk).unwrap();
        let up = n2o::props(rho, tk + e).unwrap();
        let um = n2o::props(rho, tk - e).unwrap();
        let rp = n2o::props(rho + d, tk).unwrap();
        let rm = n2o::props(rho - d, tk).unwrap();
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        assert!(rel((up.u_j_kg - um.u_j_kg) / (2.0 * e), pr.cv_j_kg_k) < 1e-6);
        assert!(rel((up.p_pa - um.p_pa) / (2.0 * e), pr.dp_dt_rho) < 1e-6);
        assert!(rel((rp.p_pa - rm.p_pa) / (2.0 * d), pr.dp_drho_t) < 1e-6);
        // Gibbs–Helmholtz: s = −(∂a/∂T)_ρ with a = u − Ts.
        let (ap, am) = (
            up.u_j_kg - (tk + e) * up.s_j_kg_k,
            um.u_j_kg - (tk - e) * um.s_j_kg_k,
        );
        assert!(rel(-(ap - am) / (2.0 * e), pr.s_j_kg_k) < 1e-6);
    }
}

/// Phase equilibrium: equal pressure and Gibbs energy of the two phases.
#[test]
fn gibbs_equal_at_saturation() {
    let mut tk = 182.33;
    while tk < 309.4 {
        let s = saturation::at_t(tk).unwrap();
        let (l, v) = (&s.liquid, &s.vapour);
        assert!((l.p_pa / v.p_pa - 1.0).abs() < 1e-9, "p at {tk}");
        assert!(
            (l.g_j_kg - v.g_j_kg).abs() < 1e-9 * l.h_j_kg.abs().max(1e4),
            "g at {tk}"
        );
        tk += 3.1;
    }
}

/// Maxwell's equal-area rule: ∫_{v′}^{v″} p(v, T) dv = p_σ (v″ − v′) along the EOS isotherm.
#[test]
fn maxwell_equal_area() {
    for tk in [200.0, 250.0, 290.0, 305.0] {
        let s = saturation::at_t(tk).unwrap();
        let (vl, vv) = (1.0 / s.liquid.rho_kg_m3, 1.0 / s.vapour.rho_kg_m3);
        // Simpson in ln v (the vapour side spans decades).
        let n = 20_000;
        let (a, b) = (vl.ln(), vv.ln());
        let hstep = (b - a) / n as f64;
        let f = |y: f64| {
            let v = y.exp();
            n2o::props(1.0 / v, tk).unwrap().p_pa * v
        };
        let mut sum = f(a) + f(b);
        for i in 1..n {
            sum += f(a + i as f64 * hstep) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        let area = sum * hstep / 3.0;
        let rect = s.p_pa * (vv - vl);
        assert!(
            (area / rect - 1.0).abs() < 1e-8,
            "T = {tk}: {area} vs {rect}"
        );
    }
}

/// Clausius–Clapeyron: dp_σ/dT = (s″ − s′)/(v″ − v′) = Δh/(T Δv) against differences of p_σ.
#[test]
fn clapeyron_eq_dpsat_dt() {
    for tk in [190.0, 240.0, 280.0, 305.0] {
        let s = saturation::at_t(tk).unwrap();
        let fd = (saturation::at_t(tk + 1e-3).unwrap().p_pa
            - saturation::at_t(tk - 1e-3).unwrap().p_pa)
            / 2e-3;
        assert!((fd / s.dp_dt() - 1.0).abs() < 1e-6, "T = {tk}");
        let dv = 1.0 / s.vapour.rho_kg_m3 - 1.0 / s.liquid.rho_kg_m3;
        assert!((s.h_lv() / (tk * dv) / s.dp_dt() - 1.0).abs() < 1e-9);
    }
}

#[test]
fn out_of_range_errors_say_what() {
    let e = saturation::at_t(320.0).unwrap_err();
    assert!(matches!(e, MotorError::FluidOutOfRange { .. }));
    assert!(e.to_string().contains("saturation temperature"), "{e}");
    let e = saturation::at_p(0.99 * saturation::P_TRIPLE).unwrap_err();
    assert!(e.to_string().contains("saturation pressure"), "{e}");
    assert!(saturation::at_p(1.01 * saturation::P_SAT_MAX).is_err());
    // The ends of the range themselves are fine, and consistent with the EOS.
    let lo = saturation::at_p(saturation::P_TRIPLE).unwrap();
    assert!((lo.t_k - n2o::T_TRIPLE).abs() < 1e-6, "{}", lo.t_k);
    let tp = saturation::at_t(n2o::T_TRIPLE).unwrap().p_pa;
    assert!((tp / saturation::P_TRIPLE - 1.0).abs() < 1e-12);
    let hi = saturation::at_t(saturation::T_SAT_MAX).unwrap().p_pa;
    assert!((hi / saturation::P_SAT_MAX - 1.0).abs() < 1e-12);
    let e = n2o::props(500.0, 150.0).unwrap_err();
    assert!(e.to_string().contains("182.33 K ≤ T ≤ 525 K"), "{e}");
    let e = flash::props_pt(6e7, 300.0).unwrap_err();
    assert!(e.to_string().contains("pressure"), "{e}");
    let e = flash::from_rho_u(-1.0, 1e5, None).unwrap_err();
    assert!(e.to_string().contains("density"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// (ρ, u) inverts (T, x) over the whole dome, cold and warm started.
    #[test]
    fn rho_u_inverts_two_phase(tk in 183.0f64..309.0, x in 0.0f64..1.0, off in -20.0f64..20.0) {
        let sat = saturation::at_t(tk).unwrap();
        let st = flash::FluidState::two_phase(sat, x);
        for guess in [None, Some((tk + off).clamp(183.0, 309.0))] {
            let s = flash::from_rho_u(st.rho_kg_m3, st.u_j_kg, guess).unwrap();
            prop_assert!((s.t_k - tk).abs() < 1e-6 * tk, "T {} vs {}", s.t_k, tk);
            prop_assert!((s.quality.unwrap() - x).abs() < 1e-6);
        }
        // Started from a neighbouring state's saturation densities (the tank's warm start).
        let near = flash::FluidState::two_phase(saturation::at_t((tk + off / 40.0).clamp(183.0, 309.0)).unwrap(), 0.5);
        let s = flash::from_rho_u_near(st.rho_kg_m3, st.u_j_kg, &near).unwrap();
        prop_assert!((s.t_k - tk).abs() < 1e-6 * tk, "near: T {} vs {}", s.t_k, tk);
    }

    /// (ρ, u) inverts (ρ, T) for single-phase states outside the dome.
    #[test]
    fn rho_u_inverts_single_phase(tk in 185.0f64..500.0, p in 1e5f64..4e7) {
        let pr = flash::props_pt(p, tk).unwrap();
        let s = flash::from_rho_u(pr.rho_kg_m3, pr.u_j_kg, None).unwrap();
        prop_assert!(s.quality.is_none());
        prop_assert!((s.t_k - tk).abs() < 1e-7 * tk, "T {} vs {}", s.t_k, tk);
    }

    /// (p, s) and (p, h) flashes invert states they produce.
    #[test]
    fn flashes_invert(tk in 190.0f64..300.0, x in 0.0f64..1.0) {
        let sat = saturation::at_t(tk).unwrap();
        let st = flash::FluidState::two_phase(sat, x);
        let a = flash::from_p_s(st.p_pa, st.s_j_kg_k).unwrap();
        prop_assert!((a.t_k - tk).abs() < 1e-6 * tk);
        let b = flash::from_p_h(st.p_pa, st.h_j_kg).unwrap();
        prop_assert!((b.quality.unwrap_or(-1.0) - x).abs() < 1e-6);
    }
}
