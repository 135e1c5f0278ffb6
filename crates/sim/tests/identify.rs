//! Identification (`hyflight_sim::identify`): synthetic fits that must recover the values a flight
//! was made with, the errors of a bad fit file, and the held-out report. The truths are flights
//! this project makes itself (`regress_*`).

use hyflight_sim::campaign::Campaign;
use hyflight_sim::identify::{Identification, IdentifiedValues, Role, Target};
use hyflight_sim::Scenario;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh folder for this test's fit and case files.
fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hyflight-identify-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const APPENDIX_A: &str = r#"
name = "appendix_a_like"
[vehicle]
gross_mass = "2100 kg"
final_mass = "609 kg"
diameter = "656 mm"
[engine]
type = "constant_isp"
isp = "260 s"
liftoff_acceleration = "78.5 m/s2"
[engine.min_flow]
type = "linear_altitude"
intercept = 0.4966
slope_per_km = -3.471e-2
ceiling = "14.31 km"
[drag]
k_cd = 0.77
[throttle]
law = "b"
"#;

const HYBRID_2100: &str = r#"
name = "m2100_of1.9_controlled"
[engine]
type = "hybrid"
gross_mass = "2100 kg"
of = 1.9
control = "controlled"
"#;

/// Fly a constant-Isp rocket with k_CD = 0.9 and Isp = 250 s, then fit both back from its
/// apogee and burn time (two parameters, two facts: Levenberg–Marquardt).
#[test]
fn regress_identify_recovers_k_cd_and_isp_from_apogee_and_burn_time() {
    let d = tmpdir("kcd");
    std::fs::write(d.join("rocket.toml"), APPENDIX_A).unwrap();
    let truth = Scenario::from_toml_str(APPENDIX_A, &d)
        .unwrap()
        .with_values(&[("drag.k_cd", 0.9), ("engine.isp", 250.0)])
        .unwrap()
        .fly()
        .unwrap();
    let (apogee, burn) = (truth.summary().apogee_m, truth.summary().burn_time_s);
    let fit = format!(
        r#"
name = "kcd_isp"
[[parameter]]
name = "k_cd"
path = "drag.k_cd"
start = 0.7
min = 0.4
max = 1.2
step = 0.002
[[parameter]]
name = "isp"
path = "engine.isp"
start = 265.0
min = 200.0
max = 300.0
step = 0.2
[[fact]]
name = "apogee"
case = "rocket.toml"
quantity = "apogee_m"
target = {apogee}
sd = 10.0
[[fact]]
name = "burn"
case = "rocket.toml"
quantity = "burn_time_s"
target = {burn}
sd = 0.01
"#
    );
    let r = Identification::from_toml_str(&fit, &d)
        .unwrap()
        .run()
        .unwrap();
    assert_eq!(r.method, "Levenberg-Marquardt");
    let (k, isp) = (r.value("k_cd").unwrap(), r.value("isp").unwrap());
    assert!((k - 0.9).abs() < 0.01, "k_cd {k} (truth 0.9): {r:#?}");
    assert!((isp - 250.0).abs() < 0.5, "isp {isp} (truth 250): {r:#?}");
    // Both facts met to well within their sd, and standard errors were computed (all facts have sd).
    for f in &r.facts {
        assert!(f.in_sd.unwrap().abs() < 1.0, "{f:#?}");
    }
    for p in &r.parameters {
        let se = p.standard_error.expect("sd given: a standard error");
        assert!(se > 0.0 && se < 0.05 * p.value, "{p:#?}");
    }
    // The apogee falls with drag: a negative elasticity.
    assert!(r.fact("apogee").unwrap().sensitivity[0] < 0.0);
}

