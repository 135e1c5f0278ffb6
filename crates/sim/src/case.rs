//! Case files: the TOML schema of a flight (`[vehicle]`, `[engine]`, `[drag]`, `[throttle]`,
//! `[simulation]`) and its translation into checked SI models.
//!
//! `[engine]`'s `type` selects `constant_isp`, `eng_file`, `hybrid` or `n2o` (an N2O motor case
//! file, `motor = "<path>"`, flown at full flow; `crate::n2o_case`) (a tagged enum). A
//! `hybrid` engine is the paper's rocket: sized from its gross mass and gross O/F (docs/model.md
//! §7; no `[vehicle]` table) and flown coupled with its motor, O/F-controlled or with a constant
//! swirl number (§11). Quantities may carry units ("656 mm", "260 s"); they are converted to SI
//! once, where they are read, and every check names the TOML path of the field, its value and
//! the bound. The hybrid engine's model tables (`[engine.sizing]`, `.regression`, `.cstar`,
//! `.erosion`, `.search`, `.separation`) are the model types themselves
//! (`hyflight_flight::hybrid::sizing::SizingInputs`, `hyflight_motor::regression::RegressionLaw`, …):
//! serde reads them with the paper's values as defaults and SI fields, and each model's own
//! check (`validate`/`check`, returning a `hyflight_numerics::FieldError`) is the one place its
//! bounds live; this module only adds the table path and the file to the message. So are
//! `[throttle]` and `[simulation]` (`hyflight_flight::control::ThrottleSettings`,
//! `hyflight_flight::flight::SimulationSettings`, from which the flight's `FlightConfig` is
//! built), and `[engine.min_flow]` (`hyflight_flight::engine::MinFlow`). What stays here is the
//! case file's own composition, which no single model type holds: `[vehicle]` (its
//! `final_mass` means the propellant for `constant_isp` and a check for `eng_file`; `diameter`
//! or `reference_area`), `[engine]`'s own keys (`max_flow` or `liftoff_acceleration`, which needs
//! the vehicle's mass; paths relative to the case file), and `[drag]`'s choice of C_D source (a
//! `cd_file` is relative to the case file); its checks are the drag module's (`CdTable`, `check_k_cd`). A serde error (a wrong
//! unit, an unknown key) names the file and the dotted TOML path too (`crate::toml_path`).
//!
//! ## Reference
//! The paper §IV–VI and Appendix A; docs/model.md §7–12.

use crate::error::{check, non_negative, positive, SimError, SimResult};
use crate::launch::{LaunchSpec, WindSpec};
use crate::units::{Dim, Quantity};
use hyflight_flight::cases::APPENDIX_A_K_CD;
use hyflight_flight::control::ThrottleSettings;
use hyflight_flight::drag::{check_k_cd, CdTable, DragModel, DEFAULT_K_CD};
use hyflight_flight::engine::Engine as _;
use hyflight_flight::engine::{ConstantIspEngine, MinFlow, ThrustCurveEngine};
use hyflight_flight::flight::{FlightConfig, SimulationSettings, Vehicle};
use hyflight_flight::hybrid::flight::{HybridCase, OfControl, OfControlSource, SwirlSearch};
use hyflight_flight::hybrid::sizing::{size, SizingInputs};
use hyflight_flight::hybrid::SeparationCriterion;
use hyflight_flight::n2o_engine::N2oEngine;
use hyflight_flight::planar::Launch;
use hyflight_flight::rasp::ThrustCurve;
use hyflight_flight::FlightError;
use hyflight_motor::cstar::CstarEfficiency;
use hyflight_motor::erosion::ErosionModel;
use hyflight_motor::n2o_motor::N2oMotor;
use hyflight_motor::regression::RegressionLaw;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A flight case file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// Name of the case (used in titles and metadata).
    pub name: String,
    #[serde(default)]
    pub description: Option<String>,
    /// Required for `constant_isp` and `eng_file`; absent for `hybrid` (sized from `[engine]`).
    #[serde(default)]
    pub vehicle: Option<VehicleSpec>,
    pub engine: EngineSpec,
    #[serde(default)]
    pub drag: DragSpec,
    /// `[throttle]`: the flight crate's settings, read with their defaults.
    #[serde(default)]
    pub throttle: ThrottleSettings,
    /// The old name of `[throttle]`: refused with a message that names the new key.
    #[serde(default)]
    pub control: Option<toml::Value>,
    /// `[simulation]`: the flight crate's settings, read with their defaults and units.
    #[serde(default)]
    pub simulation: SimulationSettings,
    /// The planar flight's rail (absent: the paper's vertical 1-D flight).
    #[serde(default)]
    pub launch: Option<LaunchSpec>,
    #[serde(default)]
    pub wind: Option<WindSpec>,
}

