//! The case-file keys of gravity and drag: `[simulation] gravity`, `[drag] cd` (constant),
//! `[drag] cd_file`, beside the built-in table and the `mach`/`cd` arrays.

use hyflight_sim::Scenario;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn appendix_a() -> String {
    std::fs::read_to_string(root().join("cases/appendix_a.toml")).unwrap()
}

/// A small constant-Isp rocket with the given `[drag]` and `[simulation]` tables' extra lines.
fn small(drag: &str, simulation: &str) -> String {
    format!(
        r#"name = "small"
[vehicle]
gross_mass = "50 kg"
final_mass = "30 kg"
diameter = "150 mm"
[engine]
type = "constant_isp"
isp = "200 s"
max_flow = "2 kg/s"
[drag]
{drag}
[simulation]
{simulation}
"#
    )
}

fn apogee(text: &str, dir: &Path) -> f64 {
    Scenario::from_toml_str(text, dir)
        .unwrap()
        .fly()
        .unwrap()
        .summary()
        .apogee_m
}

fn error(text: &str, dir: &Path) -> String {
    match Scenario::from_toml_str(text, dir) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => hyflight_sim::error_chain(&e),
    }
}

#[test]
fn regress_appendix_a_inverse_square_gravity_lands_about_5_percent_higher() {
    let base = appendix_a();
    let constant = apogee(&base, root());
    let explicit = apogee(
        &base.replace("[simulation]", "[simulation]\ngravity = \"constant\""),
        root(),
    );
    assert_eq!(constant, explicit, "constant is the default");
    let inverse = apogee(
        &base.replace("[simulation]", "[simulation]\ngravity = \"inverse_square\""),
        root(),
    );
    let gain = inverse / constant - 1.0;
    println!(
        "appendix_a apogee: constant g {constant:.1} m, inverse-square {inverse:.1} m ({:+.3} %)",
        gain * 100.0
    );
    assert!(
        (0.04..0.07).contains(&gain),
        "{constant} -> {inverse}: {gain}"
    );
}

#[test]
fn unknown_gravity_names_the_key() {
    let e = error(&small("", "gravity = \"flat\""), root());
    assert!(
        e.contains("simulation.gravity") && e.contains("inverse_square"),
        "{e}"
    );
}

#[test]
fn constant_cd_equals_a_flat_table() {
    let c = apogee(&small("cd = 0.4", ""), root());
    let t = apogee(&small("mach = [0.0, 5.0]\ncd = [0.4, 0.4]", ""), root());
    assert!((c / t - 1.0).abs() < 1e-12, "{c} vs {t}");
    let lower = apogee(&small("cd = 0.2", ""), root());
    assert!(lower > c * 1.01, "less drag flies higher: {lower} vs {c}");
    let int = apogee(&small("cd = 0", ""), root());
    assert!(int > lower, "an integer C_D is read: {int}");
}

