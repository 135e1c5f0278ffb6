//! Self-pressurising N2O tank in blowdown: a closed, adiabatic, rigid volume V holding mass m
//! with internal energy U in phase equilibrium; dm/dt = −ṁ, dU/dt = −ṁ h_out (SI: kg, J, m³,
//! K, Pa, s).
//!
//! The state (m, U, V) fixes ρ = m/V and u = U/m, hence T, p and the liquid/vapour split through
//! the equation of state ([`crate::fluid::flash::from_rho_u`]). While liquid remains the two
//! phases are saturated at one T (the tank cools as it drains: the liquid that boils to fill the
//! ullage takes its latent heat from the contents), and the outlet at the tank bottom draws
//! saturated liquid, h_out = h′(T). Once the liquid is gone the tank is *dry* and the contents
//! leave as they are, h_out = h (homogeneous: any fog that condenses as the gas expands leaves
//! with it), so the gas left behind follows an isentrope (m du = (h − u) dm = p v dm = −m p dv).
//!
//! [`Tank::step`] integrates one step of constant ṁ by Heun's method (explicit trapezoid);
//! [`Tank::rates`] gives the derivatives for an outer integrator.
//!
//! ## Reference
//! The equilibrium blowdown model of J. E. Zimmerman, B. S. Waxman, B. J. Cantwell,
//! G. G. Zilliac, "Review and Evaluation of Models for Self-Pressurizing Propellant Tank
//! Dynamics", AIAA 2013-4045 (the equilibrium model), with the real-fluid properties of
//! [`crate::fluid`] in place of property fits.
//!
//! **Warning**: no ullage pressurant (helium, nitrogen): the only gas is N2O vapour. No heat
//! exchange with the tank walls, no non-equilibrium (the measured tank pressure of a fast blowdown
//! drops below p_σ(T_liquid)), no liquid stratification. The step in which the liquid runs out is
//! integrated across the switch of h_out; take short steps there. Below the triple point
//! (182.33 K) the equation of state, and this model, stop.

use crate::error::{non_negative, positive, MotorError, MotorResult};
use crate::fluid::flash::{self, FluidState};
use crate::fluid::saturation::{self, T_SAT_MAX};
use crate::fluid::{n2o, Props};
use crate::injector::Upstream;

/// How the tank is filled: a mass of N2O at a temperature or at a saturation pressure.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Fill {
    /// Mass (kg) at temperature (K); two-phase, or vapour if the mass is small.
    MassTemperature { mass_kg: f64, t_k: f64 },
    /// Mass (kg) at a saturation pressure (Pa): T = T_σ(p).
    MassPressure { mass_kg: f64, p_pa: f64 },
}

/// The tank's thermodynamic state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TankState {
    /// Mass of N2O (kg).
    pub mass_kg: f64,
    /// Internal energy of the contents (J).
    pub energy_j: f64,
    /// Tank volume (m³).
    pub volume_m3: f64,
    /// The contents' state (bulk density, specific energy, T, p, quality).
    pub fluid: FluidState,
    /// Liquid mass (kg); 0 when dry.
    pub liquid_mass_kg: f64,
    /// Liquid volume (m³).
    pub liquid_volume_m3: f64,
    /// True once the liquid has run out (from then on the contents leave as they are).
    pub dry: bool,
}

impl TankState {
    /// Temperature (K).
    pub fn t_k(&self) -> f64 {
        self.fluid.t_k
    }

    /// Pressure (Pa).
    pub fn p_pa(&self) -> f64 {
        self.fluid.p_pa
    }

    /// Vapour mass (kg).
    pub fn vapour_mass_kg(&self) -> f64 {
        self.mass_kg - self.liquid_mass_kg
    }

    /// Specific enthalpy of what the outlet draws (J/kg): h′ while liquid remains, the bulk h once
    /// dry.
    pub fn h_out_j_kg(&self) -> f64 {
        match (&self.fluid.saturation, self.dry) {
            (Some(sat), false) => sat.liquid.h_j_kg,
            _ => self.fluid.h_j_kg,
        }
    }

    /// The fluid entering the feed line: saturated liquid while liquid remains, the contents once
    /// dry; the upstream state of an [`crate::injector::Injector`].
    pub fn outlet(&self) -> Upstream {
        match (&self.fluid.saturation, self.dry) {
            (Some(sat), false) => Upstream::saturated_liquid(sat),
            _ => Upstream::from_state(&self.fluid),
        }
    }

    fn from_fluid(mass_kg: f64, volume_m3: f64, fluid: FluidState, was_dry: bool) -> Self {
        let (liquid_mass_kg, liquid_volume_m3) = match (fluid.quality, &fluid.saturation) {
            (Some(x), Some(sat)) if x < 1.0 => {
                let ml = (1.0 - x) * mass_kg;
                (ml, ml / sat.liquid.rho_kg_m3)
            }
            _ => (0.0, 0.0),
        };
        TankState {
            mass_kg,
            energy_j: mass_kg * fluid.u_j_kg,
            volume_m3,
            fluid,
            liquid_mass_kg: if was_dry { 0.0 } else { liquid_mass_kg },
            liquid_volume_m3: if was_dry { 0.0 } else { liquid_volume_m3 },
            dry: was_dry || liquid_mass_kg <= 0.0,
        }
    }
}

/// Rates of the tank contents at one state and outflow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankRates {
    /// dm/dt (kg/s).
    pub dm_dt: f64,
    /// dU/dt (W).
    pub du_dt: f64,
    /// Enthalpy of the outflow (J/kg).
    pub h_out_j_kg: f64,
}

