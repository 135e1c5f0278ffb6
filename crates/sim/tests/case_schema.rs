//! The hybrid engine's model tables (`[engine.sizing]`, `[engine.regression]`, `[engine.cstar]`,
//! `[engine.erosion]`, `[engine.search]`, `[engine.separation]`) are the model types themselves:
//! the defaults a generated case file documents are the types' `Default`s, each bad value is
//! refused by the model's one check with the file and the TOML path, unknown keys stay errors.

use hyflight_sim::case::CaseEngine;
use hyflight_sim::Scenario;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn paper_case() -> String {
    std::fs::read_to_string(root().join("cases/paper/m233_of1.9_controlled.toml")).unwrap()
}

/// The generated case with its commented-out model tables written out (`# [engine.x]` and
/// `# key = value` lines between "# Sizing" and "# [drag]" uncommented).
fn written_out(text: &str) -> String {
    let mut inside = false;
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with("# Sizing") {
            inside = true;
        } else if line.starts_with("# [drag]") {
            inside = false;
        }
        let l = match line.strip_prefix("# ") {
            Some(rest) if inside && (rest.starts_with('[') || rest.contains(" = ")) => rest,
            _ => line,
        };
        out.push_str(l);
        out.push('\n');
    }
    out
}

fn hybrid(text: &str) -> hyflight_flight::hybrid::flight::HybridCase {
    let s = Scenario::from_toml_str(text, root()).unwrap();
    match &s.case().engine {
        CaseEngine::Hybrid(h) => (**h).clone(),
        _ => panic!("not a hybrid case"),
    }
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hyflight-schema-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Load `text` from a file (so that the error names it) and return the error's message.
fn load_error(name: &str, text: &str) -> (String, PathBuf) {
    let p = scratch(name).join("case.toml");
    std::fs::write(&p, text).unwrap();
    match Scenario::load(&p) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => (hyflight_sim::error_chain(&e), p),
    }
}

#[test]
fn the_documented_defaults_are_the_model_defaults() {
    let text = paper_case();
    // The file quotes a0 to 5 digits; the default is exp(−2.22) to the last digit.
    let full = written_out(&text).replace("a0 = 0.10861", "a0 = 0.10860910882495796");
    assert!(full.contains("\n[engine.erosion]"), "{full}");
    assert_eq!(hybrid(&text), hybrid(&full));
}

#[test]
fn a_changed_default_reaches_the_model_in_si() {
    let text = paper_case().replace(
        "control = \"controlled\"\n",
        "control = \"controlled\"\n[engine.sizing]\ngo_max = \"35 g/cm2s\"\nphi_in = 2.5\n\
         [engine.regression]\na0 = 0.2\n[engine.cstar]\ntau_i = \"20 ms\"\n\
         [engine.erosion]\nwall_temperature = 2500\n[engine.separation]\ncoefficient = 0.5\n",
    );
    let h = hybrid(&text);
    assert_eq!(h.sizing.go_max_kg_m2_s, 350.0);
    assert_eq!(h.sizing.phi_in, 2.5);
    assert_eq!(h.sizing.gross_mass_kg, 233.0);
    assert_eq!(h.sizing.regression.a0_si, 0.2 * 1e-3);
    assert_eq!(h.models.cstar.tau_i_s, 20.0 * 1e-3);
    assert_eq!(h.models.erosion.wall_temperature_k, 2500.0);
    assert_eq!(h.models.separation_coefficient, 0.5);
    assert_eq!(
        h.sizing.fuel_density_kg_m3, 900.0,
        "an absent key keeps its default"
    );
}

#[test]
fn a_bad_value_names_the_file_and_the_toml_path() {
    let with = |table: &str| {
        paper_case().replace(
            "control = \"controlled\"\n",
            &format!("control = \"controlled\"\n{table}\n"),
        )
    };
    let (e, p) = load_error("phi_in", &with("[engine.sizing]\nphi_in = 0.5"));
    assert_eq!(
        e,
        format!(
            "engine.sizing.phi_in in {}: 0.5 is out of range: must be > 1 (the port must be \
             wider than the throat)",
            p.display()
        )
    );
    let (e, _) = load_error("guess", &with("[engine.search]\nmin = 1.0\nguess = 0.5"));
    assert!(
        e.contains("engine.search.guess")
            && e.contains("[engine.search.min, engine.search.max] = [1, 20]"),
        "{e}"
    );
    let (e, _) = load_error("n1", &with("[engine.regression]\nn1 = 1.5"));
    assert!(
        e.contains("engine.regression.n1") && e.contains("(0, 1)"),
        "{e}"
    );
    let (e, _) = load_error(
        "density",
        &with("[engine.erosion]\ngraphite_density = \"-1 g/cm3\""),
    );
    assert!(
        e.contains("engine.erosion.graphite_density") && e.contains("-1000 kg/m3"),
        "{e}"
    );
    let (e, _) = load_error("sep", &with("[engine.separation]\ncoefficient = 1.0"));
    assert!(
        e.contains("engine.separation.coefficient") && e.contains("Kalt"),
        "{e}"
    );
}

