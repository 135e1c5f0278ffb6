//! A scenario: one case file (or its text, or a case built in code) ready to fly, and the flight
//! it gives — its record with the engine's channels, events, summary and, for the paper's hybrid,
//! the sizing and the motor metrics.
//!
//! ```no_run
//! let s = hyflight_sim::Scenario::load("cases/paper/m2100_of1.9_controlled.toml")?;
//! let f = s.fly()?;
//! println!("apogee {:.1} km", f.summary().apogee_m * 1e-3);
//! # Ok::<(), hyflight_sim::SimError>(())
//! ```
//!
//! ## Reference
//! docs/model.md §7–12.

use crate::case::{build_case, parse_case_text, Case, CaseEngine};
use crate::error::{SimError, SimResult};
use crate::trajectory::Trajectory;
use hyflight_flight::atmosphere::StandardAtmosphere;
use hyflight_flight::events::FlightEvents;
use hyflight_flight::flight::{fly, FlightOutcome};
use hyflight_flight::hybrid::flight::{fly_hybrid_launched, HybridFlight};
use hyflight_flight::hybrid::paper_system;
use hyflight_flight::n2o_engine::N2oSample;
use hyflight_flight::planar::fly_planar;
use hyflight_flight::summary::FlightSummary;
use hyflight_flight::FlightResult;
use hyflight_thermo::Products;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// A case ready to fly: its TOML source (kept so that values can be changed by path), the folder
/// its relative paths start from, and the checked models.
pub struct Scenario {
    text: String,
    base_dir: PathBuf,
    path: Option<PathBuf>,
    case: Case,
}

impl std::fmt::Debug for Scenario {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scenario")
            .field("name", &self.case.file.name)
            .field("path", &self.path)
            .field("engine", &self.case.engine.kind())
            .finish()
    }
}