/// What left the tank in one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankStep {
    /// Mass out (kg).
    pub mass_out_kg: f64,
    /// Enthalpy out (J): the energy the contents lost.
    pub energy_out_j: f64,
    /// Mean enthalpy of the outflow over the step (J/kg), the trapezoid of Heun's method.
    pub h_out_j_kg: f64,
}

/// A self-pressurising N2O tank (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Tank {
    state: TankState,
}

impl Tank {
    /// A tank of `volume_m3` filled as `fill` says; an error if the liquid would not fit.
    pub fn new(volume_m3: f64, fill: Fill) -> MotorResult<Tank> {
        let volume_m3 = positive("tank volume_m3", volume_m3)?;
        let (mass_kg, t_k) = match fill {
            Fill::MassTemperature { mass_kg, t_k } => (mass_kg, t_k),
            Fill::MassPressure { mass_kg, p_pa } => (mass_kg, saturation::at_p(p_pa)?.t_k),
        };
        let mass_kg = positive("tank fill mass_kg", mass_kg)?;
        n2o::check_t(t_k)?;
        let rho = mass_kg / volume_m3;
        let fluid = if t_k <= T_SAT_MAX {
            let sat = saturation::at_t(t_k)?;
            if rho >= sat.liquid.rho_kg_m3 {
                return Err(MotorError::TankOverfilled {
                    mass_kg,
                    t_k,
                    needed_m3: mass_kg / sat.liquid.rho_kg_m3,
                    volume_m3,
                });
            }
            if rho > sat.vapour.rho_kg_m3 {
                let (vl, vv) = (1.0 / sat.liquid.rho_kg_m3, 1.0 / sat.vapour.rho_kg_m3);
                FluidState::two_phase(sat, (1.0 / rho - vl) / (vv - vl))
            } else {
                FluidState::single_phase(n2o::props(rho, t_k)?)
            }
        } else {
            FluidState::single_phase(n2o::props(rho, t_k)?)
        };
        Ok(Tank {
            state: TankState::from_fluid(mass_kg, volume_m3, fluid, false),
        })
    }

    /// A tank with given contents (m, U) in volume V, e.g. from an outer integrator.
    /// `dry` says whether the liquid has already run out; `t_guess_k` warm-starts the solve.
    pub fn from_contents(
        volume_m3: f64,
        mass_kg: f64,
        energy_j: f64,
        dry: bool,
        t_guess_k: Option<f64>,
    ) -> MotorResult<Tank> {
        let volume_m3 = positive("tank volume_m3", volume_m3)?;
        let mass_kg = positive("tank mass_kg", mass_kg)?;
        let fluid = flash::from_rho_u(mass_kg / volume_m3, energy_j / mass_kg, t_guess_k)?;
        Ok(Tank {
            state: TankState::from_fluid(mass_kg, volume_m3, fluid, dry),
        })
    }

    /// The current state.
    pub fn state(&self) -> &TankState {
        &self.state
    }

    /// dm/dt and dU/dt for an outflow ṁ ≥ 0 (kg/s) at the current state.
    pub fn rates(&self, mdot_kg_s: f64) -> MotorResult<TankRates> {
        let mdot = non_negative("tank outflow mdot_kg_s", mdot_kg_s)?;
        let h = self.state.h_out_j_kg();
        Ok(TankRates {
            dm_dt: -mdot,
            du_dt: -mdot * h,
            h_out_j_kg: h,
        })
    }

    /// One step of constant outflow ṁ (kg/s) over dt (s) by Heun's method; the state is
    /// unchanged on error.
    pub fn step(&mut self, mdot_kg_s: f64, dt_s: f64) -> MotorResult<TankStep> {
        let dt = positive("tank step dt_s", dt_s)?;
        let r1 = self.rates(mdot_kg_s)?;
        let dm = mdot_kg_s * dt;
        if dm >= self.state.mass_kg {
            return Err(MotorError::OutOfRange {
                field: "tank outflow mdot_kg_s * dt_s (kg)",
                value: dm,
                bound: format!(
                    "must be below the {} kg left in the tank",
                    self.state.mass_kg
                ),
            });
        }
        let (m0, v) = (self.state.mass_kg, self.state.volume_m3);
        let m1 = m0 - dm;
        // Both solves start from the nearest known saturation state.
        let e_p = self.state.energy_j - dm * r1.h_out_j_kg;
        let fluid_p = flash::from_rho_u_near(m1 / v, e_p / m1, &self.state.fluid)?;
        let predictor = TankState::from_fluid(m1, v, fluid_p, self.state.dry);
        let h2 = predictor.h_out_j_kg();
        let h = 0.5 * (r1.h_out_j_kg + h2);
        let e1 = self.state.energy_j - dm * h;
        let fluid = flash::from_rho_u_near(m1 / v, e1 / m1, &predictor.fluid)?;
        let mut next = TankState::from_fluid(m1, v, fluid, self.state.dry);
        next.energy_j = e1; // exactly what the balance says (m u rounds)
        self.state = next;
        Ok(TankStep {
            mass_out_kg: dm,
            energy_out_j: dm * h,
            h_out_j_kg: h,
        })
    }
}

/// The saturated liquid of a tank state, if liquid remains.
pub fn liquid(state: &TankState) -> Option<&Props> {
    match (&state.fluid.saturation, state.dry) {
        (Some(sat), false) => Some(&sat.liquid),
        _ => None,
    }
}
