//! U.S. Standard Atmosphere 1976 (= ISA up to 86 km): temperature (K), pressure (Pa), density (kg/m³)
//! and speed of sound (m/s) at a geometric altitude (m), with their altitude derivatives.
//!
//! Model (docs/model.md §8): hydrostatic equilibrium of a perfect gas of constant molar mass
//! M0 = 28.9644 kg/kmol in geopotential altitude H = r0 Z / (r0 + Z), r0 = 6 356 766 m, with the
//! seven linear segments of the molecular-scale temperature T_M(H) of the 1976 standard:
//! - gradient layer (L ≠ 0): T_M = T_b + L (H − H_b), p = p_b (T_b / T_M)^(g0 M0 / (R* L)),
//! - isothermal layer:        p = p_b exp(−g0 M0 (H − H_b) / (R* T_b)),
//! - ρ = p M0 / (R* T_M), a = √(γ R* T_M / M0), γ = 1.4.
//!
//! The layer-base pressures are computed from p0 = 101 325 Pa by these formulas (not tabulated), so
//! the model is continuous in p and ρ with their first derivatives at every boundary.
//! Between 80 and 86 km geometric the kinetic temperature T = T_M · (M/M0) uses the 1976 molar-mass
//! ratio table (Table 8 of the standard), linearly interpolated; p, ρ and a use T_M, as the
//! standard does.
//!
//! **From 86 to 1000 km** the 1976 upper atmosphere (module [`upper`]): its four temperature
//! layers and the number densities of N2, O, O2, Ar, He and H from the standard's diffusion and
//! flux equations, integrated once (the embedded table of `upper`); p = n k T and
//! ρ = Σ n_i m_i / N_A. At 86 km the two parts meet with a step of 1.1e-5 relative in p, 8.6e-6
//! in ρ and 2e-8 in a (the standard's own rounding of its 86 km number densities); the speed
//! of sound above 86 km is a Mach-number convention (see [`upper`]).
//! Up to 86 km inclusive the model is exactly the lower one above.
//!
//! Valid from −5 km to 1000 km (geometric); other altitudes are an error.
//!
//! ## Reference
//! - U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562 (NOAA, NASA, USAF), §1.2–1.3, Tables 4 and 8.
//! - Above 86 km validated against the `ussa1976` Python package 0.3.4
//!   (tools/atmosphere/make_upper_reference.py, crates/flight/tests/data/ussa1976_upper_reference.csv).
//! - ISO 2533:1975 / ICAO Doc 7488 (identical up to 80 km geopotential).
//! - Validated against the `ambiance` Python package (tools/atmosphere/make_reference.py,
//!   crates/flight/tests/data/ambiance_reference.csv).

pub mod upper;

use crate::error::{FlightError, FlightResult};
use hyflight_numerics::constants::{ATM_PA, G0_M_S2};

/// Effective Earth radius of the geopotential conversion, m.
pub const R0_M: f64 = 6_356_766.0;
/// Universal gas constant of the 1976 standard, J/(kmol K): the standard's own value by its
/// definition (not CODATA's `hyflight_numerics::constants::R_J_MOL_K` × 1000, which differs in
/// the sixth digit); the standard's tables follow from this one.
pub const R_STAR_J_KMOL_K: f64 = 8_314.32;
/// Sea-level molar mass of air, kg/kmol.
pub const M0_KG_KMOL: f64 = 28.964_4;
/// Specific gas constant of air, J/(kg K).
pub const R_AIR_J_KG_K: f64 = R_STAR_J_KMOL_K / M0_KG_KMOL;
/// Ratio of specific heats of air.
pub const GAMMA_AIR: f64 = 1.4;
/// Sea-level temperature, K.
pub const T0_K: f64 = 288.15;
/// Sea-level pressure, Pa (one standard atmosphere).
pub const P0_PA: f64 = ATM_PA;
/// Lowest geometric altitude covered, m.
pub const MIN_ALTITUDE_M: f64 = -5_000.0;
/// Geometric altitude where the 1976 lower atmosphere ends and the upper one begins, m.
pub const UPPER_ALTITUDE_M: f64 = upper::Z7_M;
/// Highest geometric altitude covered (top of the 1976 standard), m.
pub const MAX_ALTITUDE_M: f64 = upper::Z12_M;

