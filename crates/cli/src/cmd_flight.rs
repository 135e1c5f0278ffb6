//! `hyflight design` (conceptual sizing, docs/model.md §7), `hyflight atmosphere` (U.S. 1976 standard
//! atmosphere as CSV) and `hyflight simulate` (one vertical flight from a TOML case file).
//!
//! Case files (see cases/appendix_a.toml, cases/paper/) have the tables `[vehicle]`, `[engine]`
//! (its `type` selects `constant_isp`, `eng_file`, `hybrid` or `n2o`: a tagged enum), `[drag]`,
//! `[throttle]` and `[simulation]` (hyflight_sim::case). A `hybrid` engine is the paper's
//! rocket: sized from its gross mass and gross O/F (§IV, docs/model.md §7; no `[vehicle]`
//! table) and flown coupled with its motor, O/F-controlled or with a constant swirl number (§V,
//! docs/model.md §11); trajectory.csv then also carries the motor channels, summary.json the
//! sizing and the flight's metrics (docs/model.md §12).
//! Quantities may carry units ("656 mm", "260 s"); they are converted to SI here, once, and
//! checked with the field, the value and the bound in every error. No non-finite number is ever
//! written: a NaN in a time series fails the case with the column and the time.
//! `simulate --compare OTHER.toml` flies a second case and overlays both (Appendix A law (b) vs
//! (a): the paper's Fig. 14).
//!
//! ## Reference
//! The paper §IV–VI and Appendix A; docs/model.md §7–12.

use crate::plot::{self, Panel};
use crate::units::{parse_quantity, Dim};
use crate::{CliError, CliResult};
use hyflight_flight::atmosphere::StandardAtmosphere;
use hyflight_flight::control::ControlLaw;
use hyflight_flight::hybrid::flight::HybridFlight;
use hyflight_flight::hybrid::sizing::{size, RegressionLaw, SizingInputs};
use hyflight_flight::hybrid::MotorSample;
use hyflight_flight::record::SampleKind;
use hyflight_sim::output;
use hyflight_sim::report::design::{design_json, design_table};
use hyflight_sim::report::flight::{flight_summary, simulate_summary_json};
use hyflight_sim::scenario::FlightSample;
use hyflight_sim::{Flight, Scenario};
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------------------------------------
// hyflight design

#[derive(clap::Args)]
pub struct DesignArgs {
    /// Gross (lift-off) mass, e.g. 2100 or "2.1 t"
    #[arg(long, allow_hyphen_values = true)]
    gross_mass: String,
    /// Gross propellant O/F (= lift-off O/F)
    #[arg(long, allow_hyphen_values = true)]
    of: f64,
    /// Geometric swirl number at lift-off Sg
    #[arg(long, default_value_t = 6.0, allow_hyphen_values = true)]
    swirl: f64,
    /// Initial thrust-to-weight ratio (F/W)_i
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    thrust_to_weight: f64,
    /// Solid-fuel density (default 900 kg/m3: a substitute, the paper does not give it)
    #[arg(long, default_value = "900 kg/m3", allow_hyphen_values = true)]
    fuel_density: String,
    /// Liquid-oxygen density for the tank
    #[arg(long, default_value = "1141 kg/m3", allow_hyphen_values = true)]
    oxidizer_density: String,
    /// Design-phase specific impulse
    #[arg(long, default_value = "280 s", allow_hyphen_values = true)]
    isp: String,
    /// Initial port-to-throat radius ratio phi_in
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    phi_in: f64,
    /// Maximum (lift-off) oxidizer mass flux
    #[arg(long, default_value = "350 kg/m2s", allow_hyphen_values = true)]
    go_max: String,
    /// Propellant mass fraction m_p / m_i
    #[arg(long, default_value_t = 0.714, allow_hyphen_values = true)]
    propellant_fraction: f64,
    /// Nozzle expansion ratio Ae/At
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    expansion_ratio: f64,
    /// Regression coefficient a0 in mm/s with Go in kg/(m2 s) (paper: exp(-2.22) = 0.10861)
    #[arg(long, allow_hyphen_values = true)]
    a0: Option<f64>,
    /// Oxidizer-flux exponent n1
    #[arg(long, default_value_t = 0.640, allow_hyphen_values = true)]
    n1: f64,
    /// Swirl exponent n2
    #[arg(long, default_value_t = 0.156, allow_hyphen_values = true)]
    n2: f64,
    /// Print JSON instead of a table
    #[arg(long)]
    json: bool,
}