/// Fly the 2100 kg rocket with a0 = 0.100 mm/s, then fit a0 back from its apogee alone (one
/// parameter, one fact: the bracketed root); a held-out fact (the burn time) is predicted and
/// matches the truth flight's.
#[test]
fn regress_identify_recovers_a0_from_the_apogee_and_predicts_held_out() {
    let d = tmpdir("a0");
    std::fs::write(d.join("rocket.toml"), HYBRID_2100).unwrap();
    let a0_true = 0.100;
    let truth = Scenario::from_toml_str(HYBRID_2100, &d)
        .unwrap()
        .with_values(&[("engine.regression.a0", a0_true)])
        .unwrap()
        .fly()
        .unwrap();
    let m = truth.hybrid().unwrap().metrics;
    let fit = format!(
        r#"
name = "a0_from_apogee"
[[parameter]]
name = "a0"
path = "engine.regression.a0"
start = 0.10861
min = 0.08
max = 0.13
step = 0.0005
[[fact]]
name = "apogee"
case = "rocket.toml"
quantity = "apogee_m"
target = {}
sd = 1.0
[[fact]]
name = "burn"
case = "rocket.toml"
quantity = "burn_time_s"
target = {}
role = "held_out"
[[fact]]
name = "aspect"
case = "rocket.toml"
quantity = "sizing.aspect_ratio"
paper = "sizing.aspect_ratio"
role = "held_out"
"#,
        m.apogee_m, m.burn_time_s
    );
    let r = Identification::from_toml_str(&fit, &d)
        .unwrap()
        .run()
        .unwrap();
    assert_eq!(r.method, "bracketed root (Illinois)");
    let a0 = r.value("a0").unwrap();
    assert!(
        (a0 - a0_true).abs() < 2e-3 * a0_true,
        "a0 {a0} (truth {a0_true})"
    );
    let burn = r.fact("burn").unwrap();
    assert_eq!(burn.role, Role::HeldOut);
    assert!(
        (burn.value - m.burn_time_s).abs() < 0.05,
        "{} vs {} (a0 {a0}, d burn/d a0 {:?})",
        burn.value,
        m.burn_time_s,
        burn.derivative
    );
    assert_eq!(r.held_out().count(), 2);
    // A range target: the deviation is the distance outside it (or 0 inside).
    let ar = r.fact("aspect").unwrap();
    let Target::Range(lo, hi) = ar.target else {
        panic!("{:?}", ar.target)
    };
    let outside = if ar.value < lo {
        ar.value - lo
    } else if ar.value > hi {
        ar.value - hi
    } else {
        0.0
    };
    assert_eq!(ar.deviation, outside);
    // An sd of 1 m on the apogee: a standard error on a0 that covers the truth.
    let se = r.parameters[0].standard_error.unwrap();
    assert!(
        se > 0.0 && (a0 - a0_true).abs() < 3.0 * se + 1e-9,
        "{a0} ± {se}"
    );
}

fn fit_error(fit: &str, case: &str) -> String {
    let d = tmpdir(&format!("err{}", fit.len()));
    std::fs::write(d.join("rocket.toml"), case).unwrap();
    match Identification::from_toml_str(fit, &d) {
        Ok(id) => id.run().map(|_| ()).unwrap_err().chain(),
        Err(e) => e.chain(),
    }
}

const PARAM: &str = r#"
name = "e"
[[parameter]]
name = "k"
path = "drag.k_cd"
start = 0.8
min = 0.5
max = 1.0
"#;

#[test]
fn identify_errors_name_the_path_the_quantity_and_missing_facts() {
    let fact = r#"
[[fact]]
name = "apogee"
case = "rocket.toml"
quantity = "apogee_m"
target = 3e5
sd = 100.0
"#;
    // An unknown path: named, with the case file.
    let e = fit_error(
        &(PARAM.replace("drag.k_cd", "drag.k_cdd") + fact),
        APPENDIX_A,
    );
    assert!(e.contains("drag.k_cdd") && e.contains("rocket.toml"), "{e}");
    // An unknown quantity: named, with the known ones listed.
    let e = fit_error(
        &(PARAM.to_string() + &fact.replace("apogee_m", "apogee_km")),
        APPENDIX_A,
    );
    assert!(
        e.contains("unknown quantity 'apogee_km'") && e.contains("apogee_m"),
        "{e}"
    );
    // No facts, or only held-out ones.
    let e = fit_error(PARAM, APPENDIX_A);
    assert!(e.contains("at least one [[fact]]"), "{e}");
    let e = fit_error(
        &(PARAM.to_string() + &fact.replace("sd = 100.0", "role = \"held_out\"")),
        APPENDIX_A,
    );
    assert!(e.contains("at least one [[fact]]"), "{e}");
    // No parameters.
    let e = fit_error(&format!("name = \"e\"\n{fact}"), APPENDIX_A);
    assert!(e.contains("at least one [[parameter]]"), "{e}");
    // A paper key that does not exist, and a start outside the bounds.
    let e = fit_error(
        &(PARAM.to_string() + &fact.replace("target = 3e5", "paper = \"no.such.key\"")),
        APPENDIX_A,
    );
    assert!(e.contains("no.such.key"), "{e}");
    let e = fit_error(
        &(PARAM.replace("start = 0.8", "start = 1.5") + fact),
        APPENDIX_A,
    );
    assert!(e.contains("start in [min, max]"), "{e}");
    // A fitted fact cannot have a range target.
    let e = fit_error(
        &(PARAM.to_string() + &fact.replace("target = 3e5", "paper = \"sizing.aspect_ratio\"")),
        APPENDIX_A,
    );
    assert!(
        e.contains("end = \\\"low\\\"") || e.contains("end = \"low\""),
        "{e}"
    );
}

/// The Eq. 39 quantities of the Appendix A flight, whose ṁ_min *is* Eq. 39: the flight's slope
/// and Eq. 39's at the same steps are the same number, their ratio 1.
#[test]
fn min_flow_slope_of_eq39_itself_is_level_one() {
    let d = tmpdir("eq39");
    let f = Scenario::from_toml_str(APPENDIX_A, &d)
        .unwrap()
        .fly()
        .unwrap();
    let (model, eq39) = hyflight_sim::identify::min_flow_slopes(&f).unwrap();
    assert!(
        model > 0.0 && (model / eq39 - 1.0).abs() < 1e-12,
        "{model} {eq39}"
    );
    // Eq. 39 per kPa over a flight: between its sea-level 0.0049 and its 10 km 0.0056.
    assert!(model > 0.003 && model < 0.008, "{model}");
}