/// Geopotential layer bases (m) and molecular-scale temperature gradients (K/m), 1976 Table 4.
const LAYERS: [(f64, f64); 8] = [
    (0.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (51_000.0, -0.0028),
    (71_000.0, -0.002),
    (84_852.0, 0.0),
];

/// M/M0 against geometric altitude, 80–86 km by 0.5 km (1976 Table 8).
const MOLAR_RATIO_80_86_KM: [f64; 13] = [
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870, 0.999829, 0.999786,
    0.999741, 0.999694, 0.999641, 0.999579,
];

/// The atmosphere at one altitude.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AtmosphereState {
    /// Geometric altitude, m.
    pub altitude_m: f64,
    /// Geopotential altitude, m.
    pub geopotential_altitude_m: f64,
    /// Kinetic temperature, K.
    pub temperature_k: f64,
    /// Molecular-scale temperature T_M = T M0/M, K (equal to T below 80 km).
    pub molecular_temperature_k: f64,
    /// Pressure, Pa.
    pub pressure_pa: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound_m_s: f64,
}

/// Derivatives of the atmosphere with respect to geometric altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereGradient {
    /// dp/dZ, Pa/m.
    pub dp_dz: f64,
    /// dρ/dZ, kg/m⁴.
    pub drho_dz: f64,
    /// da/dZ, 1/s.
    pub da_dz: f64,
}

/// U.S. Standard Atmosphere 1976, −5 to 1000 km (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct StandardAtmosphere {
    /// Molecular-scale temperature at each layer base, K.
    base_t_k: [f64; 8],
    /// Pressure at each layer base, Pa.
    base_p_pa: [f64; 8],
    /// Per-layer constants of the lean density/speed-of-sound path.
    lean: [LeanLayer; 8],
    /// The 86–1000 km part (the embedded table, read once per process, shared).
    upper: &'static upper::UpperAtmosphere,
}

/// Constants of one layer for [`StandardAtmosphere::density_and_speed_of_sound`]:
/// gradient layer ρ = ρ_b τ^e, a = a_b √τ with τ = T_M/T_b = 1 + L ΔH/T_b, e = −(g0 M0/(R* L) + 1);
/// isothermal layer ρ = ρ_b exp(k ΔH), k = −g0 M0/(R* T_b), a = a_b.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct LeanLayer {
    /// Geometric altitude of the layer base, m (layer found without waiting for H).
    z_b: f64,
    h_b: f64,
    lapse_over_t_b: f64,
    rho_b: f64,
    a_b: f64,
    exponent: f64,
    k_iso: f64,
}

impl Default for StandardAtmosphere {
    fn default() -> Self {
        Self::new()
    }
}

/// g0 M0 / R*, K/m.
const GMR_K_M: f64 = G0_M_S2 * M0_KG_KMOL / R_STAR_J_KMOL_K;

impl StandardAtmosphere {
    /// The standard atmosphere, with layer-base temperatures and pressures integrated from sea level.
    pub fn new() -> Self {
        let mut base_t_k = [0.0; 8];
        let mut base_p_pa = [0.0; 8];
        base_t_k[0] = T0_K;
        base_p_pa[0] = P0_PA;
        for i in 1..LAYERS.len() {
            let (h_b, lapse) = LAYERS[i - 1];
            let dh = LAYERS[i].0 - h_b;
            let (t, p) = layer_tp(base_t_k[i - 1], base_p_pa[i - 1], lapse, dh);
            base_t_k[i] = t;
            base_p_pa[i] = p;
        }
        let mut lean = [LeanLayer::default(); 8];
        for (i, l) in lean.iter_mut().enumerate() {
            let (h_b, lapse) = LAYERS[i];
            let t_b = base_t_k[i];
            *l = LeanLayer {
                z_b: R0_M * h_b / (R0_M - h_b),
                h_b,
                lapse_over_t_b: lapse / t_b,
                rho_b: base_p_pa[i] / (R_AIR_J_KG_K * t_b),
                a_b: (GAMMA_AIR * R_AIR_J_KG_K * t_b).sqrt(),
                exponent: if lapse != 0.0 {
                    -(GMR_K_M / lapse + 1.0)
                } else {
                    0.0
                },
                k_iso: -GMR_K_M / t_b,
            };
        }
        StandardAtmosphere {
            base_t_k,
            base_p_pa,
            lean,
            upper: upper::shared(),
        }
    }

    /// Geopotential altitude (m) of a geometric altitude (m).
    pub fn geopotential_m(altitude_m: f64) -> f64 {
        R0_M * altitude_m / (R0_M + altitude_m)
    }