#[test]
fn a_wrong_unit_or_an_unknown_key_in_a_model_table_names_the_key_and_line() {
    let with = |table: &str| {
        paper_case().replace(
            "control = \"controlled\"\n",
            &format!("control = \"controlled\"\n{table}\n"),
        )
    };
    let (e, _) = load_error("unit", &with("[engine.sizing]\ngo_max = \"350 mm\""));
    assert!(
        e.contains("go_max")
            && e.contains("unit 'mm' is not a unit of MassFlux")
            && e.contains("line"),
        "{e}"
    );
    let (e, _) = load_error("unknown", &with("[engine.cstar]\nk_barr = 20.0"));
    assert!(e.contains("k_barr") && e.contains("line"), "{e}");
    // Fields the table does not own are not keys of it.
    let (e, _) = load_error("skipped", &with("[engine.sizing]\ngross_mass_kg = 100.0"));
    assert!(e.contains("gross_mass_kg"), "{e}");
    let (e, _) = load_error("kinetics", &with("[engine.erosion]\nkinetics = 1.0"));
    assert!(e.contains("kinetics"), "{e}");
}

/// `[simulation]` and `[throttle]` are the flight crate's `SimulationSettings` and
/// `ThrottleSettings`: their defaults are the flight's defaults, their units convert to SI, and
/// their one check refuses a bad value with the file and the TOML path.
#[test]
fn simulation_and_throttle_are_the_flight_settings() {
    use hyflight_flight::control::{ControlLaw, ThrottleSettings};
    use hyflight_flight::flight::{FlightConfig, SimulationSettings};
    use hyflight_flight::gravity::Gravity;
    let bare = paper_case()
        .split("\n[throttle]")
        .next()
        .unwrap()
        .to_string();
    let s = Scenario::from_toml_str(&bare, root()).unwrap();
    assert_eq!(s.case().config, FlightConfig::default());
    assert_eq!(
        FlightConfig::from_settings(&SimulationSettings::default(), &ThrottleSettings::default()),
        FlightConfig::default()
    );
    let text = format!(
        "{bare}\n[throttle]\nlaw = \"a\"\ndelta = 2e-3\n[simulation]\ndt = \"5 ms\"\n\
         max_time = \"2 min\"\ngravity = \"inverse_square\"\n"
    );
    let c = Scenario::from_toml_str(&text, root())
        .unwrap()
        .case()
        .config;
    assert_eq!((c.law, c.delta), (ControlLaw::A, 2e-3));
    assert_eq!((c.dt_s, c.max_time_s), (5e-3, 120.0));
    assert_eq!(c.gravity, Gravity::us1976_inverse_square());

    let (e, p) = load_error("dt", &format!("{bare}\n[simulation]\ndt = \"0 ms\"\n"));
    assert_eq!(
        e,
        format!(
            "simulation.dt in {}: 0 s is out of range: must be > 0",
            p.display()
        )
    );
    let (e, p) = load_error(
        "dt_max",
        &format!("{bare}\n[simulation]\ndt = \"2 s\"\nmax_time = \"1 s\"\n"),
    );
    assert_eq!(
        e,
        format!(
            "simulation.dt in {}: 2 s is out of range: must be <= simulation.max_time = 1 s",
            p.display()
        )
    );
    let (e, p) = load_error("delta", &format!("{bare}\n[throttle]\ndelta = -1.0\n"));
    assert_eq!(
        e,
        format!(
            "throttle.delta in {}: -1 is out of range: must be > 0",
            p.display()
        )
    );
}

