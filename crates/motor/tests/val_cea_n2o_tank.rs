//! NASA CEA 3.3.4 with liquid N2O at its tank enthalpy (tests/data/cea_n2o_tank.csv, made by
//! tools/cea/make_n2o_tank_reference.py; provenance in tests/data/cea_n2o_tank.md).
//!
//! Two checks per row: (1) hyflight's oxidizer enthalpy on thermo.inp's basis,
//! h°_N2O(T) + M (h(T, ρ′) − h_ideal(T)) from its own EOS, equals the script's (CEA's h°, CoolProp's
//! departure) to 1 J/mol; (2) the rocket problem with that reactant matches CEA's Tc, MWc, c*
//! and vacuum Isp to 0.1 % (frozen rows with the named C-H-O-N list, shifting with all products).

use hyflight_motor::fluid::saturation;
use hyflight_motor::injector::Upstream;
use hyflight_motor::n2o_motor::{n2o_enthalpy_j_mol, n2o_reactant, N2O_PRODUCTS};
use hyflight_thermo::{Database, Exit, Flow, Products, Reactant, RocketSystem};
use std::collections::HashMap;

fn rows() -> Vec<HashMap<String, String>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/cea_n2o_tank.csv");
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

fn num(r: &HashMap<String, String>, k: &str) -> f64 {
    r[k].parse().unwrap_or_else(|_| panic!("{k} = {}", r[k]))
}

#[test]
fn val_cea_n2o_tank_enthalpy_and_rocket() {
    let db = Database::nasa().unwrap();
    let rows = rows();
    assert!(rows.len() >= 50, "{} rows", rows.len());
    let (mut worst_h, mut worst_perf) = (0.0f64, 0.0f64);
    for r in &rows {
        let t = num(r, "t_tank_K");
        let sat = saturation::at_t(t).unwrap();
        let h = n2o_enthalpy_j_mol(db, t, sat.liquid.h_j_kg).unwrap();
        let dh = (h - 1e3 * num(r, "ox_h_kJ_mol")).abs();
        worst_h = worst_h.max(dh);
        assert!(dh < 1.0, "T {t}: {h} J/mol vs CEA row {}", r["ox_h_kJ_mol"]);
        let ox = n2o_reactant(db, &Upstream::saturated_liquid(&sat)).unwrap();
        let fuel = if r["fuel_formula"].is_empty() {
            Reactant::new(r["fuel"].clone(), 298.15)
        } else {
            Reactant::with_formula(
                r["fuel"].clone(),
                &r["fuel_formula"],
                1e3 * num(r, "fuel_h_kJ_mol"),
                298.15,
            )
            .unwrap()
        };
        let frozen = num(r, "frozen") != 0.0;
        let products = if frozen {
            Products::Named(N2O_PRODUCTS.iter().map(|s| s.to_string()).collect())
        } else {
            Products::All
        };
        let sys = RocketSystem::new(db, &fuel, &ox, &products).unwrap();
        let flow = if frozen { Flow::Frozen } else { Flow::Shifting };
        let sol = sys
            .rocket(
                num(r, "of"),
                1e5 * num(r, "pc_bar"),
                &[Exit::AreaRatio(num(r, "area_ratio"))],
                flow,
                None,
            )
            .unwrap();
        for (name, ours, cea) in [
            ("Tc", sol.chamber.t_k, num(r, "Tc")),
            ("MWc", 1e3 * sol.chamber.molar_mass_kg_mol, num(r, "MWc")),
            ("cstar", sol.cstar_m_s, num(r, "cstar")),
            ("ivac", sol.isp_vacuum_m_s(0), num(r, "ivac")),
        ] {
            let e = (ours / cea - 1.0).abs();
            worst_perf = worst_perf.max(e);
            assert!(
                e < 1e-3,
                "{} T {t} O/F {} frozen {frozen}: {name} {ours} vs CEA {cea}",
                r["fuel"],
                r["of"]
            );
        }
    }
    eprintln!(
        "val_cea_n2o_tank: {} rows, worst enthalpy difference {worst_h:.3e} J/mol, worst \
         relative performance difference {worst_perf:.3e}",
        rows.len()
    );
}
