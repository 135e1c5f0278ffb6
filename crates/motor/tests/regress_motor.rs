//! Numbers this project produced itself (2026-12-14), to catch unintended changes: one
//! evaluation of the 2100 kg-class motor (docs/model.md §7 sizing, O/F 1.9) at full flow at sea
//! level. Tolerance 1e-6 relative (room for small refinements of the thermo crate).

mod common;

use hyflight_motor::FlowDemand;

fn close(got: f64, want: f64, what: &str) {
    assert!((got / want - 1.0).abs() < 1e-6, "{what}: {got} vs {want}");
}

#[test]
fn regress_s520_like_full_flow() {
    let m = common::s520_like(common::controlled());
    let mdot = m.mdot_max().unwrap();
    let out = m.evaluate(FlowDemand::Total(mdot), 101_325.0).unwrap();
    let e = out.erosion.as_ref().unwrap();
    // Identities of the sizing: lift-off flow (F/W)_i m_i / Isp = 75 kg/s, and the O/F
    // controller returns the swirl number the grain was sized with (Sg = 6, Eq. 24 vs Eq. 34).
    assert!((out.mdot_kg_s - 75.0).abs() < 1e-9, "{}", out.mdot_kg_s);
    assert!((out.sg - 6.0).abs() < 1e-9, "{}", out.sg);
    close(out.pc_pa, 3.362_087_325_1e6, "p_c");
    close(out.thrust_n, 1.741_397_027_7e5, "thrust");
    close(out.isp_s, 2.367_641_043_1e2, "Isp");
    close(out.eta_cstar, 8.731_792_658_0e-1, "eta_c*");
    close(out.rdot_m_s, 8.104_183_527_7e-3, "regression rate");
    close(e.rate_m_s, 2.869_798_061_7e-4, "throat erosion rate");
    close(out.chamber.tc_k, 3.329_258_573_4e3, "T_c");
    // Separation-limited flow at sea level: 44 % of full flow (Appendix A's law: 49.7 %).
    close(
        m.mdot_min(101_325.0).unwrap(),
        3.304_364_133_3e1,
        "mdot_min",
    );
}

/// The motor can be shared across threads (the campaign runs flights in parallel).
#[test]
fn motor_is_send_sync() {
    fn check<T: Send + Sync + Clone>() {}
    check::<hyflight_motor::Motor>();
    check::<hyflight_motor::MotorOutput>();
}
