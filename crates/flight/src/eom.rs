//! One-dimensional vertical flight of a point mass (§V.B, Eq. 35): state y = (x in m, v in m/s,
//! m in kg), dx/dt = v, dv/dt = F/m − D(x, v)/m − g(x), dm/dt = −ṁ, with the engine's thrust F (N)
//! and flow ṁ (kg/s) held constant over a step (§V.D).
//!
//! g(x) is the gravity model (gravity.rs): constant g0 as in the paper (§V.B, the default) or
//! inverse-square; the atmosphere is the U.S. 1976 standard (atmosphere.rs) and D the drag model
//! (drag.rs). **Warning:** no rail, wind, lift or Earth rotation; with constant gravity, no
//! decrease of g with altitude (the paper neglects it: < 1.6 % below 50 km, 9 % at 300 km).
//!
//! ## Reference
//! The paper §V.B and Eq. 35.

use crate::atmosphere::StandardAtmosphere;
use crate::atmosphere::{MAX_ALTITUDE_M, MIN_ALTITUDE_M};
use crate::drag::DragModel;
use crate::error::FlightError;
use crate::gravity::Gravity;

/// Why the right-hand side could not be evaluated (small and `Copy`: it rides in every stage's
/// `Result`); turned into a [`FlightError`] by [`EomError::into_flight_error`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EomError {
    /// Altitude outside the atmosphere model (below −5 km, above 1000 km or NaN), m.
    Altitude(f64),
    /// Mass not finite and positive, kg.
    Mass(f64),
}

impl EomError {
    /// The flight error at time `t_s`.
    pub fn into_flight_error(self, t_s: f64, atmosphere: &StandardAtmosphere) -> FlightError {
        match self {
            EomError::Altitude(z) => atmosphere.state(z).err().unwrap_or(FlightError::NonFinite {
                t_s,
                what: format!("altitude {z} m"),
            }),
            EomError::Mass(m) => FlightError::NonFinite {
                t_s,
                what: format!("vehicle mass {m} kg (must stay > 0)"),
            },
        }
    }
}

/// Index of altitude, velocity and mass in the state vector.
pub const X: usize = 0;
pub const V: usize = 1;
pub const M: usize = 2;

/// The right-hand side of Eq. 35 for one step: vehicle, environment and the held engine output.
#[derive(Debug, Clone, Copy)]
pub struct PointMassEom<'a> {
    pub atmosphere: &'a StandardAtmosphere,
    pub drag: &'a DragModel,
    /// Gravity field.
    pub gravity: Gravity,
    /// Held thrust, N.
    pub thrust_n: f64,
    /// Held propellant flow, kg/s.
    pub mdot_kg_s: f64,
}

impl PointMassEom<'_> {
    /// dy/dt from a drag `drag_n` (N) already evaluated at y (the flight's first RK stage).
    #[inline(always)]
    pub fn rhs_with_drag(&self, y: &[f64; 3], drag_n: f64) -> [f64; 3] {
        [
            y[V],
            (self.thrust_n - drag_n) / y[M] - self.gravity.at(y[X]),
            -self.mdot_kg_s,
        ]
    }

    /// dy/dt at (t, y).
    #[inline(always)]
    pub fn rhs(&self, _t_s: f64, y: &[f64; 3]) -> Result<[f64; 3], EomError> {
        let m = y[M];
        if !(m > 0.0 && m.is_finite()) {
            return Err(EomError::Mass(m));
        }
        if !(MIN_ALTITUDE_M..=MAX_ALTITUDE_M).contains(&y[X]) {
            return Err(EomError::Altitude(y[X]));
        }
        // 1/m first: the division then overlaps with the atmosphere instead of ending the chain.
        let inv_m = 1.0 / m;
        let (rho, a) = self.atmosphere.density_and_speed_of_sound_unchecked(y[X]);
        let (d, _) = self.drag.drag_rho_a(rho, a, y[V]);
        Ok([
            y[V],
            (self.thrust_n - d) * inv_m - self.gravity.at(y[X]),
            -self.mdot_kg_s,
        ])
    }
}
