//! `hyflight design`, `hyflight atmosphere` and `hyflight simulate`: the paper's Appendix A through
//! the case files, the RASP route, and bad input (clear error naming the field, non-zero exit).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_hyflight")
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "hyflight-flight-test-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    Command::new(exe()).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn simulate(case: &Path, name: &str) -> (PathBuf, serde_json::Value) {
    let out = scratch(name);
    let o = run(&[
        "simulate",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["trajectory.csv", "summary.json", "flight.png", "flight.svg"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let s =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    (out, s)
}

/// cases/appendix_a.toml reproduces the paper's law-(b) apogee 339.7 km (k_CD fitted to it; 1 m).
#[test]
fn val_paper_appendix_a_law_b_case_file() {
    let (out, s) = simulate(&repo().join("cases/appendix_a.toml"), "law_b");
    let apogee = s["summary"]["apogee_m"].as_f64().unwrap();
    assert!((apogee - 339_700.0).abs() < 1.0, "{apogee}");
    assert_eq!(s["metadata"]["law"], "b");
    assert_eq!(s["metadata"]["engine"], "constant_isp");
    assert!(
        s["metrics"].is_null(),
        "no hybrid metrics for a constant-Isp engine"
    );
    assert_eq!(s["metadata"]["case_sha256"].as_str().unwrap().len(), 64);
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert!(
        !csv.to_ascii_lowercase().contains("nan") && !csv.contains("inf"),
        "non-finite text in trajectory.csv"
    );
    let header = csv.lines().next().unwrap();
    for col in [
        "time_s",
        "altitude_m",
        "velocity_m_s",
        "acceleration_m_s2",
        "mass_kg",
        "mdot_kg_s",
        "throttle_ratio",
        "thrust_n",
        "drag_n",
        "mach",
        "switching_f",
        "control_branch",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "column {col} missing in {header}"
        );
    }
    assert!(csv.lines().count() > 25_000);
}

/// cases/appendix_a_law_a.toml: the paper's 310.1 km within 1 % (measured 312.53 km).
#[test]
fn val_paper_appendix_a_law_a_case_file() {
    let (_, s) = simulate(&repo().join("cases/appendix_a_law_a.toml"), "law_a");
    let apogee = s["summary"]["apogee_m"].as_f64().unwrap();
    assert!((apogee / 310_100.0 - 1.0).abs() < 0.01, "{apogee}");
    assert_eq!(s["summary"]["min_throttle_ratio"].as_f64().unwrap(), 1.0);
}

/// The RASP route (cases/appendix_a_eng.toml) flies like the constant-Isp law (a) case.
#[test]
fn eng_file_case_matches_constant_isp_full_thrust() {
    let (_, a) = simulate(&repo().join("cases/appendix_a_law_a.toml"), "eng_ref");
    let (_, e) = simulate(&repo().join("cases/appendix_a_eng.toml"), "eng");
    let (xa, xe) = (
        a["summary"]["apogee_m"].as_f64().unwrap(),
        e["summary"]["apogee_m"].as_f64().unwrap(),
    );
    assert!((xe / xa - 1.0).abs() < 1e-4, "{xe} vs {xa}");
}

#[test]
fn atmosphere_csv() {
    let o = run(&["atmosphere", "0", "11 km", "86000"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "altitude_m,temperature_K,pressure_Pa,density_kg_m3,speed_of_sound_m_s"
    );
    let row: Vec<f64> = lines
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    // U.S. 1976 at 11 km geometric: 216.774 K, 22 699.9 Pa, 0.364 801 kg/m³, 295.154 m/s.
    assert_eq!(row[0], 11_000.0);
    assert!((row[1] - 216.774).abs() < 1e-3 && (row[2] / 22_699.9 - 1.0).abs() < 1e-5);
    assert!((row[3] / 0.364_801 - 1.0).abs() < 1e-5 && (row[4] - 295.154).abs() < 1e-3);
}

#[test]
fn atmosphere_below_minus_5_km_is_an_error() {
    let o = run(&["atmosphere", "-6000"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("-6000") && e.contains("-5000"), "{e}");
    let o = run(&["atmosphere", "12 furlongs"]);
    assert!(!o.status.success());
}

#[test]
fn design_table_and_json() {
    let o = run(&["design", "--gross-mass", "2100", "--of", "1.9"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = String::from_utf8(o.stdout).unwrap();
    assert!(
        t.contains("vehicle diameter") && t.contains("aspect ratio") && t.contains("substitute"),
        "{t}"
    );
    let o = run(&["design", "--gross-mass", "2.1 t", "--of", "1.9", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let d = j["design"]["diameter_m"].as_f64().unwrap();
    assert!((d - 0.6729).abs() < 1e-3, "{d}");
    let ar = j["cross_checks"]["aspect_ratio_eq26"].as_f64().unwrap();
    assert!((ar / j["design"]["aspect_ratio"].as_f64().unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn design_bad_input() {
    let o = run(&["design", "--gross-mass", "-5", "--of", "1.9"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--gross-mass"), "{}", stderr(&o));
    // The flags a case file would refuse are refused here too, by the same library check.
    for (flag, v, needle) in [("--n2", "-1", "> 0"), ("--expansion-ratio", "1", "> 1")] {
        let o = run(&["design", "--gross-mass", "2100", "--of", "1.9", flag, v]);
        assert!(!o.status.success(), "{flag} {v}");
        let e = stderr(&o);
        assert!(e.contains(flag) && e.contains(needle), "{e}");
    }
    let o = run(&[
        "design",
        "--gross-mass",
        "2100",
        "--of",
        "1.9",
        "--thrust-to-weight",
        "0.5",
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("--thrust-to-weight") && stderr(&o).contains("lift off"),
        "{}",
        stderr(&o)
    );
}

/// Write cases/appendix_a.toml with `from` replaced by `to`, simulate it, expect failure with
/// every `needles` in the message.
fn bad_case(name: &str, from: &str, to: &str, needles: &[&str]) {
    let text = std::fs::read_to_string(repo().join("cases/appendix_a.toml")).unwrap();
    assert!(text.contains(from), "{from}");
    let dir = scratch(name);
    let case = dir.join("case.toml");
    std::fs::write(&case, text.replace(from, to)).unwrap();
    let o = run(&[
        "simulate",
        case.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert!(!o.status.success(), "{name}: should fail");
    let e = stderr(&o);
    for n in needles {
        assert!(e.contains(n), "{name}: '{n}' not in: {e}");
    }
}

#[test]
fn bad_case_negative_mass() {
    bad_case(
        "neg_mass",
        "gross_mass = \"2100 kg\"",
        "gross_mass = \"-2100 kg\"",
        &["vehicle.gross_mass", "-2100", "> 0"],
    );
}

#[test]
fn bad_case_missing_vehicle() {
    bad_case(
        "no_vehicle",
        "[vehicle]\ngross_mass = \"2100 kg\"\nfinal_mass = \"609 kg\"\ndiameter = \"656 mm\"\n",
        "",
        &["vehicle", "required"],
    );
}

#[test]
fn bad_case_final_not_below_gross() {
    bad_case(
        "final_ge_gross",
        "final_mass = \"609 kg\"",
        "final_mass = \"2100 kg\"",
        &["vehicle.final_mass", "2100", "must be < vehicle.gross_mass"],
    );
}

#[test]
fn bad_case_non_increasing_cd_table() {
    bad_case(
        "cd_table",
        "[drag]\n",
        "[drag]\nmach = [0.0, 1.0, 0.8, 2.0]\ncd = [0.3, 0.5, 0.4, 0.3]\n",
        &["drag.mach[2]", "0.8", "strictly increasing"],
    );
}

#[test]
fn bad_case_wrong_unit_and_unknown_fields() {
    bad_case(
        "unit",
        "diameter = \"656 mm\"",
        "diameter = \"656 kg\"",
        &["vehicle.diameter", "kg"],
    );
    bad_case(
        "engine_type",
        "type = \"constant_isp\"",
        "type = \"warp_drive\"",
        &["warp_drive"],
    );
    bad_case(
        "unknown_field",
        "[throttle]\n",
        "[throttle]\nlaww = \"b\"\n",
        &["laww"],
    );
    bad_case("law", "law = \"b\"", "law = \"c\"", &["law"]);
    // The throttle law's old table name gets a message that names the new one.
    bad_case(
        "old_control_table",
        "[throttle]\n",
        "[control]\n",
        &["control", "[throttle]"],
    );
}

/// `--compare`: both Appendix A laws in one figure (the paper's Fig. 14) and both summaries.
#[test]
fn simulate_compare_writes_fig14() {
    let out = scratch("compare");
    let o = run(&[
        "simulate",
        repo().join("cases/appendix_a.toml").to_str().unwrap(),
        "--compare",
        repo().join("cases/appendix_a_law_a.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("comparison.png").is_file() && out.join("comparison.svg").is_file());
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let (b, a) = (
        s["summary"]["apogee_m"].as_f64().unwrap(),
        s["compare"]["summary"]["apogee_m"].as_f64().unwrap(),
    );
    assert!(b > a && (b - 339_700.0).abs() < 1.0, "{b} {a}");
    assert_eq!(s["compare"]["law"], "a");
}

/// A flight that fails after its table has started (trajectory.csv is written while the rocket
/// flies) leaves no file behind: no table, no temporary file, no summary, no figure.
#[test]
fn a_failed_flight_leaves_no_file() {
    let text = std::fs::read_to_string(repo().join("cases/appendix_a.toml")).unwrap();
    let dir = scratch("failed_flight");
    let case = dir.join("case.toml");
    std::fs::write(
        &case,
        text.replace("max_time = \"3600 s\"", "max_time = \"60 s\""),
    )
    .unwrap();
    let out = dir.join("out");
    let o = run(&[
        "simulate",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success(), "a 60 s limit ends before apogee");
    assert!(
        stderr(&o).contains("max_time") || stderr(&o).contains("60"),
        "{}",
        stderr(&o)
    );
    let left: Vec<_> = std::fs::read_dir(&out)
        .map(|d| d.map(|e| e.unwrap().file_name()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "files left: {left:?}");
}
