//! The flight loop (§V.D, Fig. 8): from sea level at rest, each step of Δt (0.01 s) asks the
//! engine for ṁ_max (and for ṁ_min only where the law needs it), lets the throttle law choose the
//! flow from f(x) (Eq. 29, with the
//! previous step's Isp), evaluates the engine, integrates Eq. 35 with RK4 with the engine output
//! held, and commits the engine; until apogee (v = 0, interpolated inside the step).
//!
//! At burn-out inside a step the step is split: powered for the burn duration the engine reports
//! (the last propellant), then coasting for the rest, so burn-out falls at its exact time. The
//! vehicle rests on the pad until thrust exceeds weight plus drag (no rail model); where that
//! happens inside a step (thrust held, mass falling) it lifts off at the instant m(t) = F/g.
//!
//! Events are tracked by `events.rs`, samples by `record.rs`, the summary by `summary.rs`; the
//! pieces of a step shared with the planar loop (throttle call, burn-out split, commit, pad
//! hold) are in `step.rs`.
//!
//! ## Reference
//! The paper §V.B–D (Eq. 29–35, Fig. 8), Appendix A; docs/model.md §9–10.

use crate::atmosphere::StandardAtmosphere;
use crate::control::{
    singular_flow, switching_function, ControlBranch, ControlLaw, ThrottleController,
    ThrottleSettings,
};
use crate::drag::{DragDerivatives, DragModel};
use crate::engine::{Engine, EngineEvaluation, EngineOutput, EngineQuery};
use crate::eom::{PointMassEom, M, V, X};
use crate::error::{positive, FlightError, FlightResult};
use crate::events::{apogee_in_step, EventTracker, FlightEvents, StateEvent};
use crate::gravity::{Gravity, GravityModel};
use crate::integrator::{ButcherTableau, RK4};
use crate::record::{FlightRecord, Sample, SampleKind};
use crate::step;
use crate::summary::{summarize, FlightSummary};
use hyflight_numerics::constants::G0_M_S2;
use hyflight_numerics::FieldError;

/// Numerical and control settings of a flight.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FlightConfig {
    /// Time step, s (0.01, §V.D).
    pub dt_s: f64,
    /// Give up (error) if no apogee by this time, s.
    pub max_time_s: f64,
    /// Gravity of the throttle law and the lift-off test, m/s² (g0, §V.B).
    pub g_m_s2: f64,
    /// Gravity of the equations of motion (default: constant g0, the paper's).
    pub gravity: Gravity,
    /// Throttle law.
    pub law: ControlLaw,
    /// Switching band δ of Eq. 30.
    pub delta: f64,
    /// Keep the time series (turn off for calibration loops).
    pub record: bool,
}

impl Default for FlightConfig {
    /// The paper's settings: [`SimulationSettings::default`] and [`ThrottleSettings::default`].
    fn default() -> Self {
        FlightConfig::from_settings(&SimulationSettings::default(), &ThrottleSettings::default())
    }
}

impl FlightConfig {
    /// The settings of a case file's `[simulation]` and `[throttle]` (g0 for the throttle law,
    /// the time series kept).
    pub fn from_settings(simulation: &SimulationSettings, throttle: &ThrottleSettings) -> Self {
        FlightConfig {
            dt_s: simulation.dt_s,
            max_time_s: simulation.max_time_s,
            g_m_s2: G0_M_S2,
            gravity: simulation.gravity.gravity(),
            law: throttle.law,
            delta: throttle.delta,
            record: true,
        }
    }

    pub(crate) fn validate(&self) -> FlightResult<()> {
        let setting = |table| move |error| FlightError::InvalidSetting { table, error };
        check_time_step(self.dt_s, self.max_time_s).map_err(setting("simulation."))?;
        positive("simulation.gravity", self.g_m_s2)?;
        self.gravity.validate()?;
        ThrottleSettings {
            law: self.law,
            delta: self.delta,
        }
        .check()
        .map_err(setting("throttle."))?;
        Ok(())
    }
}

