//! The self-pressurising N2O tank: conservation, equilibrium and the adiabat of a dry blowdown.

use hyflight_motor::fluid::{flash, saturation};
use hyflight_motor::tank::{Fill, Tank};
use hyflight_motor::MotorError;

/// A 10 L tank with 6 kg at 293.15 K (about 75 % liquid by volume): a small flying hybrid's.
fn small_tank() -> Tank {
    Tank::new(
        0.010,
        Fill::MassTemperature {
            mass_kg: 6.0,
            t_k: 293.15,
        },
    )
    .unwrap()
}

#[test]
fn fill_by_temperature_is_saturated_and_consistent() {
    let t = small_tank();
    let s = t.state();
    let sat = saturation::at_t(293.15).unwrap();
    assert!((s.p_pa() / sat.p_pa - 1.0).abs() < 1e-12);
    // Liquid + vapour fill the volume and hold the mass.
    let vv = (s.vapour_mass_kg()) / sat.vapour.rho_kg_m3;
    assert!(((s.liquid_volume_m3 + vv) / 0.010 - 1.0).abs() < 1e-12);
    assert!(
        s.liquid_mass_kg > 5.0 && s.liquid_mass_kg < 6.0,
        "{}",
        s.liquid_mass_kg
    );
    // The (m, U, V) → state solve recovers the fill temperature.
    let again = Tank::from_contents(0.010, s.mass_kg, s.energy_j, false, None).unwrap();
    assert!((again.state().t_k() - 293.15).abs() < 1e-7);
}

#[test]
fn fill_by_pressure_matches_fill_by_temperature() {
    let p = saturation::at_t(280.0).unwrap().p_pa;
    let a = Tank::new(
        0.02,
        Fill::MassPressure {
            mass_kg: 10.0,
            p_pa: p,
        },
    )
    .unwrap();
    let b = Tank::new(
        0.02,
        Fill::MassTemperature {
            mass_kg: 10.0,
            t_k: 280.0,
        },
    )
    .unwrap();
    assert!((a.state().t_k() - 280.0).abs() < 1e-8);
    assert!((a.state().energy_j / b.state().energy_j - 1.0).abs() < 1e-9);
}

