//! The flight loop: closed forms with drag off, RK4 convergence, energy, the paper's Appendix A,
//! and robustness over wide inputs.

use hyflight_flight::atmosphere::StandardAtmosphere;
use hyflight_flight::cases::{
    appendix_a, fly_appendix_a, APPENDIX_A_K_CD, PAPER_APOGEE_LAW_A_M, PAPER_APOGEE_LAW_B_M,
};
use hyflight_flight::control::{ControlBranch, ControlLaw};
use hyflight_flight::drag::{CdTable, DragModel};
use hyflight_flight::engine::{ConstantIspEngine, MinFlow, ThrustCurveEngine};
use hyflight_flight::flight::{fly, fly_with, FlightConfig, FlightOutcome, Vehicle};
use hyflight_flight::integrator::{RK38, RK4};
use hyflight_flight::rasp::ThrustCurve;
use hyflight_flight::record::SampleKind;
use hyflight_numerics::constants::G0_M_S2;
use proptest::prelude::*;

const G: f64 = G0_M_S2;

/// Constant thrust, drag off: m0, propellant, ṁ, Isp.
fn drag_free(m0: f64, prop: f64, mdot: f64, isp: f64, dt: f64) -> FlightOutcome {
    let vehicle = Vehicle {
        liftoff_mass_kg: m0,
        drag: DragModel::with_diameter(CdTable::default(), 0.0, 0.5).unwrap(),
    };
    let mut engine = ConstantIspEngine::new(isp, mdot, MinFlow::Ratio(1.0), prop).unwrap();
    let config = FlightConfig {
        dt_s: dt,
        ..FlightConfig::default()
    };
    fly(&vehicle, &mut engine, &StandardAtmosphere::new(), &config).unwrap()
}

/// Tsiolkovsky with gravity loss, and the ballistic coast:
/// v_b = c ln(m0/m_b) − g t_b, h_b = c (t_b + (m_b/ṁ) ln(m_b/m0)) − g t_b²/2, apogee = h_b + v_b²/(2g).
fn closed_form(m0: f64, prop: f64, mdot: f64, isp: f64) -> (f64, f64, f64, f64) {
    let c = isp * G;
    let tb = prop / mdot;
    let mb = m0 - prop;
    let vb = c * (m0 / mb).ln() - G * tb;
    let hb = c * (tb + mb / mdot * (mb / m0).ln()) - 0.5 * G * tb * tb;
    (tb, vb, hb, hb + vb * vb / (2.0 * G))
}

#[test]
fn closed_form_drag_off_constant_thrust() {
    // Appendix A's masses and flow, drag off; burn time 20.500 s is not a multiple of Δt, so the
    // last step is a partial one.
    let (m0, prop, isp) = (2100.0, 1491.0, 260.0);
    let mdot = ConstantIspEngine::max_flow_for_liftoff_acceleration(m0, 78.5, isp);
    let o = drag_free(m0, prop, mdot, isp, 0.01);
    let (tb, vb, hb, apo) = closed_form(m0, prop, mdot, isp);
    let b = o.events.burnout.unwrap();
    println!(
        "closed form: v_b rel err {:.2e}, h_b rel err {:.2e}, apogee rel err {:.2e}",
        b.velocity_m_s / vb - 1.0,
        b.altitude_m / hb - 1.0,
        o.summary.apogee_m / apo - 1.0
    );
    assert!((b.t_s - tb).abs() < 1e-9, "t_b {} vs {tb}", b.t_s);
    assert!(
        (b.velocity_m_s / vb - 1.0).abs() < 1e-6,
        "v_b {} vs {vb}",
        b.velocity_m_s
    );
    assert!(
        (b.altitude_m / hb - 1.0).abs() < 1e-6,
        "h_b {} vs {hb}",
        b.altitude_m
    );
    assert!(
        (o.summary.apogee_m / apo - 1.0).abs() < 1e-6,
        "apogee {} vs {apo}",
        o.summary.apogee_m
    );
    assert!((o.summary.apogee_time_s - (tb + vb / G)).abs() < 1e-6);
    assert!((o.summary.propellant_used_kg - prop).abs() < 1e-9);
    assert!((o.summary.mean_isp_s - isp).abs() < 1e-9);
}