impl Scenario {
    /// Read and check the case file at `path`; errors name the file and the field's TOML path.
    pub fn load(path: impl AsRef<Path>) -> SimResult<Scenario> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| SimError::io(path, e))?;
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        Self::build(text, base, Some(path.to_path_buf()))
    }

    /// A case from its TOML text; relative paths in it (an `.eng` file) start at `base_dir`.
    pub fn from_toml_str(text: &str, base_dir: impl AsRef<Path>) -> SimResult<Scenario> {
        Self::build(text.to_string(), base_dir.as_ref().to_path_buf(), None)
    }

    /// A case from a TOML table (for example one built in code or converted from a dict).
    pub fn from_table(table: &toml::Table, base_dir: impl AsRef<Path>) -> SimResult<Scenario> {
        let text = toml::to_string(table)
            .map_err(|e| SimError::input("case", format!("cannot be written as TOML: {e}")))?;
        Self::from_toml_str(&text, base_dir)
    }

    fn build(text: String, base_dir: PathBuf, path: Option<PathBuf>) -> SimResult<Scenario> {
        let label = path.clone().unwrap_or_else(|| PathBuf::from("<case>"));
        let file = parse_case_text(&text, &label)?;
        let case = build_case(file, &base_dir).map_err(|e| e.in_file(&label))?;
        Ok(Scenario {
            text,
            base_dir,
            path,
            case,
        })
    }

    /// The same case with numeric values set by TOML path (`"engine.regression.a0"`, `"engine.of"`,
    /// `"drag.k_cd"`), in the units a bare number has in a case file (SI, or the paper's mm/s for
    /// `a0`). Tables on the path are created; a path the schema does not know is an error that
    /// names it, and so is a path through a value that is not a table.
    pub fn with_values(&self, values: &[(&str, f64)]) -> SimResult<Scenario> {
        let mut table: toml::Table = toml::from_str(&self.text)
            .map_err(|e| SimError::input("case", format!("is not valid TOML: {e}")))?;
        for &(path, v) in values {
            set_path(&mut table, path, v)?;
        }
        let text = toml::to_string(&table)
            .map_err(|e| SimError::input("case", format!("cannot be written as TOML: {e}")))?;
        let label = self.path.clone().unwrap_or_else(|| PathBuf::from("<case>"));
        let file = parse_case_text(&text, &label).map_err(|e| match e {
            SimError::CaseFile { message, .. } => SimError::input(
                values
                    .iter()
                    .map(|(p, _)| *p)
                    .collect::<Vec<_>>()
                    .join(", "),
                format!("the changed case does not match the case-file schema: {message}"),
            ),
            other => other,
        })?;
        let case = build_case(file, &self.base_dir).map_err(|e| e.in_file(&label))?;
        Ok(Scenario {
            text,
            base_dir: self.base_dir.clone(),
            path: self.path.clone(),
            case,
        })
    }

    /// The case's name.
    pub fn name(&self) -> &str {
        &self.case.file.name
    }

    /// The case file it was read from, if any.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// The TOML text of the case (after any [`Scenario::with_values`]).
    pub fn toml(&self) -> &str {
        &self.text
    }

    /// SHA-256 of the TOML text, hex.
    pub fn sha256(&self) -> String {
        Sha256::digest(self.text.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }

    /// The checked case: its file, vehicle, engine and flight settings.
    pub fn case(&self) -> &Case {
        &self.case
    }

    /// [`Scenario::fly`], writing the trajectory table as CSV into `w` (the same bytes as
    /// [`Flight::write_trajectory_csv`]). A vertical flight of a constant-Isp, `.eng` or N2O
    /// engine writes the table on another thread while the rocket flies (the record handed over
    /// in pieces, [`hyflight_flight::flight::fly_observed`]); any other case flies first and
    /// writes after. The flight's error is the error; the table's own outcome (an I/O error, or
    /// `InvalidData` at a non-finite number, which [`Flight::check_trajectory`] words with its
    /// column and time) comes beside the flight, with the writer, flushed, on success.
    pub fn fly_writing_trajectory<W: std::io::Write + Send>(
        &self,
        mut w: W,
    ) -> SimResult<(Flight, std::io::Result<W>)> {
        let c = &self.case;
        let label = || self.path.clone().unwrap_or_else(|| PathBuf::from("<case>"));
        let in_file = |e: hyflight_flight::FlightError| SimError::from(e).in_file(&label());
        let streamed = c.launch.is_none() && c.config.record;
        let atm = StandardAtmosphere::new();
        let (flown, written) = match &c.engine {
            CaseEngine::ConstantIsp(e) if streamed => {
                let (o, written) = fly_streamed(&c.vehicle, &mut e.clone(), &atm, c, w);
                (self.plain(o.map_err(in_file)?), written)
            }
            CaseEngine::EngFile(e) if streamed => {
                let (o, written) = fly_streamed(&c.vehicle, &mut e.clone(), &atm, c, w);
                (self.plain(o.map_err(in_file)?), written)
            }
            CaseEngine::N2o(e) if streamed => {
                let (o, written) = fly_streamed(&c.vehicle, &mut (**e).clone(), &atm, c, w);
                (Flown::N2o(Box::new(o.map_err(in_file)?)), written)
            }
            // Planar, unrecorded and hybrid flights: fly, then write.
            _ => {
                let f = self.fly()?;
                let written = f.write_trajectory_csv(&mut w).map(|()| w);
                return Ok((f, written));
            }
        };
        let name = c.file.name.clone();
        Ok((Flight { name, flown }, written))
    }

    /// A plain flight's outcome with the case's notes among its warnings.
    fn plain(&self, mut o: FlightOutcome) -> Flown {
        o.warnings.extend(self.case.notes.iter().cloned());
        Flown::Plain(Box::new(o))
    }

    /// Fly the case (for a hybrid: size, search the constant Sg if needed, fly coupled).
    pub fn fly(&self) -> SimResult<Flight> {
        let atm = StandardAtmosphere::new();
        let c = &self.case;
        let label = || self.path.clone().unwrap_or_else(|| PathBuf::from("<case>"));
        // Vertical 1-D (the paper's) without [launch]; planar with it.
        let plain = |outcome: FlightResult<FlightOutcome>| -> SimResult<Flown> {
            Ok(self.plain(outcome.map_err(|e| SimError::from(e).in_file(&label()))?))
        };
        let flown = match &c.engine {
            CaseEngine::ConstantIsp(e) => {
                let mut e = e.clone();
                plain(match &c.launch {
                    None => fly(&c.vehicle, &mut e, &atm, &c.config),
                    Some(l) => fly_planar(&c.vehicle, &mut e, &atm, &c.config, l),
                })?
            }
            CaseEngine::EngFile(e) => {
                let mut e = e.clone();
                plain(match &c.launch {
                    None => fly(&c.vehicle, &mut e, &atm, &c.config),
                    Some(l) => fly_planar(&c.vehicle, &mut e, &atm, &c.config, l),
                })?
            }
            CaseEngine::N2o(e) => {
                let mut e = (**e).clone();
                let flown = match &c.launch {
                    None => fly(&c.vehicle, &mut e, &atm, &c.config),
                    Some(l) => fly_planar(&c.vehicle, &mut e, &atm, &c.config, l),
                };
                Flown::N2o(Box::new(
                    flown.map_err(|e| SimError::from(e).in_file(&label()))?,
                ))
            }
            CaseEngine::Hybrid(h) => {
                let system = paper_system(&Products::Paper)?;
                let mut flown = fly_hybrid_launched(h, &system, c.launch.as_ref())
                    .map_err(|e| SimError::from(e).in_file(&label()))?;
                // The case's notes (a dropped cross-wind, …) as for the other engines.
                flown.outcome.warnings.extend(c.notes.iter().cloned());
                Flown::Hybrid(Box::new(flown))
            }
        };
        Ok(Flight {
            name: c.file.name.clone(),
            flown,
        })
    }
}

