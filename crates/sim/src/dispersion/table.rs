//! The samples table of a dispersion, one row per (sample, case): `sample, seed, case`, each
//! dispersed parameter by its TOML path, the outputs ([`OUTPUTS`]) and `error` (empty when the
//! flight flew). Written as CSV and Parquet, streamed and whole-or-absent; the CSV is read back
//! by `merge`. Numbers are written in their shortest round-trip form, so that a table read and
//! written again is the same bytes.

use crate::error::{SimError, SimResult};
use crate::output::AtomicTarget;
use arrow_array::builder::{Float64Builder, StringBuilder, UInt64Builder};
use arrow_array::{ArrayRef, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::file::properties::WriterProperties;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::Arc;

/// The outputs of every sample, in column order (SI units, fractions of the loads).
pub const OUTPUTS: [&str; 11] = [
    "apogee_m",
    "isp_avg_s",
    "burn_time_s",
    "residual_oxidizer_kg",
    "residual_fuel_kg",
    "of_min",
    "of_max",
    "throat_area_growth_final",
    "max_q_Pa",
    "residual_oxidizer_fraction",
    "residual_fuel_fraction",
];
/// Number of outputs.
pub const N_OUT: usize = OUTPUTS.len();
/// Index of an output in [`OUTPUTS`].
pub fn output_index(name: &str) -> usize {
    OUTPUTS
        .iter()
        .position(|o| *o == name)
        .expect("a known output")
}

/// Rows of the Parquet file per row group (fixed, so that the file is a function of its rows).
pub const PARQUET_ROWS_PER_GROUP: usize = 1024;

/// One flight of a dispersion.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRow {
    pub sample: u64,
    /// Index of the case in the plan.
    pub case: usize,
    /// The dispersed values, in parameter order.
    pub values: Vec<f64>,
    /// The outputs, None when the flight failed.
    pub outputs: Option<[f64; N_OUT]>,
    pub error: Option<String>,
}

/// What the table's header and rows need besides the rows.
#[derive(Debug, Clone)]
pub struct TableMeta {
    pub seed: u64,
    pub cases: Vec<String>,
    pub parameters: Vec<String>,
    /// Key–value metadata of the Parquet file (plan hash, seed, …).
    pub parquet_metadata: Vec<(String, String)>,
}

fn num(v: f64) -> String {
    if v.is_finite() {
        let mut out = [0u8; 24];
        let n = crate::trajectory::shortest(&mut zmij::Buffer::new(), v, &mut out);
        String::from_utf8_lossy(&out[..n]).into_owned()
    } else if v.is_nan() {
        "NaN".into()
    } else if v > 0.0 {
        "inf".into()
    } else {
        "-inf".into()
    }
}

fn header(meta: &TableMeta) -> Vec<String> {
    let mut h = vec!["sample".to_string(), "seed".into(), "case".into()];
    h.extend(meta.parameters.iter().cloned());
    h.extend(OUTPUTS.iter().map(|s| s.to_string()));
    h.push("error".into());
    h
}

/// The streamed writers of samples.csv and samples.parquet.
pub struct SampleWriter {
    meta: TableMeta,
    csv: Option<(AtomicTarget, csv::Writer<BufWriter<File>>)>,
    parquet: Option<(AtomicTarget, ArrowWriter<BufWriter<File>>)>,
    schema: Arc<Schema>,
    pending: Vec<SampleRow>,
}

impl SampleWriter {
    /// Start `dir/samples.csv` and `dir/samples.parquet`.
    pub fn create(dir: &Path, meta: TableMeta) -> SimResult<SampleWriter> {
        let csv_path = dir.join("samples.csv");
        let (t, w) = AtomicTarget::create(&csv_path)?;
        let mut c = csv::Writer::from_writer(w);
        c.write_record(header(&meta))
            .map_err(|source| SimError::Csv {
                path: csv_path.clone(),
                source,
            })?;
        let mut fields = vec![
            Field::new("sample", DataType::UInt64, false),
            Field::new("seed", DataType::UInt64, false),
            Field::new("case", DataType::Utf8, false),
        ];
        for p in &meta.parameters {
            fields.push(Field::new(p, DataType::Float64, false));
        }
        for o in OUTPUTS {
            fields.push(Field::new(o, DataType::Float64, true));
        }
        fields.push(Field::new("error", DataType::Utf8, true));
        let schema = Arc::new(Schema::new(fields));
        let pq_path = dir.join("samples.parquet");
        let (pt, pw) = AtomicTarget::create(&pq_path)?;
        let props = WriterProperties::builder()
            .set_key_value_metadata(Some(
                meta.parquet_metadata
                    .iter()
                    .map(|(k, v)| parquet::file::metadata::KeyValue::new(k.clone(), v.clone()))
                    .collect(),
            ))
            .set_max_row_group_row_count(Some(PARQUET_ROWS_PER_GROUP))
            .build();
        let aw = ArrowWriter::try_new(pw, schema.clone(), Some(props))
            .map_err(|e| SimError::io(&pq_path, std::io::Error::other(e.to_string())))?;
        Ok(SampleWriter {
            meta,
            csv: Some((t, c)),
            parquet: Some((pt, aw)),
            schema,
            pending: Vec::new(),
        })
    }