pub fn run_design(a: DesignArgs) -> CliResult<()> {
    let mut inputs = SizingInputs::paper(
        parse_quantity("--gross-mass", &a.gross_mass, Dim::Mass)?,
        a.of,
    );
    inputs.swirl_number = a.swirl;
    inputs.thrust_to_weight = a.thrust_to_weight;
    inputs.fuel_density_kg_m3 = parse_quantity("--fuel-density", &a.fuel_density, Dim::Density)?;
    inputs.oxidizer_density_kg_m3 =
        parse_quantity("--oxidizer-density", &a.oxidizer_density, Dim::Density)?;
    inputs.design_isp_s = parse_quantity("--isp", &a.isp, Dim::Time)?;
    inputs.phi_in = a.phi_in;
    inputs.go_max_kg_m2_s = parse_quantity("--go-max", &a.go_max, Dim::MassFlux)?;
    inputs.propellant_mass_fraction = a.propellant_fraction;
    inputs.expansion_ratio = a.expansion_ratio;
    inputs.regression = match a.a0 {
        // a0 is given in the paper's units (mm/s with Go in kg/(m² s)): convert once, here.
        Some(a0) => RegressionLaw {
            a0_si: a0 * 1e-3,
            n1: a.n1,
            n2: a.n2,
        },
        None => RegressionLaw {
            n1: a.n1,
            n2: a.n2,
            ..RegressionLaw::paper()
        },
    };
    let v = size(&inputs).map_err(design_flag_error)?;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&design_json(&v))?)?;
    } else {
        out!("{}", design_table(&v))?;
    }
    Ok(())
}

/// A sizing error worded with the user's flag (`--n2`, not `regression.n2`).
fn design_flag_error(e: hyflight_flight::FlightError) -> CliError {
    use hyflight_flight::FlightError as F;
    let flag = |field: &str| -> Option<&'static str> {
        Some(match field {
            "gross_mass" => "--gross-mass",
            "of_ratio" => "--of",
            "propellant_fraction" | "propellant_mass_fraction" => "--propellant-fraction",
            "swirl" | "swirl_number" => "--swirl",
            "thrust_to_weight" => "--thrust-to-weight",
            "design_isp" => "--isp",
            "phi_in" => "--phi-in",
            "go_max" => "--go-max",
            "fuel_density" => "--fuel-density",
            "oxidizer_density" => "--oxidizer-density",
            "expansion_ratio" => "--expansion-ratio",
            "regression.a0" => "--a0",
            "regression.n1" => "--n1",
            "regression.n2" => "--n2",
            _ => return None,
        })
    };
    match &e {
        F::OutOfRange {
            field,
            value,
            bound,
        }
        | F::InfeasibleDesign {
            what: field,
            value,
            bound,
        } => match flag(field) {
            Some(f) => CliError::input(f, format!("{value} is out of range: {bound}")),
            None => e.into(),
        },
        _ => e.into(),
    }
}

// ---------------------------------------------------------------------------------------------
// hyflight atmosphere

#[derive(clap::Args)]
pub struct AtmosphereArgs {
    /// Geometric altitudes (m, or with a unit: "11 km")
    #[arg(required = true, allow_hyphen_values = true)]
    altitudes: Vec<String>,
}

/// CSV header of `hyflight atmosphere`.
pub const ATMOSPHERE_HEADER: &str =
    "altitude_m,temperature_K,pressure_Pa,density_kg_m3,speed_of_sound_m_s";

