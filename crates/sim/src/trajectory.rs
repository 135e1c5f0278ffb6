//! The trajectory table: one row per flight sample, the flight's quantities (SI, the unit in each
//! column name) followed by the engine's own channels of the step (empty while coasting), typed in
//! memory and written as CSV directly (buffered, one pass; no non-finite number is ever written).
//!
//! ## Reference
//! docs/model.md §12 (recorded quantities).

use crate::error::{SimError, SimResult};
use hyflight_flight::engine::EngineChannels;
use hyflight_flight::record::{FlightRecord, Sample, CSV_COLUMNS};
use std::io::Write;

/// One column's values.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    /// Numbers; `None` is an empty cell (a quantity not computed at that row).
    Number(Vec<Option<f64>>),
    /// Short names (`control_branch`, `kind`).
    Text(Vec<&'static str>),
}

impl ColumnData {
    fn len(&self) -> usize {
        match self {
            ColumnData::Number(v) => v.len(),
            ColumnData::Text(v) => v.len(),
        }
    }
}

/// A trajectory as named, typed columns (all of one length).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    pub columns: Vec<(String, ColumnData)>,
}

impl Trajectory {
    /// The table of a flight record: the flight columns ([`CSV_COLUMNS`]) then `S::COLUMNS`.
    /// Fails, naming the column and the time, on any non-finite number.
    pub fn from_record<S: EngineChannels>(record: &FlightRecord<S>) -> SimResult<Trajectory> {
        let n = record.samples.len();
        let numeric = CSV_COLUMNS.len() - 2;
        let mut flight: Vec<Vec<Option<f64>>> = vec![Vec::with_capacity(n); numeric];
        let mut branch = Vec::with_capacity(n);
        let mut kind = Vec::with_capacity(n);
        let mut engine: Vec<Vec<Option<f64>>> = vec![Vec::with_capacity(n); S::COLUMNS.len()];
        for s in &record.samples {
            for (k, (name, v)) in s.numbers().into_iter().enumerate() {
                if let Some(x) = v {
                    finite(name, s.t_s, x)?;
                }
                flight[k].push(v);
            }
            branch.push(s.control_branch.as_str());
            kind.push(s.kind.as_str());
            match &s.engine {
                Some(e) => {
                    let values = e.values();
                    for ((col, name), x) in engine.iter_mut().zip(S::COLUMNS).zip(values) {
                        finite(name, s.t_s, x)?;
                        col.push(Some(x));
                    }
                }
                None => engine.iter_mut().for_each(|c| c.push(None)),
            }
        }
        let mut columns = Vec::with_capacity(CSV_COLUMNS.len() + S::COLUMNS.len());
        let mut flight = flight.into_iter();
        for name in CSV_COLUMNS {
            let data = match name {
                "control_branch" => ColumnData::Text(std::mem::take(&mut branch)),
                "kind" => ColumnData::Text(std::mem::take(&mut kind)),
                _ => ColumnData::Number(flight.next().unwrap_or_default()),
            };
            columns.push((name.to_string(), data));
        }
        for (name, data) in S::COLUMNS.iter().zip(engine) {
            columns.push((name.to_string(), ColumnData::Number(data)));
        }
        Ok(Trajectory { columns })
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }

    /// True when the table has no row.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&ColumnData> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }

    /// The numbers of column `name` (`None` where it is not a numeric column).
    pub fn numbers(&self, name: &str) -> Option<&[Option<f64>]> {
        match self.column(name)? {
            ColumnData::Number(v) => Some(v),
            ColumnData::Text(_) => None,
        }
    }

    /// Write the table as CSV (header, then one line per row; shortest round-trip numbers), in
    /// one pass through a single buffer; the same bytes as [`write_record_csv`].
    pub fn write_csv<W: Write>(&self, w: W) -> std::io::Result<()> {
        let mut out = CsvRows::new(w, self.columns.len());
        let header: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
        out.header(&header)?;
        for i in 0..self.len() {
            for (k, (_, col)) in self.columns.iter().enumerate() {
                match col {
                    ColumnData::Number(v) => out.number(k, v[i])?,
                    ColumnData::Text(v) => out.text(k, v[i])?,
                }
            }
            out.end_row()?;
        }
        out.finish()
    }
}

/// Check that every number of a flight record's table is finite (the error names the column and
/// the time), without building the table: what [`Trajectory::from_record`] refuses.
pub fn check_record<S: EngineChannels>(record: &FlightRecord<S>) -> SimResult<()> {
    check_samples(&record.samples)
}