/// A serde error (a wrong unit, an unknown key, an unknown name) names the file and the dotted
/// TOML path of the field, and keeps toml's line and caret.
#[test]
fn a_serde_error_names_the_file_and_the_toml_path() {
    let with = |table: &str| {
        paper_case().replace(
            "control = \"controlled\"\n",
            &format!("control = \"controlled\"\n{table}\n"),
        )
    };
    let (e, p) = load_error("unit_path", &with("[engine.sizing]\ngo_max = \"350 mm\""));
    let head = format!(
        "engine.sizing.go_max in {}: TOML parse error at line",
        p.display()
    );
    assert!(e.starts_with(&head), "{e}");
    assert!(e.contains("unit 'mm' is not a unit of MassFlux"), "{e}");
    let (e, _) = load_error("key_path", &with("[engine.cstar]\nk_barr = 20.0"));
    assert!(e.starts_with("engine.cstar.k_barr in "), "{e}");
    let bare = paper_case()
        .split("\n[throttle]")
        .next()
        .unwrap()
        .to_string();
    let (e, _) = load_error("dt_unit", &format!("{bare}\n[simulation]\ndt = \"5 kg\"\n"));
    assert!(
        e.starts_with("simulation.dt in ") && e.contains("unit 'kg' is not a unit of Time"),
        "{e}"
    );
    let (e, _) = load_error(
        "gravity",
        &format!("{bare}\n[simulation]\ngravity = \"flat\"\n"),
    );
    assert!(
        e.starts_with("simulation.gravity in ") && e.contains("'flat' is not a gravity model"),
        "{e}"
    );
    let (e, _) = load_error("law", &format!("{bare}\n[throttle]\nlaw = \"c\"\n"));
    assert!(e.starts_with("throttle.law in "), "{e}");
    let (e, _) = load_error("k_cd", &format!("{bare}\n[drag]\nk_cd = -1.0\n"));
    assert!(
        e.starts_with("drag.k_cd in ") && e.ends_with("-1 is out of range: must be >= 0"),
        "{e}"
    );
    // The drag module's table checks, said of the file's field.
    let (e, _) = load_error(
        "mach",
        &format!("{bare}\n[drag]\nmach = [0.0, 1.0, 0.8]\ncd = [0.3, 0.5, 0.4]\n"),
    );
    assert!(
        e.starts_with("drag.mach[2] in ") && e.contains("strictly increasing"),
        "{e}"
    );
}

/// `[engine.min_flow]` is the flight crate's `MinFlow` itself: the keys of each `type`, the unit of
/// `ceiling`, and `MinFlow::check`'s ranges, each error with the file and the TOML path.
#[test]
fn min_flow_is_the_flight_crate_model() {
    let appendix_a = std::fs::read_to_string(root().join("cases/appendix_a.toml")).unwrap();
    let s = Scenario::from_toml_str(&appendix_a, root()).unwrap();
    match &s.case().engine {
        CaseEngine::ConstantIsp(e) => {
            // Eq. 39 in SI: the ceiling read from "14.31 km".
            let f = hyflight_flight::engine::MinFlow::APPENDIX_A;
            for x in [0.0, 5_000.0, 14_000.0, 14_310.0, 20_000.0] {
                let q = hyflight_flight::engine::EngineQuery {
                    t_s: 0.0,
                    altitude_m: x,
                    velocity_m_s: 0.0,
                    mass_kg: 2100.0,
                    ambient_pressure_pa: 101_325.0,
                    dt_s: 0.01,
                };
                use hyflight_flight::engine::Engine;
                let r = e.min_flow(&q).unwrap() / e.max_flow(&q).unwrap();
                assert!((r - f.ratio(x)).abs() < 1e-12, "{x}: {r} vs {}", f.ratio(x));
            }
        }
        _ => panic!("appendix_a is a constant_isp case"),
    }
    let table = |body: &str| {
        let head = appendix_a.split("[engine.min_flow]").next().unwrap();
        let tail = &appendix_a[appendix_a.find("[drag]").unwrap()..];
        format!("{head}[engine.min_flow]\n{body}\n\n{tail}")
    };
    for (name, body, wanted) in [
        (
            "mf_missing",
            "type = \"linear_altitude\"\nintercept = 0.5\nceiling = \"14 km\"",
            &[
                "engine.min_flow",
                "`slope_per_km` is required with type = \"linear_altitude\"",
            ][..],
        ),
        (
            "mf_foreign",
            "type = \"ratio\"\nratio = 0.2\nceiling = \"14 km\"",
            &[
                "engine.min_flow",
                "`ceiling` is not a key of type = \"ratio\"",
            ],
        ),
        (
            "mf_type",
            "type = \"quadratic\"\nratio = 0.2",
            &["engine.min_flow", "type 'quadratic' is not one of"],
        ),
        (
            "mf_unit",
            "type = \"linear_altitude\"\nintercept = 0.5\nslope_per_km = -0.03\nceiling = \"14 s\"",
            &["engine.min_flow.ceiling", "not a unit of Length"],
        ),
        (
            "mf_range",
            "type = \"ratio\"\nratio = 1.5",
            &[
                "engine.min_flow.ratio",
                "1.5 is out of range: must be in [0, 1]",
            ],
        ),
        (
            "mf_slope",
            "type = \"linear_altitude\"\nintercept = 0.5\nslope_per_km = 0.03\nceiling = \"14 km\"",
            &["engine.min_flow.slope_per_km", "must be <= 0"],
        ),
        (
            "mf_unknown",
            "type = \"ratio\"\nratio = 0.2\nratoi = 0.3",
            &["engine.min_flow", "ratoi"],
        ),
    ] {
        let (msg, path) = load_error(name, &table(body));
        assert!(msg.contains(&*path.to_string_lossy()), "{name}: {msg}");
        for w in wanted {
            assert!(msg.contains(w), "{name}: '{w}' not in: {msg}");
        }
    }
}