pub fn run_atmosphere(a: AtmosphereArgs) -> CliResult<()> {
    let atm = StandardAtmosphere::new();
    let mut out = String::from(ATMOSPHERE_HEADER);
    out.push('\n');
    for (i, text) in a.altitudes.iter().enumerate() {
        let z = parse_quantity(&format!("altitude #{}", i + 1), text, Dim::Length)?;
        let s = atm.state(z)?;
        out.push_str(&format!(
            "{},{},{},{},{}\n",
            num(z),
            num(s.temperature_k),
            num(s.pressure_pa),
            num(s.density_kg_m3),
            num(s.speed_of_sound_m_s)
        ));
    }
    out!("{out}")?;
    Ok(())
}

/// A number for CSV: plain when 1e-3 <= |v| < 1e7 (or 0), else in exponent form; both round-trip.
fn num(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-3..1e7).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

// ---------------------------------------------------------------------------------------------
// hyflight simulate

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// Case file (TOML), e.g. cases/appendix_a.toml or cases/paper/m233_of1.9_controlled.toml
    case: PathBuf,
    /// Output directory (trajectory.csv, summary.json, flight.png/.svg; for a hybrid rocket also
    /// motor.png/.svg)
    #[arg(long)]
    out: PathBuf,
    /// A second case flown for comparison: adds comparison.png/.svg (throttle ratio, f(x) and
    /// altitude of both; with cases/appendix_a_law_a.toml this is the paper's Fig. 14) and its
    /// summary under "compare" in summary.json
    #[arg(long)]
    compare: Option<PathBuf>,
}

pub fn run_simulate(a: SimulateArgs) -> CliResult<()> {
    let scenario = Scenario::load(&a.case)?;
    let compared_scenario = match &a.compare {
        Some(p) => Some(Scenario::load(p)?),
        None => None,
    };
    // The destination is checked before the flight spends its time.
    output::prepare_dir(&a.out)?;
    // trajectory.csv is written into a temporary file while the rocket flies (for a vertical
    // plain flight; after it otherwise), and kept only if everything below passes: an error
    // drops `target`, which removes the temporary file.
    let traj_path = a.out.join("trajectory.csv");
    let (target, w) = output::AtomicTarget::create(&traj_path)?;
    let (flight, written) = scenario.fly_writing_trajectory(w)?;
    let compared = match &compared_scenario {
        Some(c) => Some(c.fly()?),
        None => None,
    };
    for w in flight.warnings() {
        eprintln!("warning: {}: {w}", scenario.name());
    }
    // Everything is checked before anything is written (a non-finite number: its column and
    // time, whether or not the table's writer met it first).
    flight.check_trajectory()?;
    let table = written.map_err(|e| hyflight_sim::SimError::io(&traj_path, e))?;
    let summary = simulate_summary_json(
        &scenario,
        &a.case,
        &flight,
        compared_scenario
            .as_ref()
            .zip(a.compare.as_deref())
            .zip(compared.as_ref())
            .map(|((s, p), f)| (s, p, f)),
    );
    let summary_text = serde_json::to_string_pretty(&summary)? + "\n";
    // This run's files replace an earlier run's; figures of another kind of case are removed.
    output::clear_owned(
        &a.out,
        &[
            "motor.png",
            "motor.svg",
            "comparison.png",
            "comparison.svg",
            "comparison_motor.png",
            "comparison_motor.svg",
        ],
    )?;
    // The table is synced and renamed while the figures are drawn.
    let (committed, figures) = rayon::join(
        || target.commit(table),
        || {
            figures(
                &a,
                &scenario,
                &flight,
                compared_scenario.as_ref(),
                compared.as_ref(),
            )
        },
    );
    committed?;
    figures?;
    output::write_text(&a.out.join("summary.json"), &summary_text)?;
    out!("{}", flight_summary(scenario.name(), &flight))?;
    outln!("  wrote {}", a.out.display())?;
    Ok(())
}

