//! The engine as the vehicle sees it: thrust (N), propellant flow (kg/s) and Isp (s) for a requested
//! flow at a flight state, the throttle range [ṁ_min, ṁ_max] (kg/s), and the propellant left (kg).
//!
//! Protocol, once per time step of the flight loop (flight.rs):
//! 1. `max_flow(q)` – ṁ_max at this state; `min_flow(q)` / `at_or_above_min` only where the
//!    throttle law needs ṁ_min (engines with a costly ṁ_min override them; the defaults call
//!    `flow_range`);
//! 2. `evaluate(q, ṁ_request)` – pure: what the engine would deliver over the step (thrust, actual
//!    flow, Isp, and `burn_duration_s` < Δt if the propellant runs out inside the step, the last
//!    step using what remains); an engine with internal state (hybrid motor: port radius, throat
//!    radius, oxidizer left) puts whatever it needs to advance into its `Evaluation`;
//! 3. `commit(&evaluation)` – advance the internal state over the step (Euler in the motor, §V.D).
//!
//! The flight loop holds the evaluated thrust and flow constant over the step (§V.D). Two engines
//! live here: [`ConstantIspEngine`] (Appendix A: Isp fixed, flow throttled in a range that may
//! depend on altitude, Eq. 39) and [`ThrustCurveEngine`] (a RASP thrust curve; not throttleable:
//! ṁ_min = ṁ_max = the curve's; propellant burnt in proportion to impulse).
//!
//! ## Reference
//! The paper §V.C–D (block diagram, Fig. 8) and Appendix A (Eq. 38–39).

use crate::error::{non_negative, positive, FlightError, FlightResult};
use crate::rasp::ThrustCurve;
use hyflight_numerics::constants::G0_M_S2;

/// The flight state and ambient conditions an engine is evaluated at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineQuery {
    /// Flight time, s.
    pub t_s: f64,
    /// Geometric altitude, m.
    pub altitude_m: f64,
    /// Vertical velocity, m/s.
    pub velocity_m_s: f64,
    /// Vehicle mass, kg.
    pub mass_kg: f64,
    /// Ambient pressure, Pa.
    pub ambient_pressure_pa: f64,
    /// Length of the step the output will be held over, s.
    pub dt_s: f64,
}

/// Admissible total propellant flow, kg/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowRange {
    pub min_kg_s: f64,
    pub max_kg_s: f64,
}

/// What the engine delivers over one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EngineOutput {
    /// Thrust, N.
    pub thrust_n: f64,
    /// Total propellant flow actually burnt, kg/s.
    pub mdot_kg_s: f64,
    /// Specific impulse F/(ṁ g0), s (the last meaningful value when ṁ = 0).
    pub isp_s: f64,
    /// Time the engine burns within the step, s: the whole step, or less at burn-out.
    pub burn_duration_s: f64,
}

/// An engine's evaluation over a step: at least the [`EngineOutput`].
pub trait EngineEvaluation: Clone + std::fmt::Debug {
    fn output(&self) -> EngineOutput;
}

impl EngineEvaluation for EngineOutput {
    fn output(&self) -> EngineOutput {
        *self
    }
}

/// An engine's own per-step channels, recorded with the flight state of the step they belong
/// to (one per powered row of the flight record): chamber pressure, O/F, swirl number, … for the
/// hybrid motor; nothing for the simple engines.
pub trait EngineChannels: Clone + std::fmt::Debug {
    /// Column names, in the order of [`EngineChannels::values`], with the SI unit in the name
    /// where it is not obvious (`pc_pa`, `mdot_o_kg_s`).
    const COLUMNS: &'static [&'static str];

    /// The values of [`EngineChannels::COLUMNS`], in SI units.
    fn values(&self) -> Vec<f64>;
}