/// [`check_record`] of some of a record's samples.
fn check_samples<S: EngineChannels>(samples: &[Sample<S>]) -> SimResult<()> {
    for s in samples {
        for (name, v) in s.numbers() {
            if let Some(x) = v {
                finite(name, s.t_s, x)?;
            }
        }
        if let Some(e) = &s.engine {
            for (name, x) in S::COLUMNS.iter().zip(e.values()) {
                finite(name, s.t_s, x)?;
            }
        }
    }
    Ok(())
}

/// Write a flight record's trajectory table as CSV straight from the record (no copy into
/// columns): byte for byte what `Trajectory::from_record(record)?.write_csv(w)` writes. The
/// record is checked first ([`check_record`]), so a non-finite number fails before any byte is
/// written; the error is then an `InvalidData` I/O error carrying the checked message.
///
/// A long record is formatted in two halves at once (rayon): the first is written as it is
/// formatted while the second is formatted into memory on another thread, then written. The
/// bytes are the same as one pass (each half starts its repeated-cell cache afresh, which only
/// changes what is reused, not the text).
pub fn write_record_csv<S: EngineChannels + Sync, W: Write>(
    record: &FlightRecord<S>,
    mut w: W,
) -> std::io::Result<()> {
    check_record(record).map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))?;
    /// Below this many rows one pass is as fast.
    const SPLIT_AT: usize = 8192;
    let samples = &record.samples[..];
    if samples.len() < SPLIT_AT {
        let mut out = CsvRows::for_record::<S>(&mut w)?;
        write_rows::<S, _>(&mut out, samples)?;
        return out.finish();
    }
    let (first, second) = samples.split_at(samples.len() / 2);
    let columns = CSV_COLUMNS.len() + S::COLUMNS.len();
    let mut second_text: Option<std::io::Result<Vec<u8>>> = None;
    // The second half is a task for another thread; the first is formatted and written here
    // (the writer never leaves this thread). A thread that is free takes the task; if none is,
    // this thread runs it itself at the end of the scope.
    let first_result = rayon::in_place_scope(|scope| {
        let slot = &mut second_text;
        scope.spawn(move |_| {
            *slot = Some((|| {
                // About the size of the text (≈ 190 bytes a row without engine channels).
                let mut text = Vec::with_capacity(second.len() * (8 * columns + 40));
                let mut out = CsvRows::new(&mut text, columns);
                write_rows::<S, _>(&mut out, second)?;
                out.finish()?;
                Ok(text)
            })());
        });
        let mut out = CsvRows::for_record::<S>(&mut w)?;
        write_rows::<S, _>(&mut out, first)?;
        out.finish()
    });
    first_result?;
    match second_text {
        Some(text) => w.write_all(&text?)?,
        None => {
            return Err(std::io::Error::other(
                "the second half of the table was not formatted",
            ))
        }
    }
    w.flush()
}

/// The rows of `samples`, in order.
fn write_rows<S: EngineChannels, W: Write>(
    out: &mut CsvRows<W>,
    samples: &[Sample<S>],
) -> std::io::Result<()> {
    let blank = vec![None; S::COLUMNS.len()];
    for s in samples {
        let n = s.numbers();
        // CSV_COLUMNS order: 14 numbers, control_branch, kind, then the 3 planar numbers.
        for (k, (_, v)) in n[..14].iter().enumerate() {
            out.number(k, *v)?;
        }
        out.text(14, s.control_branch.as_str())?;
        out.text(15, s.kind.as_str())?;
        for (k, (_, v)) in n[14..].iter().enumerate() {
            out.number(16 + k, *v)?;
        }
        match &s.engine {
            Some(e) => {
                for (k, x) in e.values().into_iter().enumerate() {
                    out.number(CSV_COLUMNS.len() + k, Some(x))?;
                }
            }
            None => {
                for (k, x) in blank.iter().enumerate() {
                    out.number(CSV_COLUMNS.len() + k, *x)?;
                }
            }
        }
        out.end_row()?;
    }
    Ok(())
}

/// CSV rows formatted into one reused buffer handed to the writer in large pieces (no String
/// per cell or row). A number equal (bit for bit) to the one above it in its column reuses that
/// cell's text instead of formatting it again: a coasting flight repeats its mass, thrust, Isp…
/// on every row. Numbers are written shortest round-trip ([`shortest`]), so the text is the same
/// either way.
struct CsvRows<W: Write> {
    w: W,
    /// The rows not yet written: `buf[..pos]`. `buf` has a fixed length, so that a cell is
    /// copied as a fixed-size block (24 bytes) and only `pos` moves by the cell's length.
    buf: Vec<u8>,
    pos: usize,
    digits: zmij::Buffer,
    /// Per column: the bits of the last number formatted and its text.
    last: Vec<(u64, [u8; 24], u8)>,
    first_in_row: bool,
}