/// `[vehicle]`
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Lift-off mass including all propellant.
    pub gross_mass: Quantity,
    /// Burn-out mass (constant_isp: the propellant is gross − final; eng_file: optional check).
    #[serde(default)]
    pub final_mass: Option<Quantity>,
    /// Drag reference diameter (A_ref = π d²/4); or give `reference_area`.
    #[serde(default)]
    pub diameter: Option<Quantity>,
    #[serde(default)]
    pub reference_area: Option<Quantity>,
}

/// `[engine]`, selected by `type`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum EngineSpec {
    /// Constant specific impulse with a throttle range (the paper's Appendix A).
    ConstantIsp(ConstantIspSpec),
    /// A RASP `.eng` thrust curve (path relative to the case file); not throttleable.
    EngFile(EngFileSpec),
    /// The paper's hybrid rocket, sized from its gross mass and gross O/F (docs/model.md §7) and
    /// flown coupled with its motor (§11).
    Hybrid(Box<HybridSpec>),
    /// An N2O hybrid motor case file (path relative to the case file; `hyflight_sim::n2o_case`),
    /// flown at full flow.
    N2o { motor: PathBuf },
}

/// `[engine]` with `type = "constant_isp"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantIspSpec {
    /// The tag (consumed by [`EngineSpec`]; seen only when a parse error is worded).
    #[serde(rename = "type", default)]
    #[allow(dead_code)]
    pub kind: Option<String>,
    pub isp: Quantity,
    /// Full flow; or give `liftoff_acceleration`.
    #[serde(default)]
    pub max_flow: Option<Quantity>,
    /// Net upward acceleration at lift-off at full flow: ṁ_max = m0 (a0 + g0)/(Isp g0).
    #[serde(default)]
    pub liftoff_acceleration: Option<Quantity>,
    /// `[engine.min_flow]`: the flight crate's ṁ_min model itself (read with its default,
    /// checked by `MinFlow::check`).
    #[serde(default)]
    pub min_flow: MinFlow,
}

/// `[engine]` with `type = "eng_file"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngFileSpec {
    /// The tag (consumed by [`EngineSpec`]; seen only when a parse error is worded).
    #[serde(rename = "type", default)]
    #[allow(dead_code)]
    pub kind: Option<String>,
    pub path: PathBuf,
}

/// `[engine]` with `type = "hybrid"`: the paper's rocket. Every table below it is optional and
/// defaults to the paper's values (docs/model.md §4–7, §11).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HybridSpec {
    /// The tag `type = "hybrid"` (consumed by [`EngineSpec`]; seen only when a parse error is worded).
    #[serde(rename = "type", default)]
    #[allow(dead_code)]
    pub kind: Option<String>,
    /// Gross (lift-off) mass m_i.
    pub gross_mass: Quantity,
    /// Gross propellant O/F (= lift-off O/F).
    pub of: f64,
    /// "controlled" (A-SOFT, Sg from Eq. 34) or "uncontrolled" (SOFT, constant Sg).
    pub control: String,
    /// Uncontrolled: the constant Sg to fly; absent → searched so that both propellants run out
    /// together (§V.A).
    #[serde(default)]
    pub swirl: Option<f64>,
    /// Controlled: an upper limit of the injector's Sg (absent: none).
    #[serde(default)]
    pub swirl_max: Option<f64>,
    /// Controlled: what Sg is set from — "feedback" (ideal O/F measurement, Eq. 34 with the true
    /// regression law; the default and the paper's) or "model" (open loop: Eq. 34 with the
    /// design's nominal law, aiming at the design O/F).
    #[serde(default)]
    pub of_control: Option<String>,
    /// Post-combustion chamber volume, m³ (0 in the paper's conceptual design).
    #[serde(default)]
    pub post_chamber_volume: Option<Quantity>,
    /// `[engine.search]`, `[engine.sizing]`, `[engine.regression]`, `[engine.cstar]`,
    /// `[engine.erosion]`, `[engine.separation]`: the model types themselves, read with the
    /// paper's values as their defaults and checked by their own `check`/`validate`.
    #[serde(default)]
    pub search: SwirlSearch,
    #[serde(default)]
    pub sizing: SizingInputs,
    #[serde(default)]
    pub regression: RegressionLaw,
    #[serde(default)]
    pub cstar: CstarEfficiency,
    #[serde(default)]
    pub erosion: ErosionModel,
    #[serde(default)]
    pub separation: SeparationCriterion,
}