/// The time step and time limit of a case file's `[simulation]` (keys `dt`, `max_time`, with
/// units: `dt = "10 ms"`) and its `gravity` model; an absent key keeps the default (the paper's
/// 0.01 s, one hour, constant g0); [`SimulationSettings::check`] is its range check.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationSettings {
    /// Time step, s (0.01, §V.D).
    #[serde(rename = "dt", deserialize_with = "hyflight_numerics::units::de::time")]
    pub dt_s: f64,
    /// Give up (error) if no apogee by this time, s.
    #[serde(
        rename = "max_time",
        deserialize_with = "hyflight_numerics::units::de::time"
    )]
    pub max_time_s: f64,
    /// Gravity of the equations of motion.
    pub gravity: GravityModel,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            dt_s: 0.01,
            max_time_s: 3_600.0,
            gravity: GravityModel::Constant,
        }
    }
}

impl SimulationSettings {
    /// The range check, each setting by its case-file key: 0 < dt <= max_time, at most
    /// [`MAX_STEPS`] steps (the same check the flight makes of its [`FlightConfig`]).
    pub fn check(&self) -> Result<(), FieldError> {
        check_time_step(self.dt_s, self.max_time_s)
    }
}

/// dt and max_time finite and > 0, dt <= max_time and max_time / dt <= [`MAX_STEPS`].
fn check_time_step(dt_s: f64, max_time_s: f64) -> Result<(), FieldError> {
    use hyflight_numerics::check::{check, TABLE};
    let s = |e: FieldError| e.unit("s");
    let dt = positive("dt", dt_s).map_err(s)?;
    let t = positive("max_time", max_time_s).map_err(s)?;
    check(
        "dt",
        dt,
        |v| t / v <= MAX_STEPS,
        format!(
            "must be >= {TABLE}max_time / {MAX_STEPS:e} = {:e} s (at most {MAX_STEPS:e} steps a \
             flight)",
            t / MAX_STEPS
        ),
    )
    .map_err(s)?;
    check(
        "dt",
        dt,
        |v| v <= t,
        format!("must be <= {TABLE}max_time = {t} s"),
    )
    .map_err(s)?;
    Ok(())
}

/// The vehicle as the flight sees it (the engine is separate).
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Lift-off mass including all propellant, kg.
    pub liftoff_mass_kg: f64,
    pub drag: DragModel,
}

/// Largest number of time steps a flight may take (max_time / dt): a bound on the work and the
/// memory of one flight, checked before it starts.
pub const MAX_STEPS: f64 = 2.0e7;

/// A step longer than this is flown but flagged: the paper flies 10 ms, and 1 s already moves
/// the apogee of a small rocket by a per cent.
pub const COARSE_STEP_S: f64 = 0.1;

/// Everything a flight produces; `S` is the engine's per-step channels.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightOutcome<S = ()> {
    pub record: FlightRecord<S>,
    pub events: FlightEvents,
    pub summary: FlightSummary,
    /// Results are valid but deserve a look (a coarse time step, …).
    pub warnings: Vec<String>,
}

/// Fly `vehicle` with `engine` from sea level at rest to apogee.
pub fn fly<E: Engine>(
    vehicle: &Vehicle,
    engine: &mut E,
    atmosphere: &StandardAtmosphere,
    config: &FlightConfig,
) -> FlightResult<FlightOutcome<E::Sample>> {
    fly_with(vehicle, engine, atmosphere, config, &RK4)
}

/// [`fly`] with another explicit Runge–Kutta tableau.
pub fn fly_with<E: Engine, const S: usize>(
    vehicle: &Vehicle,
    engine: &mut E,
    atmosphere: &StandardAtmosphere,
    config: &FlightConfig,
    tableau: &ButcherTableau<S>,
) -> FlightResult<FlightOutcome<E::Sample>> {
    fly_tableau_observed(vehicle, engine, atmosphere, config, tableau, |_| {})
}

/// Samples handed to [`fly_observed`]'s observer at a time (the last call may have fewer).
pub const OBSERVE_EVERY: usize = 2048;