impl<W: Write> CsvRows<W> {
    const FLUSH_AT: usize = 1 << 16;
    /// Room kept for one cell (a separator and at most 24 bytes of text).
    const CELL: usize = 32;

    fn new(w: W, columns: usize) -> Self {
        CsvRows {
            w,
            buf: vec![0; Self::FLUSH_AT + Self::CELL],
            pos: 0,
            digits: zmij::Buffer::new(),
            // A NaN pattern no finite number has: the first number of a column is formatted.
            last: vec![(f64::NAN.to_bits(), [0; 24], 0); columns],
            first_in_row: true,
        }
    }

    #[cold]
    #[inline(never)]
    fn flush_buf(&mut self) -> std::io::Result<()> {
        self.w.write_all(&self.buf[..self.pos])?;
        self.pos = 0;
        Ok(())
    }

    fn header(&mut self, names: &[&str]) -> std::io::Result<()> {
        self.w.write_all(names.join(",").as_bytes())?;
        self.w.write_all(b"\n")
    }

    /// The rows of a flight record's table: its header ([`CSV_COLUMNS`], then the engine's
    /// channels) already written to `w`.
    fn for_record<S: EngineChannels>(w: W) -> std::io::Result<Self> {
        let header: Vec<&str> = CSV_COLUMNS.iter().chain(S::COLUMNS).copied().collect();
        let mut rows = CsvRows::new(w, header.len());
        rows.header(&header)?;
        Ok(rows)
    }

    /// The separator before a cell; the room for the cell is there afterwards.
    #[inline(always)]
    fn sep(&mut self) -> std::io::Result<()> {
        if self.pos + Self::CELL > self.buf.len() {
            self.flush_buf()?;
        }
        if !self.first_in_row {
            self.buf[self.pos] = b',';
            self.pos += 1;
        }
        self.first_in_row = false;
        Ok(())
    }

    /// Column `k`'s cell: the number, or empty for `None`.
    #[inline(always)]
    fn number(&mut self, k: usize, v: Option<f64>) -> std::io::Result<()> {
        self.sep()?;
        let Some(x) = v else { return Ok(()) };
        let bits = x.to_bits();
        let (last_bits, text, len) = &mut self.last[k];
        if *last_bits != bits {
            *len = shortest(&mut self.digits, x, text) as u8;
            *last_bits = bits;
        }
        self.buf[self.pos..self.pos + 24].copy_from_slice(text);
        self.pos += *len as usize;
        Ok(())
    }

    #[inline(always)]
    fn text(&mut self, _k: usize, v: &str) -> std::io::Result<()> {
        self.sep()?;
        let v = v.as_bytes();
        if v.len() < Self::CELL {
            self.buf[self.pos..self.pos + v.len()].copy_from_slice(v);
            self.pos += v.len();
            Ok(())
        } else {
            self.flush_buf()?;
            self.w.write_all(v)
        }
    }

    #[inline(always)]
    fn end_row(&mut self) -> std::io::Result<()> {
        if self.pos + 1 > self.buf.len() {
            self.flush_buf()?;
        }
        self.buf[self.pos] = b'\n';
        self.pos += 1;
        self.first_in_row = true;
        if self.pos >= Self::FLUSH_AT {
            self.flush_buf()?;
        }
        Ok(())
    }

    fn finish(self) -> std::io::Result<()> {
        self.into_inner().map(drop)
    }

    /// [`CsvRows::finish`], giving the writer back.
    fn into_inner(mut self) -> std::io::Result<W> {
        self.flush_buf()?;
        self.w.flush()?;
        Ok(self.w)
    }
}

/// A trajectory table written while its record grows, piece by piece in order (the pieces
/// [`hyflight_flight::flight::fly_observed`] hands over): the same bytes as
/// [`write_record_csv`] of the whole record. Each piece is checked before it is written, so
/// the table stops at the first non-finite number (an `InvalidData` error naming the column and
/// the time); the caller writes into a temporary file and keeps it only if everything passed.
pub struct RecordCsvStream<S: EngineChannels, W: Write> {
    rows: CsvRows<W>,
    _channels: std::marker::PhantomData<S>,
}