/// No channels (engines whose whole output is in [`EngineOutput`]).
impl EngineChannels for () {
    const COLUMNS: &'static [&'static str] = &[];

    fn values(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// A propulsion system the flight loop can fly (evaluate, then commit).
pub trait Engine {
    /// Everything the engine computed in `evaluate` and needs in `commit`.
    type Evaluation: EngineEvaluation;

    /// The engine's per-step channels recorded with each powered flight sample.
    type Sample: EngineChannels;

    /// The channels of the step evaluated as `evaluation` (called before `commit`, so the
    /// engine's state is the step's start).
    fn sample(&self, q: &EngineQuery, evaluation: &Self::Evaluation) -> Self::Sample;

    /// Admissible total flow at this state and ambient pressure.
    fn flow_range(&self, q: &EngineQuery) -> FlightResult<FlowRange>;

    /// ṁ_max alone. Override where ṁ_min is expensive (the hybrid's separation limit): the
    /// flight loop asks for ṁ_min only when the throttle law needs it.
    fn max_flow(&self, q: &EngineQuery) -> FlightResult<f64> {
        Ok(self.flow_range(q)?.max_kg_s)
    }

    /// ṁ_min alone.
    fn min_flow(&self, q: &EngineQuery) -> FlightResult<f64> {
        Ok(self.flow_range(q)?.min_kg_s)
    }

    /// Whether the requested flow `mdot_kg_s` (≤ ṁ_max), evaluated as `evaluation`, is at or
    /// above ṁ_min. Override where the evaluation itself answers it more cheaply than ṁ_min does
    /// (the hybrid: the separation margin of the evaluated nozzle, which rises with the flow).
    /// The default compares the request, not the evaluated flow (which an engine may clamp).
    fn at_or_above_min(
        &self,
        q: &EngineQuery,
        mdot_kg_s: f64,
        _evaluation: &Self::Evaluation,
    ) -> FlightResult<bool> {
        Ok(mdot_kg_s >= self.min_flow(q)?)
    }

    /// The engine's output over a step of `q.dt_s` at the requested flow (clamped to the range;
    /// cut short at burn-out). Does not change the engine.
    fn evaluate(&self, q: &EngineQuery, mdot_request_kg_s: f64) -> FlightResult<Self::Evaluation>;

    /// Advance the engine's internal state over the evaluated step.
    fn commit(&mut self, evaluation: &Self::Evaluation) -> FlightResult<()>;

    /// Propellant left on board, kg.
    fn propellant_remaining_kg(&self) -> f64;

    /// True once the engine can deliver no more thrust.
    fn is_burned_out(&self) -> bool;
}

/// Relative propellant residue treated as empty (avoids a last step of a few nanograms).
const EMPTY_FRACTION: f64 = 1e-12;

/// ṁ_min of a constant-Isp engine.
///
/// In a case file, `[engine.min_flow]` reads into it (default: ratio 0): `type = "ratio"` with
/// `ratio` (ṁ_min/ṁ_max), or `type = "linear_altitude"` with `intercept`, `slope_per_km` and
/// `ceiling` (a length, e.g. "14.31 km"). A key of the other type, a missing key or another
/// `type` is a read error naming it; the ranges are [`MinFlow::check`]'s.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "MinFlowTable")]
pub enum MinFlow {
    /// ṁ_min = ratio · ṁ_max at every altitude.
    Ratio(f64),
    /// ṁ_min/ṁ_max = intercept + slope_per_km · x_km below `ceiling_m`, 0 above, clamped to [0, 1]
    /// (Appendix A, Eq. 39: slope −3.471e-2, intercept 0.4966, ceiling 14.31 km).
    LinearInAltitude {
        intercept: f64,
        slope_per_km: f64,
        ceiling_m: f64,
    },
}

impl Default for MinFlow {
    /// No throttle floor: ṁ_min = 0.
    fn default() -> Self {
        MinFlow::Ratio(0.0)
    }
}

/// `[engine.min_flow]` as written: a plain table (not a serde-tagged enum) so that a wrong type
/// of a value names its key and line.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct MinFlowTable {
    #[serde(rename = "type")]
    kind: String,
    #[serde(default)]
    ratio: Option<f64>,
    #[serde(default)]
    intercept: Option<f64>,
    #[serde(default)]
    slope_per_km: Option<f64>,
    #[serde(default, deserialize_with = "optional_length")]
    ceiling: Option<f64>,
}

