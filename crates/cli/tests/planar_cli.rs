//! `hyflight simulate` of a planar case (cases/planar_small.toml): the summary carries the rail
//! exit and the downrange at apogee, the trajectory the planar columns; RocketPy's 3 DOF point
//! mass gives 10 367.87 m apogee and 10 589.08 m downrange for this case
//! (tools/rocketpy/point_mass_reference.json, 85 deg, −5 m/s).

use std::path::Path;
use std::process::Command;

#[test]
fn val_rocketpy_planar_case_file_through_the_cli() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::env::temp_dir().join(format!("hyflight-planar-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_hyflight"))
        .args([
            "simulate",
            repo.join("cases/planar_small.toml").to_str().unwrap(),
        ])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let apogee = s["summary"]["apogee_m"].as_f64().unwrap();
    let dr = s["events"]["downrange_at_apogee_m"].as_f64().unwrap();
    assert!((apogee / 10_367.87 - 1.0).abs() < 1e-3, "{apogee}");
    assert!((dr / 10_589.08 - 1.0).abs() < 1e-3, "{dr}");
    assert!(s["events"]["rail_exit"]["speed_m_s"].as_f64().unwrap() > 26.0);
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == "downrange_m").unwrap();
    let last: Vec<&str> = csv.lines().last().unwrap().split(',').collect();
    let dr_csv: f64 = last[k].parse().unwrap();
    assert!((dr_csv - dr).abs() < 1e-6 * dr, "{dr_csv} vs {dr}");
    std::fs::remove_dir_all(&out).ok();
}