impl<S: EngineChannels, W: Write> RecordCsvStream<S, W> {
    /// Start the table: its header goes to `w`.
    pub fn new(w: W) -> std::io::Result<Self> {
        Ok(RecordCsvStream {
            rows: CsvRows::for_record::<S>(w)?,
            _channels: std::marker::PhantomData,
        })
    }

    /// The next samples of the record, in order.
    pub fn push(&mut self, samples: &[Sample<S>]) -> std::io::Result<()> {
        check_samples(samples)
            .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))?;
        write_rows::<S, _>(&mut self.rows, samples)
    }

    /// The table is complete: everything flushed to the writer, which is given back.
    pub fn finish(self) -> std::io::Result<W> {
        self.rows.into_inner()
    }
}

/// The shortest text that reads back as `x` (finite), written into `out`; returns its length.
/// Plain decimals from 1e-5 up to 1e16, exponent form outside (`1e16`, `2.5e-7`, no `+`), as
/// ryu spells them (the tables' format before zmij). The digits come from zmij (a Schubfach/yy
/// shortest-digit algorithm, about twice as fast as ryu here); its only difference in spelling,
/// the `+` of a positive exponent, is dropped, so a table is the same text whichever is used.
#[inline]
pub(crate) fn shortest(digits: &mut zmij::Buffer, x: f64, out: &mut [u8; 24]) -> usize {
    let s = digits.format_finite(x).as_bytes();
    if x.abs() < 1e16 {
        // Plain decimal or a negative exponent: no `+`.
        out[..s.len()].copy_from_slice(s);
        return s.len();
    }
    let mut n = 0;
    for &b in s {
        if b != b'+' {
            out[n] = b;
            n += 1;
        }
    }
    n
}

#[inline]
fn finite(column: &str, t_s: f64, value: f64) -> SimResult<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(non_finite(column, t_s, value))
    }
}