fn optional_length<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    use serde::Deserialize;
    Option::<hyflight_numerics::units::Quantity>::deserialize(d)?
        .map(|q| {
            q.si("ceiling", hyflight_numerics::units::Dim::Length)
                .map_err(|e| serde::de::Error::custom(e.message))
        })
        .transpose()
}

impl TryFrom<MinFlowTable> for MinFlow {
    type Error = String;

    fn try_from(t: MinFlowTable) -> Result<Self, String> {
        let kind = t.kind.as_str();
        let need = |key: &str, v: Option<f64>| {
            v.ok_or_else(|| format!("`{key}` is required with type = \"{kind}\""))
        };
        let refuse = |keys: &[(&str, bool)]| -> Result<(), String> {
            match keys.iter().find(|(_, given)| *given) {
                Some((k, _)) => Err(format!("`{k}` is not a key of type = \"{kind}\"")),
                None => Ok(()),
            }
        };
        match kind {
            "ratio" => {
                refuse(&[
                    ("intercept", t.intercept.is_some()),
                    ("slope_per_km", t.slope_per_km.is_some()),
                    ("ceiling", t.ceiling.is_some()),
                ])?;
                Ok(MinFlow::Ratio(need("ratio", t.ratio)?))
            }
            "linear_altitude" => {
                refuse(&[("ratio", t.ratio.is_some())])?;
                Ok(MinFlow::LinearInAltitude {
                    intercept: need("intercept", t.intercept)?,
                    slope_per_km: need("slope_per_km", t.slope_per_km)?,
                    ceiling_m: need("ceiling", t.ceiling)?,
                })
            }
            other => Err(format!(
                "type '{other}' is not one of \"ratio\", \"linear_altitude\""
            )),
        }
    }
}

impl MinFlow {
    /// Eq. 39 of the paper.
    pub const APPENDIX_A: MinFlow = MinFlow::LinearInAltitude {
        intercept: 0.4966,
        slope_per_km: -3.471e-2,
        ceiling_m: 14_310.0,
    };

    /// ṁ_min/ṁ_max at altitude `altitude_m`.
    pub fn ratio(&self, altitude_m: f64) -> f64 {
        match *self {
            MinFlow::Ratio(r) => r,
            MinFlow::LinearInAltitude {
                intercept,
                slope_per_km,
                ceiling_m,
            } => {
                if altitude_m >= ceiling_m {
                    0.0
                } else {
                    (intercept + slope_per_km * altitude_m * 1e-3).clamp(0.0, 1.0)
                }
            }
        }
    }

    /// The range check, each value by its case-file key in `[engine.min_flow]`: a ratio in
    /// [0, 1]; an intercept in [0, 1] (a ratio of flows at sea level), a slope ≤ 0 (the
    /// separation limit falls with altitude) and a ceiling > 0.
    pub fn check(&self) -> Result<(), hyflight_numerics::FieldError> {
        use hyflight_numerics::check::{check, positive};
        match *self {
            MinFlow::Ratio(r) => {
                check(
                    "ratio",
                    r,
                    |v| (0.0..=1.0).contains(&v),
                    "must be in [0, 1]",
                )?;
            }
            MinFlow::LinearInAltitude {
                intercept,
                slope_per_km,
                ceiling_m,
            } => {
                check(
                    "intercept",
                    intercept,
                    |v| (0.0..=1.0).contains(&v),
                    "must be in [0, 1] (a ratio of flows at sea level)",
                )?;
                check(
                    "slope_per_km",
                    slope_per_km,
                    |v| v <= 0.0,
                    "must be <= 0 (the separation limit falls with altitude)",
                )
                .map_err(|e| e.unit("1/km"))?;
                positive("ceiling", ceiling_m).map_err(|e| e.unit("m"))?;
            }
        }
        Ok(())
    }

