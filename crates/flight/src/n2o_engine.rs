//! The N2O hybrid motor as a flight engine: full flow, no throttle law. ṁ_max = ṁ_min = the
//! motor's flow at its tank state and the ambient pressure (tank → injector → chamber balance,
//! `hyflight_motor::n2o_motor`); the thrust follows the ambient pressure along the flight.
//!
//! The balance is solved once per step: `max_flow`, `min_flow` and `evaluate` at the same state
//! and ambient pressure share one evaluation (a one-entry cache).
//!
//! ## Reference
//! docs/n2o.md; the engine protocol of [`crate::engine`].

use crate::engine::{Engine, EngineChannels, EngineOutput, EngineQuery, FlowRange};
use crate::error::{FlightError, FlightResult};
use hyflight_motor::n2o_motor::{N2oEnd, N2oMotor, N2oOutput};
use std::sync::Mutex;

/// The last evaluation (motor time, ambient pressure, output), shareable between threads.
#[derive(Debug, Default)]
struct Cache(Mutex<Option<(f64, f64, Option<N2oOutput>)>>);

impl Clone for Cache {
    fn clone(&self) -> Self {
        Cache(Mutex::new(
            self.0.lock().unwrap_or_else(|e| e.into_inner()).clone(),
        ))
    }
}

/// One powered step of the N2O motor, as flown.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct N2oSample {
    pub p_tank_pa: f64,
    pub t_tank_k: f64,
    pub m_liquid_kg: f64,
    pub m_vapour_kg: f64,
    pub mdot_o_kg_s: f64,
    pub mdot_f_kg_s: f64,
    pub pc_pa: f64,
    pub of: f64,
    pub ambient_pressure_pa: f64,
    pub r_port_m: f64,
}

impl EngineChannels for N2oSample {
    const COLUMNS: &'static [&'static str] = &[
        "p_tank_pa",
        "t_tank_k",
        "m_liquid_kg",
        "m_vapour_kg",
        "mdot_o_kg_s",
        "mdot_f_kg_s",
        "pc_pa",
        "of",
        "ambient_pressure_pa",
        "r_port_m",
    ];

    fn values(&self) -> Vec<f64> {
        vec![
            self.p_tank_pa,
            self.t_tank_k,
            self.m_liquid_kg,
            self.m_vapour_kg,
            self.mdot_o_kg_s,
            self.mdot_f_kg_s,
            self.pc_pa,
            self.of,
            self.ambient_pressure_pa,
            self.r_port_m,
        ]
    }
}

/// What one step evaluated: the motor's operating point (None once the flow has stopped).
#[derive(Debug, Clone)]
pub struct N2oEvaluation {
    pub output: EngineOutput,
    pub motor: Option<N2oOutput>,
    pub ambient_pressure_pa: f64,
    pub dt_s: f64,
}

impl crate::engine::EngineEvaluation for N2oEvaluation {
    fn output(&self) -> EngineOutput {
        self.output
    }
}

/// An N2O hybrid flown at full flow.
#[derive(Debug, Clone)]
pub struct N2oEngine {
    motor: N2oMotor,
    cache: Cache,
}

impl N2oEngine {
    pub fn new(motor: N2oMotor) -> Self {
        N2oEngine {
            motor,
            cache: Cache::default(),
        }
    }

    pub fn motor(&self) -> &N2oMotor {
        &self.motor
    }

    fn point(&self, q: &EngineQuery) -> FlightResult<Option<N2oOutput>> {
        let key = (self.motor.time_s(), q.ambient_pressure_pa);
        if let Some((t, p, o)) = self
            .cache
            .0
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .as_ref()
        {
            if *t == key.0 && *p == key.1 {
                return Ok(o.clone());
            }
        }
        let o = self
            .motor
            .evaluate(q.ambient_pressure_pa)
            .map_err(|e| FlightError::engine(q.t_s, e))?;
        *self.cache.0.lock().unwrap_or_else(|e| e.into_inner()) = Some((key.0, key.1, o.clone()));
        Ok(o)
    }
}

impl Engine for N2oEngine {
    type Evaluation = N2oEvaluation;
    type Sample = N2oSample;

    fn sample(&self, _q: &EngineQuery, ev: &N2oEvaluation) -> N2oSample {
        let ts = self.motor.tank();
        let o = ev.motor.as_ref();
        N2oSample {
            p_tank_pa: ts.p_pa(),
            t_tank_k: ts.t_k(),
            m_liquid_kg: ts.liquid_mass_kg,
            m_vapour_kg: ts.vapour_mass_kg(),
            mdot_o_kg_s: o.map_or(0.0, |o| o.mdot_o_kg_s),
            mdot_f_kg_s: o.map_or(0.0, |o| o.mdot_f_kg_s),
            pc_pa: o.map_or(0.0, |o| o.pc_pa),
            of: o.map_or(0.0, |o| o.of),
            ambient_pressure_pa: ev.ambient_pressure_pa,
            r_port_m: self.motor.r_port_m(),
        }
    }

    /// Full flow only: ṁ_min = ṁ_max = the motor's flow at this state.
    fn flow_range(&self, q: &EngineQuery) -> FlightResult<FlowRange> {
        let m = self.point(q)?.map_or(0.0, |o| o.mdot_kg_s());
        Ok(FlowRange {
            min_kg_s: m,
            max_kg_s: m,
        })
    }

    /// The flow is set by the tank and the chamber: the request is not used.
    fn evaluate(&self, q: &EngineQuery, _mdot_request_kg_s: f64) -> FlightResult<N2oEvaluation> {
        let o = self.point(q)?;
        let output = match &o {
            Some(o) => EngineOutput {
                thrust_n: o.thrust_n,
                mdot_kg_s: o.mdot_kg_s(),
                isp_s: o.isp_s,
                burn_duration_s: self.motor.step_duration(o, q.dt_s).0,
            },
            None => EngineOutput::default(),
        };
        Ok(N2oEvaluation {
            output,
            motor: o,
            ambient_pressure_pa: q.ambient_pressure_pa,
            dt_s: q.dt_s,
        })
    }

    fn commit(&mut self, ev: &N2oEvaluation) -> FlightResult<()> {
        let t = self.motor.time_s();
        match &ev.motor {
            Some(o) => {
                self.motor
                    .advance(o, ev.dt_s)
                    .map_err(|e| FlightError::engine(t, e))?;
            }
            None => self.motor.finish(N2oEnd::FlowStopped),
        }
        *self.cache.0.lock().unwrap_or_else(|e| e.into_inner()) = None;
        Ok(())
    }

    fn propellant_remaining_kg(&self) -> f64 {
        self.motor.propellant_remaining_kg()
    }

    fn is_burned_out(&self) -> bool {
        self.motor.end().is_some()
    }
}
