//! `hyflight motor`: a ground firing of a hybrid motor given by a case file (TOML), or the
//! throat-erosion map (erosion rate against equivalence ratio at several wall temperatures,
//! the shape of the paper's Fig. 4).
//!
//! Outputs of a firing (in `--out DIR`): `motor.csv` (time series), `<name>.eng` (RASP thrust
//! curve for OpenRocket/RocketPy), `motor.png/.svg` (thrust, p_c, O/F, throat growth) and
//! `summary.json`. Outputs of `--erosion-map`: `erosion_map.csv` and `erosion_map.png/.svg`.

use crate::plot::{self, Panel};
use crate::units::{Dim, Quantity};
use crate::{CliError, CliResult};
use hyflight_motor::chamber::{self, ChamberInput, EtaCstar, OxidizerIndices};
use hyflight_motor::cstar::CstarEfficiency;
use hyflight_motor::erosion::ErosionModel;
use hyflight_motor::motor::{FlowDemand, Motor, MotorDesign, MotorOutput, MotorState};
use hyflight_motor::of_control::{OfTarget, SwirlMode};
use hyflight_motor::regression::RegressionLaw;
use hyflight_thermo::{Database, Products, Reactant, RocketSystem, Transport};
use serde::Deserialize;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Paraffin wax (as 1-octene, MODEL.md §1) and gaseous oxygen, both at 298.15 K.
const FUEL: &str = "C8H16,1-octene";
const OXIDIZER: &str = "O2";
/// Stoichiometric O/F of C8H16 + 12 O2 (mass).
const OF_STOICHIOMETRIC: f64 = 12.0 * 31.998 / 112.213;
const SEA_LEVEL_PA: f64 = 101_325.0;

#[derive(clap::Args)]
#[command(
    after_help = "A firing runs until a propellant is spent. The case file (TOML) gives the grain, \
                  nozzle, oxidizer load and schedule, and the swirl mode; see \
                  cases/motor_example.toml.\n\n\
                  --erosion-map needs no case file: it writes erosion rate against equivalence \
                  ratio φ = (O/F)_st/(O/F) at wall temperatures 2000–3250 K for the chamber \
                  pressure, throat diameter and expansion ratio given by --pc, \
                  --throat-diameter and --expansion-ratio (ideal c*, frozen nozzle)."
)]
pub struct Args {
    /// Case file (TOML) of the firing
    #[arg(required_unless_present = "erosion_map")]
    pub case: Option<PathBuf>,
    /// Output directory (created if needed)
    #[arg(long, short)]
    pub out: PathBuf,
    /// Write the erosion map instead of firing a motor
    #[arg(long)]
    pub erosion_map: bool,
    /// Erosion map: chamber pressure (e.g. "2 MPa")
    #[arg(long, default_value = "2 MPa")]
    pub pc: String,
    /// Erosion map: throat diameter (e.g. "12 mm")
    #[arg(long, default_value = "12 mm")]
    pub throat_diameter: String,
    /// Erosion map: nozzle expansion ratio Ae/At
    #[arg(long, default_value_t = 4.0)]
    pub expansion_ratio: f64,
    /// Erosion map: lowest and highest equivalence ratio
    #[arg(long, num_args = 2, default_values_t = [0.6, 3.0])]
    pub phi_range: Vec<f64>,
    /// Erosion map: wall temperatures (K)
    #[arg(long, num_args = 1.., default_values_t = [2000.0, 2250.0, 2500.0, 2750.0, 3000.0, 3250.0])]
    pub wall_temperatures: Vec<f64>,
}