#[test]
fn cd_file_is_read_relative_to_the_case_and_equals_the_arrays() {
    let dir = std::env::temp_dir().join(format!("hyflight_cd_file_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("drag.csv"),
        "# exported\nMach,Cd\n0.0,0.30\n0.8,0.35\n1.0,0.60\n2.0,0.50\n5.0,0.30\n",
    )
    .unwrap();
    let f = apogee(&small("cd_file = \"drag.csv\"", ""), &dir);
    let t = apogee(
        &small(
            "mach = [0.0, 0.8, 1.0, 2.0, 5.0]\ncd = [0.30, 0.35, 0.60, 0.50, 0.30]",
            "",
        ),
        &dir,
    );
    assert_eq!(f, t);
    let e = error(&small("cd_file = \"missing.csv\"", ""), &dir);
    assert!(e.contains("missing.csv"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn two_drag_sources_are_refused_naming_the_keys() {
    let e = error(&small("cd = 0.3\ncd_file = \"drag.csv\"", ""), root());
    assert!(
        e.contains("drag.cd_file") && e.contains("exactly") || e.contains("one C_D source"),
        "{e}"
    );
    let e = error(&small("mach = [0.0, 1.0]\ncd = 0.3", ""), root());
    assert!(e.contains("drag.cd") && e.contains("array"), "{e}");
    let e = error(&small("cd = [0.3, 0.4]", ""), root());
    assert!(e.contains("drag.mach"), "{e}");
    let e = error(&small("cd = \"high\"", ""), root());
    assert!(e.contains("constant C_D"), "{e}");
    let e = error(&small("cd = -0.1", ""), root());
    assert!(e.contains("drag.cd"), "{e}");
}

#[test]
fn launch_and_wind_keys_fly_the_planar_flight() {
    let vertical = Scenario::from_toml_str(&small("cd = 0.4", ""), root())
        .unwrap()
        .fly()
        .unwrap();
    let text = small("cd = 0.4", "")
        + "[launch]\nelevation = \"85 deg\"\nrail_length = \"12 m\"\n[wind]\nspeed = \"5 m/s\"\ndirection = \"head\"\n";
    let f = Scenario::from_toml_str(&text, root())
        .unwrap()
        .fly()
        .unwrap();
    let e = f.events();
    let dr = e.downrange_at_apogee_m.unwrap();
    assert!(dr > 100.0, "a head wind and 85 deg fly downrange: {dr}");
    assert!(e.rail_exit.unwrap().speed_m_s > 10.0);
    assert!(vertical.events().downrange_at_apogee_m.is_none());
    assert!(f.summary().apogee_m < vertical.summary().apogee_m);
    // The trajectory table carries the planar columns, filled.
    let t = f.trajectory().unwrap();
    let col = t
        .columns
        .iter()
        .find(|(n, _)| n == "downrange_m")
        .map(|(_, c)| c.clone())
        .unwrap();
    match col {
        hyflight_sim::trajectory::ColumnData::Number(v) => assert!(v.iter().all(Option::is_some)),
        _ => panic!("downrange_m is numeric"),
    }
    // A wind from the heading it blows from: from 180 deg with a launch heading of 0 deg is a
    // tail wind; from 90 deg is pure cross-wind (dropped with a warning).
    let from = |dir: &str| {
        let t = small("cd = 0.4", "")
            + "[launch]\nelevation = \"85°\"\nrail_length = \"12 m\"\nheading = \"0 deg\"\n[wind]\nspeed = \"5 m/s\"\n"
            + &format!("direction = \"{dir}\"\n");
        Scenario::from_toml_str(&t, root()).unwrap().fly().unwrap()
    };
    let tail = small("cd = 0.4", "")
        + "[launch]\nelevation = \"85 deg\"\nrail_length = \"12 m\"\n[wind]\nspeed = \"5 m/s\"\n";
    let tail = Scenario::from_toml_str(&tail, root())
        .unwrap()
        .fly()
        .unwrap();
    let a = from("180 deg").events().downrange_at_apogee_m.unwrap();
    let b = tail.events().downrange_at_apogee_m.unwrap();
    assert!((a - b).abs() < 1e-6 * b.abs(), "{a} vs {b}");
    let cross = from("90 deg");
    assert!(
        cross.warnings().iter().any(|w| w.contains("cross-wind")),
        "{:?}",
        cross.warnings()
    );
}

#[test]
fn bad_launch_and_wind_name_the_keys() {
    let base = small("cd = 0.4", "");
    let cases = [
        ("[launch]\nelevation = \"95 deg\"\n", "launch.elevation"),
        ("[launch]\nelevation = \"85 m\"\n", "launch.elevation"),
        (
            "[launch]\nelevation = \"85 deg\"\nrail_length = \"-1 m\"\n",
            "launch.rail_length",
        ),
        (
            "[launch]\nelevation = \"85 deg\"\nearth = \"oblate\"\n",
            "launch.earth",
        ),
        ("[wind]\nspeed = \"5 m/s\"\n", "[launch]"),
        (
            "[launch]\nelevation = \"85 deg\"\n[wind]\nspeed = \"5 m/s\"\ndirection = \"up\"\n",
            "wind.direction",
        ),
        (
            "[launch]\nelevation = \"85 deg\"\n[wind]\nspeed = \"-5 m/s\"\n",
            "wind.speed",
        ),
    ];
    for (extra, key) in cases {
        let e = error(&(base.clone() + extra), root());
        assert!(e.contains(key), "{extra}: {e}");
    }
}
