//! `hyflight rocket` end to end: the binary on a small batch (results in input order, agreeing
//! with NASA CEA's frozen 1-octene/O2 point within 0.1 %), on a bad batch row (error column,
//! non-zero exit, other rows solved) and on an unknown species (suggestion, non-zero exit).

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hyflight"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hyflight_rocket_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn read_csv(path: &PathBuf) -> (Vec<String>, Vec<Vec<String>>) {
    let mut rdr = csv::Reader::from_path(path).unwrap();
    let h = rdr.headers().unwrap().iter().map(String::from).collect();
    let rows = rdr
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (h, rows)
}

#[test]
fn rocket_batch_small() {
    let input = tmp("in.csv");
    let output = tmp("out.csv");
    // Columns in a free order, plus one the command ignores (and copies).
    std::fs::write(
        &input,
        "note,of,chamber_pressure_Pa,area_ratio,frozen,fuel,fuel_temperature_K,oxidizer,oxidizer_temperature_K,products\n\
         a,2.0,3e6,5,1,\"C8H16,1-octene\",298.15,O2,298.15,paper\n\
         b,2.0,3e6,5,0,\"C8H16,1-octene\",298.15,O2,298.15,paper\n\
         c,6.0,1e7,50,0,H2,298.15,O2,298.15,all\n\
         d,2.2,3e6,5,1,\"C8H16,1-octene\",298.15,O2,298.15,paper\n",
    )
    .unwrap();
    let out = bin()
        .args(["rocket", "--batch"])
        .arg(&input)
        .arg("--out")
        .arg(&output)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (h, rows) = read_csv(&output);
    assert_eq!(h[0], "note");
    assert!(h.iter().any(|c| c == "cstar_m_s") && h.last().unwrap() == "error");
    assert_eq!(rows.len(), 4);
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let notes: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(notes, ["a", "b", "c", "d"]);
    // NASA CEA 3.3.4, data/reference/cea_paraffin_gox.csv: O/F 2, 30 bar, ε 5.
    let v = |r: usize, c: &str| -> f64 { rows[r][col(c)].parse().unwrap() };
    let close = |a: f64, b: f64| ((a - b) / b).abs() < 1e-3;
    assert!(close(v(0, "chamber_temperature_K"), 3406.383));
    assert!(close(v(0, "exit_temperature_K"), 1688.501));
    assert!(close(v(0, "cstar_m_s"), 1802.988));
    assert!(close(v(0, "isp_vacuum_m_s"), 2935.212));
    assert!(close(v(0, "throat_viscosity_Pa_s"), 9.397462e-05));
    assert!(close(v(1, "isp_vacuum_m_s"), 3037.059));
    assert!(close(v(3, "chamber_temperature_K"), 3525.505));
    assert!(rows.iter().all(|r| r[col("error")].is_empty()));
}

#[test]
fn rocket_batch_bad_row_and_unknown_species() {
    let input = tmp("bad.csv");
    let output = tmp("bad_out.csv");
    std::fs::write(
        &input,
        "fuel,fuel_temperature_K,oxidizer,oxidizer_temperature_K,products,of,chamber_pressure_Pa,area_ratio,frozen\n\
         \"C8H16,1-octene\",298.15,O2,298.15,paper,2.0,3e6,5,1\n\
         C8H16,298.15,O2,298.15,paper,2.0,3e6,5,1\n\
         \"C8H16,1-octene\",298.15,O2,298.15,paper,-1,3e6,5,1\n\
         \"C8H16,1-octene\",298.15,O2,298.15,paper,2.0,3e6,0.5,0\n\
         \"C8H16,1-octene\",298.15,O2,298.15,paper,2.1,3e6,5,1\n",
    )
    .unwrap();
    let out = bin()
        .args(["rocket", "--batch"])
        .arg(&input)
        .arg("--out")
        .arg(&output)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("3 of 5 cases failed"), "{stderr}");
    let (h, rows) = read_csv(&output);
    let err = h.iter().position(|c| c == "error").unwrap();
    assert!(rows[0][err].is_empty());
    assert!(
        rows[1][err].contains("unknown species 'C8H16'") && rows[1][err].contains("C8H16,1-octene")
    );
    assert!(rows[2][err].contains("of = -1"), "{}", rows[2][err]);
    assert!(
        rows[3][err].contains("area_ratio = 0.5"),
        "{}",
        rows[3][err]
    );
    assert!(rows[4][err].is_empty());

    let out = bin()
        .args([
            "rocket",
            "--fuel",
            "C8H16,1-octen",
            "--oxidizer",
            "O2",
            "--of",
            "2",
            "--pc",
            "30 bar",
            "--area-ratio",
            "5",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("unknown species 'C8H16,1-octen'; did you mean: C8H16,1-octene"),
        "{stderr}"
    );
}