pub fn run(args: Args) -> CliResult<()> {
    std::fs::create_dir_all(&args.out).map_err(|e| CliError::io(&args.out, e))?;
    if args.erosion_map {
        return erosion_map(&args);
    }
    let path = args
        .case
        .as_ref()
        .ok_or_else(|| CliError::input("case", "a case file is required"))?;
    let text = std::fs::read_to_string(path).map_err(|e| CliError::io(path, e))?;
    if hyflight_sim::n2o_case::is_n2o_case(&text) {
        return crate::cmd_n2o::run(&text, path, &args.out);
    }
    let case = MotorCase::parse(&text, path)?;
    let firing = fire(&case)?;
    write_outputs(&case, &firing, &args.out)?;
    eprintln!(
        "{}: burn {:.3} s, total impulse {:.1} N s, mean Isp {:.2} s, throat area growth {:.2} %, \
         ended by {}",
        case.name,
        firing.burn_time_s,
        firing.total_impulse_ns,
        firing.mean_isp_s,
        firing.throat_area_growth_pct,
        firing.ended_by
    );
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Case file

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseFile {
    name: String,
    grain: GrainIn,
    nozzle: NozzleIn,
    oxidizer: OxidizerIn,
    swirl: SwirlIn,
    #[serde(default)]
    run: RunIn,
    #[serde(default)]
    motor: MotorIn,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GrainIn {
    length: Quantity,
    port_radius: Quantity,
    outer_radius: Quantity,
    density: Option<Quantity>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct NozzleIn {
    throat_radius: Quantity,
    expansion_ratio: Option<f64>,
    exit_radius: Option<Quantity>,
    wall_temperature: Option<Quantity>,
    post_chamber_volume: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OxidizerIn {
    mass: Quantity,
    /// Constant oxidizer flow.
    flow: Option<Quantity>,
    /// Table of [time (s), oxidizer flow (kg/s)], linearly interpolated, held after the end.
    schedule: Option<Vec<[f64; 2]>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SwirlIn {
    mode: String,
    sg: Option<f64>,
    target_of: Option<f64>,
    sg_max: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RunIn {
    time_step: Option<Quantity>,
    ambient_pressure: Option<Quantity>,
    max_time: Option<Quantity>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct MotorIn {
    dry_mass: Option<Quantity>,
    manufacturer: Option<String>,
}

/// Oxidizer flow against time.
#[derive(Debug, Clone)]
enum Schedule {
    Constant(f64),
    Table(Vec<(f64, f64)>),
}

impl Schedule {
    fn at(&self, t: f64) -> f64 {
        match self {
            Schedule::Constant(m) => *m,
            Schedule::Table(p) => {
                if t <= p[0].0 {
                    return p[0].1;
                }
                for w in p.windows(2) {
                    let ((t0, m0), (t1, m1)) = (w[0], w[1]);
                    if t <= t1 {
                        return m0 + (m1 - m0) * (t - t0) / (t1 - t0);
                    }
                }
                p[p.len() - 1].1
            }
        }
    }
}

/// A validated case, in SI.
#[derive(Debug, Clone)]
struct MotorCase {
    name: String,
    grain_length_m: f64,
    r_port_m: f64,
    r_outer_m: f64,
    fuel_density_kg_m3: f64,
    r_throat_m: f64,
    exit_area_m2: f64,
    wall_temperature_k: f64,
    post_chamber_volume_m3: f64,
    m_ox_kg: f64,
    schedule: Schedule,
    swirl: SwirlMode,
    dt_s: f64,
    p_amb_pa: f64,
    max_time_s: f64,
    dry_mass_kg: f64,
    manufacturer: String,
}

fn bound(field: &str, value: f64, rule: &str) -> CliError {
    CliError::input(field, format!("{value} is out of range: {rule}"))
}

fn positive(field: &str, v: f64) -> CliResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bound(field, v, "must be > 0"))
    }
}

impl MotorCase {
    fn parse(text: &str, path: &Path) -> CliResult<Self> {
        let f: CaseFile = toml::from_str(text).map_err(|e| CliError::CaseFile {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let name = f.name.trim().to_string();
        if name.is_empty() || name.contains(char::is_whitespace) {
            return Err(CliError::input(
                "name",
                format!("'{}' must be one word (it names the RASP motor)", f.name),
            ));
        }
        let l = positive(
            "grain.length",
            f.grain.length.si("grain.length", Dim::Length)?,
        )?;
        let rp = positive(
            "grain.port_radius",
            f.grain.port_radius.si("grain.port_radius", Dim::Length)?,
        )?;
        let ro = positive(
            "grain.outer_radius",
            f.grain.outer_radius.si("grain.outer_radius", Dim::Length)?,
        )?;
        if rp >= ro {
            return Err(bound(
                "grain.port_radius",
                rp,
                &format!("must be < grain.outer_radius = {ro} m"),
            ));
        }
        let rho = match &f.grain.density {
            Some(q) => positive("grain.density", q.si("grain.density", Dim::Density)?)?,
            None => 900.0,
        };
        let rt = positive(
            "nozzle.throat_radius",
            f.nozzle
                .throat_radius
                .si("nozzle.throat_radius", Dim::Length)?,
        )?;
        let a_t = PI * rt * rt;
        let a_e = match (&f.nozzle.expansion_ratio, &f.nozzle.exit_radius) {
            (Some(_), Some(_)) => {
                return Err(CliError::input(
                    "nozzle",
                    "give either expansion_ratio or exit_radius, not both",
                ))
            }
            (Some(eps), None) => {
                if !(eps.is_finite() && *eps > 1.0) {
                    return Err(bound("nozzle.expansion_ratio", *eps, "must be > 1"));
                }
                eps * a_t
            }
            (None, Some(q)) => {
                let re = positive(
                    "nozzle.exit_radius",
                    q.si("nozzle.exit_radius", Dim::Length)?,
                )?;
                if re <= rt {
                    return Err(bound(
                        "nozzle.exit_radius",
                        re,
                        &format!("must be > nozzle.throat_radius = {rt} m"),
                    ));
                }
                PI * re * re
            }
            (None, None) => {
                return Err(CliError::input(
                    "nozzle",
                    "expansion_ratio or exit_radius is required",
                ))
            }
        };
        let tw = match &f.nozzle.wall_temperature {
            Some(q) => positive(
                "nozzle.wall_temperature",
                q.si("nozzle.wall_temperature", Dim::Temperature)?,
            )?,
            None => 3000.0,
        };
        let vpc = f.nozzle.post_chamber_volume.unwrap_or(0.0);
        if !(vpc.is_finite() && vpc >= 0.0) {
            return Err(bound(
                "nozzle.post_chamber_volume",
                vpc,
                "must be >= 0 (m³)",
            ));
        }
        let m_ox = positive(
            "oxidizer.mass",
            f.oxidizer.mass.si("oxidizer.mass", Dim::Mass)?,
        )?;
        let schedule = match (&f.oxidizer.flow, &f.oxidizer.schedule) {
            (Some(_), Some(_)) => {
                return Err(CliError::input(
                    "oxidizer",
                    "give either flow or schedule, not both",
                ))
            }
            (Some(q), None) => Schedule::Constant(positive(
                "oxidizer.flow",
                q.si("oxidizer.flow", Dim::MassFlow)?,
            )?),
            (None, Some(rows)) => {
                if rows.is_empty() {
                    return Err(CliError::input("oxidizer.schedule", "is empty"));
                }
                let mut last_t = f64::NEG_INFINITY;
                for (i, [t, m]) in rows.iter().enumerate() {
                    let field = format!("oxidizer.schedule[{i}]");
                    if !(t.is_finite() && *t >= 0.0 && *t > last_t) {
                        return Err(bound(
                            &field,
                            *t,
                            "time must be >= 0 s and increase from row to row",
                        ));
                    }
                    positive(&field, *m)?;
                    last_t = *t;
                }
                Schedule::Table(rows.iter().map(|r| (r[0], r[1])).collect())
            }
            (None, None) => {
                return Err(CliError::input(
                    "oxidizer",
                    "flow (constant, kg/s) or schedule ([[t, flow], ...]) is required",
                ))
            }
        };
        let swirl = match f.swirl.mode.as_str() {
            "constant" => {
                let sg = f.swirl.sg.ok_or_else(|| {
                    CliError::input("swirl.sg", "is required for mode = \"constant\"")
                })?;
                if !(sg.is_finite() && sg >= 0.0) {
                    return Err(bound("swirl.sg", sg, "must be >= 0"));
                }
                SwirlMode::Constant { sg }
            }
            "of-controlled" => {
                let target = match f.swirl.target_of {
                    Some(of) => OfTarget::Fixed(positive("swirl.target_of", of)?),
                    None => OfTarget::OnBoard,
                };
                if let Some(m) = f.swirl.sg_max {
                    if !(m.is_finite() && m >= 0.0) {
                        return Err(bound("swirl.sg_max", m, "must be >= 0"));
                    }
                }
                SwirlMode::OfControlled {
                    target,
                    sg_max: f.swirl.sg_max,
                }
            }
            other => {
                return Err(CliError::input(
                    "swirl.mode",
                    format!("'{other}' is not one of \"constant\", \"of-controlled\""),
                ))
            }
        };
        let dt = match &f.run.time_step {
            Some(q) => positive("run.time_step", q.si("run.time_step", Dim::Time)?)?,
            None => 0.01,
        };
        let pa = match &f.run.ambient_pressure {
            Some(q) => {
                let p = q.si("run.ambient_pressure", Dim::Pressure)?;
                if !(p.is_finite() && p >= 0.0) {
                    return Err(bound("run.ambient_pressure", p, "must be >= 0"));
                }
                p
            }
            None => SEA_LEVEL_PA,
        };
        let tmax = match &f.run.max_time {
            Some(q) => positive("run.max_time", q.si("run.max_time", Dim::Time)?)?,
            None => 600.0,
        };
        let dry = match &f.motor.dry_mass {
            Some(q) => {
                let m = q.si("motor.dry_mass", Dim::Mass)?;
                if !(m.is_finite() && m >= 0.0) {
                    return Err(bound("motor.dry_mass", m, "must be >= 0"));
                }
                m
            }
            None => 0.0,
        };
        Ok(MotorCase {
            name,
            grain_length_m: l,
            r_port_m: rp,
            r_outer_m: ro,
            fuel_density_kg_m3: rho,
            r_throat_m: rt,
            exit_area_m2: a_e,
            wall_temperature_k: tw,
            post_chamber_volume_m3: vpc,
            m_ox_kg: m_ox,
            schedule,
            swirl,
            dt_s: dt,
            p_amb_pa: pa,
            max_time_s: tmax,
            dry_mass_kg: dry,
            manufacturer: f
                .motor
                .manufacturer
                .unwrap_or_else(|| "hyflight".into())
                .replace(char::is_whitespace, "_"),
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Firing

/// The propellant system without transport data (fast rocket solves; the motor attaches
/// transport for the one viscosity it needs).
fn paper_system() -> CliResult<RocketSystem> {
    Ok(RocketSystem::new(
        Database::nasa()?,
        &Reactant::new(FUEL, 298.15),
        &Reactant::new(OXIDIZER, 298.15),
        &Products::Paper,
    )?)
}

/// One row of the firing record.
#[derive(Debug, Clone)]
struct Row {
    t_s: f64,
    dt_s: f64,
    out: MotorOutput,
}

#[derive(Debug)]
struct Firing {
    rows: Vec<Row>,
    final_state: MotorState,
    initial_state: MotorState,
    burn_time_s: f64,
    total_impulse_ns: f64,
    propellant_burnt_kg: f64,
    mean_isp_s: f64,
    throat_area_growth_pct: f64,
    ended_by: String,
}

fn fire(case: &MotorCase) -> CliResult<Firing> {
    let system = paper_system()?;
    let design = MotorDesign {
        grain_length_m: case.grain_length_m,
        grain_outer_radius_m: case.r_outer_m,
        fuel_density_kg_m3: case.fuel_density_kg_m3,
        exit_area_m2: case.exit_area_m2,
        post_chamber_volume_m3: case.post_chamber_volume_m3,
        // Ground firing: the schedule sets the flow; ṁo,max is only reported.
        mdot_o_max_kg_s: 350.0 * PI * case.r_port_m * case.r_port_m,
        regression: RegressionLaw::paper(),
        cstar: CstarEfficiency::paper(),
        erosion: ErosionModel::paper().with_wall_temperature(case.wall_temperature_k)?,
        swirl: case.swirl,
    };
    let state = MotorState::initial(&design, case.r_port_m, case.r_throat_m, case.m_ox_kg)?;
    let mut motor = Motor::new(design, system, Transport::nasa()?, state)?;
    let initial = *motor.state();
    let mut rows = Vec::new();
    let mut impulse = 0.0;
    let ended_by;
    loop {
        let s = *motor.state();
        if s.t_s >= case.max_time_s {
            ended_by = format!("run.max_time = {} s", case.max_time_s);
            break;
        }
        let demand = FlowDemand::Oxidizer(case.schedule.at(s.t_s));
        let out = motor.evaluate(demand, case.p_amb_pa)?;
        check_finite(&out)?;
        let adv = motor.advance(&out, case.dt_s)?;
        impulse += out.thrust_n * adv.dt_s;
        rows.push(Row {
            t_s: s.t_s,
            dt_s: adv.dt_s,
            out,
        });
        if let Some(b) = adv.burnout {
            ended_by = format!("{b:?} spent").to_lowercase();
            break;
        }
    }
    let fin = *motor.state();
    let burnt = (initial.m_ox_kg - fin.m_ox_kg) + (initial.m_fuel_kg - fin.m_fuel_kg);
    Ok(Firing {
        burn_time_s: fin.t_s,
        total_impulse_ns: impulse,
        propellant_burnt_kg: burnt,
        mean_isp_s: impulse / (burnt * hyflight_motor::chamber::G0),
        throat_area_growth_pct: 100.0 * ((fin.r_throat_m / initial.r_throat_m).powi(2) - 1.0),
        rows,
        final_state: fin,
        initial_state: initial,
        ended_by,
    })
}

fn check_finite(o: &MotorOutput) -> CliResult<()> {
    let vals = [
        o.mdot_o_kg_s,
        o.mdot_f_kg_s,
        o.of,
        o.sg,
        o.pc_pa,
        o.thrust_n,
        o.isp_s,
        o.eta_cstar,
        o.rdot_m_s,
        o.rdot_throat_m_s,
    ];
    if vals.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(CliError::input(
            "motor",
            format!(
                "non-finite output at t = {} s (state {:?}): {vals:?}",
                o.state.t_s, o.state
            ),
        ))
    }
}

// ---------------------------------------------------------------------------------------------
// Outputs

fn write_file(path: &Path, text: &str) -> CliResult<()> {
    std::fs::write(path, text).map_err(|e| CliError::io(path, e))
}

fn write_outputs(case: &MotorCase, f: &Firing, dir: &Path) -> CliResult<()> {
    // motor.csv
    let mut csv = String::from(
        "time_s,mdot_o_kg_s,mdot_f_kg_s,of,sg,pc_pa,thrust_n,isp_s,eta_cstar,r_throat_m,\
         rdot_m_s,rdot_throat_m_s,r_port_m,pe_pa,dt_s\n",
    );
    for r in &f.rows {
        let o = &r.out;
        let _ = writeln!(
            csv,
            "{:.4},{:.8e},{:.8e},{:.8},{:.8},{:.8e},{:.8e},{:.6},{:.8},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.6}",
            r.t_s,
            o.mdot_o_kg_s,
            o.mdot_f_kg_s,
            o.of,
            o.sg,
            o.pc_pa,
            o.thrust_n,
            o.isp_s,
            o.eta_cstar,
            o.state.r_throat_m,
            o.rdot_m_s,
            o.rdot_throat_m_s,
            o.state.r_port_m,
            o.pe_pa,
            r.dt_s
        );
    }
    write_file(&dir.join("motor.csv"), &csv)?;
    write_file(&dir.join(format!("{}.eng", case.name)), &rasp_eng(case, f))?;
    write_file(&dir.join("summary.json"), &summary_json(case, f)?)?;

    let pts = |g: &dyn Fn(&Row) -> f64| -> Vec<(f64, f64)> {
        f.rows.iter().map(|r| (r.t_s, g(r))).collect()
    };
    let r_t0 = f.initial_state.r_throat_m;
    let panels = vec![
        Panel::new("Thrust", "time (s)", "thrust (N)").with("F", pts(&|r| r.out.thrust_n)),
        Panel::new("Chamber pressure", "time (s)", "p_c (MPa)")
            .with("p_c", pts(&|r| r.out.pc_pa * 1e-6)),
        Panel::new("Mixture ratio and swirl", "time (s)", "O/F, Sg")
            .with("O/F", pts(&|r| r.out.of))
            .with("target O/F", pts(&|r| r.out.target_of))
            .with("Sg", pts(&|r| r.out.sg)),
        Panel::new("Throat growth", "time (s)", "A_t/A_t0 − 1 (%)").with(
            "throat area growth",
            pts(&|r| 100.0 * ((r.out.state.r_throat_m / r_t0).powi(2) - 1.0)),
        ),
    ];
    plot::write_figure(
        &dir.join("motor"),
        &format!("{}: ground firing at {:.0} Pa", case.name, case.p_amb_pa),
        &panels,
        2,
    )
}

/// RASP .eng thrust curve: comment, header `name diameter_mm length_mm delays propellant_kg
/// total_kg manufacturer`, then `time thrust` pairs ending at zero thrust.
fn rasp_eng(case: &MotorCase, f: &Firing) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "; {} - hybrid paraffin/GOX motor, simulated by hyflight {} (ground firing at {:.0} Pa)",
        case.name,
        env!("CARGO_PKG_VERSION"),
        case.p_amb_pa
    );
    let _ = writeln!(
        s,
        "{} {:.1} {:.1} P {:.5} {:.5} {}",
        case.name,
        2000.0 * case.r_outer_m,
        1000.0 * case.grain_length_m,
        f.propellant_burnt_kg,
        f.propellant_burnt_kg + case.dry_mass_kg,
        case.manufacturer
    );
    // At most ~200 points, evenly decimated, always keeping the last one.
    let n = f.rows.len();
    let stride = n.div_ceil(200).max(1);
    let mut last_t = 0.0;
    for (i, r) in f.rows.iter().enumerate() {
        if i % stride != 0 && i + 1 != n {
            continue;
        }
        // RASP times start after ignition; the first sample sits at t = 0.
        let t = if r.t_s <= 0.0 {
            (0.1 * r.dt_s).min(1e-3)
        } else {
            r.t_s
        };
        if t <= last_t {
            continue;
        }
        let _ = writeln!(s, "{:.4} {:.3}", t, r.out.thrust_n.max(0.0));
        last_t = t;
    }
    let t_end = f.burn_time_s.max(last_t + 1e-4);
    let _ = writeln!(s, "{:.4} 0.000", t_end);
    s.push_str(";\n");
    s
}

fn summary_json(case: &MotorCase, f: &Firing) -> CliResult<String> {
    let max_of = f
        .rows
        .iter()
        .map(|r| r.out.of)
        .fold(f64::NEG_INFINITY, f64::max);
    let min_of = f
        .rows
        .iter()
        .map(|r| r.out.of)
        .fold(f64::INFINITY, f64::min);
    let max_pc = f.rows.iter().map(|r| r.out.pc_pa).fold(0.0, f64::max);
    let v = serde_json::json!({
        "name": case.name,
        "version": env!("CARGO_PKG_VERSION"),
        "ambient_pressure_pa": case.p_amb_pa,
        "burn_time_s": f.burn_time_s,
        "ended_by": f.ended_by,
        "total_impulse_n_s": f.total_impulse_ns,
        "propellant_burnt_kg": f.propellant_burnt_kg,
        "mean_isp_s": f.mean_isp_s,
        "of_range": [min_of, max_of],
        "max_pc_pa": max_pc,
        "throat_area_growth_pct": f.throat_area_growth_pct,
        "initial_state": f.initial_state,
        "final_state": f.final_state,
        "steps": f.rows.len(),
    });
    Ok(serde_json::to_string_pretty(&v)?)
}

// ---------------------------------------------------------------------------------------------
// Erosion map

fn erosion_map(args: &Args) -> CliResult<()> {
    let pc = crate::units::parse_quantity("--pc", &args.pc, Dim::Pressure)?;
    positive("--pc", pc)?;
    let dt = crate::units::parse_quantity("--throat-diameter", &args.throat_diameter, Dim::Length)?;
    positive("--throat-diameter", dt)?;
    if !(args.expansion_ratio.is_finite() && args.expansion_ratio > 1.0) {
        return Err(bound(
            "--expansion-ratio",
            args.expansion_ratio,
            "must be > 1",
        ));
    }
    let (phi_lo, phi_hi) = (args.phi_range[0], args.phi_range[1]);
    if !(phi_lo > 0.0 && phi_hi > phi_lo) {
        return Err(bound("--phi-range", phi_lo, "need 0 < low < high"));
    }
    for &tw in &args.wall_temperatures {
        positive("--wall-temperatures", tw)?;
    }
    let system = paper_system()?;
    let viscous = paper_system()?.with_transport(Transport::nasa()?)?;
    let idx = OxidizerIndices::new(&system)?;
    let a_t = 0.25 * PI * dt * dt;
    let n = 49;
    let mut csv = String::from(
        "phi,of,pc_pa,throat_diameter_m,t_wall_k,rate_mm_s,x_o2,x_co2,x_h2o,x_oh,x_o,\
         g_o2,g_co2,g_h2o,g_oh,g_o\n",
    );
    let mut series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); args.wall_temperatures.len()];
    let mut warm = None;
    let mut warm_eq = None;
    // From lean to rich: φ increasing.
    for k in 0..n {
        let phi = phi_lo + (phi_hi - phi_lo) * k as f64 / (n - 1) as f64;
        let of = OF_STOICHIOMETRIC / phi;
        // Ideal chamber (η_c* = 1) at the given p_c: ṁ = p_c A_t / c*_i, found by the balance.
        let cstar_guess = 1700.0;
        let mdot = pc * a_t / cstar_guess;
        let input = ChamberInput {
            mdot_o_kg_s: mdot * of / (1.0 + of),
            mdot_f_kg_s: mdot / (1.0 + of),
            a_throat_m2: a_t,
            a_exit_m2: a_t * args.expansion_ratio,
            p_amb_pa: SEA_LEVEL_PA,
        };
        let first = chamber::solve(&system, &input, EtaCstar::Fixed(1.0), warm.as_ref())?;
        // Rescale the flow so that the chamber sits at exactly p_c.
        let scale = pc / first.pc_pa;
        let input = ChamberInput {
            mdot_o_kg_s: input.mdot_o_kg_s * scale,
            mdot_f_kg_s: input.mdot_f_kg_s * scale,
            ..input
        };
        let ch = chamber::solve(&system, &input, EtaCstar::Fixed(1.0), Some(&first))?;
        let (edge, eq) =
            chamber::throat_edge(&system, &viscous, &idx, &ch, 1.05, warm_eq.as_ref())?;
        let g_t = ch.mdot_kg_s / a_t;
        for (j, &tw) in args.wall_temperatures.iter().enumerate() {
            let model = ErosionModel::paper().with_wall_temperature(tw)?;
            let e = model.erosion(&edge, dt, g_t)?;
            series[j].push((phi, e.rate_m_s * 1e3));
            let _ = write!(
                csv,
                "{phi:.4},{of:.5},{:.6e},{dt:.6e},{tw:.1},{:.6e}",
                ch.pc_pa,
                e.rate_m_s * 1e3
            );
            for s in &e.species {
                let _ = write!(csv, ",{:.6e}", s.x_edge);
            }
            for s in &e.species {
                let _ = write!(csv, ",{:.6e}", s.carbon_flux_kg_m2_s);
            }
            csv.push('\n');
        }
        warm = Some(ch);
        warm_eq = Some(eq);
    }
    write_file(&args.out.join("erosion_map.csv"), &csv)?;
    let mut panel = Panel::new(
        format!(
            "p_c = {:.2} MPa, D_t = {:.1} mm, ε = {}",
            pc * 1e-6,
            dt * 1e3,
            args.expansion_ratio
        ),
        "equivalence ratio φ = (O/F)_st / (O/F)",
        "throat erosion rate (mm/s)",
    );
    for (j, &tw) in args.wall_temperatures.iter().enumerate() {
        panel = panel.with(format!("T_w = {tw:.0} K"), std::mem::take(&mut series[j]));
    }
    plot::write_figure(
        &args.out.join("erosion_map"),
        "Graphite throat erosion, paraffin/GOX",
        &[panel],
        1,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_interpolates_and_holds() {
        let s = Schedule::Table(vec![(0.0, 1.0), (2.0, 3.0)]);
        assert_eq!(s.at(1.0), 2.0);
        assert_eq!(s.at(5.0), 3.0);
    }

    #[test]
    fn stoichiometric_of() {
        assert!((OF_STOICHIOMETRIC - 3.4219).abs() < 1e-3);
    }
}
