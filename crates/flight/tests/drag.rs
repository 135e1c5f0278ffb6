//! Drag derivatives against central finite differences (analytic D_v, D_vv, D_x, D_xv), and the
//! table checks.

use hyflight_flight::atmosphere::StandardAtmosphere;
use hyflight_flight::drag::{CdTable, DragModel};
use hyflight_flight::FlightError;
use proptest::prelude::*;

fn data_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn model() -> DragModel {
    DragModel::with_diameter(CdTable::default(), 0.8, 0.656).unwrap()
}

fn d(m: &DragModel, atm: &StandardAtmosphere, x: f64, v: f64) -> f64 {
    m.drag(&atm.state(x).unwrap(), v).0
}

fn dv(m: &DragModel, atm: &StandardAtmosphere, x: f64, v: f64) -> f64 {
    let (s, g) = atm.state_with_gradient(x).unwrap();
    m.derivatives(&s, &g, v).d_v
}

/// Relative-or-absolute closeness with scale `scale`.
fn close(a: f64, b: f64, tol: f64, scale: f64) -> bool {
    (a - b).abs() <= tol * (a.abs().max(b.abs()).max(scale))
}

/// D_v, D_vv, D_x, D_xv of `m` against central differences at altitudes `xs` and velocities
/// across the Mach range (both signs of v).
fn check_derivatives(m: &DragModel, xs: &[f64]) {
    let atm = StandardAtmosphere::new();
    for &x in xs {
        for &v in &[
            30.0, 150.0, 250.0, 310.0, 380.0, 520.0, 700.0, 1_100.0, 1_500.0, -400.0,
        ] {
            let (s, g) = atm.state_with_gradient(x).unwrap();
            let e = m.derivatives(&s, &g, v);
            assert!((e.drag_n - d(m, &atm, x, v)).abs() <= 1e-12 * e.drag_n.abs());
            let hv = 1e-4 * v.abs().max(1.0);
            let hx = 1.0;
            let fd_v = (d(m, &atm, x, v + hv) - d(m, &atm, x, v - hv)) / (2.0 * hv);
            let fd_vv = (dv(m, &atm, x, v + hv) - dv(m, &atm, x, v - hv)) / (2.0 * hv);
            let fd_x = (d(m, &atm, x + hx, v) - d(m, &atm, x - hx, v)) / (2.0 * hx);
            let fd_xv = (dv(m, &atm, x + hx, v) - dv(m, &atm, x - hx, v)) / (2.0 * hx);
            let scale_v = e.drag_n.abs() / v.abs();
            assert!(
                close(e.d_v, fd_v, 1e-5, scale_v),
                "D_v x {x} v {v}: {} vs {fd_v}",
                e.d_v
            );
            assert!(
                close(e.d_vv, fd_vv, 1e-4, scale_v / v.abs()),
                "D_vv x {x} v {v}: {} vs {fd_vv}",
                e.d_vv
            );
            assert!(
                close(e.d_x, fd_x, 1e-5, e.drag_n.abs() / 7_000.0),
                "D_x x {x} v {v}: {} vs {fd_x}",
                e.d_x
            );
            assert!(
                close(e.d_xv, fd_xv, 1e-4, scale_v / 7_000.0),
                "D_xv x {x} v {v}: {} vs {fd_xv}",
                e.d_xv
            );
        }
    }
}

/// Altitudes inside layers (FD across a layer boundary sees a kink in a'), including the upper
/// atmosphere (86–1000 km).
const ALTITUDES: [f64; 10] = [
    500.0, 5_000.0, 15_000.0, 25_000.0, 40_000.0, 60_000.0, 95_040.0, 130_020.0, 250_300.0,
    700_400.0,
];

#[test]
fn derivatives_match_finite_differences() {
    check_derivatives(&model(), &ALTITUDES);
}

#[test]
fn constant_cd_derivatives_match_finite_differences() {
    let m = DragModel::with_diameter(CdTable::constant(0.45).unwrap(), 1.0, 0.656).unwrap();
    check_derivatives(&m, &ALTITUDES);
    let atm = StandardAtmosphere::new();
    let (s, g) = atm.state_with_gradient(10_000.0).unwrap();
    for v in [50.0, 340.0, 2_000.0] {
        let e = m.derivatives(&s, &g, v);
        assert_eq!(e.cd, 0.45);
        // D = ½ ρ v² C_D A exactly, D_v = 2 D / v.
        let a_ref = std::f64::consts::PI * 0.25 * 0.656 * 0.656;
        let expect = 0.5 * s.density_kg_m3 * v * v * 0.45 * a_ref;
        assert!((e.drag_n / expect - 1.0).abs() < 1e-14);
        assert!((e.d_v / (2.0 * expect / v) - 1.0).abs() < 1e-14);
    }
}

#[test]
fn csv_table_derivatives_match_finite_differences() {
    let t = CdTable::from_csv_file(data_path("cd_user_example.csv")).unwrap();
    let m = DragModel::with_diameter(t, 1.0, 0.656).unwrap();
    check_derivatives(&m, &ALTITUDES);
}

/// The lean paths (from ρ and a only) agree with the full one.
#[test]
fn lean_paths_equal_full_derivatives() {
    let m = model();
    let atm = StandardAtmosphere::new();
    for &(x, v) in &[
        (1_000.0, 250.0),
        (20_000.0, -900.0),
        (60_000.0, 1_800.0),
        (120_000.0, 2_000.0),
    ] {
        let (s, g) = atm.state_with_gradient(x).unwrap();
        let full = m.derivatives(&s, &g, v);
        let (rho, a) = atm.density_and_speed_of_sound(x).unwrap();
        let lean = m.velocity_derivatives(rho, a, v);
        for (p, q) in [
            (full.drag_n, lean.drag_n),
            (full.d_v, lean.d_v),
            (full.d_vv, lean.d_vv),
            (full.mach, lean.mach),
        ] {
            assert!((p - q).abs() <= 1e-12 * p.abs(), "x {x} v {v}: {p} vs {q}");
        }
        let (d, mach) = m.drag_rho_a(rho, a, v);
        assert!((d - full.drag_n).abs() <= 1e-12 * d.abs() && (mach - full.mach).abs() < 1e-12);
    }
}