/// [`fly`] that also hands the record to `observe` while it grows: every [`OBSERVE_EVERY`]
/// samples the ones added since the last call, in order, and the rest at apogee before it
/// returns, so that the calls together see the whole record exactly once, as the outcome holds
/// it (samples are never changed once recorded). Nothing is observed of an unrecorded flight; a
/// flight that fails stops the calls where it failed. For consumers that work beside the flight
/// (a trajectory table written while the rocket is still flying).
pub fn fly_observed<E: Engine>(
    vehicle: &Vehicle,
    engine: &mut E,
    atmosphere: &StandardAtmosphere,
    config: &FlightConfig,
    observe: impl FnMut(&[Sample<E::Sample>]),
) -> FlightResult<FlightOutcome<E::Sample>> {
    fly_tableau_observed(vehicle, engine, atmosphere, config, &RK4, observe)
}

/// The flight loop: [`fly_with`] handing the record to `observe` as [`fly_observed`] says.
fn fly_tableau_observed<E: Engine, const S: usize>(
    vehicle: &Vehicle,
    engine: &mut E,
    atmosphere: &StandardAtmosphere,
    config: &FlightConfig,
    tableau: &ButcherTableau<S>,
    mut observe: impl FnMut(&[Sample<E::Sample>]),
) -> FlightResult<FlightOutcome<E::Sample>> {
    let mut run = FlightRun::new(vehicle, engine, atmosphere, config, tableau)?;
    let mut seen = 0;
    loop {
        if let Some(outcome) = run.step()? {
            if seen < outcome.record.samples.len() {
                observe(&outcome.record.samples[seen..]);
            }
            return Ok(outcome);
        }
        let samples = &run.record.samples;
        if samples.len() >= seen + OBSERVE_EVERY {
            observe(&samples[seen..]);
            seen = samples.len();
        }
    }
}

/// The state of a flight in progress: one [`FlightRun::step`] per time step.
struct FlightRun<'a, E: Engine, const S: usize> {
    vehicle: &'a Vehicle,
    engine: &'a mut E,
    atmosphere: &'a StandardAtmosphere,
    config: &'a FlightConfig,
    tableau: &'a ButcherTableau<S>,
    controller: ThrottleController,
    tracker: EventTracker,
    record: FlightRecord<E::Sample>,
    warnings: Vec<String>,
    /// [x, v, m].
    y: [f64; 3],
    lifted: bool,
    /// Isp of the last powered step (f(x) of Eq. 29 uses it).
    isp_prev: Option<f64>,
    max_thrust_n: f64,
    /// Index of the current step.
    n: u64,
}

/// What the throttle law chose for a step, with the engine's evaluation of it.
pub(crate) struct Throttled<V> {
    pub(crate) evaluation: Option<V>,
    pub(crate) out: EngineOutput,
    pub(crate) range: Range,
    pub(crate) branch: ControlBranch,
    pub(crate) f: f64,
}

/// How a segment of a step ended.
enum Segment {
    /// The segment was flown to its end.
    Flown,
    /// Apogee inside the segment: the flight is over.
    Apogee(StateEvent),
}

/// Room reserved for the record of a flight (one sample per step, plus burn-out and apogee):
/// the steps to `max_time`, at most `RESERVE_CAP` (a 327 s flight at 10 ms, e.g. Appendix A's
/// 28 534 samples), and none for an unrecorded flight. A longer flight's record grows from there.
///
/// The cap matters where one process flies many flights (benchmarks, dispersion runs, Python):
/// a reservation for the whole `max_time` (400 000 samples, 76 MB) is above what the allocator
/// keeps for reuse, so every flight mapped fresh pages and faulted them in again (+1.8 ms on the
/// Appendix A flight); 32 768 samples (6.2 MB here) are reused from one flight to the next. A
/// record that used less than half of it is shrunk at the end.
fn expected_samples(config: &FlightConfig) -> usize {
    const RESERVE_CAP: f64 = 32_768.0;
    let n = (config.max_time_s / config.dt_s).ceil() + 3.0;
    if config.record && n.is_finite() && n > 0.0 {
        n.min(RESERVE_CAP) as usize
    } else {
        0
    }
}

