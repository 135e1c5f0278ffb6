//! N2O property solves as a tank model calls them every motor step: the saturation solve, the
//! (ρ, u) tank-state solve (cold, warm-started from a temperature 0.05 K off, and from the previous
//! step's saturation state, as one 10 ms blowdown step moves it), a full tank step, and an injector flow.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hyflight_motor::fluid::{flash, saturation, FluidState};
use hyflight_motor::injector::{Injector, InjectorModel};
use hyflight_motor::tank::{Fill, Tank};

fn n2o(c: &mut Criterion) {
    let mut g = c.benchmark_group("n2o");
    g.bench_function("saturation_at_t_285K", |b| {
        b.iter(|| saturation::at_t(black_box(285.0)).unwrap())
    });
    let st = FluidState::two_phase(saturation::at_t(285.0).unwrap(), 0.05);
    g.bench_function("tank_state_rho_u_cold", |b| {
        b.iter(|| flash::from_rho_u(black_box(st.rho_kg_m3), black_box(st.u_j_kg), None).unwrap())
    });
    g.bench_function("tank_state_rho_u_warm", |b| {
        b.iter(|| {
            flash::from_rho_u(black_box(st.rho_kg_m3), black_box(st.u_j_kg), Some(285.05)).unwrap()
        })
    });
    // As the tank calls it: started from the previous step's saturation state.
    let prev = FluidState::two_phase(saturation::at_t(285.05).unwrap(), 0.0501);
    g.bench_function("tank_state_rho_u_near_previous", |b| {
        b.iter(|| {
            flash::from_rho_u_near(black_box(st.rho_kg_m3), black_box(st.u_j_kg), &prev).unwrap()
        })
    });
    let tank = Tank::new(
        0.010,
        Fill::MassTemperature {
            mass_kg: 6.0,
            t_k: 293.15,
        },
    )
    .unwrap();
    g.bench_function("tank_step_10ms", |b| {
        b.iter(|| {
            let mut t = tank.clone();
            t.step(black_box(0.5), 0.01).unwrap()
        })
    });
    let up = tank.state().outlet();
    let dyer = Injector::new(0.7, 2e-5, InjectorModel::Dyer).unwrap();
    g.bench_function("injector_dyer", |b| {
        b.iter(|| dyer.flow(black_box(&up), black_box(2.5e6)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, n2o);
criterion_main!(benches);
