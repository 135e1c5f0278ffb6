//! The streaming batch runner (hyflight_thermo::batch): results identical for any thread count
//! and chunk size, input order kept, one bad row (invalid UTF-8, an unterminated quote, a bad
//! number) is that row's error, bad headers are errors, the output file is replaced atomically,
//! and no non-finite number is ever written.

use hyflight_thermo::batch::{self, BatchOptions, Progress, RESULT_COLUMNS};
use hyflight_thermo::{Database, Exit, Flow, Products, Reactant, RocketSystem, Transport};

const HEADER: &str = "note,fuel,fuel_temperature_K,oxidizer,oxidizer_temperature_K,products,of,chamber_pressure_Pa,area_ratio,frozen";

fn run_bytes(input: &[u8], opts: &BatchOptions) -> (Vec<u8>, batch::BatchSummary) {
    let mut out = Vec::new();
    let s = batch::run(
        Database::nasa().unwrap(),
        Transport::nasa().unwrap(),
        input,
        "test.csv",
        &mut out,
        opts,
        &mut |_: &Progress| {},
    )
    .unwrap();
    (out, s)
}

fn rows(out: &[u8]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut rdr = csv::Reader::from_reader(out);
    let h = rdr.headers().unwrap().iter().map(String::from).collect();
    let r = rdr
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (h, r)
}

/// A batch of `n` rows: 1-octene/O2 frozen and shifting, O/F and pc varying, every 37th row bad.
fn sample(n: usize) -> String {
    let mut s = format!("{HEADER}\n");
    for i in 0..n {
        let of = 1.2 + 0.01 * (i % 150) as f64;
        let pc = 1e6 + 2e4 * (i % 90) as f64;
        let frozen = (i / 7) % 2;
        let eps = 2.0 + (i % 11) as f64;
        if i % 37 == 5 {
            s += &format!(
                "r{i},\"C8H16,1-octene\",298.15,O2,298.15,paper,-{of},{pc},{eps},{frozen}\n"
            );
        } else {
            s += &format!(
                "r{i},\"C8H16,1-octene\",298.15,O2,298.15,paper,{of},{pc},{eps},{frozen}\n"
            );
        }
    }
    s
}

#[test]
fn batch_identical_bytes_for_1_and_3_threads_and_any_chunk() {
    let input = sample(300);
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let (a, sa) = pool(1).install(|| run_bytes(input.as_bytes(), &BatchOptions::default()));
    let small = BatchOptions {
        chunk_rows: 64,
        ..BatchOptions::default()
    };
    let (b, sb) = pool(3).install(|| run_bytes(input.as_bytes(), &small));
    let (c, _) = pool(3).install(|| {
        run_bytes(
            input.as_bytes(),
            &BatchOptions {
                chunk_rows: 100, // rounded up to 128
                ..BatchOptions::default()
            },
        )
    });
    assert_eq!(sa, sb);
    assert_eq!(sa.rows, 300);
    assert_eq!(sa.failed, 8, "{:?}", sa.first_errors);
    assert!(a == b, "1 thread and 3 threads differ");
    assert!(a == c, "chunk sizes differ");
    // Input order kept.
    let (h, r) = rows(&a);
    assert_eq!(h.last().unwrap(), "error");
    for (i, row) in r.iter().enumerate() {
        assert_eq!(row[0], format!("r{i}"));
    }
}

#[test]
fn batch_rows_agree_with_direct_solves() {
    // A warm-started row is the same solution as a cold solve, to the solver's tolerance.
    let input = sample(80);
    let (out, _) = run_bytes(input.as_bytes(), &BatchOptions::default());
    let (h, r) = rows(&out);
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let sys = RocketSystem::new(
        Database::nasa().unwrap(),
        &Reactant::new("C8H16,1-octene", 298.15),
        &Reactant::new("O2", 298.15),
        &Products::Paper,
    )
    .unwrap();
    for row in r.iter().filter(|row| row[col("error")].is_empty()) {
        let v = |n: &str| row[col(n)].parse::<f64>().unwrap();
        let flow = if v("frozen") == 1.0 {
            Flow::Frozen
        } else {
            Flow::Shifting
        };
        let d = sys
            .rocket(
                v("of"),
                v("chamber_pressure_Pa"),
                &[Exit::AreaRatio(v("area_ratio"))],
                flow,
                None,
            )
            .unwrap();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(rel(v("isp_vacuum_m_s"), d.isp_vacuum_m_s(0)) < 1e-6);
        assert!(rel(v("exit_temperature_K"), d.exits[0].t_k) < 1e-6);
    }
}