/// The error of [`finite`], kept out of line: the check runs for every cell of a table.
#[cold]
#[inline(never)]
fn non_finite(column: &str, t_s: f64, value: f64) -> SimError {
    SimError::NonFinite {
        table: "trajectory",
        column: column.to_string(),
        t_s,
        value,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hyflight_flight::control::ControlBranch;
    use hyflight_flight::record::SampleKind;

    fn text_of(x: f64) -> String {
        let mut out = [0u8; 24];
        let n = shortest(&mut zmij::Buffer::new(), x, &mut out);
        String::from_utf8(out[..n].to_vec()).unwrap()
    }

    /// The spelling the tables had with ryu: plain decimals in [1e-5, 1e16), exponent form
    /// outside it without a `+`.
    #[test]
    fn regress_shortest_keeps_the_ryu_spelling() {
        for (x, want) in [
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (1.0, "1.0"),
            (0.1 + 0.2, "0.30000000000000004"),
            (72.73085296515826, "72.73085296515826"),
            (1e-5, "0.00001"),
            (9.9e-6, "9.9e-6"),
            (1.5e-4, "0.00015"),
            (1e15, "1000000000000000.0"),
            (1e16, "1e16"),
            (-2.5e-12, "-2.5e-12"),
            (1.7976931348623157e308, "1.7976931348623157e308"),
            (5e-324, "5e-324"),
        ] {
            assert_eq!(text_of(x), want, "{x:e}");
        }
    }

    proptest::proptest! {
        /// Every finite f64 reads back bit for bit from its text, which never holds a `+`.
        #[test]
        fn shortest_round_trips(bits in proptest::prelude::any::<u64>()) {
            let x = f64::from_bits(bits);
            proptest::prop_assume!(x.is_finite());
            let t = text_of(x);
            proptest::prop_assert!(!t.contains('+'), "{}", t);
            proptest::prop_assert_eq!(t.parse::<f64>().unwrap().to_bits(), bits);
        }
    }

    #[derive(Debug, Clone)]
    struct Two(f64, f64);

    impl EngineChannels for Two {
        const COLUMNS: &'static [&'static str] = &["a_pa", "b"];
        fn values(&self) -> Vec<f64> {
            vec![self.0, self.1]
        }
    }

    fn sample(t_s: f64, kind: SampleKind, engine: Option<Two>) -> Sample<Two> {
        Sample {
            t_s,
            altitude_m: 10.0 * t_s,
            velocity_m_s: 1.0,
            acceleration_m_s2: 0.5,
            mass_kg: 100.0,
            mdot_kg_s: 1.0,
            throttle_ratio: 1.0,
            min_throttle_ratio: None,
            thrust_n: 2000.0,
            drag_n: 1.0,
            mach: 0.01,
            dynamic_pressure_pa: 0.6,
            isp_s: 200.0,
            switching_f: 1.0,
            control_branch: ControlBranch::AboveSurface,
            kind,
            engine,
            downrange_m: None,
            horizontal_velocity_m_s: None,
            flight_path_angle_deg: None,
        }
    }

    /// Engine channels ride on their own rows; empty cells where there are none.
    #[test]
    fn engine_channels_follow_the_flight_columns() {
        let rec = FlightRecord {
            samples: vec![
                sample(0.0, SampleKind::Step, Some(Two(3e6, 1.5))),
                sample(0.01, SampleKind::Apogee, None),
            ],
        };
        let t = Trajectory::from_record(&rec).unwrap();
        assert_eq!(t.len(), 2);
        let mut out = Vec::new();
        t.write_csv(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert!(
            lines[0].starts_with("time_s,altitude_m,")
                && lines[0].ends_with(
                    ",kind,downrange_m,horizontal_velocity_m_s,flight_path_angle_deg,a_pa,b"
                )
        );
        assert!(
            lines[1].ends_with(",above_surface,step,,,,3000000.0,1.5"),
            "{}",
            lines[1]
        );
        assert!(lines[2].ends_with(",apogee,,,,,"), "{}", lines[2]);
        // min_throttle_ratio not computed: an empty cell, not NaN.
        assert!(lines[1].contains(",1.0,,2000.0,"), "{}", lines[1]);
        for l in &lines {
            assert_eq!(l.split(',').count(), lines[0].split(',').count());
        }
    }

    /// Identity: the table streamed from the record is byte for byte the table built in columns
    /// and then written (repeated numbers reuse their text, empty cells stay empty, a non-finite
    /// number fails before anything is written).
    #[test]
    fn record_csv_eq_trajectory_csv() {
        // 300 rows: one pass; 20 001 rows: the two-halves path (an odd count, a half boundary
        // inside a run of repeated cells).
        for n in [300usize, 20_001] {
            let mut samples = Vec::new();
            for k in 0..n {
                let t = k as f64 * 0.01;
                let engine = (k < 120).then_some(Two(3e6 - k as f64, 1.5));
                let kind = if k == n - 1 {
                    SampleKind::Apogee
                } else {
                    SampleKind::Step
                };
                let mut s = sample(t, kind, engine);
                s.mass_kg = if k < 120 {
                    100.0 - 0.1 * k as f64
                } else {
                    88.0
                };
                s.min_throttle_ratio = (k % 7 == 0).then_some(0.25 + k as f64 * 1e-9);
                s.downrange_m = (k > 200).then_some(-1.5e-7 * k as f64);
                s.mach = if k > n / 3 {
                    1e17 + k as f64 * 1e3
                } else {
                    0.01
                };
                samples.push(s);
            }
            let rec = FlightRecord { samples };
            let mut a = Vec::new();
            Trajectory::from_record(&rec)
                .unwrap()
                .write_csv(&mut a)
                .unwrap();
            let mut b = Vec::new();
            write_record_csv(&rec, &mut b).unwrap();
            assert_eq!(a.len(), b.len(), "{n} rows");
            assert!(a == b, "{n} rows: the texts differ");
            let text = String::from_utf8(b).unwrap();
            assert_eq!(text.lines().count(), n + 1);
            assert!(
                text.contains(",1e17,") || text.contains("e17,"),
                "exponent form written"
            );
            assert!(!text.contains('+'));

            let mut bad = rec.clone();
            bad.samples[150].drag_n = f64::INFINITY;
            let mut c = Vec::new();
            let e = write_record_csv(&bad, &mut c).unwrap_err().to_string();
            assert!(e.contains("drag_n") && e.contains("1.5"), "{e}");
            assert!(c.is_empty());
        }
    }

    /// No NaN or inf reaches a trajectory table: the error names the column and the time.
    #[test]
    fn non_finite_values_are_refused_with_column_and_time() {
        let mut s = sample(0.01, SampleKind::Step, None);
        s.switching_f = f64::NAN;
        let e = Trajectory::from_record(&FlightRecord { samples: vec![s] })
            .unwrap_err()
            .to_string();
        assert!(e.contains("switching_f") && e.contains("0.01"), "{e}");
        let s = sample(0.02, SampleKind::Step, Some(Two(1.0, f64::INFINITY)));
        let e = Trajectory::from_record(&FlightRecord { samples: vec![s] })
            .unwrap_err()
            .to_string();
        assert!(e.contains("column b") && e.contains("inf"), "{e}");
    }
}
