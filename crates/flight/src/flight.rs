//! The flight loop (§V.D, Fig. 8): from sea level at rest, each step of Δt (0.01 s) asks the
//! engine for ṁ_max (and for ṁ_min only where the law needs it), lets the throttle law choose the
//! flow from f(x) (Eq. 29, with the
//! previous step's Isp), evaluates the engine, integrates Eq. 35 with RK4 with the engine output
//! held, and commits the engine; until apogee (v = 0, interpolated inside the step).
//!
//! At burn-out inside a step the step is split: powered for the burn duration the engine reports
//! (the last propellant), then coasting for the rest, so burn-out falls at its exact time. The
//! vehicle rests on the pad until thrust exceeds weight plus drag (no rail model).
//!
//! Events are tracked by `events.rs`, samples by `record.rs`, the summary by `summary.rs`.
//!
//! ## Reference
//! The paper §V.B–D (Eq. 29–35, Fig. 8), Appendix A; MODEL.md §9–10.

use crate::atmosphere::{StandardAtmosphere, G0_M_S2};
use crate::control::{
    singular_flow, switching_function, ControlBranch, ControlLaw, ThrottleController, DEFAULT_DELTA,
};
use crate::drag::{DragDerivatives, DragModel};
use crate::engine::{Engine, EngineEvaluation, EngineOutput, EngineQuery};
use crate::eom::{PointMassEom, M, V, X};
use crate::error::{positive, FlightError, FlightResult};
use crate::events::{apogee_in_step, EventTracker, FlightEvents, StateEvent};
use crate::gravity::Gravity;
use crate::integrator::{ButcherTableau, RK4};
use crate::record::{FlightRecord, Sample, SampleKind};
use crate::summary::{summarize, FlightSummary};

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
    fn default() -> Self {
        FlightConfig {
            dt_s: 0.01,
            max_time_s: 3_600.0,
            g_m_s2: G0_M_S2,
            gravity: Gravity::default(),
            law: ControlLaw::B,
            delta: DEFAULT_DELTA,
            record: true,
        }
    }
}

impl FlightConfig {
    fn validate(&self) -> FlightResult<()> {
        positive("simulation.dt", self.dt_s)?;
        positive("simulation.max_time", self.max_time_s)?;
        positive("simulation.gravity", self.g_m_s2)?;
        self.gravity.validate()?;
        positive("control.delta", self.delta)?;
        if self.dt_s > self.max_time_s {
            return Err(FlightError::OutOfRange {
                field: "simulation.dt",
                value: self.dt_s,
                bound: format!("must be <= simulation.max_time = {} s", self.max_time_s),
            });
        }
        Ok(())
    }
}

/// The vehicle as the flight sees it (the engine is separate).
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Lift-off mass including all propellant, kg.
    pub liftoff_mass_kg: f64,
    pub drag: DragModel,
}

/// Everything a flight produces.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightOutcome {
    pub record: FlightRecord,
    pub events: FlightEvents,
    pub summary: FlightSummary,
}

/// Fly `vehicle` with `engine` from sea level at rest to apogee.
pub fn fly<E: Engine>(
    vehicle: &Vehicle,
    engine: &mut E,
    atmosphere: &StandardAtmosphere,
    config: &FlightConfig,
) -> FlightResult<FlightOutcome> {
    fly_with(vehicle, engine, atmosphere, config, &RK4)
}