#[test]
fn batch_invalid_utf8_and_unterminated_quote_are_row_errors() {
    let mut input = format!("{HEADER}\n").into_bytes();
    input.extend_from_slice(b"a,\"C8H16,1-octene\",298.15,O2,298.15,paper,2,3e6,5,1\n");
    input.extend_from_slice(b"b\xff\xfe,\"C8H16,1-octene\",298.15,O2,298.15,paper,2,3e6,5,1\n");
    input.extend_from_slice(b"c,\"C8H16,1-octene\",298.15,O2,298.15,paper,2.1,3e6,5,1\n");
    input.extend_from_slice(b"d,\"C8H16,1-octene,298.15,O2,298.15,paper,2.2,3e6,5,1\n");
    input.extend_from_slice(b"e,\"C8H16,1-octene\",298.15,O2,298.15,paper,2.3,3e6,5,1\n");
    let (out, s) = run_bytes(&input, &BatchOptions::default());
    let (h, r) = rows(&out);
    let err = h.iter().position(|c| c == "error").unwrap();
    assert_eq!(r[0][err], "");
    assert!(
        r[1][err].contains("line 3") && r[1][err].contains("UTF-8"),
        "{}",
        r[1][err]
    );
    assert!(
        r[1][0].starts_with('b'),
        "the row's other cells are kept: {:?}",
        r[1]
    );
    assert_eq!(r[2][err], "");
    assert!(
        r[3][err].contains("line 5") && r[3][err].contains("unterminated quote"),
        "{}",
        r[3][err]
    );
    assert_eq!(s.failed, 2);
}

#[test]
fn batch_bad_headers_are_errors() {
    let dup = "of,fuel,fuel_temperature_K,oxidizer,oxidizer_temperature_K,products,of,chamber_pressure_Pa,area_ratio,frozen\n";
    let res = format!("{HEADER},cstar_m_s\n");
    let missing = "fuel,oxidizer\n";
    for (h, expect) in [
        (dup, "column 'of' appears twice"),
        (res.as_str(), "'cstar_m_s' has the name of a result column"),
        (missing, "missing column 'fuel_temperature_K'"),
    ] {
        let mut out = Vec::new();
        let e = batch::run(
            Database::nasa().unwrap(),
            Transport::nasa().unwrap(),
            h.as_bytes(),
            "in.csv",
            &mut out,
            &BatchOptions::default(),
            &mut |_: &Progress| {},
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains(expect) && e.contains("in.csv line 1"), "{e}");
    }
}

#[test]
fn batch_never_writes_non_finite_numbers() {
    let input = format!(
        "{HEADER}\n\
         a,\"C8H16,1-octene\",298.15,O2,298.15,paper,1e-15,3e6,5,0\n\
         b,\"C8H16,1-octene\",298.15,O2,298.15,paper,2,1e308,5,0\n\
         c,\"C8H16,1-octene\",298.15,O2,298.15,paper,inf,3e6,5,0\n\
         d,\"C8H16,1-octene\",298.15,O2,298.15,paper,2,3e6,NaN,1\n\
         e,\"C8H16,1-octene\",298.15,O2,298.15,paper,2,3e6,1e308,1\n\
         f,H2,298.15,O2,298.15,all,8,1e7,1e6,1\n\
         g,\"C8H16,1-octene\",298.15,O2,298.15,paper,2,3e6,5,1\n"
    );
    let (out, s) = run_bytes(input.as_bytes(), &BatchOptions::default());
    let (h, r) = rows(&out);
    let err = h.iter().position(|c| c == "error").unwrap();
    for row in &r {
        for (k, cell) in row.iter().enumerate().skip(h.len() - RESULT_COLUMNS.len()) {
            if k != err && !cell.is_empty() {
                assert!(cell.parse::<f64>().unwrap().is_finite(), "{row:?}");
            }
        }
    }
    let e = |i: usize| r[i][err].as_str();
    assert!(e(0).starts_with("of = 1e-15"), "{}", e(0));
    assert!(e(1).starts_with("chamber_pressure_Pa = 1e308"), "{}", e(1));
    assert!(
        e(2).starts_with("of: 'inf' is not a finite number"),
        "{}",
        e(2)
    );
    assert!(e(3).starts_with("area_ratio: 'NaN'"), "{}", e(3));
    // ε = 1e308 is a valid input whose exit lies far below the data: the station's error.
    assert!(
        e(4).starts_with("exit 1: T = ") && e(4).contains("below the product data"),
        "{}",
        e(4)
    );
    assert!(
        e(5).contains("exit 1: T =") && e(5).contains("below the product data"),
        "{}",
        e(5)
    );
    assert_eq!(e(6), "");
    assert_eq!(s.failed, 6);
}

