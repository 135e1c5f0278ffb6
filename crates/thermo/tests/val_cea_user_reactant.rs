//! NASA CEA 3.3.4 reference for user reactants (data/reference/cea_user_reactants.csv, made by
//! tools/cea/make_user_reactant_reference.py; provenance in data/reference/cea_user_reactants.md):
//! a fuel given by its formula and assigned enthalpy ("C 7.337 H 10.982 O 0.058", −58 kJ/mol),
//! thermo.inp's `Paraffin` record, and liquid N2O as N2O at an assigned 65.55 kJ/mol, each fed to
//! CEA exactly as here. Tolerance 0.1 % on Tc, MWc, Tt, Te, c* and vacuum Isp on every row.

mod common;

use common::{num, read_rows, rel, Row};
use hyflight_thermo::{Database, Exit, Flow, Products, Reactant, RocketSystem};

fn reactant(row: &Row, who: &str, t_col: &str) -> Reactant {
    let name = row[who].clone();
    let formula = &row[&format!("{who}_formula")];
    let h = &row[&format!("{who}_h_kJ_mol")];
    let t = num(row, t_col);
    if formula.is_empty() {
        Reactant::new(name, t)
    } else {
        let h: f64 = h.parse().unwrap();
        Reactant::with_formula(name, formula, h * 1e3, t).unwrap()
    }
}

fn products(tag: &str) -> Products {
    match tag {
        "all" => Products::All,
        other => Products::Named(other.split_whitespace().map(String::from).collect()),
    }
}

/// Check the rows of one fuel/oxidizer pair; returns (rows, worst relative error).
fn check(fuel: &str, ox: &str) -> (usize, f64) {
    let db = Database::nasa().unwrap();
    let mut worst: f64 = 0.0;
    let mut n = 0;
    let mut bad = Vec::new();
    for row in read_rows("cea_user_reactants.csv")
        .iter()
        .filter(|r| r["fuel"] == fuel && r["oxidizer"] == ox)
    {
        let sys = RocketSystem::new(
            db,
            &reactant(row, "fuel", "t_fuel"),
            &reactant(row, "oxidizer", "t_ox"),
            &products(&row["products"]),
        )
        .unwrap();
        let flow = if num(row, "frozen") != 0.0 {
            Flow::Frozen
        } else {
            Flow::Shifting
        };
        let (of, pc, eps) = (
            num(row, "of"),
            num(row, "pc_bar") * 1e5,
            num(row, "area_ratio"),
        );
        let r = sys
            .rocket(of, pc, &[Exit::AreaRatio(eps)], flow, None)
            .unwrap_or_else(|e| panic!("{fuel}/{ox} O/F {of} pc {pc} ε {eps}: {e}"));
        for (col, v) in [
            ("Tc", r.chamber.t_k),
            ("MWc", r.chamber.molar_mass_kg_mol * 1e3),
            ("Tt", r.throat.t_k),
            ("Te", r.exits[0].t_k),
            ("cstar", r.cstar_m_s),
            ("ivac", r.isp_vacuum_m_s(0)),
        ] {
            let e = rel(v, num(row, col));
            worst = worst.max(e);
            if e > 1e-3 {
                bad.push(format!(
                    "{fuel}/{ox} {flow:?} O/F {of} pc {pc} ε {eps}: {col} {v} vs CEA {} ({e:.1e})",
                    row[col]
                ));
            }
        }
        n += 1;
    }
    assert!(n >= 8, "{fuel}/{ox}: only {n} rows");
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    (n, worst)
}

#[test]
fn val_cea_user_reactant_wax_formula_o2() {
    let (n, worst) = check("wax", "O2");
    eprintln!("wax/O2: {n} rows, worst {worst:.2e}");
}

#[test]
fn val_cea_user_reactant_wax_formula_n2o_liquid() {
    let (n, worst) = check("wax", "N2O(L)");
    eprintln!("wax/N2O(L): {n} rows, worst {worst:.2e}");
}

#[test]
fn val_cea_user_reactant_paraffin_record_n2o_liquid() {
    let (n, worst) = check("Paraffin", "N2O(L)");
    eprintln!("Paraffin/N2O(L): {n} rows, worst {worst:.2e}");
}