/// [`fly`] with another explicit Runge–Kutta tableau.
pub fn fly_with<E: Engine, const S: usize>(
    vehicle: &Vehicle,
    engine: &mut E,
    atmosphere: &StandardAtmosphere,
    config: &FlightConfig,
    tableau: &ButcherTableau<S>,
) -> FlightResult<FlightOutcome> {
    config.validate()?;
    let m0 = positive("vehicle.liftoff_mass", vehicle.liftoff_mass_kg)?;
    let prop = engine.propellant_remaining_kg();
    if prop.is_nan() || prop >= m0 {
        return Err(FlightError::OutOfRange {
            field: "engine.propellant_mass",
            value: prop,
            bound: format!(
                "must be < vehicle.liftoff_mass = {m0} kg (the final mass must stay > 0)"
            ),
        });
    }
    let g = config.g_m_s2;
    let dt = config.dt_s;
    let drag = &vehicle.drag;
    let mut controller = ThrottleController::new(config.law, config.delta)?;
    let mut tracker = EventTracker::new(config.delta);
    let mut record = FlightRecord::with_capacity(if config.record {
        (config.max_time_s.min(600.0) / dt) as usize + 8
    } else {
        0
    });
    let mut y = [0.0, 0.0, m0];
    let mut lifted = false;
    let mut isp_prev: Option<f64> = None;
    let mut max_thrust_n: f64 = 0.0;
    let mut n: u64 = 0;
    loop {
        let t = n as f64 * dt;
        if t > config.max_time_s {
            return Err(FlightError::NoApogee {
                max_time_s: config.max_time_s,
                altitude_m: y[X],
                velocity_m_s: y[V],
            });
        }
        let powered = !engine.is_burned_out();
        // Powered: the full atmosphere and all drag derivatives (ṁ_s needs D_x, D_xv; the engine
        // needs the ambient pressure). Coasting: only ρ, a and D.
        let (dd, rho, pa) = if powered {
            let (atm, grad) = atmosphere.state_with_gradient(y[X])?;
            (
                drag.derivatives(&atm, &grad, y[V]),
                atm.density_kg_m3,
                atm.pressure_pa,
            )
        } else {
            let (rho, a) = atmosphere.density_and_speed_of_sound(y[X])?;
            let (drag_n, mach) = drag.drag_rho_a(rho, a, y[V]);
            let dd = DragDerivatives {
                drag_n,
                mach,
                ..DragDerivatives::default()
            };
            (dd, rho, 0.0)
        };
        let q = EngineQuery {
            t_s: t,
            altitude_m: y[X],
            velocity_m_s: y[V],
            mass_kg: y[M],
            ambient_pressure_pa: pa,
            dt_s: dt,
        };
        let (evaluation, out, range, branch, f) = if powered {
            let max = engine.max_flow(&q)?;
            let isp_f = match isp_prev {
                Some(i) => i,
                None => engine.evaluate(&q, max)?.output().isp_s,
            };
            let f = switching_function(&dd, y[M], y[V], isp_f, g);
            // ṁ_min only where the law needs it; an evaluation made to test ṁ_s ≥ ṁ_min is
            // reused when ṁ_s is flown.
            let mut min: Option<f64> = None;
            let mut tried: Option<(f64, E::Evaluation)> = None;
            let decision = controller.decide_lazy(
                f,
                max,
                || {
                    let m = engine.min_flow(&q)?;
                    min = Some(m);
                    Ok::<f64, FlightError>(m)
                },
                |m| {
                    // A non-positive ṁ_s is below any ṁ_min (no engine evaluation at it).
                    if m.is_nan() || m <= 0.0 {
                        return Ok(false);
                    }
                    // Where the engine cannot run at ṁ_s (e.g. far below its limit), the
                    // plain comparison with ṁ_min decides, as the law states it.
                    match engine.evaluate(&q, m) {
                        Ok(ev) => {
                            let ok = engine.at_or_above_min(&q, m, &ev)?;
                            tried = Some((m, ev));
                            Ok(ok)
                        }
                        Err(_) => Ok(m >= engine.min_flow(&q)?),
                    }
                },
                || singular_flow(&dd, y[M], y[V], g),
            )?;
            let ev = match tried {
                Some((m, ev)) if m == decision.mdot_kg_s => ev,
                _ => engine.evaluate(&q, decision.mdot_kg_s)?,
            };
            let out = ev.output();
            check_output(t, &out)?;
            let range = Range {
                min_kg_s: min.map(|m| m.min(max)),
                max_kg_s: max,
            };
            (Some(ev), out, range, decision.branch, f)
        } else {
            // f is a throttle-law quantity: not evaluated (recorded as 0) once the engine is out.
            let f = 0.0;
            let range = Range {
                min_kg_s: Some(0.0),
                max_kg_s: 0.0,
            };
            (
                None,
                EngineOutput::default(),
                range,
                ControlBranch::Coast,
                f,
            )
        };
        max_thrust_n = max_thrust_n.max(out.thrust_n);
        let acting = Acting {
            thrust_n: out.thrust_n,
            mdot_kg_s: out.mdot_kg_s,
            isp_s: out.isp_s,
            range,
            f,
            branch,
        };
        let net = (out.thrust_n - dd.drag_n) / y[M] - g;
        let on_pad = !lifted && y[X] <= 0.0 && y[V] <= 0.0;
        if config.record {
            let mut smp = sample(
                t,
                &y,
                &acting,
                Air {
                    drag_n: dd.drag_n,
                    mach: dd.mach,
                    rho,
                },
                g,
                SampleKind::Step,
            );
            if on_pad && net <= 0.0 {
                smp.acceleration_m_s2 = 0.0;
            }
            record.samples.push(smp);
        }
        tracker.observe_step(t, branch, f, lifted || net > 0.0);

        // Integrate: powered part, then coast for the rest of the step (burn-out inside the step).
        let tau = if powered {
            out.burn_duration_s.clamp(0.0, dt)
        } else {
            0.0
        };
        let segments = [(tau, out.thrust_n, out.mdot_kg_s), (dt - tau, 0.0, 0.0)];
        let mut ts = t;
        let mut y_end_of_burn = y;
        for (k, &(h, thrust, mdot)) in segments.iter().enumerate() {
            if h <= 1e-12 * dt {
                continue;
            }
            let eom = PointMassEom {
                atmosphere,
                drag,
                gravity: config.gravity,
                thrust_n: thrust,
                mdot_kg_s: mdot,
            };
            let mut rhs = |tt: f64, yy: &[f64; 3]| eom.rhs(tt, yy);
            // First stage: from the drag already evaluated at the step start (when this segment
            // starts there), else afresh.
            let a0 = if ts == t {
                eom.rhs_with_drag(&y, dd.drag_n)
            } else {
                rhs(ts, &y).map_err(|e| e.into_flight_error(ts, atmosphere))?
            };
            let y1 = if !lifted && y[X] <= 0.0 && y[V] <= 0.0 && a0[V] <= 0.0 {
                [0.0, 0.0, y[M] - mdot * h]
            } else {
                if !lifted {
                    lifted = true;
                    tracker.liftoff(ts);
                }
                tableau
                    .step_with_first_stage(&mut rhs, ts, &y, h, a0)
                    .map_err(|e| e.into_flight_error(ts, atmosphere))?
            };
            if !y1.iter().all(|c| c.is_finite()) {
                return Err(FlightError::NonFinite {
                    t_s: ts + h,
                    what: format!("state {y1:?}"),
                });
            }
            if lifted && y[V] > 0.0 && y1[V] <= 0.0 {
                let a1 = rhs(ts + h, &y1).map_err(|e| e.into_flight_error(ts + h, atmosphere))?;
                let (s, x_apo) = apogee_in_step(h, y[X], y[V], a0[V], y1[X], y1[V], a1[V]);
                let t_apo = ts + s;
                let m_apo = y[M] - mdot * s;
                if k == 0 && powered {
                    // Apogee while still burning: account for the part burnt up to apogee.
                    tracker.add_burn(thrust, mdot, s, t_apo);
                }
                let apo = StateEvent {
                    t_s: t_apo,
                    altitude_m: x_apo,
                    velocity_m_s: 0.0,
                    mass_kg: m_apo,
                };
                tracker.apogee(apo);
                let (atm_a, grad_a) = atmosphere.state_with_gradient(x_apo)?;
                let dd_a = drag.derivatives(&atm_a, &grad_a, 0.0);
                if config.record {
                    let acting_apo = Acting {
                        thrust_n: thrust,
                        mdot_kg_s: mdot,
                        isp_s: 0.0,
                        branch: if mdot > 0.0 {
                            branch
                        } else {
                            ControlBranch::Coast
                        },
                        ..acting
                    };
                    let air = Air {
                        drag_n: dd_a.drag_n,
                        mach: 0.0,
                        rho: atm_a.density_kg_m3,
                    };
                    let y_apo = [x_apo, 0.0, m_apo];
                    record.samples.push(sample(
                        t_apo,
                        &y_apo,
                        &acting_apo,
                        air,
                        g,
                        SampleKind::Apogee,
                    ));
                }
                let events = tracker.finish(t_apo);
                let summary = summarize(&record, &events, n as usize + 1);
                return Ok(FlightOutcome {
                    record,
                    events,
                    summary,
                });
            }
            y = y1;
            ts += h;
            if k == 0 && powered {
                // End of the powered part of this step.
                tracker.add_burn(thrust, mdot, h, ts);
                y_end_of_burn = y;
            }
        }
        if let Some(ev) = evaluation {
            engine.commit(&ev)?;
            if out.mdot_kg_s > 0.0 {
                isp_prev = Some(out.isp_s);
            }
            if engine.is_burned_out() {
                if !lifted {
                    return Err(FlightError::NoLiftOff {
                        thrust_n: max_thrust_n,
                        weight_n: m0 * g,
                    });
                }
                let t_b = t + tau;
                let burn = y_end_of_burn;
                tracker.burnout(StateEvent {
                    t_s: t_b,
                    altitude_m: burn[X],
                    velocity_m_s: burn[V],
                    mass_kg: burn[M],
                });
                if config.record {
                    let (atm_b, _) = atmosphere.state_with_gradient(burn[X])?;
                    let (d_b, mach_b) = drag.drag(&atm_b, burn[V]);
                    let air = Air {
                        drag_n: d_b,
                        mach: mach_b,
                        rho: atm_b.density_kg_m3,
                    };
                    record
                        .samples
                        .push(sample(t_b, &burn, &acting, air, g, SampleKind::Burnout));
                }
            }
        }
        n += 1;
    }
}

/// What acted on the vehicle during a step: engine output, flow range, f and the branch.
#[derive(Debug, Clone, Copy)]
struct Acting {
    thrust_n: f64,
    mdot_kg_s: f64,
    isp_s: f64,
    range: Range,
    f: f64,
    branch: ControlBranch,
}

/// The flow range of a step as far as it was computed (ṁ_min only where the law needed it).
#[derive(Debug, Clone, Copy)]
struct Range {
    min_kg_s: Option<f64>,
    max_kg_s: f64,
}

/// Drag, Mach number and air density at a sample.
#[derive(Debug, Clone, Copy)]
struct Air {
    drag_n: f64,
    mach: f64,
    rho: f64,
}

/// A record row at time `t` and state `y`.
fn sample(t: f64, y: &[f64; 3], a: &Acting, air: Air, g: f64, kind: SampleKind) -> Sample {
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
    }
}

/// Reject a non-finite or negative engine output.
fn check_output(t_s: f64, o: &EngineOutput) -> FlightResult<()> {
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