/// flight.png/.svg (and motor, comparison figures) of `hyflight simulate`.
fn figures(
    a: &SimulateArgs,
    scenario: &Scenario,
    flight: &Flight,
    compared_scenario: Option<&Scenario>,
    compared: Option<&Flight>,
) -> CliResult<()> {
    let case = scenario.case();
    let hybrid = flight.hybrid();
    let samples = flight.samples();
    let fsum = flight.summary();

    // Figure: altitude and velocity over the flight; throttle ratio and f(x) over the burn
    // (for Appendix A the last two panels are the paper's Fig. 14). Series are thinned to what a
    // figure can show.
    let t_burn = fsum.burn_time_s;
    let burn_window = t_burn + (0.1 * t_burn).max(1.0);
    let in_burn = |t: f64| t <= burn_window;
    let steps: Vec<&FlightSample> = samples
        .iter()
        .filter(|s| s.kind == SampleKind::Step)
        .collect();
    let all = |v: fn(&FlightSample) -> f64| -> Vec<(f64, f64)> {
        samples.iter().map(|s| (s.t_s, v(s))).collect()
    };
    let panels = vec![
        Panel::new("Altitude", "time [s]", "altitude [km]")
            .with("altitude", all(|s| s.altitude_m * 1e-3)),
        Panel::new("Velocity", "time [s]", "velocity [m/s]")
            .with("velocity", all(|s| s.velocity_m_s)),
        Panel::new("Throttle ratio", "time [s]", "mdot / mdot_max [-]")
            .with(
                "throttle ratio",
                steps
                    .iter()
                    .filter(|s| in_burn(s.t_s))
                    .map(|s| (s.t_s, s.throttle_ratio))
                    .collect(),
            )
            .with(
                "minimum (separation limit)",
                steps
                    .iter()
                    .filter(|s| in_burn(s.t_s) && s.t_s <= t_burn)
                    .map(|s| (s.t_s, s.min_throttle_ratio.unwrap_or(f64::NAN)))
                    .collect(),
            ),
        Panel::new("Switching function f(x), Eq. 29", "time [s]", "f(x) [-]").with(
            "f(x)",
            steps
                .iter()
                .filter(|s| s.t_s <= t_burn)
                .map(|s| (s.t_s, s.switching_f))
                .collect(),
        ),
    ];
    plot::write_figure(
        &a.out.join("flight"),
        &format!("{}: law ({:?})", scenario.name(), case.config.law).to_lowercase(),
        &panels,
        2,
    )?;
    if let Some(h) = hybrid {
        motor_figure(&a.out.join("motor"), scenario.name(), h)?;
    }

    if let (Some(cs), Some(o)) = (compared_scenario, compared) {
        let c = cs.case();
        let label = |name: &str, law: ControlLaw| format!("{name} (law {law:?})").to_lowercase();
        let (la, lb) = (
            label(scenario.name(), case.config.law),
            label(cs.name(), c.config.law),
        );
        let osamples = o.samples();
        let t_end = fsum.burn_time_s.max(o.summary().burn_time_s);
        let burn =
            |ss: &[FlightSample], t_b: f64, v: fn(&FlightSample) -> f64| -> Vec<(f64, f64)> {
                ss.iter()
                    .filter(|s| s.kind == SampleKind::Step && s.t_s <= t_b)
                    .map(|s| (s.t_s, v(s)))
                    .collect()
            };
        let series = |ss: &[FlightSample], v: fn(&FlightSample) -> f64, t_max: f64| {
            ss.iter()
                .filter(|s| s.t_s <= t_max)
                .map(|s| (s.t_s, v(s)))
                .collect::<Vec<_>>()
        };
        let (tb1, tb2) = (fsum.burn_time_s, o.summary().burn_time_s);
        let panels = vec![
            Panel::new("Throttle ratio", "time [s]", "mdot / mdot_max [-]")
                .with(la.clone(), burn(&samples, tb1, |s| s.throttle_ratio))
                .with(lb.clone(), burn(&osamples, tb2, |s| s.throttle_ratio))
                .with(
                    "minimum",
                    burn(&samples, tb1, |s| s.min_throttle_ratio.unwrap_or(f64::NAN)),
                ),
            Panel::new("Switching function f(x), Eq. 29", "time [s]", "f(x) [-]")
                .with(la.clone(), burn(&samples, tb1, |s| s.switching_f))
                .with(lb.clone(), burn(&osamples, tb2, |s| s.switching_f)),
            Panel::new("Altitude", "time [s]", "altitude [km]")
                .with(
                    la.clone(),
                    series(&samples, |s| s.altitude_m * 1e-3, f64::INFINITY),
                )
                .with(
                    lb.clone(),
                    series(&osamples, |s| s.altitude_m * 1e-3, f64::INFINITY),
                ),
            Panel::new("Velocity during the burn", "time [s]", "velocity [m/s]")
                .with(la, series(&samples, |s| s.velocity_m_s, t_end))
                .with(lb, series(&osamples, |s| s.velocity_m_s, t_end)),
        ];
        let title = if case.config.law != c.config.law {
            "throttle laws compared (paper Fig. 14)".to_string()
        } else {
            format!("{} against {}", scenario.name(), cs.name())
        };
        plot::write_figure(&a.out.join("comparison"), &title, &panels, 2)?;
        if let (Some(h1), Some(h2)) = (hybrid, o.hybrid()) {
            motor_comparison_figure(
                &a.out.join("comparison_motor"),
                [(scenario.name(), h1), (cs.name(), h2)],
            )?;
        }
        outln!(
            "{}: apogee {:.3} km (compared)",
            cs.name(),
            o.summary().apogee_m * 1e-3
        )?;
    }

    Ok(())
}