/// The identified campaign reads cases/identify/paper_identified.toml and sets φ_in, the wax
/// density and k_CD in every case; an unknown path is refused by name.
#[test]
fn identified_campaign_uses_the_stored_values() {
    let text =
        std::fs::read_to_string(root().join("cases/identify/paper_identified.toml")).unwrap();
    let v = IdentifiedValues::from_toml_str(&text).unwrap();
    assert!(v
        .command
        .starts_with("hyflight identify cases/identify/paper.toml"));
    let phi = v.get("engine.sizing.phi_in").unwrap();
    let rho = v.get("engine.sizing.fuel_density").unwrap();
    // The identification's own claims (docs/fidelity.md): a wider throat, a lighter wax.
    assert!(phi > 1.5 && phi < 1.95, "{phi}");
    assert!(rho > 700.0 && rho < 820.0, "{rho}");
    // The alternative reading is stored too: a larger separation constant than Kalt & Badal's.
    let alt = IdentifiedValues::paper_separation().unwrap();
    let sep = alt.get("engine.separation.coefficient").unwrap();
    assert!(sep > 2.0 / 3.0 && sep < 1.0, "{sep}");
    // The wax density does not see the throat or C: the same value from both fits.
    let rho_alt = alt.get("engine.sizing.fuel_density").unwrap();
    assert!((rho_alt - rho).abs() < 1e-6 * rho, "{rho_alt} vs {rho}");
    let c = Campaign::identified().unwrap();
    assert_eq!(c.cases.len(), 36);
    assert!(c
        .cases
        .iter()
        .all(|k| k.sizing.phi_in == phi && k.sizing.fuel_density_kg_m3 == rho));
    assert_ne!(c.sha256(), Campaign::paper().sha256());
    let e = Campaign::paper()
        .with_values(&[("engine.sizing.swirl", 8.0)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("engine.sizing.swirl"), "{e}");
    let e = Campaign::paper()
        .with_values(&[("engine.sizing.phi_in", 0.5)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("> 1"), "{e}");
}

/// The fit files of cases/identify load (every path settable in every listed case, every paper
/// key known).
#[test]
fn paper_fit_files_load() {
    for f in [
        "paper.toml",
        "paper_separation.toml",
        "example_a0_from_burn_time.toml",
    ] {
        let id = Identification::load(root().join("cases/identify").join(f))
            .unwrap_or_else(|e| panic!("{f}: {}", e.chain()));
        assert!(!id.name().is_empty());
    }
}

/// `engine.separation.coefficient` C: where the rocket flies at ṁ_min, its nozzle sits on the
/// criterion p_e/p_a = C (p_c/p_a)^(−0.2) with *that* C (the exact rewrite of
/// crates/flight/src/hybrid.rs), and a larger C raises ṁ_min.
#[test]
fn separation_coefficient_sets_the_flown_min_flow_limit() {
    use hyflight_flight::control::ControlBranch;
    let d = tmpdir("sep");
    let c = 0.8;
    let base = Scenario::from_toml_str(HYBRID_2100, &d).unwrap();
    let f = base
        .with_values(&[("engine.separation.coefficient", c)])
        .unwrap()
        .fly()
        .unwrap();
    let h = f.hybrid().unwrap();
    let dt = h.case.config.dt_s;
    let mut checked = 0;
    for s in &h.outcome.record.samples {
        let (Some(m), Some(r)) = (&s.engine, s.min_throttle_ratio) else {
            continue;
        };
        let at_min = matches!(
            s.control_branch,
            ControlBranch::BelowSurface | ControlBranch::SurfaceBelowMin
        );
        if !at_min || r >= 1.0 || m.burn_duration_s < dt || m.ambient_pressure_pa <= 0.0 {
            continue;
        }
        let pa = m.ambient_pressure_pa;
        let limit = c * (m.pc_pa / pa).powf(-0.2);
        assert!(
            ((m.pe_pa / pa) / limit - 1.0).abs() < 1e-6,
            "t = {} s: p_e/p_a = {}, C (p_c/p_a)^-0.2 = {limit}",
            s.t_s,
            m.pe_pa / pa
        );
        checked += 1;
    }
    assert!(checked > 10, "only {checked} steps at ṁ_min");
    let (model_c, _) = hyflight_sim::identify::min_flow_slopes(&f).unwrap();
    let (model_kb, _) = hyflight_sim::identify::min_flow_slopes(&base.fly().unwrap()).unwrap();
    // ṁ_min ∝ C^(1/1.2) at a given p_a: (0.8 / (2/3))^(1/1.2) = 1.164.
    let ratio = model_c / model_kb;
    assert!(ratio > 1.10 && ratio < 1.23, "{ratio}");
}