#[test]
fn rk4_error_falls_16x_when_dt_halves() {
    // Large steps so that the truncation error dominates round-off; burn time 24 s is a multiple
    // of every Δt.
    let (m0, prop, mdot, isp) = (2100.0, 1680.0, 70.0, 260.0);
    let (_, vb, _, _) = closed_form(m0, prop, mdot, isp);
    for tab in ["rk4", "rk38"] {
        let err = |dt: f64| {
            let vehicle = Vehicle {
                liftoff_mass_kg: m0,
                drag: DragModel::with_diameter(CdTable::default(), 0.0, 0.5).unwrap(),
            };
            let mut e = ConstantIspEngine::new(isp, mdot, MinFlow::Ratio(1.0), prop).unwrap();
            let cfg = FlightConfig {
                dt_s: dt,
                ..FlightConfig::default()
            };
            let atm = StandardAtmosphere::new();
            let o = if tab == "rk4" {
                fly_with(&vehicle, &mut e, &atm, &cfg, &RK4).unwrap()
            } else {
                fly_with(&vehicle, &mut e, &atm, &cfg, &RK38).unwrap()
            };
            (o.events.burnout.unwrap().velocity_m_s - vb).abs()
        };
        let (e1, e2, e3) = (err(2.0), err(1.0), err(0.5));
        let (r1, r2) = (e1 / e2, e2 / e3);
        println!("{tab}: |v_b error| {e1:.3e} {e2:.3e} {e3:.3e} m/s at dt 2, 1, 0.5 s: ratios {r1:.2} {r2:.2}");
        assert!(
            r1 > 13.0 && r1 < 19.0 && r2 > 13.0 && r2 < 19.0,
            "{tab}: ratios {r1} {r2} ({e1} {e2} {e3})"
        );
    }
}

#[test]
fn energy_conserved_in_drag_free_coast() {
    let o = drag_free(1000.0, 600.0, 40.0, 250.0, 0.01);
    let tb = o.events.burnout.unwrap().t_s;
    let coast: Vec<_> = o.record.samples.iter().filter(|s| s.t_s > tb).collect();
    assert!(coast.len() > 1000);
    let e0 = 0.5 * coast[0].velocity_m_s.powi(2) + G * coast[0].altitude_m;
    for s in coast {
        let e = 0.5 * s.velocity_m_s.powi(2) + G * s.altitude_m;
        // RK4 is exact for a constant acceleration: only round-off (measured ≤ 1.2e-12 over 200 s).
        assert!((e / e0 - 1.0).abs() < 1e-10, "t {}: {e} vs {e0}", s.t_s);
    }
    // Powered: d(½v² + g x)/dt = F v / m, so the rise in specific energy over the burn is ∫F v/m dt.
    let b = o.events.burnout.unwrap();
    let (_, vb, hb, _) = closed_form(1000.0, 600.0, 40.0, 250.0);
    assert!(
        ((0.5 * b.velocity_m_s.powi(2) + G * b.altitude_m) / (0.5 * vb * vb + G * hb) - 1.0).abs()
            < 1e-9
    );
}

/// The paper's Appendix A, law (b): 339.7 km. k_CD was fitted to this (calibrate.rs), so this
/// checks the fit is reproduced: tolerance 1 m (measured residual 0.03 m).
#[test]
fn val_paper_appendix_a_law_b() {
    let o = fly_appendix_a(ControlLaw::B, APPENDIX_A_K_CD, true).unwrap();
    let s = &o.summary;
    assert!(
        (s.apogee_m - PAPER_APOGEE_LAW_B_M).abs() < 1.0,
        "apogee {}",
        s.apogee_m
    );
    // On the singular surface until burn-out: the paper says from 13.88 s; measured 14.48 s.
    let last = s.singular_arcs.last().unwrap();
    assert!(
        (last.end_s - s.burn_time_s).abs() < 1e-9,
        "{last:?} vs burn {}",
        s.burn_time_s
    );
    assert!(
        (last.start_s - 13.88).abs() < 1.0,
        "on surface from {}",
        last.start_s
    );
    assert!((s.propellant_used_kg - 1491.0).abs() < 1e-6);
}

