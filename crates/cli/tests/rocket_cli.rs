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
        ("--area-ratio", "0.5", "area_ratio = 0.5"),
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