#[test]
fn batch_user_reactant_columns() {
    let input = "fuel,fuel_formula,fuel_enthalpy,fuel_temperature_K,oxidizer,oxidizer_enthalpy,oxidizer_temperature_K,products,of,chamber_pressure_Pa,area_ratio,frozen\n\
                 wax,C 7.337 H 10.982 O 0.058,-58 kJ/mol,298.15,N2O,65.55 kJ/mol,298.15,all,7.5,3e6,25,0\n\
                 Paraffin,,,298.15,N2O,65550,298.15,all,7.5,3e6,25,0\n\
                 wax,C 7.337 H 10.982 O 0.058,,298.15,O2,,298.15,all,2,3e6,5,0\n\
                 wax,C 7.337 Qq 1,-58 kJ/mol,298.15,O2,,298.15,all,2,3e6,5,0\n\
                 wax,C 7.337 H 10.982 O 0.058,-58 kJ/kg,298.15,O2,,298.15,all,2,3e6,5,0\n";
    let (out, s) = run_bytes(input.as_bytes(), &BatchOptions::default());
    let (h, r) = rows(&out);
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let db = Database::nasa().unwrap();
    let ox = Reactant::new("N2O", 298.15).with_enthalpy(65_550.0);
    let wax = Reactant::with_formula("wax", "C 7.337 H 10.982 O 0.058", -58e3, 298.15).unwrap();
    for (i, fuel) in [wax, Reactant::new("Paraffin", 298.15)].iter().enumerate() {
        let d = RocketSystem::new(db, fuel, &ox, &Products::All)
            .unwrap()
            .rocket(7.5, 3e6, &[Exit::AreaRatio(25.0)], Flow::Shifting, None)
            .unwrap();
        let v: f64 = r[i][col("isp_vacuum_m_s")].parse().unwrap();
        assert!(((v - d.isp_vacuum_m_s(0)) / v).abs() < 1e-9, "row {i}");
    }
    assert!(
        r[2][col("error")].starts_with("fuel_enthalpy:"),
        "{}",
        r[2][col("error")]
    );
    assert!(
        r[3][col("error")].starts_with("fuel_formula:") && r[3][col("error")].contains("'Qq'"),
        "{}",
        r[3][col("error")]
    );
    assert!(
        r[4][col("error")].starts_with("fuel_enthalpy:") && r[4][col("error")].contains("kj/kg"),
        "{}",
        r[4][col("error")]
    );
    assert_eq!(s.failed, 3);
}

#[test]
fn batch_file_replaced_atomically_and_progress_reported() {
    let dir = std::env::temp_dir().join(format!("hyflight_batch_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (inp, outp) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&outp, "old results\n").unwrap();
    // A header error: the old output stays as it was, no temporary file is left.
    std::fs::write(&inp, "fuel,fuel\n").unwrap();
    let db = Database::nasa().unwrap();
    let tr = Transport::nasa().unwrap();
    let opts = BatchOptions {
        chunk_rows: 64,
        ..BatchOptions::default()
    };
    assert!(batch::run_file(db, tr, &inp, &outp, &opts, &mut |_: &Progress| {}).is_err());
    assert_eq!(std::fs::read_to_string(&outp).unwrap(), "old results\n");
    let names = || -> Vec<String> {
        std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect()
    };
    assert_eq!(names().len(), 2, "{:?}", names());
    // A good batch replaces it; the hook sees every chunk.
    std::fs::write(&inp, sample(130)).unwrap();
    let mut seen: Vec<Progress> = Vec::new();
    let s = batch::run_file(db, tr, &inp, &outp, &opts, &mut |p: &Progress| {
        seen.push(*p)
    })
    .unwrap();
    assert_eq!(s.rows, 130);
    assert_eq!(
        seen.iter().map(|p| p.rows).collect::<Vec<_>>(),
        [64, 128, 130]
    );
    assert_eq!(
        seen.last().unwrap().bytes_read,
        std::fs::metadata(&inp).unwrap().len()
    );
    let (_, r) = rows(&std::fs::read(&outp).unwrap());
    assert_eq!(r.len(), 130);
    assert_eq!(names().len(), 2, "{:?}", names());
    std::fs::remove_dir_all(&dir).unwrap();
}