/// motor.png/.svg of a hybrid flight: Sg, O/F (chamber and on board), η_c*, A_t/A_t,0, p_c and
/// thrust against time over the burn (the paper's Figs. 10–12 channels).
fn motor_figure(stem: &Path, name: &str, h: &HybridFlight) -> CliResult<()> {
    let series = |v: fn(&MotorSample) -> f64| -> Vec<(f64, f64)> {
        h.motor_log().map(|m| (m.t_s, v(m))).collect()
    };
    let panels = vec![
        Panel::new("Swirl number", "time [s]", "Sg [-]").with("Sg", series(|m| m.swirl_number)),
        Panel::new("O/F", "time [s]", "O/F [-]")
            .with("chamber", series(|m| m.of))
            .with("on board", series(|m| m.onboard_of)),
        Panel::new("c* efficiency", "time [s]", "eta_c* [-]")
            .with("eta_c*", series(|m| m.eta_cstar)),
        Panel::new("Throat area", "time [s]", "At / At,0 [-]")
            .with("At / At,0", series(|m| m.throat_area_ratio)),
        Panel::new("Chamber pressure", "time [s]", "pc [MPa]")
            .with("pc", series(|m| m.pc_pa * 1e-6)),
        Panel::new("Thrust", "time [s]", "thrust [kN]")
            .with("thrust", series(|m| m.thrust_n * 1e-3)),
    ];
    plot::write_figure(
        stem,
        &format!("{name}: {} hybrid motor", h.case.control.name()),
        &panels,
        2,
    )
}

/// comparison_motor.png/.svg: the motor channels of two hybrid flights overlaid (controlled
/// against uncontrolled: the paper's Figs. 10–11).
fn motor_comparison_figure(stem: &Path, flights: [(&str, &HybridFlight); 2]) -> CliResult<()> {
    let panel = |title: &str, y: &str, v: fn(&MotorSample) -> f64| -> Panel {
        let mut p = Panel::new(title, "time [s]", y);
        for (label, h) in flights {
            p = p.with(label, h.motor_log().map(|m| (m.t_s, v(m))).collect());
        }
        p
    };
    let panels = vec![
        panel("Swirl number", "Sg [-]", |m| m.swirl_number),
        panel("Chamber O/F", "O/F [-]", |m| m.of),
        panel("c* efficiency", "eta_c* [-]", |m| m.eta_cstar),
        panel("Throat area", "At / At,0 [-]", |m| m.throat_area_ratio),
        panel("Chamber pressure", "pc [MPa]", |m| m.pc_pa * 1e-6),
        panel("Mass flow", "mdot [kg/s]", |m| m.mdot_kg_s),
    ];
    plot::write_figure(stem, "hybrid motors compared", &panels, 2)
}
