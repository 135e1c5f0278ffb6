//! The flight's time series: one sample per time step (at the step's start, with the engine output
//! held over that step), plus samples at burn-out (engine still on) and at apogee. SI units.
//!
//! [`CSV_COLUMNS`] names the flight quantities as trajectory tables write them; the engine's own
//! channels ride on each powered row ([`Sample::engine`]).
//!
//! ## Reference
//! docs/model.md §9 and §12 (recorded quantities); the paper Fig. 14 (throttle ratio and f(x)).

use crate::control::ControlBranch;

/// What a sample marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleKind {
    /// Start of a time step.
    Step,
    /// Burn-out instant (thrust of the last powered step still acting).
    Burnout,
    /// Apogee (v = 0, interpolated within the step).
    Apogee,
}

impl SampleKind {
    /// Short name used in tables.
    pub fn as_str(self) -> &'static str {
        match self {
            SampleKind::Step => "step",
            SampleKind::Burnout => "burnout",
            SampleKind::Apogee => "apogee",
        }
    }
}

/// One row of the time series; `S` is the engine's own channels of the step
/// ([`crate::engine::Engine::Sample`]), present on powered rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample<S = ()> {
    pub t_s: f64,
    pub altitude_m: f64,
    pub velocity_m_s: f64,
    /// (F − D)/m − g0, m/s² (0 while held on the pad).
    pub acceleration_m_s2: f64,
    pub mass_kg: f64,
    /// Total propellant flow, kg/s.
    pub mdot_kg_s: f64,
    /// ṁ / ṁ_max.
    pub throttle_ratio: f64,
    /// ṁ_min / ṁ_max, where the throttle law needed ṁ_min this step (empty otherwise).
    pub min_throttle_ratio: Option<f64>,
    pub thrust_n: f64,
    pub drag_n: f64,
    pub mach: f64,
    pub dynamic_pressure_pa: f64,
    /// Specific impulse of the step, s (0 when coasting).
    pub isp_s: f64,
    /// Switching function f(x), Eq. 29 (with the previous step's Isp); 0 when coasting.
    pub switching_f: f64,
    pub control_branch: ControlBranch,
    pub kind: SampleKind,
    /// The engine's channels of the step: on powered steps and at burn-out (the last step's),
    /// `None` while coasting and at apogee.
    pub engine: Option<S>,
    /// Planar flight only (`None` in the vertical mode): downrange distance, m.
    pub downrange_m: Option<f64>,
    /// Planar flight only: horizontal (downrange) inertial velocity, m/s.
    pub horizontal_velocity_m_s: Option<f64>,
    /// Planar flight only: inertial flight-path angle above the local horizontal, deg.
    pub flight_path_angle_deg: Option<f64>,
}

/// Column names of [`Sample`]'s flight quantities, in table order (the engine's channels follow).
pub const CSV_COLUMNS: [&str; 19] = [
    "time_s",
    "altitude_m",
    "velocity_m_s",
    "acceleration_m_s2",
    "mass_kg",
    "mdot_kg_s",
    "throttle_ratio",
    "min_throttle_ratio",
    "thrust_n",
    "drag_n",
    "mach",
    "dynamic_pressure_pa",
    "isp_s",
    "switching_f",
    "control_branch",
    "kind",
    "downrange_m",
    "horizontal_velocity_m_s",
    "flight_path_angle_deg",
];

impl<S> Sample<S> {
    /// This row without the engine's channels.
    pub fn without_engine(&self) -> Sample<()> {
        Sample {
            t_s: self.t_s,
            altitude_m: self.altitude_m,
            velocity_m_s: self.velocity_m_s,
            acceleration_m_s2: self.acceleration_m_s2,
            mass_kg: self.mass_kg,
            mdot_kg_s: self.mdot_kg_s,
            throttle_ratio: self.throttle_ratio,
            min_throttle_ratio: self.min_throttle_ratio,
            thrust_n: self.thrust_n,
            drag_n: self.drag_n,
            mach: self.mach,
            dynamic_pressure_pa: self.dynamic_pressure_pa,
            isp_s: self.isp_s,
            switching_f: self.switching_f,
            control_branch: self.control_branch,
            kind: self.kind,
            engine: self.engine.as_ref().map(|_| ()),
            downrange_m: self.downrange_m,
            horizontal_velocity_m_s: self.horizontal_velocity_m_s,
            flight_path_angle_deg: self.flight_path_angle_deg,
        }
    }

    /// The numeric flight quantities in [`CSV_COLUMNS`] order (`min_throttle_ratio` is `None`
    /// where it was not computed; `control_branch` and `kind` are not numbers and are left out).
    pub fn numbers(&self) -> [(&'static str, Option<f64>); 17] {
        [
            ("time_s", Some(self.t_s)),
            ("altitude_m", Some(self.altitude_m)),
            ("velocity_m_s", Some(self.velocity_m_s)),
            ("acceleration_m_s2", Some(self.acceleration_m_s2)),
            ("mass_kg", Some(self.mass_kg)),
            ("mdot_kg_s", Some(self.mdot_kg_s)),
            ("throttle_ratio", Some(self.throttle_ratio)),
            ("min_throttle_ratio", self.min_throttle_ratio),
            ("thrust_n", Some(self.thrust_n)),
            ("drag_n", Some(self.drag_n)),
            ("mach", Some(self.mach)),
            ("dynamic_pressure_pa", Some(self.dynamic_pressure_pa)),
            ("isp_s", Some(self.isp_s)),
            ("switching_f", Some(self.switching_f)),
            ("downrange_m", self.downrange_m),
            ("horizontal_velocity_m_s", self.horizontal_velocity_m_s),
            ("flight_path_angle_deg", self.flight_path_angle_deg),
        ]
    }
}

/// The recorded time series.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightRecord<S = ()> {
    pub samples: Vec<Sample<S>>,
}

impl<S> Default for FlightRecord<S> {
    fn default() -> Self {
        FlightRecord {
            samples: Vec::new(),
        }
    }
}

impl<S> FlightRecord<S> {
    /// (t, value) pairs of one quantity, for plots.
    pub fn series(&self, value: impl Fn(&Sample<S>) -> f64) -> Vec<(f64, f64)> {
        self.samples.iter().map(|s| (s.t_s, value(s))).collect()
    }

    /// The powered steps with their engine channels, in order.
    pub fn engine_steps(&self) -> impl Iterator<Item = (&Sample<S>, &S)> {
        self.samples
            .iter()
            .filter_map(|s| match (s.kind, &s.engine) {
                (SampleKind::Step, Some(e)) => Some((s, e)),
                _ => None,
            })
    }
}