/// `[drag]`
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragSpec {
    /// Scale factor k_CD on the table (default `hyflight_flight::drag::DEFAULT_K_CD` = 1; for a
    /// hybrid rocket the Appendix A fit `hyflight_flight::cases::APPENDIX_A_K_CD`, as in
    /// `hyflight paper`); checked by `hyflight_flight::drag::check_k_cd`.
    #[serde(default)]
    pub k_cd: Option<f64>,
    /// User table: Mach (strictly increasing) and C_D; default the docs/model.md §8 table.
    #[serde(default)]
    pub mach: Option<Vec<f64>>,
    /// With `mach`: the table's C_D values; alone: one constant C_D.
    #[serde(default)]
    pub cd: Option<CdSpec>,
    /// A two-column Mach, C_D file (OpenRocket/RocketPy export), relative to the case file.
    #[serde(default)]
    pub cd_file: Option<PathBuf>,
}

/// `[drag] cd`: a constant C_D or, with `mach`, the C_D column of a table.
#[derive(Debug, Clone, Deserialize)]
#[serde(
    untagged,
    expecting = "a number (a constant C_D) or an array of C_D values (with `mach`)"
)]
pub enum CdSpec {
    Constant(f64),
    Table(Vec<f64>),
}

/// The engine of a case, ready to fly.
pub enum CaseEngine {
    ConstantIsp(ConstantIspEngine),
    EngFile(ThrustCurveEngine),
    /// The coupled hybrid flight (sizing → motor → flight).
    Hybrid(Box<HybridCase>),
    /// An N2O hybrid at full flow.
    N2o(Box<N2oEngine>),
}

impl CaseEngine {
    /// The `type` of the case file's `[engine]`.
    pub fn kind(&self) -> &'static str {
        match self {
            CaseEngine::ConstantIsp(_) => "constant_isp",
            CaseEngine::EngFile(_) => "eng_file",
            CaseEngine::Hybrid(_) => "hybrid",
            CaseEngine::N2o(_) => "n2o",
        }
    }
}

/// A case turned into SI values and models.
pub struct Case {
    pub file: CaseFile,
    /// For a hybrid rocket: the sized vehicle (diameter from the sizing).
    pub vehicle: Vehicle,
    pub engine: CaseEngine,
    pub config: FlightConfig,
    /// `[launch]`/`[wind]`: the planar flight, or `None` (vertical).
    pub launch: Option<Launch>,
    /// Notes on the inputs (e.g. a dropped cross-wind), passed on to the flight's warnings.
    pub notes: Vec<String>,
}

/// A case file with its `[engine]` read as one engine type's plain table rather than through
/// the tagged [`EngineSpec`]: serde's tagged enums lose the key and line of a type error
/// (`of = "x"` would only point at `[engine]`), this reading keeps them. Used only to word a
/// parse error.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct TypedCaseFile<E> {
    name: String,
    #[serde(default)]
    description: Option<String>,
    #[serde(default)]
    vehicle: Option<VehicleSpec>,
    engine: E,
    #[serde(default)]
    drag: DragSpec,
    #[serde(default)]
    throttle: ThrottleSettings,
    #[serde(default)]
    control: Option<toml::Value>,
    #[serde(default)]
    simulation: SimulationSettings,
    #[serde(default)]
    launch: Option<LaunchSpec>,
    #[serde(default)]
    wind: Option<WindSpec>,
}