impl<'a, E: Engine, const S: usize> FlightRun<'a, E, S> {
    fn new(
        vehicle: &'a Vehicle,
        engine: &'a mut E,
        atmosphere: &'a StandardAtmosphere,
        config: &'a FlightConfig,
        tableau: &'a ButcherTableau<S>,
    ) -> FlightResult<Self> {
        let m0 = step::start_mass(vehicle, &*engine, config)?;
        let warnings = step::start_warnings(config);
        Ok(FlightRun {
            vehicle,
            engine,
            atmosphere,
            config,
            tableau,
            controller: ThrottleController::new(config.law, config.delta)?,
            tracker: EventTracker::new(config.delta),
            record: FlightRecord {
                samples: Vec::with_capacity(expected_samples(config)),
            },
            warnings,
            y: [0.0, 0.0, m0],
            lifted: false,
            isp_prev: None,
            max_thrust_n: 0.0,
            n: 0,
        })
    }

    /// One time step: air, throttle, record, integrate (powered part, then coast), commit and
    /// burn-out. `Some` once apogee is reached.
    fn step(&mut self) -> FlightResult<Option<FlightOutcome<E::Sample>>> {
        let config = self.config;
        let (g, dt) = (config.g_m_s2, config.dt_s);
        let t = self.n as f64 * dt;
        let y = self.y;
        step::check_time(config, t, y[X], y[V])?;
        let powered = !self.engine.is_burned_out();
        let (dd, rho, pa) = self.air(powered)?;
        let q = EngineQuery {
            t_s: t,
            altitude_m: y[X],
            velocity_m_s: y[V],
            mass_kg: y[M],
            ambient_pressure_pa: pa,
            dt_s: dt,
        };
        let th = step::throttle_step(
            powered,
            &*self.engine,
            &mut self.controller,
            self.isp_prev,
            &q,
            &dd,
            y[M],
            y[V],
            g,
        )?;
        let out = th.out;
        self.max_thrust_n = self.max_thrust_n.max(out.thrust_n);
        let acting = Acting::of(&th);
        let channels = th.evaluation.as_ref().map(|ev| self.engine.sample(&q, ev));
        let net = (out.thrust_n - dd.drag_n) / y[M] - g;
        if config.record {
            let air = Air {
                drag_n: dd.drag_n,
                mach: dd.mach,
                rho,
            };
            let mut smp = sample(t, &y, &acting, air, g, SampleKind::Step, channels.clone());
            if step::held_on_pad(self.on_pad(&y), net) {
                smp.acceleration_m_s2 = 0.0;
            }
            self.record.samples.push(smp);
        }
        self.tracker
            .observe_step(t, th.branch, th.f, self.lifted || net > 0.0);

        // Integrate: powered part, then coast for the rest of the step (burn-out inside the step).
        let split = step::Split::new(powered, &out, dt);
        let mut ts = t;
        let mut y_end_of_burn = y;
        for part in split.parts() {
            let (h, thrust, mdot, burning) = (part.h, part.thrust_n, part.mdot_kg_s, part.burning);
            let first_drag = if ts == t { Some(dd.drag_n) } else { None };
            match self.segment(ts, h, thrust, mdot, first_drag, burning, &acting)? {
                Segment::Apogee(apo) => return Ok(Some(self.finish(apo))),
                Segment::Flown => {}
            }
            ts += h;
            if burning {
                // End of the powered part of this step.
                self.tracker.add_burn(thrust, mdot, h, ts);
                y_end_of_burn = self.y;
            }
        }
        if step::commit(self.engine, th.evaluation, &out, &mut self.isp_prev)? {
            self.burnout(t + split.tau_s, y_end_of_burn, &acting, channels)?;
        }
        self.n += 1;
        Ok(None)
    }

    /// Air at the current state. Powered: the full atmosphere and all drag derivatives (ṁ_s
    /// needs D_x, D_xv; the engine needs the ambient pressure). Coasting: only ρ, a and D.
    fn air(&self, powered: bool) -> FlightResult<(DragDerivatives, f64, f64)> {
        let (x, v) = (self.y[X], self.y[V]);
        let drag = &self.vehicle.drag;
        if powered {
            let (atm, grad) = self.atmosphere.state_with_gradient(x)?;
            Ok((
                drag.derivatives(&atm, &grad, v),
                atm.density_kg_m3,
                atm.pressure_pa,
            ))
        } else {
            let (rho, a) = self.atmosphere.density_and_speed_of_sound(x)?;
            let (drag_n, mach) = drag.drag_rho_a(rho, a, v);
            let dd = DragDerivatives {
                drag_n,
                mach,
                ..DragDerivatives::default()
            };
            Ok((dd, rho, 0.0))
        }
    }