/// One vertical flight whose trajectory table is written into `w` by another thread while it
/// flies: the flight thread sends each observed piece of the record (a copy) down a channel; the
/// writer checks and formats it. The writer stops writing at its first error but keeps
/// receiving, so the flight never waits for it.
fn fly_streamed<E, W>(
    vehicle: &hyflight_flight::flight::Vehicle,
    engine: &mut E,
    atm: &StandardAtmosphere,
    case: &Case,
    w: W,
) -> (FlightResult<FlightOutcome<E::Sample>>, std::io::Result<W>)
where
    E: hyflight_flight::engine::Engine,
    E::Sample: Send + Sync,
    W: std::io::Write + Send,
{
    use crate::trajectory::RecordCsvStream;
    use hyflight_flight::record::Sample;
    let (tx, rx) = std::sync::mpsc::channel::<Vec<Sample<E::Sample>>>();
    let mut written = None;
    // The writer is a task for rayon's pool; the flight runs on this thread. (From inside the
    // pool, with no other worker free, the task runs when the flight is over: the same bytes,
    // only later.)
    let outcome = rayon::in_place_scope(|scope| {
        let slot = &mut written;
        scope.spawn(move |_| {
            let mut table = RecordCsvStream::<E::Sample, W>::new(w);
            for piece in rx {
                if let Ok(t) = &mut table {
                    if let Err(e) = t.push(&piece) {
                        table = Err(e);
                    }
                }
            }
            *slot = Some(table.and_then(RecordCsvStream::finish));
        });
        // Owned by this body, so that the channel closes (and the writer ends) however the
        // body ends.
        let tx = tx;
        hyflight_flight::flight::fly_observed(
            vehicle,
            engine,
            atm,
            &case.config,
            |piece: &[Sample<E::Sample>]| {
                // A closed channel means the writer is gone; its outcome says why.
                let _ = tx.send(piece.to_vec());
            },
        )
    });
    let written = written.unwrap_or_else(|| {
        Err(std::io::Error::other(
            "the trajectory table's writer did not finish",
        ))
    });
    (outcome, written)
}