/// The parse error of a case file, worded by its engine type's own reading where there is one,
/// naming the TOML path of the field it points at.
fn parse_error(text: &str, label: &Path, e: toml::de::Error) -> SimError {
    let kind = toml::from_str::<toml::Table>(text).ok().and_then(|t| {
        t.get("engine")
            .and_then(|e| e.get("type"))
            .and_then(|v| v.as_str().map(str::to_string))
    });
    let typed = match kind.as_deref() {
        Some("hybrid") => toml::from_str::<TypedCaseFile<HybridSpec>>(text).err(),
        Some("constant_isp") => toml::from_str::<TypedCaseFile<ConstantIspSpec>>(text).err(),
        Some("eng_file") => toml::from_str::<TypedCaseFile<EngFileSpec>>(text).err(),
        _ => None,
    };
    crate::toml_path::toml_error(label, text, &typed.unwrap_or(e))
}

/// Parse a case file's text (`label` names it in errors: its path or `<case>`).
pub fn parse_case_text(text: &str, label: &Path) -> SimResult<CaseFile> {
    toml::from_str(text).map_err(|e| parse_error(text, label, e))
}

/// Check a parsed case file and build its models; relative paths start at `base_dir`.
pub fn build_case(file: CaseFile, base_dir: &Path) -> SimResult<Case> {
    if file.control.is_some() {
        return Err(SimError::input(
            "control",
            "the throttle law's table is now called [throttle] (law, delta): rename [control] \
             to [throttle]",
        ));
    }
    let config = flight_config(&file)?;
    let table = drag_table(&file.drag, base_dir)?;
    let hybrid = matches!(file.engine, EngineSpec::Hybrid(_));
    let k_cd = match file.drag.k_cd {
        Some(k) => check_k_cd(k).map_err(|e| SimError::field_in("drag.", e))?,
        None if hybrid => APPENDIX_A_K_CD,
        None => DEFAULT_K_CD,
    };
    let mut notes = Vec::new();
    let launch = crate::launch::launch(file.launch.as_ref(), file.wind.as_ref(), &mut notes)?;
    let (vehicle, engine) = match &file.engine {
        EngineSpec::Hybrid(h) => hybrid_vehicle(&file, h, table, k_cd, config)?,
        EngineSpec::ConstantIsp(ConstantIspSpec {
            isp,
            max_flow,
            liftoff_acceleration,
            min_flow,
            ..
        }) => {
            let (vehicle, m_final) = plain_vehicle(&file, table, k_cd)?;
            let m0 = vehicle.liftoff_mass_kg;
            let isp = positive("engine.isp", isp.si("engine.isp", Dim::Time)?, "s")?;
            let mdot_max = match (max_flow, liftoff_acceleration) {
                (Some(q), None) => positive(
                    "engine.max_flow",
                    q.si("engine.max_flow", Dim::MassFlow)?,
                    "kg/s",
                )?,
                (None, Some(q)) => {
                    let a0 = q.si("engine.liftoff_acceleration", Dim::Acceleration)?;
                    if !(a0.is_finite() && a0 > 0.0) {
                        return Err(SimError::input(
                            "engine.liftoff_acceleration",
                            format!(
                                "{a0} m/s2 is out of range: must be > 0 (the rocket must lift off)"
                            ),
                        ));
                    }
                    let mdot = ConstantIspEngine::max_flow_for_liftoff_acceleration(m0, a0, isp);
                    check(
                        "engine.isp",
                        isp,
                        "s",
                        |_| mdot.is_finite() && mdot > 0.0,
                        &format!(
                            "with vehicle.gross_mass = {m0:e} kg and \
                             engine.liftoff_acceleration = {a0} m/s2 it needs a full flow of \
                             {mdot:e} kg/s, which must be finite"
                        ),
                    )?;
                    mdot
                }
                _ => {
                    return Err(SimError::input(
                        "engine",
                        "constant_isp needs exactly one of `max_flow` and `liftoff_acceleration`",
                    ))
                }
            };
            let mf = m_final.ok_or_else(|| {
                SimError::input("vehicle.final_mass", "required with a constant_isp engine")
            })?;
            min_flow
                .check()
                .map_err(|e| SimError::field_in("engine.min_flow.", e))?;
            let engine = ConstantIspEngine::new(isp, mdot_max, *min_flow, m0 - mf)?;
            (vehicle, CaseEngine::ConstantIsp(engine))
        }
        EngineSpec::N2o { motor } => {
            let (vehicle, _) = plain_vehicle(&file, table, k_cd)?;
            let p = base_dir.join(motor);
            let m = crate::n2o_case::N2oCase::load(&p)?;
            let engine = N2oEngine::new(N2oMotor::new(m.design.clone())?);
            let prop = engine.propellant_remaining_kg();
            if prop >= vehicle.liftoff_mass_kg {
                return Err(SimError::input(
                    "vehicle.gross_mass",
                    format!(
                        "{} kg must exceed the motor's propellant, {prop} kg",
                        vehicle.liftoff_mass_kg
                    ),
                ));
            }
            (vehicle, CaseEngine::N2o(Box::new(engine)))
        }
        EngineSpec::EngFile(EngFileSpec { path, .. }) => {
            let (vehicle, m_final) = plain_vehicle(&file, table, k_cd)?;
            let m0 = vehicle.liftoff_mass_kg;
            let p = base_dir.join(path);
            let text = std::fs::read_to_string(&p).map_err(|e| SimError::io(&p, e))?;
            let curve = ThrustCurve::parse_eng(&text).map_err(|e| SimError::CaseFile {
                path: p.clone(),
                message: e.to_string(),
            })?;
            if curve.propellant_mass_kg >= m0 {
                return Err(SimError::input(
                    "engine.path",
                    format!(
                        "the motor's propellant {} kg must be < vehicle.gross_mass = {m0} kg",
                        curve.propellant_mass_kg
                    ),
                ));
            }
            if let Some(mf) = m_final {
                let implied = m0 - curve.propellant_mass_kg;
                if (mf - implied).abs() > 1e-6 * m0 {
                    return Err(SimError::input(
                        "vehicle.final_mass",
                        format!(
                            "{mf} kg disagrees with gross mass − the motor's propellant = {implied} kg"
                        ),
                    ));
                }
            }
            (vehicle, CaseEngine::EngFile(ThrustCurveEngine::new(curve)?))
        }
    };
    Ok(Case {
        file,
        vehicle,
        engine,
        config,
        launch,
        notes,
    })
}

