//! The trajectory table: one row per flight sample, the flight's quantities (SI, the unit in each
//! column name) followed by the engine's own channels of the step (empty while coasting), typed in
//! memory and written as CSV directly (buffered, one pass; no non-finite number is ever written).
//!
//! ## Reference
//! docs/model.md §12 (recorded quantities).

use crate::error::{SimError, SimResult};
use hyflight_flight::engine::EngineChannels;
use hyflight_flight::record::{FlightRecord, CSV_COLUMNS};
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

    /// Write the table as CSV (header, then one line per row; shortest round-trip numbers).
    /// Rows are formatted in blocks, in parallel (rayon), and written in order.
    pub fn write_csv<W: Write>(&self, w: W) -> std::io::Result<()> {
        use rayon::prelude::*;
        const BLOCK: usize = 2048;
        let mut w = std::io::BufWriter::with_capacity(1 << 16, w);
        let header: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
        w.write_all(header.join(",").as_bytes())?;
        w.write_all(b"\n")?;
        let n = self.len();
        let blocks: Vec<Vec<u8>> = (0..n.div_ceil(BLOCK))
            .into_par_iter()
            .map(|b| self.format_rows(b * BLOCK..((b + 1) * BLOCK).min(n)))
            .collect();
        for block in blocks {
            w.write_all(&block)?;
        }
        w.flush()
    }

    /// Rows `rows` as CSV lines.
    fn format_rows(&self, rows: std::ops::Range<usize>) -> Vec<u8> {
        let mut out = Vec::with_capacity(rows.len() * 24 * self.columns.len());
        let mut buf = ryu::Buffer::new();
        for i in rows {
            for (k, (_, col)) in self.columns.iter().enumerate() {
                if k > 0 {
                    out.push(b',');
                }
                match col {
                    ColumnData::Number(v) => {
                        if let Some(x) = v[i] {
                            out.extend_from_slice(buf.format_finite(x).as_bytes());
                        }
                    }
                    ColumnData::Text(v) => out.extend_from_slice(v[i].as_bytes()),
                }
            }
            out.push(b'\n');
        }
        out
    }
}

fn finite(column: &str, t_s: f64, value: f64) -> SimResult<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(SimError::NonFinite {
            table: "trajectory",
            column: column.to_string(),
            t_s,
            value,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hyflight_flight::control::ControlBranch;
    use hyflight_flight::record::{Sample, SampleKind};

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