    /// The atmosphere at geometric altitude `altitude_m`.
    pub fn state(&self, altitude_m: f64) -> FlightResult<AtmosphereState> {
        self.state_with_gradient(altitude_m).map(|(s, _)| s)
    }

    /// Density (kg/m³) and speed of sound (m/s) only: the lean path used inside the integrator.
    #[inline]
    pub fn density_and_speed_of_sound(&self, altitude_m: f64) -> FlightResult<(f64, f64)> {
        if !(MIN_ALTITUDE_M..=MAX_ALTITUDE_M).contains(&altitude_m) {
            return Err(self.out_of_range(altitude_m));
        }
        Ok(self.density_and_speed_of_sound_unchecked(altitude_m))
    }

    /// [`Self::density_and_speed_of_sound`] for an altitude the caller has checked (finite,
    /// −5 to 1000 km); finite results for any finite altitude ≥ −5 km (above 1000 km: the values
    /// at 1000 km).
    #[inline(always)]
    pub fn density_and_speed_of_sound_unchecked(&self, altitude_m: f64) -> (f64, f64) {
        if altitude_m > UPPER_ALTITUDE_M {
            return self.upper.density_and_speed_of_sound(altitude_m);
        }
        let mut i = self.lean.len() - 1;
        while i > 0 && altitude_m < self.lean[i].z_b {
            i -= 1;
        }
        let l = &self.lean[i];
        let dh = Self::geopotential_m(altitude_m) - l.h_b;
        if l.exponent == 0.0 {
            (l.rho_b * (l.k_iso * dh).exp(), l.a_b)
        } else {
            let tau = 1.0 + l.lapse_over_t_b * dh;
            // τ^e as exp(e ln τ): about twice as fast as powf here, error ~1e-16 relative.
            (l.rho_b * (l.exponent * tau.ln()).exp(), l.a_b * tau.sqrt())
        }
    }

    #[cold]
    fn out_of_range(&self, altitude_m: f64) -> FlightError {
        FlightError::AltitudeOutOfRange {
            altitude_m,
            bound: format!(
                "the model covers geometric altitudes from {MIN_ALTITUDE_M} m to \
                 {MAX_ALTITUDE_M} m (U.S. Standard Atmosphere 1976)"
            ),
        }
    }

    /// The atmosphere and its altitude derivatives at geometric altitude `altitude_m`.
    pub fn state_with_gradient(
        &self,
        altitude_m: f64,
    ) -> FlightResult<(AtmosphereState, AtmosphereGradient)> {
        if !(MIN_ALTITUDE_M..=MAX_ALTITUDE_M).contains(&altitude_m) {
            return Err(self.out_of_range(altitude_m));
        }
        let h = Self::geopotential_m(altitude_m);
        if altitude_m > UPPER_ALTITUDE_M {
            let u = self.upper.state(altitude_m);
            let p = u.number_density_m3 * upper::BOLTZMANN_J_K * u.temperature_k;
            let state = AtmosphereState {
                altitude_m,
                geopotential_altitude_m: h,
                temperature_k: u.temperature_k,
                molecular_temperature_k: u.temperature_k * M0_KG_KMOL / u.molar_mass_kg_kmol,
                pressure_pa: p,
                density_kg_m3: u.density_kg_m3,
                speed_of_sound_m_s: u.speed_of_sound_m_s,
            };
            let grad = AtmosphereGradient {
                dp_dz: p * (u.dln_n_dz + u.dt_dz / u.temperature_k),
                drho_dz: u.drho_dz,
                da_dz: u.da_dz,
            };
            return Ok((state, grad));
        }
        let dh_dz = (R0_M / (R0_M + altitude_m)).powi(2);
        let i = layer_index(h);
        let (h_b, lapse) = LAYERS[i];
        let (t_m, p) = layer_tp(self.base_t_k[i], self.base_p_pa[i], lapse, h - h_b);
        let rho = p / (R_AIR_J_KG_K * t_m);
        let a = (GAMMA_AIR * R_AIR_J_KG_K * t_m).sqrt();
        // Hydrostatic: dp/dH = −ρ g0; dT_M/dH = L.
        let dp_dh = -rho * G0_M_S2;
        let dt_dh = lapse;
        // dρ/dH = ρ (d ln p/dH − d ln T_M/dH), d ln p/dH = −g0/(R T_M) (no 0/0 when p underflows).
        let drho_dh = -rho * (G0_M_S2 / (R_AIR_J_KG_K * t_m) + dt_dh / t_m);
        let da_dh = 0.5 * a * dt_dh / t_m;
        let temperature_k = t_m * molar_ratio(altitude_m);
        let state = AtmosphereState {
            altitude_m,
            geopotential_altitude_m: h,
            temperature_k,
            molecular_temperature_k: t_m,
            pressure_pa: p,
            density_kg_m3: rho,
            speed_of_sound_m_s: a,
        };
        let grad = AtmosphereGradient {
            dp_dz: dp_dh * dh_dz,
            drho_dz: drho_dh * dh_dz,
            da_dz: da_dh * dh_dz,
        };
        Ok((state, grad))
    }
}

