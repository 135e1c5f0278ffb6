//! Throat growth of motors sized as the paper's rockets (docs/model.md §7), O/F-controlled, burnt at
//! constant throttle to burn-out at sea-level pressure, for comparison with the paper's
//! §VI.B throat-area growth (5.23–8.88 % for 2100 kg, 19.7–32.6 % for 233 kg, O/F 1.6–2.1,
//! throttled flights). Run: `cargo run --release -p hyflight-motor --example erosion_check`.

use hyflight_motor::cstar::CstarEfficiency;
use hyflight_motor::erosion::ErosionModel;
use hyflight_motor::regression::RegressionLaw;
use hyflight_motor::{FlowDemand, Motor, MotorDesign, MotorState, OfTarget, SwirlMode};
use hyflight_thermo::{Database, Products, Reactant, RocketSystem, Transport};
use std::f64::consts::PI;

fn motor(m_i: f64, of: f64) -> Motor {
    let (go_max, sg, rho) = (350.0, 6.0_f64, 900.0);
    let law = RegressionLaw::paper();
    let m_p = 0.714 * m_i;
    let m_sf = m_p / (1.0 + of);
    let m_o = m_p * of / (1.0 + of);
    let mdot = 10.0 * m_i / 280.0;
    let r_p: f64 = (mdot * of / (1.0 + of) / (PI * go_max)).sqrt();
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
        swirl: SwirlMode::OfControlled {
            target: OfTarget::OnBoard,
            sg_max: None,
        },
    };
    let sys = RocketSystem::new(
        Database::nasa().unwrap(),
        &Reactant::new("C8H16,1-octene", 298.15),
        &Reactant::new("O2", 298.15),
        &Products::Paper,
    )
    .unwrap();
    let state = MotorState::initial(&design, r_p, r_t, m_o).unwrap();
    Motor::new(design, sys, Transport::nasa().unwrap(), state).unwrap()
}

fn main() {
    println!("m_i_kg  O/F  throttle  burn_s  mean_rdot_t_mm_s  throat_area_growth_%  mflow_weighted_growth_%  r_t0_mm");
    for &m_i in &[2100.0, 233.0] {
        for &of in &[1.6, 1.9, 2.1] {
            for &throttle in &[1.0, 0.5] {
                let mut m = motor(m_i, of);
                let s0 = *m.state();
                let (mut w, mut wsum) = (0.0, 0.0);
                while !m.state().burnt_out() {
                    let mdot = throttle * m.mdot_max().unwrap();
                    let out = m.evaluate(FlowDemand::Total(mdot), 101_325.0).unwrap();
                    let adv = m.advance(&out, 0.01).unwrap();
                    let growth = (out.state.r_throat_m / s0.r_throat_m).powi(2) - 1.0;
                    w += growth * out.mdot_kg_s * adv.dt_s;
                    wsum += out.mdot_kg_s * adv.dt_s;
                }
                let s1 = *m.state();
                let dr = s1.r_throat_m - s0.r_throat_m;
                println!(
                    "{m_i:6.0} {of:4.1} {throttle:8.1} {:7.2} {:17.4} {:21.2} {:24.2} {:8.1}",
                    s1.t_s,
                    1e3 * dr / s1.t_s,
                    100.0 * ((s1.r_throat_m / s0.r_throat_m).powi(2) - 1.0),
                    100.0 * w / wsum,
                    1e3 * s0.r_throat_m
                );
            }
        }
    }
}