    /// Append rows (in table order).
    pub fn write(&mut self, rows: &[SampleRow]) -> SimResult<()> {
        let (t, c) = self.csv.as_mut().expect("open until finish");
        for r in rows {
            let mut rec = vec![
                r.sample.to_string(),
                self.meta.seed.to_string(),
                self.meta.cases[r.case].clone(),
            ];
            rec.extend(r.values.iter().map(|&v| num(v)));
            match &r.outputs {
                Some(o) => rec.extend(o.iter().map(|&v| num(v))),
                None => rec.extend(std::iter::repeat_n(String::new(), N_OUT)),
            }
            rec.push(r.error.clone().unwrap_or_default());
            c.write_record(&rec).map_err(|source| SimError::Csv {
                path: t.path().to_path_buf(),
                source,
            })?;
        }
        self.pending.extend_from_slice(rows);
        while self.pending.len() >= PARQUET_ROWS_PER_GROUP {
            let rest = self.pending.split_off(PARQUET_ROWS_PER_GROUP);
            let group = std::mem::replace(&mut self.pending, rest);
            self.write_group(&group)?;
        }
        Ok(())
    }

    fn write_group(&mut self, rows: &[SampleRow]) -> SimResult<()> {
        let (t, w) = self.parquet.as_mut().expect("open until finish");
        let path = t.path().to_path_buf();
        let mut sample = UInt64Builder::new();
        let mut seed = UInt64Builder::new();
        let mut case = StringBuilder::new();
        let mut values: Vec<Float64Builder> = self
            .meta
            .parameters
            .iter()
            .map(|_| Float64Builder::new())
            .collect();
        let mut outs: Vec<Float64Builder> = (0..N_OUT).map(|_| Float64Builder::new()).collect();
        let mut error = StringBuilder::new();
        for r in rows {
            sample.append_value(r.sample);
            seed.append_value(self.meta.seed);
            case.append_value(&self.meta.cases[r.case]);
            for (b, &v) in values.iter_mut().zip(&r.values) {
                b.append_value(v);
            }
            for (k, b) in outs.iter_mut().enumerate() {
                b.append_option(r.outputs.map(|o| o[k]));
            }
            error.append_option(r.error.as_deref());
        }
        let mut cols: Vec<ArrayRef> = vec![
            Arc::new(sample.finish()),
            Arc::new(seed.finish()),
            Arc::new(case.finish()),
        ];
        cols.extend(values.iter_mut().map(|b| Arc::new(b.finish()) as ArrayRef));
        cols.extend(outs.iter_mut().map(|b| Arc::new(b.finish()) as ArrayRef));
        cols.push(Arc::new(error.finish()));
        let pq =
            |e: &dyn std::fmt::Display| SimError::io(&path, std::io::Error::other(e.to_string()));
        let batch = RecordBatch::try_new(self.schema.clone(), cols).map_err(|e| pq(&e))?;
        w.write(&batch).map_err(|e| pq(&e))?;
        w.flush().map_err(|e| pq(&e))?;
        Ok(())
    }

    /// Write what is pending, close both files and rename them into place.
    pub fn finish(mut self) -> SimResult<()> {
        let rest = std::mem::take(&mut self.pending);
        if !rest.is_empty() {
            self.write_group(&rest)?;
        }
        let (t, c) = self.csv.take().expect("open until finish");
        let w = c
            .into_inner()
            .map_err(|e| SimError::io(t.path(), std::io::Error::other(e.to_string())))?;
        let (pt, aw) = self.parquet.take().expect("open until finish");
        let pw = aw
            .into_inner()
            .map_err(|e| SimError::io(pt.path(), std::io::Error::other(e.to_string())))?;
        t.commit(w)?;
        pt.commit(pw)
    }
}

/// Read a samples.csv written by [`SampleWriter`] (a shard's): its rows, checked against `meta`
/// (same columns, seed and cases).
pub fn read_samples_csv(path: &Path, meta: &TableMeta) -> SimResult<Vec<SampleRow>> {
    let bad = |m: String| SimError::input(path.display().to_string(), m);
    let mut r = csv::Reader::from_path(path).map_err(|source| SimError::Csv {
        path: path.to_path_buf(),
        source,
    })?;
    let want = header(meta);
    let got: Vec<String> = r
        .headers()
        .map_err(|source| SimError::Csv {
            path: path.to_path_buf(),
            source,
        })?
        .iter()
        .map(str::to_string)
        .collect();
    if got != want {
        return Err(bad(format!(
            "columns {got:?} differ from the plan's {want:?}"
        )));
    }
    let p = meta.parameters.len();
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|source| SimError::Csv {
            path: path.to_path_buf(),
            source,
        })?;
        let line = rec.position().map(|q| q.line()).unwrap_or(0);
        let f = |i: usize| -> SimResult<f64> {
            rec[i].parse::<f64>().map_err(|_| {
                bad(format!(
                    "line {line}: column {} = '{}' is not a number",
                    want[i], &rec[i]
                ))
            })
        };
        let sample = rec[0]
            .parse::<u64>()
            .map_err(|_| bad(format!("line {line}: sample '{}' is not an index", &rec[0])))?;
        if rec[1] != meta.seed.to_string() {
            return Err(bad(format!(
                "line {line}: seed {} is not the shard's {}",
                &rec[1], meta.seed
            )));
        }
        let case = meta
            .cases
            .iter()
            .position(|c| c == &rec[2])
            .ok_or_else(|| {
                bad(format!(
                    "line {line}: case '{}' is not in the plan",
                    &rec[2]
                ))
            })?;
        let values = (0..p).map(|i| f(3 + i)).collect::<SimResult<Vec<_>>>()?;
        let outputs = if rec[3 + p].is_empty() {
            None
        } else {
            let mut o = [0.0; N_OUT];
            for (k, v) in o.iter_mut().enumerate() {
                *v = f(3 + p + k)?;
            }
            Some(o)
        };
        let e = &rec[3 + p + N_OUT];
        rows.push(SampleRow {
            sample,
            case,
            values,
            outputs,
            error: (!e.is_empty()).then(|| e.to_string()),
        });
    }
    Ok(rows)
}
