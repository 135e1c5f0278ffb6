//! Property test over batch rows (the same parser and solver `hyflight rocket` uses): any cells,
//! including 0, negatives, NaN, inf, ±1e308, empty strings, stray units and random text, give
//! either finite results or an error that names its field; never a panic, never a non-finite
//! number.

use hyflight_thermo::batch::{self, Columns, INPUT_COLUMNS, REACTANT_COLUMNS};
use hyflight_thermo::{Database, Transport};
use proptest::prelude::*;

/// A numeric cell: special values, random magnitudes, with or without a unit or junk.
fn number_cell() -> impl Strategy<Value = String> {
    let special = prop::sample::select(vec![
        "0", "-0", "-1", "1", "NaN", "nan", "inf", "-inf", "infinity", "1e308", "-1e308", "1e-308",
        "5e-324", "", " ", "1e", "--2", "2.0.1", "0x10", "1_000",
    ])
    .prop_map(String::from);
    let value = (-400.0f64..400.0, -320i32..320).prop_map(|(m, e)| format!("{m}e{e}"));
    let plain = (0.0f64..100.0).prop_map(|v| format!("{v}"));
    let unit = prop::sample::select(vec!["", "", "", " bar", "Pa", " K", "kJ/mol", " m", "%"]);
    (prop_oneof![special, value, plain], unit).prop_map(|(v, u)| format!("{v}{u}"))
}

fn name_cell() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "C8H16,1-octene",
            "O2",
            "H2",
            "CH4",
            "Paraffin",
            "N2O",
            "",
            "Xy",
            "C(gr)"
        ])
        .prop_map(String::from),
        "[ -~]{0,12}",
    ]
}

fn formula_cell() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(String::new()),
        Just(String::new()),
        Just("C 7.337 H 10.982 O 0.058".to_string()),
        (number_cell(), number_cell()).prop_map(|(a, b)| format!("C {a} H {b}")),
        "[A-Za-z0-9 .]{0,16}",
    ]
}

fn enthalpy_cell() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(String::new()),
        Just("-58 kJ/mol".to_string()),
        number_cell(),
        (
            number_cell(),
            prop::sample::select(vec!["kJ/mol", "J/mol", "kcal/mol", "kJ/kg"])
        )
            .prop_map(|(v, u)| format!("{v} {u}")),
    ]
}

/// Mostly a good value (so that most rows reach the solver), sometimes a nasty one.
fn mostly(good: BoxedStrategy<String>, nasty: BoxedStrategy<String>) -> BoxedStrategy<String> {
    prop_oneof![14 => good, 1 => nasty].boxed()
}

fn pick(v: &[&'static str]) -> BoxedStrategy<String> {
    prop::sample::select(v.to_vec())
        .prop_map(String::from)
        .boxed()
}

fn range(lo: f64, hi: f64) -> BoxedStrategy<String> {
    (lo..hi).prop_map(|v| v.to_string()).boxed()
}

fn row() -> impl Strategy<Value = Vec<String>> {
    (
        (
            mostly(
                pick(&["C8H16,1-octene", "H2", "CH4", "Paraffin"]),
                name_cell().boxed(),
            ),
            mostly(pick(&["298.15"]), number_cell().boxed()),
            mostly(pick(&["O2", "N2O"]), name_cell().boxed()),
            mostly(
                prop_oneof![pick(&["298.15"]), range(250.0, 900.0)].boxed(),
                number_cell().boxed(),
            ),
        ),
        (
            mostly(
                pick(&["paper", "all", "all"]),
                pick(&["", "CO2 H2O", "O2 Xx", "H2O", "junk"]),
            ),
            mostly(range(0.3, 9.0), number_cell().boxed()),
            mostly(range(1e4, 2e7), number_cell().boxed()),
            mostly(range(1.0, 80.0), number_cell().boxed()),
            mostly(pick(&["0", "1"]), pick(&["", "yes", "2", "-1", "x"])),
        ),
        (
            mostly(pick(&[""]), formula_cell().boxed()),
            mostly(pick(&["", "-58 kJ/mol"]), enthalpy_cell().boxed()),
            mostly(pick(&[""]), formula_cell().boxed()),
            mostly(pick(&["", "65.55 kJ/mol"]), enthalpy_cell().boxed()),
        ),
    )
        .prop_map(
            |((f, tf, o, to), (p, of, pc, eps, fr), (ff, fh, of_, oh))| {
                vec![f, tf, o, to, p, of, pc, eps, fr, ff, fh, of_, oh]
            },
        )
}

/// The fields an error may name: the columns, or the station / product set / solve it concerns.
fn names_a_field(msg: &str) -> bool {
    INPUT_COLUMNS
        .iter()
        .chain(REACTANT_COLUMNS.iter())
        .any(|c| msg.starts_with(c))
        || msg.starts_with("product set")
        || msg.starts_with("exit 1")
        || msg.starts_with("throat")
        || msg.contains("equilibrium did not converge")
        || msg.contains("equilibrium temperature")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, ..ProptestConfig::default() })]

    #[test]
    fn prop_batch_row_no_panic_no_non_finite_error_names_field(cells in row()) {
        let header: Vec<&str> = INPUT_COLUMNS.iter().chain(REACTANT_COLUMNS.iter()).copied().collect();
        let cols = Columns::from_header(&header).unwrap();
        let fields: Vec<&str> = cells.iter().map(String::as_str).collect();
        let db = Database::nasa().unwrap();
        let tr = Transport::nasa().unwrap();
        let result = batch::parse_row(&cols, &fields)
            .and_then(|case| {
                let sys = batch::system_for(db, tr, &case)?;
                batch::solve_case(&sys, &case, None)
            })
            .and_then(|sol| batch::result_fields(&sol));
        match result {
            Ok(out) => {
                for c in out.iter().filter(|c| !c.is_empty()) {
                    let v: f64 = c.parse().unwrap();
                    prop_assert!(v.is_finite(), "{cells:?} -> {out:?}");
                }
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(names_a_field(&msg), "{cells:?}: {msg}");
                prop_assert!(msg.len() < 600, "long message: {msg}");
                prop_assert!(!msg.contains("000000000000000"), "unreadable number: {msg}");
            }
        }
    }
}