/// Index of the layer containing geopotential altitude `h` (searched from the top: a sounding
/// rocket spends most of its flight high up).
#[inline]
fn layer_index(h: f64) -> usize {
    let mut i = LAYERS.len() - 1;
    while i > 0 && h < LAYERS[i].0 {
        i -= 1;
    }
    i
}

/// Temperature and pressure at `dh` (m) above a layer base of temperature `t_b`, pressure `p_b`
/// and gradient `lapse` (K/m).
#[inline]
fn layer_tp(t_b: f64, p_b: f64, lapse: f64, dh: f64) -> (f64, f64) {
    if lapse == 0.0 {
        (t_b, p_b * (-GMR_K_M * dh / t_b).exp())
    } else {
        let t = t_b + lapse * dh;
        (t, p_b * (t_b / t).powf(GMR_K_M / lapse))
    }
}

/// M/M0 of the 1976 standard at a geometric altitude, 80–86 km (1 below 80 km).
fn molar_ratio(altitude_m: f64) -> f64 {
    const Z0: f64 = 80_000.0;
    const DZ: f64 = 500.0;
    if altitude_m <= Z0 {
        return 1.0;
    }
    let s = (altitude_m - Z0) / DZ;
    let last = MOLAR_RATIO_80_86_KM.len() - 1;
    if s >= last as f64 {
        return MOLAR_RATIO_80_86_KM[last];
    }
    let k = s.floor() as usize;
    let w = s - k as f64;
    MOLAR_RATIO_80_86_KM[k] * (1.0 - w) + MOLAR_RATIO_80_86_KM[k + 1] * w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_level() {
        let s = StandardAtmosphere::new().state(0.0).unwrap();
        assert_eq!(s.temperature_k, 288.15);
        assert_eq!(s.pressure_pa, 101_325.0);
        assert!((s.density_kg_m3 - 1.225).abs() < 1e-4);
        assert!((s.speed_of_sound_m_s - 340.294).abs() < 1e-3);
    }

    #[test]
    fn val_us1976_86km() {
        // U.S. Standard Atmosphere 1976, Table I at Z = 86 km: T = 186.87 K, p = 3.7338e-1 Pa,
        // ρ = 6.958e-6 kg/m³ (printed to 4–5 digits).
        let s = StandardAtmosphere::new().state(86_000.0).unwrap();
        assert!(
            (s.temperature_k - 186.867).abs() < 2e-3,
            "{}",
            s.temperature_k
        );
        assert!(
            (s.pressure_pa / 0.37338 - 1.0).abs() < 2e-4,
            "{}",
            s.pressure_pa
        );
        assert!(
            (s.density_kg_m3 / 6.958e-6 - 1.0).abs() < 2e-4,
            "{}",
            s.density_kg_m3
        );
    }

    #[test]
    fn lean_path_equals_full_path() {
        let atm = StandardAtmosphere::new();
        for i in 0..=4020 {
            let z = -5_000.0 + i as f64 * 250.0;
            let s = atm.state(z).unwrap();
            let (rho, a) = atm.density_and_speed_of_sound(z).unwrap();
            assert!(
                (rho - s.density_kg_m3).abs() <= 1e-12 * s.density_kg_m3,
                "rho at {z}"
            );
            assert!((a / s.speed_of_sound_m_s - 1.0).abs() < 1e-14, "a at {z}");
        }
        assert!(atm.density_and_speed_of_sound(-5_001.0).is_err());
        assert!(atm.density_and_speed_of_sound(1_000_001.0).is_err());
        assert!(atm.density_and_speed_of_sound(1_000_000.0).is_ok());
    }

    #[test]
    fn below_minus_5_km_is_an_error() {
        let e = StandardAtmosphere::new().state(-5_001.0).unwrap_err();
        assert!(e.to_string().contains("-5001"), "{e}");
        assert!(StandardAtmosphere::new().state(f64::NAN).is_err());
    }
}