/// `[drag]`'s C_D source: the built-in table, `mach` with `cd` (a table), `cd` alone (a
/// constant) or `cd_file`; exactly one.
fn drag_table(d: &DragSpec, base_dir: &Path) -> SimResult<CdTable> {
    const ONE: &str = "give one C_D source: `cd = 0.3` (constant), `mach` with `cd` arrays \
                       (a table), `cd_file` (a Mach, C_D file) or none (the built-in table)";
    // The drag module's checks, said of this file's field (`drag.mach[2] in case.toml: …`).
    let field = |e: FlightError| match e {
        FlightError::InvalidTable {
            field,
            index,
            value,
            bound,
        } => SimError::input(
            format!("{field}[{index}]"),
            format!("{value} is invalid: {bound}"),
        ),
        FlightError::OutOfRange {
            field,
            value,
            bound,
        } => SimError::input(field, format!("{value} is out of range: {bound}")),
        other => other.into(),
    };
    Ok(match (&d.mach, &d.cd, &d.cd_file) {
        (None, None, None) => CdTable::default(),
        (Some(m), Some(CdSpec::Table(c)), None) => {
            CdTable::new(m.clone(), c.clone()).map_err(field)?
        }
        (None, Some(CdSpec::Constant(c)), None) => CdTable::constant(*c).map_err(field)?,
        (None, None, Some(p)) => CdTable::from_csv_file(base_dir.join(p))?,
        (Some(_), Some(CdSpec::Constant(_)), None) => {
            return Err(SimError::input(
                "drag.cd",
                "with `mach`, `cd` must be an array of the same length (or drop `mach` for a \
                 constant C_D)",
            ))
        }
        (None, Some(CdSpec::Table(_)), None) => {
            return Err(SimError::input(
                "drag.mach",
                "an array `cd` needs the `mach` array beside it",
            ))
        }
        (Some(_), None, None) => {
            return Err(SimError::input(
                "drag.cd",
                "`mach` needs the `cd` array beside it",
            ))
        }
        (_, _, Some(_)) => return Err(SimError::input("drag.cd_file", ONE)),
    })
}