#[test]
fn drag_is_odd_in_velocity_and_scaled_by_k_cd() {
    let atm = StandardAtmosphere::new();
    let s = atm.state(1_000.0).unwrap();
    let m = model();
    assert_eq!(m.drag(&s, 200.0).0, -m.drag(&s, -200.0).0);
    let m2 = m.with_k_cd(1.6).unwrap();
    assert!((m2.drag(&s, 200.0).0 / m.drag(&s, 200.0).0 - 2.0).abs() < 1e-12);
    let off = m.with_k_cd(0.0).unwrap();
    assert_eq!(off.drag(&s, 200.0).0, 0.0);
}

#[test]
fn user_table_rules() {
    let e = CdTable::new(vec![0.0, 0.5, 0.4], vec![0.3, 0.3, 0.3])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("drag.mach[2] = 0.4") && e.contains("> drag.mach[1] = 0.5"),
        "{e}"
    );
    let e = CdTable::new(vec![0.0, 1.0], vec![0.3, f64::NAN])
        .unwrap_err()
        .to_string();
    assert!(e.contains("drag.cd[1]"), "{e}");
    assert!(DragModel::with_diameter(CdTable::default(), -1.0, 0.5).is_err());
    let t = CdTable::new(vec![0.5, 2.0], vec![0.2, 0.4]).unwrap();
    assert_eq!(t.eval(0.1).cd, 0.2);
    assert!((t.eval(1.25).cd - 0.3).abs() < 1e-15);
}

#[test]
fn csv_table_reads_openrocket_and_rocketpy_layouts() {
    let t = CdTable::from_csv_file(data_path("cd_user_example.csv")).unwrap();
    assert_eq!(t.mach().len(), 11);
    assert_eq!((t.mach()[4], t.cd()[4]), (1.05, 0.71));
    // The same numbers as a RocketPy-style headerless file, whitespace or comma separated, and
    // as the in-memory table: the same spline.
    let rows: Vec<(f64, f64)> = t
        .mach()
        .iter()
        .copied()
        .zip(t.cd().iter().copied())
        .collect();
    let commas: String = rows.iter().map(|(m, c)| format!("{m},{c}\n")).collect();
    let spaces: String = rows
        .iter()
        .map(|(m, c)| format!("  {m}\t {c}  \r\n"))
        .collect();
    let direct = CdTable::new(t.mach().to_vec(), t.cd().to_vec()).unwrap();
    for text in [commas, spaces] {
        let u = CdTable::from_csv_str(&text, "inline").unwrap();
        assert_eq!(u, direct);
    }
    for m in [0.2, 1.1, 2.7, 5.0, 8.0] {
        assert_eq!(t.eval(m), direct.eval(m));
    }
    assert!(!t.is_constant() && CdTable::constant(0.3).unwrap().is_constant());
}

#[test]
fn csv_table_errors_name_file_line_and_rule() {
    let cases: [(&str, &str); 7] = [
        (
            "mach,cd\n0,0.3\n0.5,0.3\n0.5,0.4\n",
            "line 4: Mach must increase: Mach = 0.5 must be > 0.5 (line 3)",
        ),
        (
            "0,0.3\n# comment\n1.0,-0.1\n",
            "line 3: C_D = -0.1 at Mach 1 must be finite and >= 0",
        ),
        (
            "0,0.3\n1.0,NaN\n",
            "line 2: C_D = NaN at Mach 1 must be finite and >= 0",
        ),
        (
            "mach,cd\n0.5,0.3\n",
            "line 2: end of file after 1 data row(s): a C_D(Mach) table needs at least 2",
        ),
        (
            "0,0.3,7\n1,0.3\n",
            "line 1: expected 2 columns (Mach, C_D), found 3",
        ),
        (
            "0,0.3\n1,0.3\nmach,cd\n",
            "line 3: `mach` is not a number (only the first data line may be a header)",
        ),
        (
            "-0.1,0.3\n1,0.3\n",
            "line 1: Mach = -0.1 must be finite and >= 0",
        ),
    ];
    for (text, want) in cases {
        let e = CdTable::from_csv_str(text, "my_cd.csv").unwrap_err();
        assert!(matches!(e, FlightError::DragFile { .. }), "{e}");
        let msg = e.to_string();
        assert_eq!(msg, format!("drag table my_cd.csv, {want}"));
    }
    let e = CdTable::from_csv_file("/nonexistent/dir/cd.csv").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("drag table /nonexistent/dir/cd.csv: cannot be read"),
        "{e}"
    );
    assert!(CdTable::constant(-0.1).is_err() && CdTable::constant(f64::INFINITY).is_err());
}

proptest! {
    #[test]
    fn no_nan(x in -5_000.0f64..1.0e6, v in -1.0e4f64..1.0e4, k in 0.0f64..10.0) {
        let atm = StandardAtmosphere::new();
        let (s, g) = atm.state_with_gradient(x).unwrap();
        let e = model().with_k_cd(k).unwrap().derivatives(&s, &g, v);
        for q in [e.drag_n, e.d_v, e.d_vv, e.d_x, e.d_xv, e.mach, e.cd] {
            prop_assert!(q.is_finite());
        }
    }
}