    fn validate(&self) -> FlightResult<()> {
        self.check().map_err(|error| FlightError::InvalidSetting {
            table: "engine.min_flow.",
            error,
        })
    }
}

/// Constant-Isp engine with a throttle range (Appendix A): F = ṁ g0 Isp, no pressure thrust.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantIspEngine {
    isp_s: f64,
    mdot_max_kg_s: f64,
    min_flow: MinFlow,
    propellant_kg: f64,
    used_kg: f64,
    burned_out: bool,
}

impl ConstantIspEngine {
    /// An engine of specific impulse `isp_s`, full flow `mdot_max_kg_s`, minimum flow `min_flow`
    /// and `propellant_kg` of propellant.
    pub fn new(
        isp_s: f64,
        mdot_max_kg_s: f64,
        min_flow: MinFlow,
        propellant_kg: f64,
    ) -> FlightResult<Self> {
        positive("engine.isp", isp_s)?;
        positive("engine.max_flow", mdot_max_kg_s)?;
        positive("engine.propellant_mass", propellant_kg)?;
        min_flow.validate()?;
        Ok(ConstantIspEngine {
            isp_s,
            mdot_max_kg_s,
            min_flow,
            propellant_kg,
            used_kg: 0.0,
            burned_out: false,
        })
    }

    /// Full flow giving lift-off acceleration `a0_m_s2` (net, upward) to a vehicle of mass `m0_kg`:
    /// ṁ_max = m0 (a0 + g0) / (Isp g0).
    pub fn max_flow_for_liftoff_acceleration(m0_kg: f64, a0_m_s2: f64, isp_s: f64) -> f64 {
        m0_kg * (a0_m_s2 + G0_M_S2) / (isp_s * G0_M_S2)
    }

    /// Specific impulse, s.
    pub fn isp_s(&self) -> f64 {
        self.isp_s
    }

    /// Full flow, kg/s.
    pub fn mdot_max_kg_s(&self) -> f64 {
        self.mdot_max_kg_s
    }

    /// Initial propellant, kg.
    pub fn propellant_kg(&self) -> f64 {
        self.propellant_kg
    }
}

impl Engine for ConstantIspEngine {
    type Evaluation = EngineOutput;
    type Sample = ();

    fn sample(&self, _q: &EngineQuery, _evaluation: &EngineOutput) {}

    fn flow_range(&self, q: &EngineQuery) -> FlightResult<FlowRange> {
        Ok(FlowRange {
            min_kg_s: self.min_flow.ratio(q.altitude_m) * self.mdot_max_kg_s,
            max_kg_s: self.mdot_max_kg_s,
        })
    }

    fn evaluate(&self, q: &EngineQuery, mdot_request_kg_s: f64) -> FlightResult<EngineOutput> {
        non_negative("engine.mdot_request", mdot_request_kg_s)?;
        positive("dt", q.dt_s)?;
        let range = self.flow_range(q)?;
        let remaining = self.propellant_remaining_kg();
        if self.burned_out || remaining <= 0.0 {
            return Ok(EngineOutput {
                isp_s: self.isp_s,
                ..EngineOutput::default()
            });
        }
        let mdot = mdot_request_kg_s.clamp(range.min_kg_s, range.max_kg_s);
        let mut burn = q.dt_s;
        if mdot * q.dt_s >= remaining * (1.0 - EMPTY_FRACTION) && mdot > 0.0 {
            burn = (remaining / mdot).min(q.dt_s);
        }
        Ok(EngineOutput {
            thrust_n: mdot * self.isp_s * G0_M_S2,
            mdot_kg_s: mdot,
            isp_s: self.isp_s,
            burn_duration_s: burn,
        })
    }