    /// Never lifted and at rest on the ground.
    fn on_pad(&self, y: &[f64; 3]) -> bool {
        !self.lifted && y[X] <= 0.0 && y[V] <= 0.0
    }

    /// Integrate one segment [ts, ts + h] of a step with thrust and flow held (RK4; the pad
    /// holds the vehicle until thrust exceeds weight plus drag). `first_drag`: the drag already
    /// evaluated at the segment's start (the step's start), reused as the first stage.
    #[allow(clippy::too_many_arguments)]
    fn segment(
        &mut self,
        ts: f64,
        h: f64,
        thrust: f64,
        mdot: f64,
        first_drag: Option<f64>,
        burning: bool,
        acting: &Acting,
    ) -> FlightResult<Segment> {
        let atmosphere = self.atmosphere;
        let y = self.y;
        let eom = PointMassEom {
            atmosphere,
            drag: &self.vehicle.drag,
            gravity: self.config.gravity,
            thrust_n: thrust,
            mdot_kg_s: mdot,
        };
        let mut rhs = |tt: f64, yy: &[f64; 3]| eom.rhs(tt, yy);
        let a0 = match first_drag {
            Some(d) => eom.rhs_with_drag(&y, d),
            None => rhs(ts, &y).map_err(|e| e.into_flight_error(ts, atmosphere))?,
        };
        let y1 = if step::held_on_pad(self.on_pad(&y), a0[V]) {
            // Held; with the thrust held and the mass falling, F/m(t) − g crosses 0 where
            // m(t) = F/g (no drag at rest): lift off there and fly the rest of the segment.
            match step::liftoff_in_segment(y[M], thrust, mdot, eom.gravity.at(y[X]), h) {
                Some(s) => {
                    let t_lift = ts + s;
                    let y_lift = [0.0, 0.0, y[M] - mdot * s];
                    self.lifted = true;
                    self.tracker.liftoff(t_lift);
                    let a_lift = rhs(t_lift, &y_lift)
                        .map_err(|e| e.into_flight_error(t_lift, atmosphere))?;
                    self.tableau
                        .step_with_first_stage(&mut rhs, t_lift, &y_lift, h - s, a_lift)
                        .map_err(|e| e.into_flight_error(t_lift, atmosphere))?
                }
                None => [0.0, 0.0, y[M] - mdot * h],
            }
        } else {
            if !self.lifted {
                self.lifted = true;
                self.tracker.liftoff(ts);
            }
            self.tableau
                .step_with_first_stage(&mut rhs, ts, &y, h, a0)
                .map_err(|e| e.into_flight_error(ts, atmosphere))?
        };
        if !y1.iter().all(|c| c.is_finite()) {
            return Err(FlightError::NonFinite {
                t_s: ts + h,
                what: format!("state {y1:?}"),
            });
        }
        if self.lifted && y[V] > 0.0 && y1[V] <= 0.0 {
            let a1 = rhs(ts + h, &y1).map_err(|e| e.into_flight_error(ts + h, atmosphere))?;
            let (s, x_apo) = apogee_in_step(h, y[X], y[V], a0[V], y1[X], y1[V], a1[V]);
            let t_apo = ts + s;
            let m_apo = y[M] - mdot * s;
            if burning {
                // Apogee while still burning: account for the part burnt up to apogee.
                self.tracker.add_burn(thrust, mdot, s, t_apo);
            }
            let apo = StateEvent {
                t_s: t_apo,
                altitude_m: x_apo,
                velocity_m_s: 0.0,
                mass_kg: m_apo,
            };
            if self.config.record {
                self.record_apogee(&apo, thrust, mdot, acting)?;
            }
            return Ok(Segment::Apogee(apo));
        }
        self.y = y1;
        Ok(Segment::Flown)
    }