/// A hybrid rocket's vehicle (sized from `[engine]`; no `[vehicle]` table) and engine.
fn hybrid_vehicle(
    file: &CaseFile,
    h: &HybridSpec,
    table: CdTable,
    k_cd: f64,
    config: FlightConfig,
) -> SimResult<(Vehicle, CaseEngine)> {
    if file.vehicle.is_some() {
        return Err(SimError::input(
            "vehicle",
            "a hybrid rocket is sized from [engine] (gross_mass, of; docs/model.md §7): \
             remove the [vehicle] table",
        ));
    }
    let case = hybrid_case(&file.name, h, table, k_cd, config)?;
    // Sized here to check the design before flying; `fly_hybrid` sizes the same inputs.
    let sized = size(&case.sizing)?;
    let drag = DragModel::with_diameter(case.cd_table.clone(), k_cd, sized.diameter_m)?;
    Ok((
        Vehicle {
            liftoff_mass_kg: sized.inputs.gross_mass_kg,
            drag,
        },
        CaseEngine::Hybrid(Box::new(case)),
    ))
}

/// `[vehicle]` of a constant_isp or eng_file case: the vehicle (gross mass, drag on the given
/// reference area) and the final mass (optional here), SI.
fn plain_vehicle(file: &CaseFile, table: CdTable, k_cd: f64) -> SimResult<(Vehicle, Option<f64>)> {
    let v = file.vehicle.as_ref().ok_or_else(|| {
        SimError::input(
            "vehicle",
            "the [vehicle] table (gross_mass, final_mass, diameter) is required with this engine",
        )
    })?;
    let m0 = positive(
        "vehicle.gross_mass",
        v.gross_mass.si("vehicle.gross_mass", Dim::Mass)?,
        "kg",
    )?;
    let m_final = match &v.final_mass {
        Some(q) => {
            let mf = positive(
                "vehicle.final_mass",
                q.si("vehicle.final_mass", Dim::Mass)?,
                "kg",
            )?;
            if mf >= m0 {
                return Err(SimError::input(
                    "vehicle.final_mass",
                    format!("{mf} kg is out of range: must be < vehicle.gross_mass = {m0} kg"),
                ));
            }
            Some(mf)
        }
        None => None,
    };
    let area = match (&v.diameter, &v.reference_area) {
        (Some(d), None) => {
            let d = positive(
                "vehicle.diameter",
                d.si("vehicle.diameter", Dim::Length)?,
                "m",
            )?;
            let area = std::f64::consts::PI * 0.25 * d * d;
            check(
                "vehicle.diameter",
                d,
                "m",
                |_| area.is_finite() && area > 0.0,
                &format!("its reference area π d²/4 = {area:e} m2 must be finite and > 0"),
            )?;
            area
        }
        (None, Some(a)) => positive(
            "vehicle.reference_area",
            a.si("vehicle.reference_area", Dim::Area)?,
            "m2",
        )?,
        _ => {
            return Err(SimError::input(
                "vehicle",
                "give exactly one of `diameter` and `reference_area`",
            ))
        }
    };
    let drag = DragModel::new(table, k_cd, area)?;
    Ok((
        Vehicle {
            liftoff_mass_kg: m0,
            drag,
        },
        m_final,
    ))
}