/// The paper's Appendix A, law (a): 310.1 km, the independent check of the drag fit.
/// Measured 312.53 km (+0.78 %); tolerance 1 %. Law (a) stays at full flow throughout (paper:
/// "throttling ratio continued to be 100 %").
#[test]
fn val_paper_appendix_a_law_a() {
    let o = fly_appendix_a(ControlLaw::A, APPENDIX_A_K_CD, true).unwrap();
    let s = &o.summary;
    assert!(
        (s.apogee_m / PAPER_APOGEE_LAW_A_M - 1.0).abs() < 0.01,
        "apogee {}",
        s.apogee_m
    );
    assert_eq!(s.min_throttle_ratio, 1.0);
    assert!(s.singular_arcs.is_empty());
    assert!(s.apogee_m < PAPER_APOGEE_LAW_B_M);
}

/// Numbers this project produced for Appendix A (k_CD fitted), pinned against accidental change.
#[test]
fn regress_appendix_a() {
    let a = fly_appendix_a(ControlLaw::A, APPENDIX_A_K_CD, true)
        .unwrap()
        .summary;
    let b = fly_appendix_a(ControlLaw::B, APPENDIX_A_K_CD, true)
        .unwrap()
        .summary;
    assert!((a.apogee_m - 312_534.0).abs() < 5.0, "{}", a.apogee_m);
    assert!((a.burn_time_s - 20.500).abs() < 1e-3);
    assert_eq!(
        a.surface_reached_s.map(|t| (t * 100.0).round() / 100.0),
        Some(3.34)
    );
    assert_eq!(
        b.surface_reached_s.map(|t| (t * 100.0).round() / 100.0),
        Some(3.34)
    );
    assert!((b.singular_arcs.last().unwrap().start_s - 14.48).abs() < 0.015);
    assert!((b.burn_time_s - 35.19).abs() < 0.01, "{}", b.burn_time_s);
}

#[test]
fn record_is_consistent() {
    let o = fly_appendix_a(ControlLaw::B, APPENDIX_A_K_CD, true).unwrap();
    let r = &o.record.samples;
    assert_eq!(r.last().unwrap().kind, SampleKind::Apogee);
    assert_eq!(
        r.iter().filter(|s| s.kind == SampleKind::Burnout).count(),
        1
    );
    assert!(r.windows(2).all(|w| w[1].t_s >= w[0].t_s));
    for s in r {
        assert!(s.throttle_ratio >= 0.0 && s.throttle_ratio <= 1.0 + 1e-12);
        if s.control_branch != ControlBranch::Coast && s.kind == SampleKind::Step {
            // ṁ_min is recorded where the law needed it; elsewhere it is Eq. 39 at the altitude.
            let min = s
                .min_throttle_ratio
                .unwrap_or_else(|| MinFlow::APPENDIX_A.ratio(s.altitude_m));
            assert!(s.throttle_ratio >= min - 1e-12, "t {}", s.t_s);
        }
    }
    assert!(
        o.summary.steps > 25_000 && o.summary.steps < 35_000,
        "{}",
        o.summary.steps
    );
}

/// A RASP curve of Appendix A's full-thrust burn (tests/data/appendix_a_full_thrust.eng) flies
/// like the constant-Isp engine at full flow (law (a) never throttles). The file's thrust is
/// rounded to 0.1 N, and its propellant is burnt in proportion to impulse: apogee within 0.01 %.
#[test]
fn eng_full_thrust_equals_constant_isp_law_a() {
    let text = include_str!("../../../cases/appendix_a_full_thrust.eng");
    let curve = ThrustCurve::parse_eng(text).unwrap();
    let mut engine = ThrustCurveEngine::new(curve).unwrap();
    let case = appendix_a(ControlLaw::A, APPENDIX_A_K_CD).unwrap();
    let o = fly(
        &case.vehicle,
        &mut engine,
        &StandardAtmosphere::new(),
        &case.config,
    )
    .unwrap();
    let a = fly_appendix_a(ControlLaw::A, APPENDIX_A_K_CD, false).unwrap();
    assert!(
        (o.summary.apogee_m / a.summary.apogee_m - 1.0).abs() < 1e-4,
        "{} vs {}",
        o.summary.apogee_m,
        a.summary.apogee_m
    );
}