    /// The apogee row of the record.
    fn record_apogee(
        &mut self,
        apo: &StateEvent,
        thrust: f64,
        mdot: f64,
        acting: &Acting,
    ) -> FlightResult<()> {
        let (atm_a, grad_a) = self.atmosphere.state_with_gradient(apo.altitude_m)?;
        let dd_a = self.vehicle.drag.derivatives(&atm_a, &grad_a, 0.0);
        let acting_apo = Acting {
            thrust_n: thrust,
            mdot_kg_s: mdot,
            isp_s: 0.0,
            branch: if mdot > 0.0 {
                acting.branch
            } else {
                ControlBranch::Coast
            },
            ..*acting
        };
        let air = Air {
            drag_n: dd_a.drag_n,
            mach: 0.0,
            rho: atm_a.density_kg_m3,
        };
        let y_apo = [apo.altitude_m, 0.0, apo.mass_kg];
        let g = self.config.g_m_s2;
        self.record.samples.push(sample(
            apo.t_s,
            &y_apo,
            &acting_apo,
            air,
            g,
            SampleKind::Apogee,
            None,
        ));
        Ok(())
    }

    /// Burn-out at `t_b` with state `burn` (the end of the powered part of the step).
    fn burnout(
        &mut self,
        t_b: f64,
        burn: [f64; 3],
        acting: &Acting,
        channels: Option<E::Sample>,
    ) -> FlightResult<()> {
        let g = self.config.g_m_s2;
        if !self.lifted {
            return Err(FlightError::NoLiftOff {
                thrust_n: self.max_thrust_n,
                weight_n: self.vehicle.liftoff_mass_kg * g,
            });
        }
        self.tracker.burnout(StateEvent {
            t_s: t_b,
            altitude_m: burn[X],
            velocity_m_s: burn[V],
            mass_kg: burn[M],
        });
        if self.config.record {
            let (atm_b, _) = self.atmosphere.state_with_gradient(burn[X])?;
            let (d_b, mach_b) = self.vehicle.drag.drag(&atm_b, burn[V]);
            let air = Air {
                drag_n: d_b,
                mach: mach_b,
                rho: atm_b.density_kg_m3,
            };
            self.record.samples.push(sample(
                t_b,
                &burn,
                acting,
                air,
                g,
                SampleKind::Burnout,
                channels,
            ));
        }
        Ok(())
    }

    /// The outcome, at apogee.
    fn finish(&mut self, apo: StateEvent) -> FlightOutcome<E::Sample> {
        let mut tracker = std::mem::take(&mut self.tracker);
        tracker.apogee(apo);
        let events = tracker.finish(apo.t_s);
        let mut record = std::mem::take(&mut self.record);
        // Return the reservation's unused rest only where it is most of it: shrinking a nearly
        // full record would move it to a smaller block, and the next flight's reservation would
        // then no longer fit in the memory the allocator keeps (fresh pages, page faults again).
        if record.samples.len() < record.samples.capacity() / 2 {
            record.samples.shrink_to_fit();
        }
        let summary = summarize(&record, &events, self.n as usize + 1);
        FlightOutcome {
            record,
            events,
            summary,
            warnings: std::mem::take(&mut self.warnings),
        }
    }
}

