//! `hyflight paper` end to end on a part of the campaign (the 233 kg rocket at O/F 1.8 and 1.9,
//! both types; the whole campaign runs in CI as the main job): 1 and 2 threads give the same
//! tables bit for bit, every output is written, and no NaN reaches a file.

use std::path::Path;
use std::process::Command;

fn run(out: &Path, threads: usize) {
    let o = Command::new(env!("CARGO_BIN_EXE_hyflight"))
        .args([
            "paper",
            "--gross-mass",
            "233",
            "--of",
            "1.8,1.9",
            "--no-flight-folders",
        ])
        .args(["--threads", &threads.to_string(), "--out"])
        .arg(out)
        .output()
        .expect("run hyflight paper");
    assert!(
        o.status.success(),
        "hyflight paper failed:\n{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn regress_paper_campaign_deterministic_across_threads() {
    let base = std::env::temp_dir().join(format!("hyflight-paper-{}", std::process::id()));
    let (one, two) = (base.join("t1"), base.join("t2"));
    run(&one, 1);
    run(&two, 2);
    for f in ["table1.csv", "share.csv", "appendix_a.csv"] {
        let a = std::fs::read(one.join(f)).unwrap();
        let b = std::fs::read(two.join(f)).unwrap();
        assert_eq!(a, b, "{f} differs between 1 and 2 threads");
        let text = String::from_utf8(a).unwrap();
        assert!(
            !text.to_lowercase().contains("nan"),
            "{f} has a NaN:\n{text}"
        );
    }
    let table = std::fs::read_to_string(one.join("table1.csv")).unwrap();
    let mut lines = table.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with(
        "gross_mass_kg,of,control,apogee_m,isp_avg_s,burn_time_s,swirl_min,swirl_max,of_min,of_max,\
         cstar_eff_weighted,throat_area_growth_final,throat_area_growth_weighted,throttle_min"
    ));
    assert_eq!(lines.count(), 4);
    for fig in [
        "fig09_apogee_isp_vs_of",
        "fig10_trajectory",
        "fig11_motor",
        "fig12_throat_cstar_vs_of",
        "fig13_isp_shares",
        "fig14_appendix_a",
    ] {
        for ext in ["png", "svg"] {
            let p = one.join("figures").join(format!("{fig}.{ext}"));
            assert!(
                std::fs::metadata(&p)
                    .map(|m| m.len() > 1000)
                    .unwrap_or(false),
                "{}",
                p.display()
            );
        }
    }
    let report = std::fs::read_to_string(one.join("report.md")).unwrap();
    assert!(report.contains("213.8 km") && report.contains("4 flights"));
    // The identified variant: the same files and columns in identified/, deterministic too, and
    // not the as-stated numbers (its throat and wax density differ); report.md has both.
    for f in ["table1.csv", "share.csv", "appendix_a.csv", "report.md"] {
        let a = std::fs::read(one.join("identified").join(f)).unwrap();
        if f != "report.md" {
            assert_eq!(
                a,
                std::fs::read(two.join("identified").join(f)).unwrap(),
                "{f}"
            );
        }
    }
    let ident = std::fs::read_to_string(one.join("identified/table1.csv")).unwrap();
    assert_eq!(ident.lines().next().unwrap(), header);
    assert_ne!(ident, table);
    assert!(
        report.contains("| quantity | paper | as stated | identified |")
            && report.contains("engine.sizing.phi_in"),
        "{report}"
    );
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn negative_gross_mass_is_a_clear_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_hyflight"))
        .args(["paper", "--gross-mass", "-3", "--out"])
        .arg(std::env::temp_dir().join("hyflight-never"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--gross-mass") && err.contains("must be > 0"),
        "{err}"
    );
}

#[test]
fn zero_and_huge_thread_counts_are_clear_errors() {
    for n in ["0", "100000"] {
        let o = Command::new(env!("CARGO_BIN_EXE_hyflight"))
            .args(["paper", "--threads", n, "--out"])
            .arg(std::env::temp_dir().join("hyflight-never"))
            .output()
            .unwrap();
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("--threads") && err.contains("must be in [1, 256]"),
            "{err}"
        );
    }
    assert!(!std::env::temp_dir().join("hyflight-never").exists());
}