#[test]
fn no_lift_off_is_an_error() {
    let vehicle = Vehicle {
        liftoff_mass_kg: 100.0,
        drag: DragModel::with_diameter(CdTable::default(), 1.0, 0.2).unwrap(),
    };
    let mut engine = ConstantIspEngine::new(200.0, 0.3, MinFlow::Ratio(1.0), 10.0).unwrap();
    let e = fly(
        &vehicle,
        &mut engine,
        &StandardAtmosphere::new(),
        &FlightConfig::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("no lift-off"), "{e}");
}

#[test]
fn propellant_heavier_than_vehicle_is_an_error() {
    let vehicle = Vehicle {
        liftoff_mass_kg: 100.0,
        drag: DragModel::with_diameter(CdTable::default(), 1.0, 0.2).unwrap(),
    };
    let mut engine = ConstantIspEngine::new(200.0, 10.0, MinFlow::Ratio(1.0), 100.0).unwrap();
    let e = fly(
        &vehicle,
        &mut engine,
        &StandardAtmosphere::new(),
        &FlightConfig::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("engine.propellant_mass"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// No panic and no NaN over wide inputs: every outcome is Ok with finite numbers, or an error.
    #[test]
    fn no_nan_no_panic(
        m0 in 1.0f64..1.0e5,
        final_fraction in 0.02f64..0.99,
        isp in 20.0f64..500.0,
        accel in -5.0f64..300.0,
        min_ratio in 0.0f64..1.0,
        diameter in 0.01f64..5.0,
        k_cd in 0.0f64..5.0,
        law_b in proptest::bool::ANY,
        dt in 0.02f64..0.5,
    ) {
        let vehicle = Vehicle {
            liftoff_mass_kg: m0,
            drag: DragModel::with_diameter(CdTable::default(), k_cd, diameter).unwrap(),
        };
        let mdot = ConstantIspEngine::max_flow_for_liftoff_acceleration(m0, accel, isp);
        let Ok(mut engine) = ConstantIspEngine::new(isp, mdot, MinFlow::Ratio(min_ratio), m0 * (1.0 - final_fraction)) else {
            return Ok(());
        };
        let cfg = FlightConfig {
            dt_s: dt,
            law: if law_b { ControlLaw::B } else { ControlLaw::A },
            ..FlightConfig::default()
        };
        if let Ok(o) = fly(&vehicle, &mut engine, &StandardAtmosphere::new(), &cfg) {
            let s = &o.summary;
            for q in [s.apogee_m, s.apogee_time_s, s.burn_time_s, s.max_velocity_m_s, s.max_acceleration_m_s2,
                      s.max_dynamic_pressure_pa, s.mean_isp_s, s.total_impulse_n_s, s.min_throttle_ratio] {
                prop_assert!(q.is_finite());
            }
            for r in &o.record.samples {
                for q in [r.altitude_m, r.velocity_m_s, r.acceleration_m_s2, r.mass_kg, r.thrust_n, r.drag_n, r.switching_f, r.throttle_ratio] {
                    prop_assert!(q.is_finite());
                }
            }
            prop_assert!(s.apogee_m >= 0.0);
        }
    }
}

/// Lift-off inside a step: F/W < 1 at ignition, the held thrust lifts the vehicle once the mass
/// falls to m* = F/g (t* = (m0 − m*)/ṁ, not on the 10 ms grid). With drag off the flight after
/// t* is the closed form from m* at rest; the pad used to hold the vehicle to the next step.
#[test]
fn regress_liftoff_inside_the_step_drag_off() {
    let (m0, prop, mdot, isp) = (50.0, 20.0, 0.23, 200.0);
    let thrust = mdot * isp * G;
    let m_star = thrust / G;
    let t_star = (m0 - m_star) / mdot;
    assert!(
        (t_star / 0.01).fract() > 0.1,
        "t* = {t_star} must fall inside a step"
    );
    let o = drag_free(m0, prop, mdot, isp, 0.01);
    let lift = o.events.liftoff_s.unwrap();
    assert!((lift - t_star).abs() < 1e-9, "lift-off {lift} vs {t_star}");
    let (tb, _vb, _hb, apo) = closed_form(m_star, m_star - (m0 - prop), mdot, isp);
    assert!((o.events.burnout.unwrap().t_s - (t_star + tb)).abs() < 1e-9);
    let err = o.summary.apogee_m / apo - 1.0;
    println!("lift-off inside the step: apogee rel err {err:.2e}");
    assert!(err.abs() < 1e-9, "apogee {} vs {apo}", o.summary.apogee_m);
}

/// A flight refuses a bad setting with its case-file path, by the same checks a case file's
/// `[simulation]` and `[throttle]` get (`SimulationSettings::check`, `ThrottleSettings::check`),
/// and the default settings are the paper's.
#[test]
fn a_bad_setting_names_its_case_file_path() {
    use hyflight_flight::control::ThrottleSettings;
    use hyflight_flight::flight::SimulationSettings;
    let refused = |config: FlightConfig| {
        let mut c = appendix_a(ControlLaw::B, APPENDIX_A_K_CD).unwrap();
        fly(
            &c.vehicle,
            &mut c.engine,
            &StandardAtmosphere::new(),
            &config,
        )
        .unwrap_err()
        .to_string()
    };
    let d = FlightConfig::default();
    assert_eq!((d.dt_s, d.max_time_s, d.delta), (0.01, 3600.0, 1e-3));
    assert_eq!(
        refused(FlightConfig { dt_s: 0.0, ..d }),
        "simulation.dt = 0 s is out of range: must be > 0"
    );
    assert_eq!(
        refused(FlightConfig { dt_s: 1e-5, ..d }),
        "simulation.dt = 0.00001 s is out of range: must be >= simulation.max_time / 2e7 = \
         1.8e-4 s (at most 2e7 steps a flight)"
    );
    assert_eq!(
        refused(FlightConfig { delta: -1.0, ..d }),
        "throttle.delta = -1 is out of range: must be > 0"
    );
    let s = SimulationSettings {
        dt_s: 2.0,
        max_time_s: 1.0,
        ..SimulationSettings::default()
    };
    assert_eq!(
        s.check().unwrap_err().message_in("simulation."),
        "2 s is out of range: must be <= simulation.max_time = 1 s"
    );
    let t = ThrottleSettings {
        delta: f64::NAN,
        ..ThrottleSettings::default()
    };
    assert_eq!(t.check().unwrap_err().field, "delta");
}

/// The observed flight hands over the whole record exactly once, in order, in pieces of at most
/// `OBSERVE_EVERY` samples, and flies the same flight as `fly`, bit for bit.
#[test]
fn observed_flight_sees_the_record_once_and_flies_the_same() {
    use hyflight_flight::flight::{fly_observed, OBSERVE_EVERY};
    let atm = StandardAtmosphere::new();
    let case = appendix_a(ControlLaw::B, APPENDIX_A_K_CD).unwrap();
    let plain = fly(&case.vehicle, &mut case.engine.clone(), &atm, &case.config).unwrap();
    let mut seen = Vec::new();
    let mut calls = 0;
    let observed = fly_observed(
        &case.vehicle,
        &mut case.engine.clone(),
        &atm,
        &case.config,
        |s: &[hyflight_flight::record::Sample]| {
            assert!(!s.is_empty() && s.len() <= OBSERVE_EVERY + 3, "{}", s.len());
            seen.extend_from_slice(s);
            calls += 1;
        },
    )
    .unwrap();
    assert_eq!(observed.record, plain.record);
    assert_eq!(observed.summary, plain.summary);
    assert_eq!(seen, plain.record.samples);
    assert!(
        calls >= plain.record.samples.len() / OBSERVE_EVERY,
        "{calls} calls"
    );
    // Unrecorded: nothing to observe.
    let mut unrecorded = case.config;
    unrecorded.record = false;
    let mut n = 0;
    fly_observed(
        &case.vehicle,
        &mut case.engine.clone(),
        &atm,
        &unrecorded,
        |s: &[hyflight_flight::record::Sample]| n += s.len(),
    )
    .unwrap();
    assert_eq!(n, 0);
}