/// The throttle law (Eq. 29–32) at mass `m` and speed `v` (along the path) with gravity `g`:
/// ṁ_max, f(x) with the previous step's Isp `isp_prev`, ṁ_min only where the law needs it, and
/// the engine's evaluation of the chosen flow.
#[allow(clippy::too_many_arguments)]
pub(crate) fn throttle_law<E: Engine>(
    engine: &E,
    controller: &mut ThrottleController,
    isp_prev: Option<f64>,
    q: &EngineQuery,
    dd: &DragDerivatives,
    m: f64,
    v: f64,
    g: f64,
) -> FlightResult<Throttled<E::Evaluation>> {
    let max = engine.max_flow(q)?;
    let isp_f = match isp_prev {
        Some(i) => i,
        None => engine.evaluate(q, max)?.output().isp_s,
    };
    let f = switching_function(dd, m, v, isp_f, g);
    // ṁ_min only where the law needs it; an evaluation made to test ṁ_s ≥ ṁ_min is reused
    // when ṁ_s is flown.
    let mut min: Option<f64> = None;
    let mut tried: Option<(f64, E::Evaluation)> = None;
    let decision = controller.decide_lazy(
        f,
        max,
        || {
            let m = engine.min_flow(q)?;
            min = Some(m);
            Ok::<f64, FlightError>(m)
        },
        |m| {
            // A non-positive ṁ_s is below any ṁ_min (no engine evaluation at it).
            if m.is_nan() || m <= 0.0 {
                return Ok(false);
            }
            // Where the engine cannot run at ṁ_s (e.g. far below its limit), the plain
            // comparison with ṁ_min decides, as the law states it.
            match engine.evaluate(q, m) {
                Ok(ev) => {
                    let ok = engine.at_or_above_min(q, m, &ev)?;
                    tried = Some((m, ev));
                    Ok(ok)
                }
                Err(_) => Ok(m >= engine.min_flow(q)?),
            }
        },
        || singular_flow(dd, m, v, g),
    )?;
    let ev = match tried {
        Some((m, ev)) if m == decision.mdot_kg_s => ev,
        _ => engine.evaluate(q, decision.mdot_kg_s)?,
    };
    let out = ev.output();
    Ok(Throttled {
        evaluation: Some(ev),
        out,
        range: Range {
            min_kg_s: min.map(|m| m.min(max)),
            max_kg_s: max,
        },
        branch: decision.branch,
        f,
    })
}

/// What acted on the vehicle during a step: engine output, flow range, f and the branch.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Acting {
    pub(crate) thrust_n: f64,
    pub(crate) mdot_kg_s: f64,
    pub(crate) isp_s: f64,
    pub(crate) range: Range,
    pub(crate) f: f64,
    pub(crate) branch: ControlBranch,
}

/// The flow range of a step as far as it was computed (ṁ_min only where the law needed it).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Range {
    pub(crate) min_kg_s: Option<f64>,
    pub(crate) max_kg_s: f64,
}

/// Drag, Mach number and air density at a sample.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Air {
    pub(crate) drag_n: f64,
    pub(crate) mach: f64,
    pub(crate) rho: f64,
}

/// A record row at time `t` and state `y`.
pub(crate) fn sample<C>(
    t: f64,
    y: &[f64; 3],
    a: &Acting,
    air: Air,
    g: f64,
    kind: SampleKind,
    engine: Option<C>,
) -> Sample<C> {
    let ratio = |v: f64| {
        if a.range.max_kg_s > 0.0 {
            v / a.range.max_kg_s
        } else {
            0.0
        }
    };
    Sample {
        t_s: t,
        altitude_m: y[X],
        velocity_m_s: y[V],
        acceleration_m_s2: (a.thrust_n - air.drag_n) / y[M] - g,
        mass_kg: y[M],
        mdot_kg_s: a.mdot_kg_s,
        throttle_ratio: ratio(a.mdot_kg_s),
        min_throttle_ratio: a.range.min_kg_s.map(ratio),
        thrust_n: a.thrust_n,
        drag_n: air.drag_n,
        mach: air.mach,
        dynamic_pressure_pa: 0.5 * air.rho * y[V] * y[V],
        isp_s: if a.mdot_kg_s > 0.0 { a.isp_s } else { 0.0 },
        switching_f: a.f,
        control_branch: a.branch,
        kind,
        engine,
        downrange_m: None,
        horizontal_velocity_m_s: None,
        flight_path_angle_deg: None,
    }
}

/// Reject a non-finite or negative engine output.
pub(crate) fn check_output(t_s: f64, o: &EngineOutput) -> FlightResult<()> {
    for (what, v) in [
        ("engine thrust", o.thrust_n),
        ("engine flow", o.mdot_kg_s),
        ("engine burn duration", o.burn_duration_s),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(FlightError::NonFinite {
                t_s,
                what: format!("{what} = {v} (must be finite and >= 0)"),
            });
        }
    }
    if !o.isp_s.is_finite() {
        return Err(FlightError::NonFinite {
            t_s,
            what: format!("engine Isp = {} s", o.isp_s),
        });
    }
    Ok(())
}