/// Set `path` (dot-separated) in `table` to `v`, creating tables on the way.
fn set_path(table: &mut toml::Table, path: &str, v: f64) -> SimResult<()> {
    if !v.is_finite() {
        return Err(SimError::input(path, format!("{v} is not finite")));
    }
    let keys: Vec<&str> = path.split('.').collect();
    if keys.iter().any(|k| k.is_empty()) {
        return Err(SimError::input(path, "is not a TOML path (a.b.c)"));
    }
    let (last, parents) = keys.split_last().expect("split yields at least one key");
    let mut t = table;
    for (i, k) in parents.iter().enumerate() {
        let entry = t
            .entry(k.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match entry {
            toml::Value::Table(inner) => inner,
            _ => {
                return Err(SimError::input(
                    path,
                    format!("{} is a value, not a table", keys[..=i].join(".")),
                ))
            }
        };
    }
    match t.get(*last) {
        None | Some(toml::Value::Float(_)) | Some(toml::Value::Integer(_)) => {}
        Some(toml::Value::String(s)) if crate::units::parse_number_prefix(s) => {}
        Some(other) => {
            return Err(SimError::input(
                path,
                format!("names a {} ({other}), not a number", other.type_str()),
            ))
        }
    }
    t.insert(last.to_string(), toml::Value::Float(v));
    Ok(())
}

/// A flown case: a plain flight, or a coupled hybrid flight with its sizing and metrics.
#[derive(Debug, Clone)]
pub enum Flown {
    Plain(Box<FlightOutcome>),
    Hybrid(Box<HybridFlight>),
    /// An N2O hybrid at full flow, with its tank and chamber channels.
    N2o(Box<FlightOutcome<N2oSample>>),
}

/// What [`Scenario::fly`] returns.
#[derive(Debug, Clone)]
pub struct Flight {
    /// The case's name.
    pub name: String,
    pub flown: Flown,
}

impl Flight {
    /// The flight's summary (apogee, burn time, maxima, singular-arc times).
    pub fn summary(&self) -> &FlightSummary {
        match &self.flown {
            Flown::Plain(o) => &o.summary,
            Flown::N2o(o) => &o.summary,
            Flown::Hybrid(h) => &h.outcome.summary,
        }
    }

    /// The flight's events.
    pub fn events(&self) -> &FlightEvents {
        match &self.flown {
            Flown::Plain(o) => &o.events,
            Flown::N2o(o) => &o.events,
            Flown::Hybrid(h) => &h.outcome.events,
        }
    }

    /// Warnings of the flight (a coarse step, …).
    pub fn warnings(&self) -> &[String] {
        match &self.flown {
            Flown::Plain(o) => &o.warnings,
            Flown::N2o(o) => &o.warnings,
            Flown::Hybrid(h) => &h.outcome.warnings,
        }
    }

    /// The coupled hybrid flight, if the case flew one.
    pub fn hybrid(&self) -> Option<&HybridFlight> {
        match &self.flown {
            Flown::Plain(_) | Flown::N2o(_) => None,
            Flown::Hybrid(h) => Some(h),
        }
    }

    /// The trajectory table (flight columns, then the motor's for a hybrid); checked finite.
    pub fn trajectory(&self) -> SimResult<Trajectory> {
        match &self.flown {
            Flown::Plain(o) => Trajectory::from_record(&o.record),
            Flown::N2o(o) => Trajectory::from_record(&o.record),
            Flown::Hybrid(h) => Trajectory::from_record(&h.outcome.record),
        }
    }

    /// Check the trajectory table without building it: every number finite (the error names
    /// the column and the time). What [`Flight::trajectory`] refuses.
    pub fn check_trajectory(&self) -> SimResult<()> {
        match &self.flown {
            Flown::Plain(o) => crate::trajectory::check_record(&o.record),
            Flown::N2o(o) => crate::trajectory::check_record(&o.record),
            Flown::Hybrid(h) => crate::trajectory::check_record(&h.outcome.record),
        }
    }

    /// Write the trajectory table as CSV straight from the flight record, in one buffered pass:
    /// the same bytes as `self.trajectory()?.write_csv(w)` without the copy into columns.
    pub fn write_trajectory_csv<W: std::io::Write>(&self, w: W) -> std::io::Result<()> {
        match &self.flown {
            Flown::Plain(o) => crate::trajectory::write_record_csv(&o.record, w),
            Flown::N2o(o) => crate::trajectory::write_record_csv(&o.record, w),
            Flown::Hybrid(h) => crate::trajectory::write_record_csv(&h.outcome.record, w),
        }
    }

    /// (t, value) pairs of one flight quantity, for plots.
    pub fn series(&self, value: impl Fn(&FlightSample) -> f64) -> Vec<(f64, f64)> {
        self.samples().iter().map(|s| (s.t_s, value(s))).collect()
    }

    /// The flight samples without the engine channels (for plots and comparisons).
    pub fn samples(&self) -> Vec<FlightSample> {
        match &self.flown {
            Flown::Plain(o) => o
                .record
                .samples
                .iter()
                .map(|s| s.without_engine())
                .collect(),
            Flown::N2o(o) => o
                .record
                .samples
                .iter()
                .map(|s| s.without_engine())
                .collect(),
            Flown::Hybrid(h) => h
                .outcome
                .record
                .samples
                .iter()
                .map(|s| s.without_engine())
                .collect(),
        }
    }

    /// summary.json of the flight, without the run's metadata (time, file hash): the case, its
    /// summary, events and, for a hybrid, the sizing, cross-checks, metrics and settings.
    pub fn summary_json(&self, case: &Case) -> serde_json::Value {
        let hybrid = self.hybrid();
        serde_json::json!({
            "case": case.file.name,
            "description": case.file.description,
            "engine": case.engine.kind(),
            "law": case.config.law,
            "dt_s": case.config.dt_s,
            "k_cd": case.vehicle.drag.k_cd(),
            "reference_area_m2": case.vehicle.drag.reference_area_m2(),
            "summary": self.summary(),
            "warnings": self.warnings(),
            "metrics": hybrid.map(|h| h.metrics),
            "sizing": hybrid.map(|h| h.sized),
            "sizing_cross_checks": hybrid.map(|h| h.sized.cross_checks()),
            "hybrid": hybrid.map(|h| hybrid_json(case, h)),
            "events": self.events(),
        })
    }
}

/// A flight sample without the engine channels.
pub type FlightSample = hyflight_flight::record::Sample<()>;

/// The hybrid part of summary.json: settings, sizing and metrics.
fn hybrid_json(case: &Case, h: &HybridFlight) -> serde_json::Value {
    let c = &h.case;
    let mut notes = vec![];
    if c.sizing.fuel_density_kg_m3 == 900.0 {
        notes.push("fuel density 900 kg/m3 is a substitute (not given in the paper)");
    }
    if case.file.drag.k_cd.is_none() {
        notes.push("drag scale k_cd: the Appendix A fit (hyflight_flight::cases::APPENDIX_A_K_CD)");
    }
    serde_json::json!({
        "control": c.control,
        "swirl": h.swirl,
        "constant_swirl_given": c.constant_swirl,
        "swirl_max": c.swirl_max,
        "swirl_search": c.search,
        "motor_models": {
            "cstar": c.models.cstar,
            "erosion": c.models.erosion,
            "post_chamber_volume_m3": c.models.post_chamber_volume_m3,
        },
        "initial_throat_radius_m": h.r_throat0_m,
        "powered_steps": h.powered_steps(),
        "notes": notes,
    })
}