#[test]
fn rocket_single_table_and_json() {
    let out = bin()
        .args([
            "rocket",
            "--fuel",
            "C8H16,1-octene",
            "--oxidizer",
            "O2",
            "--of",
            "2.0",
            "--pc",
            "30 bar",
            "--area-ratio",
            "5",
            "--frozen",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("CSTAR, m/s") && s.contains("1802.9"), "{s}");
    let out = bin()
        .args([
            "rocket",
            "--fuel",
            "C8H16,1-octene",
            "--oxidizer",
            "O2",
            "--of",
            "2.0",
            "--pc",
            "3MPa",
            "--area-ratio",
            "5,25",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["stations"].as_array().unwrap().len(), 4);
    let isp = v["stations"][2]["isp_vacuum_m_s"].as_f64().unwrap();
    assert!(((isp - 3037.059) / 3037.059).abs() < 1e-3, "{isp}");
}

#[test]
fn rocket_negative_values_name_the_field_and_bound() {
    for (flag, value, expect) in [
        ("--of", "-1", "of = -1"),
        ("--pc", "-3e6", "must be"),
        ("--area-ratio", "0.5", "--area-ratio = 0.5"),
    ] {
        let mut args = vec![
            "rocket",
            "--fuel",
            "C8H16,1-octene",
            "--oxidizer",
            "O2",
            "--of",
            "2",
            "--pc",
            "3e6",
            "--area-ratio",
            "5",
        ];
        let i = args.iter().position(|a| *a == flag).unwrap();
        args[i + 1] = value;
        let o = bin().args(&args).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{flag} {value}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(expect), "{flag} {value}: {err}");
    }
}

fn rocket(extra: &[&str]) -> (bool, String, String) {
    let mut args = vec!["rocket"];
    args.extend_from_slice(extra);
    let o = bin().args(&args).output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

const OCTENE: [&str; 4] = ["--fuel", "C8H16,1-octene", "--oxidizer", "O2"];

#[test]
fn rocket_no_silent_wrong_answers() {
    // (extra flags, text the error must contain)
    let cases: [(&[&str], &[&str]); 8] = [
        (
            &["--of", "2", "--pc", "30 bar", "--pressure-ratio", "1.0001"],
            &["--pressure-ratio = 1.0001", "pc/p* = 1.74"],
        ),
        (
            &[
                "--of",
                "2",
                "--pc",
                "30 bar",
                "--pressure-ratio",
                "1.5",
                "--frozen",
            ],
            &["--pressure-ratio = 1.5", "pc/p* = 1.79"],
        ),
        (
            &["--of", "1e-15", "--pc", "30 bar", "--area-ratio", "5"],
            &["--of = 1e-15", "1e-6"],
        ),
        (
            &["--of", "2", "--pc", "1e308", "--area-ratio", "5"],
            &["--pc = 1e308", "≤ 1e9 Pa"],
        ),
        (
            &[
                "--of",
                "2",
                "--pc",
                "30 bar",
                "--area-ratio",
                "5",
                "--ambient-pressure",
                "31 bar",
            ],
            &[
                "--ambient-pressure = 3100000",
                "below the chamber pressure 3000000 Pa",
            ],
        ),
        (
            &[
                "--of",
                "2",
                "--pc",
                "30 bar",
                "--area-ratio",
                "5000",
                "--frozen",
            ],
            &["exit 1: T = ", "below the product data range (≥ 200 K)"],
        ),
        (
            &[
                "--of",
                "2",
                "--pc",
                "30 bar",
                "--area-ratio",
                "5",
                "--products",
                "CO2 H2O",
            ],
            &["cannot hold the reactants' elements at O/F = 2"],
        ),
        (
            &[
                "--of",
                "2",
                "--pc",
                "30 bar",
                "--area-ratio",
                "5",
                "--fuel-temperature",
                "-5",
            ],
            &["--fuel-temperature = -5"],
        ),
    ];
    for (extra, expect) in cases {
        let mut args = OCTENE.to_vec();
        args.extend_from_slice(extra);
        let (ok, out, err) = rocket(&args);
        assert!(!ok, "{extra:?} succeeded: {out}");
        for e in expect {
            assert!(err.contains(e), "{extra:?}: '{e}' not in {err}");
        }
        assert!(!err.contains("0000000000000"), "{err}");
    }
    // Shifting below the data floor: the same rule as frozen.
    let (ok, _, err) = rocket(&[
        "--fuel",
        "H2",
        "--oxidizer",
        "O2",
        "--of",
        "8",
        "--pc",
        "100 bar",
        "--pressure-ratio",
        "1e9",
    ]);
    assert!(
        !ok && err.contains("exit 1: T = ") && err.contains("below the product data"),
        "{err}"
    );
}

#[test]
fn rocket_batch_and_single_flags_do_not_mix() {
    let (ok, _, err) = rocket(&["--batch", "in.csv", "--out", "o.csv", "--frozen"]);
    assert!(
        !ok && err.contains("--frozen: not taken with --batch"),
        "{err}"
    );
    let (ok, _, err) = rocket(&["--batch", "in.csv", "--out", "o.csv", "--of", "2"]);
    assert!(!ok && err.contains("--of: not taken with --batch"), "{err}");
    let (ok, _, err) = rocket(&["--batch", "in.csv", "--out", "o.csv", "--products", "all"]);
    assert!(
        !ok && err.contains("--products: not taken with --batch"),
        "{err}"
    );
    let mut args = OCTENE.to_vec();
    args.extend_from_slice(&[
        "--of",
        "2",
        "--pc",
        "3e6",
        "--area-ratio",
        "5",
        "--out",
        "x.csv",
    ]);
    let (ok, _, err) = rocket(&args);
    assert!(!ok && err.contains("--out: only with --batch"), "{err}");
}

/// NASA CEA 3.3.4, data/reference/cea_user_reactants.csv: Paraffin (thermo.inp record) / liquid
/// N2O at an assigned 65.55 kJ/mol, O/F 7.5, 20 bar, ε 25, shifting; and the user wax formula.
#[test]
fn val_cea_user_reactant_cli_paraffin_n2o_and_wax_formula() {
    let (ok, out, err) = rocket(&[
        "--fuel",
        "Paraffin",
        "--oxidizer",
        "N2O",
        "--oxidizer-enthalpy",
        "65.55 kJ/mol",
        "--of",
        "7.5",
        "--pc",
        "20 bar",
        "--area-ratio",
        "25",
        "--products",
        "all",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let close = |a: f64, b: f64| ((a - b) / b).abs() < 1e-3;
    let ref_row = reference_row("Paraffin", 7.5, 20.0, 25.0);
    assert!(
        close(v["stations"][0]["t_k"].as_f64().unwrap(), ref_row.0),
        "{out}"
    );
    assert!(close(v["cstar_m_s"].as_f64().unwrap(), ref_row.1));
    assert!(close(
        v["stations"][2]["isp_vacuum_m_s"].as_f64().unwrap(),
        ref_row.2
    ));
    let (ok, out, err) = rocket(&[
        "--fuel",
        "wax",
        "--fuel-formula",
        "C 7.337 H 10.982 O 0.058",
        "--fuel-enthalpy",
        "-58 kJ/mol",
        "--oxidizer",
        "N2O",
        "--oxidizer-enthalpy",
        "65550",
        "--of",
        "7.5",
        "--pc",
        "30 bar",
        "--area-ratio",
        "25",
        "--products",
        "all",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let ref_row = reference_row("wax", 7.5, 30.0, 25.0);
    assert!(
        close(v["stations"][0]["t_k"].as_f64().unwrap(), ref_row.0),
        "{out}"
    );
    assert!(close(
        v["stations"][2]["isp_vacuum_m_s"].as_f64().unwrap(),
        ref_row.2
    ));
    // A formula without its enthalpy, and a bad unit, name the flag.
    let (ok, _, err) = rocket(&[
        "--fuel-formula",
        "C 1 H 2",
        "--oxidizer",
        "O2",
        "--of",
        "3",
        "--pc",
        "3e6",
        "--area-ratio",
        "5",
    ]);
    assert!(
        !ok && err.contains("--fuel-enthalpy: required with --fuel-formula"),
        "{err}"
    );
    let (ok, _, err) = rocket(&[
        "--fuel-formula",
        "C 1 H 2",
        "--fuel-enthalpy",
        "-20 kJ/kg",
        "--oxidizer",
        "O2",
        "--of",
        "3",
        "--pc",
        "3e6",
        "--area-ratio",
        "5",
    ]);
    assert!(
        !ok && err.contains("--fuel-enthalpy: unit 'kj/kg'"),
        "{err}"
    );
}

/// (Tc, c*, Ivac) of the shifting row of cea_user_reactants.csv with oxidizer N2O(L).
fn reference_row(fuel: &str, of: f64, pc_bar: f64, eps: f64) -> (f64, f64, f64) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/reference/cea_user_reactants.csv");
    let (h, rows) = read_csv(&path);
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let f = |r: &Vec<String>, n: &str| r[col(n)].parse::<f64>().unwrap();
    let r = rows
        .iter()
        .find(|r| {
            r[col("fuel")] == fuel
                && r[col("oxidizer")] == "N2O(L)"
                && f(r, "of") == of
                && f(r, "pc_bar") == pc_bar
                && f(r, "area_ratio") == eps
                && f(r, "frozen") == 0.0
        })
        .unwrap();
    (f(r, "Tc"), f(r, "cstar"), f(r, "ivac"))
}

#[test]
fn rocket_batch_bad_header_keeps_old_output_and_bad_bytes_are_row_errors() {
    let input = tmp("dup.csv");
    let output = tmp("dup_out.csv");
    std::fs::write(&output, "previous results\n").unwrap();
    std::fs::write(
        &input,
        "fuel,fuel_temperature_K,oxidizer,oxidizer_temperature_K,products,of,chamber_pressure_Pa,area_ratio,frozen,isp_vacuum_m_s\n",
    )
    .unwrap();
    let o = bin()
        .args(["rocket", "--batch"])
        .arg(&input)
        .arg("--out")
        .arg(&output)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("'isp_vacuum_m_s' has the name of a result column"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&output).unwrap(),
        "previous results\n"
    );

    let mut bytes = b"fuel,fuel_temperature_K,oxidizer,oxidizer_temperature_K,products,of,chamber_pressure_Pa,area_ratio,frozen\n".to_vec();
    bytes.extend_from_slice(b"\"C8H16,1-octene\",298.15,O2,298.15,paper,2,3e6,5,1\n");
    bytes.extend_from_slice(b"\"C8H16,1-octene\",298.15,O\xc3\x28,298.15,paper,2,3e6,5,1\n");
    bytes.extend_from_slice(b"\"C8H16,1-octene\",298.15,O2,298.15,paper,1e-15,3e6,5,0\n");
    bytes.extend_from_slice(b"\"C8H16,1-octene\",298.15,O2,298.15,paper,2.2,3e6,5,1\n");
    std::fs::write(&input, bytes).unwrap();
    let o = bin()
        .args(["rocket", "--batch"])
        .arg(&input)
        .arg("--out")
        .arg(&output)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("2 of 4 cases failed"),
        "{err}"
    );
    let (h, rows) = read_csv(&output);
    let e = h.iter().position(|c| c == "error").unwrap();
    let isp = h.iter().position(|c| c == "isp_vacuum_m_s").unwrap();
    assert!(
        rows[1][e].contains("line 3: field 3 is not valid UTF-8"),
        "{}",
        rows[1][e]
    );
    assert!(rows[2][e].starts_with("of = 1e-15"), "{}", rows[2][e]);
    assert!(rows[2][isp].is_empty());
    assert!(rows[0][e].is_empty() && rows[3][e].is_empty());
}