/// Liquid N2O as thermo.inp's N2O record with an assigned enthalpy is the same reactant as the
/// formula "N 2 O 1" at that enthalpy: same elements, molar mass (atomic weights vs the record's
/// 44.0128 g/mol) and enthalpy, so the same rocket to round-off.
#[test]
fn n2o_record_with_enthalpy_eq_n2o_formula() {
    let db = Database::nasa().unwrap();
    let h = 65_550.0;
    let by_name = Reactant::new("N2O", 298.15).with_enthalpy(h);
    let by_formula = Reactant::with_formula("N2O(L)", "N 2 O 1", h, 298.15).unwrap();
    let fuel = Reactant::new("Paraffin", 298.15);
    let run = |ox: &Reactant| {
        RocketSystem::new(db, &fuel, ox, &Products::All)
            .unwrap()
            .rocket(7.5, 3e6, &[Exit::AreaRatio(10.0)], Flow::Shifting, None)
            .unwrap()
    };
    let (a, b) = (run(&by_name), run(&by_formula));
    assert!(rel(a.chamber.t_k, b.chamber.t_k) < 1e-9);
    assert!(rel(a.isp_vacuum_m_s(0), b.isp_vacuum_m_s(0)) < 1e-9);
}

/// The formula's molar mass is Σ n_i M_i with the standard atomic weights CEA uses.
#[test]
fn formula_molar_mass_eq_sum_of_atomic_weights() {
    let f = hyflight_thermo::parse_formula("C 7.337 H 10.982 O 0.058").unwrap();
    let m: f64 = f
        .iter()
        .map(|(e, a)| a * hyflight_thermo::atomic_weight_kg_mol(e).unwrap())
        .sum();
    let expect = 7.337 * 12.0107e-3 + 10.982 * 1.00794e-3 + 0.058 * 15.9994e-3;
    assert!(rel(m, expect) < 1e-14);
    // Same as thermo.inp's record of a real molecule: CO2 44.0095 g/mol.
    let co2: f64 = hyflight_thermo::parse_formula("C 1 O 2")
        .unwrap()
        .iter()
        .map(|(e, a)| a * hyflight_thermo::atomic_weight_kg_mol(e).unwrap())
        .sum();
    assert!(rel(co2, db_mw("CO2")) < 1e-6);
}

fn db_mw(name: &str) -> f64 {
    Database::nasa()
        .unwrap()
        .get(name)
        .unwrap()
        .molar_mass_kg_mol
}

#[test]
fn bad_formulas_and_enthalpies_say_what() {
    for (f, expect) in [
        ("", "empty"),
        ("C 7.3 H", "pairs"),
        ("Xx 1", "'Xx'"),
        ("C abc", "not a number"),
        ("C -1", "≥ 0"),
        ("C 0 H 0", "> 0"),
        ("C inf", "finite"),
    ] {
        let e = hyflight_thermo::parse_formula(f).unwrap_err().to_string();
        assert!(e.contains(expect), "{f}: {e}");
    }
    let h = |t: &str| hyflight_thermo::parse_molar_enthalpy("fuel_enthalpy", t);
    assert_eq!(h("-58 kJ/mol").unwrap(), -58_000.0);
    assert_eq!(h("-58000").unwrap(), -58_000.0);
    assert_eq!(h("1e3 J/mol").unwrap(), 1e3);
    assert_eq!(h("-1 kcal/mol").unwrap(), -4184.0);
    for t in ["", "abc", "5 kJ/kg", "inf", "1e308 kJ/mol", "NaN"] {
        let e = h(t).unwrap_err().to_string();
        assert!(e.starts_with("fuel_enthalpy:"), "{t}: {e}");
    }
    // A formula without enthalpy is an error naming the enthalpy.
    let db = Database::nasa().unwrap();
    let mut r = Reactant::with_formula("wax", "C 1 H 2", 0.0, 298.15).unwrap();
    r.enthalpy_j_mol = None;
    let e = RocketSystem::new(db, &r, &Reactant::new("O2", 298.15), &Products::All)
        .unwrap_err()
        .to_string();
    assert!(e.contains("fuel enthalpy"), "{e}");
}