    fn commit(&mut self, e: &EngineOutput) -> FlightResult<()> {
        let burnt = e.mdot_kg_s * e.burn_duration_s;
        self.used_kg += burnt;
        if self.propellant_kg - self.used_kg <= self.propellant_kg * EMPTY_FRACTION {
            self.used_kg = self.propellant_kg;
            self.burned_out = true;
        }
        Ok(())
    }

    fn propellant_remaining_kg(&self) -> f64 {
        (self.propellant_kg - self.used_kg).max(0.0)
    }

    fn is_burned_out(&self) -> bool {
        self.burned_out
    }
}

/// A RASP thrust curve flown as-is: thrust averaged over each step (so the impulse is exact),
/// propellant burnt in proportion to impulse, ṁ = m_p F / I_total, Isp = I_total / (m_p g0).
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustCurveEngine {
    curve: ThrustCurve,
    /// Cumulative impulse at each curve point, N s.
    impulse_n_s: Vec<f64>,
    total_impulse_n_s: f64,
    /// Time since ignition, s.
    t_engine_s: f64,
}

/// Evaluation of a thrust-curve engine: the output and the engine time it advances to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustCurveEvaluation {
    pub output: EngineOutput,
    pub t_engine_end_s: f64,
}

impl EngineEvaluation for ThrustCurveEvaluation {
    fn output(&self) -> EngineOutput {
        self.output
    }
}

impl ThrustCurveEngine {
    pub fn new(curve: ThrustCurve) -> FlightResult<Self> {
        let mut impulse = vec![0.0; curve.time_s.len()];
        for i in 1..curve.time_s.len() {
            impulse[i] = impulse[i - 1]
                + 0.5
                    * (curve.thrust_n[i - 1] + curve.thrust_n[i])
                    * (curve.time_s[i] - curve.time_s[i - 1]);
        }
        let total = *impulse.last().unwrap_or(&0.0);
        positive("engine.total_impulse", total)?;
        positive("engine.propellant_mass", curve.propellant_mass_kg)?;
        Ok(ThrustCurveEngine {
            curve,
            impulse_n_s: impulse,
            total_impulse_n_s: total,
            t_engine_s: 0.0,
        })
    }

    /// The curve.
    pub fn curve(&self) -> &ThrustCurve {
        &self.curve
    }

    /// Isp = I_total / (m_p g0), s.
    pub fn isp_s(&self) -> f64 {
        self.total_impulse_n_s / (self.curve.propellant_mass_kg * G0_M_S2)
    }

    /// Impulse delivered from ignition to engine time `t` (s), N s (exact for the linear curve).
    pub fn impulse_at(&self, t: f64) -> f64 {
        let ts = &self.curve.time_s;
        let fs = &self.curve.thrust_n;
        if t <= ts[0] {
            return 0.0;
        }
        if t >= ts[ts.len() - 1] {
            return self.total_impulse_n_s;
        }
        let k = ts.partition_point(|&x| x <= t) - 1;
        let dt = t - ts[k];
        let slope = (fs[k + 1] - fs[k]) / (ts[k + 1] - ts[k]);
        self.impulse_n_s[k] + fs[k] * dt + 0.5 * slope * dt * dt
    }

    fn step_average(&self, dt_s: f64) -> (f64, f64) {
        let t0 = self.t_engine_s;
        let t1 = (t0 + dt_s).min(self.curve.burn_time_s());
        let tau = (t1 - t0).max(0.0);
        if tau <= 0.0 {
            return (0.0, 0.0);
        }
        ((self.impulse_at(t1) - self.impulse_at(t0)) / tau, tau)
    }
}

impl Engine for ThrustCurveEngine {
    type Evaluation = ThrustCurveEvaluation;
    type Sample = ();

    fn sample(&self, _q: &EngineQuery, _evaluation: &ThrustCurveEvaluation) {}

    fn flow_range(&self, q: &EngineQuery) -> FlightResult<FlowRange> {
        let (f, _) = self.step_average(q.dt_s);
        let mdot = self.curve.propellant_mass_kg * f / self.total_impulse_n_s;
        Ok(FlowRange {
            min_kg_s: mdot,
            max_kg_s: mdot,
        })
    }