/// `[throttle]` and `[simulation]` as flight settings: the settings' own checks, named by their
/// TOML path.
fn flight_config(file: &CaseFile) -> SimResult<FlightConfig> {
    let within = |table: &'static str| move |e| SimError::field_in(table, e);
    file.simulation.check().map_err(within("simulation."))?;
    file.throttle.check().map_err(within("throttle."))?;
    Ok(FlightConfig::from_settings(
        &file.simulation,
        &file.throttle,
    ))
}

/// `[engine]` of type hybrid → the flight crate's [`HybridCase`], every value checked here with
/// its field name (so that the sizing and the motor only see valid numbers).
fn hybrid_case(
    name: &str,
    h: &HybridSpec,
    cd_table: CdTable,
    k_cd: f64,
    config: FlightConfig,
) -> SimResult<HybridCase> {
    let m0 = positive(
        "engine.gross_mass",
        h.gross_mass.si("engine.gross_mass", Dim::Mass)?,
        "kg",
    )?;
    let of = positive("engine.of", h.of, "")?;
    let control = match h.control.as_str() {
        "controlled" => OfControl::Controlled,
        "uncontrolled" => OfControl::Uncontrolled,
        other => {
            return Err(SimError::input(
                "engine.control",
                format!("'{other}' is not a control type: expected \"controlled\" (A-SOFT, Sg from Eq. 34) or \"uncontrolled\" (SOFT, constant Sg)"),
            ))
        }
    };
    let mut case = HybridCase::paper(m0, of, control, k_cd);
    case.name = name.to_string();
    case.cd_table = cd_table;
    case.config = config;

    match (control, h.swirl, h.swirl_max) {
        (OfControl::Controlled, Some(sg), _) => {
            return Err(SimError::input(
                "engine.swirl",
                format!("{sg}: a constant Sg is for control = \"uncontrolled\"; a controlled rocket sets Sg each step (use swirl_max for a limit)"),
            ))
        }
        (OfControl::Uncontrolled, _, Some(s)) => {
            return Err(SimError::input(
                "engine.swirl_max",
                format!("{s}: a swirl limit is for control = \"controlled\""),
            ))
        }
        _ => {}
    }
    if let Some(src) = &h.of_control {
        if control != OfControl::Controlled {
            return Err(SimError::input(
                "engine.of_control",
                format!("'{src}': the O/F controller's source is for control = \"controlled\""),
            ));
        }
        case.of_control_source = match src.as_str() {
            "feedback" => OfControlSource::Feedback,
            "model" => OfControlSource::Model,
            other => {
                return Err(SimError::input(
                    "engine.of_control",
                    format!("'{other}' is not an O/F control source: expected \"feedback\" (ideal O/F measurement) or \"model\" (open loop on the nominal regression law)"),
                ))
            }
        };
    }
    if let Some(sg) = h.swirl {
        case.constant_swirl = Some(non_negative("engine.swirl", sg, "")?);
    }
    if let Some(s) = h.swirl_max {
        case.swirl_max = Some(non_negative("engine.swirl_max", s, "")?);
    }

    // The model tables: each model's own check, its fields named by their TOML path.
    let within = |table: &'static str| move |e| SimError::field_in(table, e);
    h.search.check().map_err(within("engine.search."))?;
    h.sizing
        .check_assumptions()
        .map_err(within("engine.sizing."))?;
    h.regression
        .validate()
        .map_err(within("engine.regression."))?;
    h.cstar.validate().map_err(within("engine.cstar."))?;
    h.erosion.check().map_err(within("engine.erosion."))?;
    h.separation.check().map_err(within("engine.separation."))?;
    case.search = h.search;
    case.sizing = SizingInputs {
        gross_mass_kg: m0,
        of_ratio: of,
        regression: h.regression,
        ..h.sizing
    };
    let m = &mut case.models;
    m.cstar = h.cstar;
    m.erosion = h.erosion;
    m.separation_coefficient = h.separation.coefficient;
    if let Some(q) = &h.post_chamber_volume {
        let f = "engine.post_chamber_volume";
        m.post_chamber_volume_m3 = non_negative(f, q.si(f, Dim::Volume)?, "m3")?;
    }
    Ok(case)
}
