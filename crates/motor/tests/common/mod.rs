//! Shared motors for the motor crate's tests and benchmark.
#![allow(dead_code)]

use hyflight_motor::cstar::CstarEfficiency;
use hyflight_motor::erosion::ErosionModel;
use hyflight_motor::regression::RegressionLaw;
use hyflight_motor::{Motor, MotorDesign, MotorState, OfTarget, SwirlMode};
use hyflight_thermo::{Database, Products, Reactant, RocketSystem, Transport};
use std::f64::consts::PI;

/// Paraffin (1-octene) / GOX with the paper's 11 products, without transport data.
pub fn system() -> RocketSystem {
    RocketSystem::new(
        Database::nasa().unwrap(),
        &Reactant::new("C8H16,1-octene", 298.15),
        &Reactant::new("O2", 298.15),
        &Products::Paper,
    )
    .unwrap()
}

/// The same with transport data (viscosities).
pub fn viscous_system() -> RocketSystem {
    system().with_transport(Transport::nasa().unwrap()).unwrap()
}

pub fn transport() -> &'static Transport {
    Transport::nasa().unwrap()
}

/// A motor sized as the paper's 2100 kg, O/F 1.9 rocket (docs/model.md §7): r_p0 = 0.2113 m,
/// r_t0 = r_p0/2, L_sf from Eq. 24 with Sg = 6, ε = 5, Go_max = 350 kg/(m² s).
pub fn s520_like(swirl: SwirlMode) -> Motor {
    let (m_i, of, go_max, sg, rho) = (2100.0, 1.9, 350.0, 6.0_f64, 900.0);
    let law = RegressionLaw::paper();
    let m_p = 0.714 * m_i;
    let m_sf = m_p / (1.0 + of);
    let m_o = m_p * of / (1.0 + of);
    let mdot = 10.0 * m_i / 280.0;
    let mdot_o = mdot * of / (1.0 + of);
    let r_p: f64 = (mdot_o / (PI * go_max)).sqrt();
    let r_t = r_p / 2.0;
    let l = go_max.powf(1.0 - law.n1) * r_p
        / (2.0 * rho * law.a0_si * (1.0 + sg * sg).powf(law.n2) * of);
    let r_out = (r_p * r_p + m_sf / (PI * rho * l)).sqrt();
    let design = MotorDesign {
        grain_length_m: l,
        grain_outer_radius_m: r_out,
        fuel_density_kg_m3: rho,
        exit_area_m2: 5.0 * PI * r_t * r_t,
        post_chamber_volume_m3: 0.0,
        mdot_o_max_kg_s: go_max * PI * r_p * r_p,
        regression: law,
        cstar: CstarEfficiency::paper(),
        erosion: ErosionModel::paper(),
        swirl,
    };
    let state = MotorState::initial(&design, r_p, r_t, m_o).unwrap();
    Motor::new(design, system(), transport(), state).unwrap()
}

pub fn controlled() -> SwirlMode {
    SwirlMode::OfControlled {
        target: OfTarget::OnBoard,
        sg_max: None,
    }
}

/// A lab-scale motor (as cases/motor_example.toml).
pub fn lab(swirl: SwirlMode, post_chamber_m3: f64) -> Motor {
    let r_t: f64 = 0.0055;
    let design = MotorDesign {
        grain_length_m: 0.15,
        grain_outer_radius_m: 0.038,
        fuel_density_kg_m3: 900.0,
        exit_area_m2: 4.0 * PI * r_t * r_t,
        post_chamber_volume_m3: post_chamber_m3,
        mdot_o_max_kg_s: 350.0 * PI * 0.0125 * 0.0125,
        regression: RegressionLaw::paper(),
        cstar: CstarEfficiency::paper(),
        erosion: ErosionModel::paper(),
        swirl,
    };
    let state = MotorState::initial(&design, 0.0125, r_t, 1.3).unwrap();
    Motor::new(design, system(), transport(), state).unwrap()
}