    fn evaluate(
        &self,
        q: &EngineQuery,
        _mdot_request_kg_s: f64,
    ) -> FlightResult<ThrustCurveEvaluation> {
        positive("dt", q.dt_s)?;
        let (f, tau) = self.step_average(q.dt_s);
        Ok(ThrustCurveEvaluation {
            output: EngineOutput {
                thrust_n: f,
                mdot_kg_s: self.curve.propellant_mass_kg * f / self.total_impulse_n_s,
                isp_s: self.isp_s(),
                burn_duration_s: tau,
            },
            t_engine_end_s: self.t_engine_s + tau,
        })
    }

    fn commit(&mut self, e: &ThrustCurveEvaluation) -> FlightResult<()> {
        self.t_engine_s = e.t_engine_end_s;
        Ok(())
    }

    fn propellant_remaining_kg(&self) -> f64 {
        let burnt = self.impulse_at(self.t_engine_s) / self.total_impulse_n_s;
        (self.curve.propellant_mass_kg * (1.0 - burnt)).max(0.0)
    }

    fn is_burned_out(&self) -> bool {
        self.t_engine_s >= self.curve.burn_time_s()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(dt: f64, x: f64) -> EngineQuery {
        EngineQuery {
            t_s: 0.0,
            altitude_m: x,
            velocity_m_s: 0.0,
            mass_kg: 100.0,
            ambient_pressure_pa: 1e5,
            dt_s: dt,
        }
    }

    #[test]
    fn appendix_a_min_flow() {
        let m = MinFlow::APPENDIX_A;
        assert!((m.ratio(0.0) - 0.4966).abs() < 1e-15);
        assert!((m.ratio(10_000.0) - (0.4966 - 0.3471)).abs() < 1e-12);
        assert_eq!(m.ratio(14_310.0), 0.0);
        assert_eq!(m.ratio(20_000.0), 0.0);
    }

    #[test]
    fn constant_isp_last_step_uses_what_remains() {
        let mut e = ConstantIspEngine::new(250.0, 10.0, MinFlow::Ratio(0.0), 1.005).unwrap();
        for _ in 0..10 {
            let o = e.evaluate(&q(0.01, 0.0), 10.0).unwrap();
            assert_eq!(o.burn_duration_s, 0.01);
            e.commit(&o).unwrap();
        }
        let o = e.evaluate(&q(0.01, 0.0), 10.0).unwrap();
        assert!(
            (o.burn_duration_s - 0.0005).abs() < 1e-12,
            "{}",
            o.burn_duration_s
        );
        e.commit(&o).unwrap();
        assert!(e.is_burned_out());
        assert_eq!(e.propellant_remaining_kg(), 0.0);
    }

    #[test]
    fn thrust_curve_burns_in_proportion_to_impulse() {
        let c = ThrustCurve::parse_eng("T 50 300 0 0.5 1.0 X\n0.0 0\n0.5 100\n1.0 100\n1.5 0\n")
            .unwrap();
        let mut e = ThrustCurveEngine::new(c).unwrap();
        let itot = 25.0 + 50.0 + 25.0;
        assert!((e.isp_s() - itot / (0.5 * G0_M_S2)).abs() < 1e-12);
        let mut impulse = 0.0;
        let mut mass = 0.0;
        while !e.is_burned_out() {
            let ev = e.evaluate(&q(0.07, 0.0), 0.0).unwrap();
            impulse += ev.output.thrust_n * ev.output.burn_duration_s;
            mass += ev.output.mdot_kg_s * ev.output.burn_duration_s;
            e.commit(&ev).unwrap();
        }
        assert!((impulse - itot).abs() < 1e-9);
        assert!((mass - 0.5).abs() < 1e-12);
        assert!(e.propellant_remaining_kg() < 1e-12);
    }
}