#[test]
fn overfilled_tank_is_an_error() {
    // ρ′(293.15 K) ≈ 785 kg/m³: 8 kg of liquid needs more than 10 L.
    let e = Tank::new(
        0.010,
        Fill::MassTemperature {
            mass_kg: 8.0,
            t_k: 293.15,
        },
    )
    .unwrap_err();
    assert!(matches!(e, MotorError::TankOverfilled { .. }), "{e}");
    assert!(e.to_string().contains("tank overfilled"), "{e}");
    let e = Tank::new(
        -1.0,
        Fill::MassTemperature {
            mass_kg: 1.0,
            t_k: 293.15,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("tank volume_m3"), "{e}");
}

/// Liquid blowdown at 0.5 kg/s: mass and energy are conserved (U₀ − U = Σ ṁ h_out dt with h_out
/// the saturated liquid's), the state stays on the saturation line, the tank cools.
#[test]
fn energy_conserved_and_state_on_saturation_line_while_two_phase() {
    let mut t = small_tank();
    let (m0, u0) = (t.state().mass_kg, t.state().energy_j);
    let (mdot, dt) = (0.5, 0.01);
    let (mut m_out, mut e_out) = (0.0, 0.0);
    let mut t_prev = t.state().t_k();
    let mut steps = 0;
    while !t.state().dry {
        let h_start = t.state().h_out_j_kg();
        let st = t.step(mdot, dt).unwrap();
        m_out += st.mass_out_kg;
        e_out += st.energy_out_j;
        steps += 1;
        let s = t.state();
        if s.dry {
            break;
        }
        // h_out is the trapezoid of the saturated liquid's enthalpy over the step (Heun's
        // predictor end differs from the step's end by O(dt²) only).
        let h_end = s.h_out_j_kg();
        let trap = 0.5 * (h_start + h_end);
        // (The step in which the liquid runs out draws vapour for part of it.)
        let near_dry = s.liquid_mass_kg < 4.0 * mdot * dt;
        assert!(
            near_dry || (st.h_out_j_kg - trap).abs() <= 0.02 * (h_end - h_start).abs(),
            "h_out {} vs trapezoid {trap} (start {h_start}, end {h_end})",
            st.h_out_j_kg
        );
        // On the saturation line: p = p_σ(T), ρ′ ≥ ρ ≥ ρ″ (independent saturation solve).
        let sat = saturation::at_t(s.t_k()).unwrap();
        assert!(
            (s.p_pa() / sat.p_pa - 1.0).abs() < 1e-9,
            "p off the saturation line"
        );
        let rho = s.mass_kg / s.volume_m3;
        assert!(rho < sat.liquid.rho_kg_m3 && rho > sat.vapour.rho_kg_m3);
        assert!(s.t_k() < t_prev, "the tank cools as it drains");
        t_prev = s.t_k();
        assert!(steps < 2000);
    }
    let s = t.state();
    assert!((m0 - s.mass_kg - m_out).abs() < 1e-12 * m0);
    assert!((u0 - s.energy_j - e_out).abs() < 1e-9 * u0.abs());
    // The energy identity with the state's own u: m u from the EOS equals the integrated U.
    let mu = s.mass_kg * s.fluid.u_j_kg;
    assert!(
        (mu / s.energy_j - 1.0).abs() < 1e-9,
        "{mu} vs {}",
        s.energy_j
    );
    // Most of the 6 kg leaves as liquid before the tank goes dry; the rest is vapour.
    assert!(m_out > 5.0 && m_out < 6.0, "{m_out}");
    assert!(s.t_k() < 283.0, "cooled to {}", s.t_k());
}

/// Heun's method: halving the step cuts the error in T at a fixed drained mass by about 4.
#[test]
fn blowdown_converges_second_order() {
    let run = |dt: f64| {
        let mut t = small_tank();
        let n = (2.0 / dt).round() as usize;
        for _ in 0..n {
            t.step(1.0, dt).unwrap();
        }
        t.state().t_k()
    };
    let (a, b, c) = (run(0.2), run(0.1), run(0.05));
    let ratio = (a - b) / (b - c);
    assert!(
        ratio > 3.0 && ratio < 5.0,
        "error ratio {ratio} ({a}, {b}, {c})"
    );
}

/// A dry (vapour-only) blowdown: the gas left behind keeps its specific entropy.
#[test]
fn isentropic_vapour_blowdown_entropy_constant() {
    // 0.5 kg in 10 L at 300 K: ρ = 50 kg/m³ < ρ″(300 K), superheated vapour.
    let mut t = Tank::new(
        0.010,
        Fill::MassTemperature {
            mass_kg: 0.5,
            t_k: 300.0,
        },
    )
    .unwrap();
    assert!(t.state().dry && t.state().fluid.quality.is_none());
    let s0 = t.state().fluid.s_j_kg_k;
    for _ in 0..300 {
        t.step(0.5, 0.002).unwrap();
    }
    let s = t.state();
    assert!(s.mass_kg < 0.21 && s.mass_kg > 0.19);
    assert!(
        (s.fluid.s_j_kg_k / s0 - 1.0).abs() < 1e-6,
        "s {} vs {s0}",
        s.fluid.s_j_kg_k
    );
    // Independent check: the (p, s₀) flash gives the tank's temperature.
    let f = flash::from_p_s(s.p_pa(), s0).unwrap();
    assert!((f.t_k - s.t_k()).abs() < 1e-3, "{} vs {}", f.t_k, s.t_k());
    assert!(s.t_k() < 270.0, "the gas cools as it expands: {}", s.t_k());
}

#[test]
fn step_errors_leave_the_state() {
    let mut t = small_tank();
    let before = *t.state();
    let e = t.step(1000.0, 1.0).unwrap_err();
    assert!(e.to_string().contains("kg left in the tank"), "{e}");
    assert!(t.step(-1.0, 0.01).is_err());
    assert_eq!(*t.state(), before);
}

/// Through both phases: once the liquid is gone, the vapour left follows an isentrope, and
/// mass and energy stay conserved over the whole run.
#[test]
fn after_liquid_runs_out_the_gas_follows_the_adiabat() {
    let mut t = small_tank();
    let (m0, u0) = (t.state().mass_kg, t.state().energy_j);
    let (mut m_out, mut e_out) = (0.0, 0.0);
    let mut step = |t: &mut Tank, mdot: f64, dt: f64| {
        let s = t.step(mdot, dt).unwrap();
        m_out += s.mass_out_kg;
        e_out += s.energy_out_j;
    };
    while !t.state().dry {
        step(&mut t, 1.0, 0.01);
    }
    step(&mut t, 0.2, 0.001); // one step clear of the switch
    let (s_dry, p_dry) = (t.state().fluid.s_j_kg_k, t.state().p_pa());
    while t.state().p_pa() > 0.5 * p_dry {
        step(&mut t, 0.2, 0.001);
    }
    let s = t.state();
    assert!(
        (s.fluid.s_j_kg_k / s_dry - 1.0).abs() < 1e-6,
        "s {} vs {s_dry}",
        s.fluid.s_j_kg_k
    );
    assert!((m0 - s.mass_kg - m_out).abs() < 1e-12 * m0);
    assert!((u0 - s.energy_j - e_out).abs() < 1e-9 * u0.abs());
    assert!(!s.outlet().liquid && s.liquid_mass_kg == 0.0);
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Any fill that fits: (m, U, V) gives back the fill temperature and a saturated state;
        /// a step conserves mass and energy and keeps the state on the saturation line.
        #[test]
        fn fill_and_step_over_the_range(
            t_k in 230.0f64..305.0,
            fill in 0.05f64..0.95,
            volume in 0.001f64..0.2,
            mdot_frac in 0.001f64..0.05,
        ) {
            let sat = saturation::at_t(t_k).unwrap();
            // Bulk density between the vapour and the liquid at this temperature.
            let rho = sat.vapour.rho_kg_m3 + fill * (sat.liquid.rho_kg_m3 - sat.vapour.rho_kg_m3);
            let mut tank = Tank::new(volume, Fill::MassTemperature { mass_kg: rho * volume, t_k }).unwrap();
            let s0 = *tank.state();
            let back = Tank::from_contents(volume, s0.mass_kg, s0.energy_j, false, None).unwrap();
            prop_assert!((back.state().t_k() - t_k).abs() < 1e-6);
            let mdot = mdot_frac * s0.mass_kg / 0.01;
            let step = tank.step(mdot, 0.01).unwrap();
            let s1 = tank.state();
            prop_assert!((s0.mass_kg - s1.mass_kg - step.mass_out_kg).abs() < 1e-12 * s0.mass_kg);
            prop_assert!((s0.energy_j - s1.energy_j - step.energy_out_j).abs() < 1e-9 * s0.energy_j.abs().max(1.0));
            if !s1.dry {
                let sat1 = saturation::at_t(s1.t_k()).unwrap();
                prop_assert!((s1.p_pa() / sat1.p_pa - 1.0).abs() < 1e-9);
                prop_assert!(s1.t_k() < t_k, "drawing liquid cools the tank");
            }
        }
    }
}
