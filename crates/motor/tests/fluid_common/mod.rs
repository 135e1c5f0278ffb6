//! Reading the CoolProp reference tables of `tests/data/` (see `tests/data/n2o_coolprop.md`).
#![allow(dead_code)]

use std::collections::HashMap;

/// One CSV table: the header names and the rows of numbers.
pub struct Table {
    pub cols: HashMap<String, usize>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn load(name: &str) -> Table {
        let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let mut lines = text.lines();
        let cols = lines
            .next()
            .expect("header")
            .split(',')
            .enumerate()
            .map(|(i, c)| (c.to_string(), i))
            .collect();
        let rows = lines
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
            .collect();
        Table { cols, rows }
    }

    pub fn get(&self, row: &[f64], col: &str) -> f64 {
        row[*self
            .cols
            .get(col)
            .unwrap_or_else(|| panic!("no column {col}"))]
    }
}

/// Relative difference |a/b − 1|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// Assert |a/b − 1| ≤ tol with a message naming the quantity and the state.
pub fn assert_rel(what: &str, a: f64, b: f64, tol: f64, at: &str) {
    assert!(
        rel(a, b) <= tol,
        "{what} at {at}: {a} vs CoolProp {b} (rel {:.2e} > {tol:.0e})",
        rel(a, b)
    );
}
