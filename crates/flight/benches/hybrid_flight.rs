//! The coupled hybrid flight of the paper (sizing → motor → flight loop), 2100 kg, gross O/F 1.9,
//! Appendix A drag fit: one O/F-controlled flight (target ≤ 100 ms), one uncontrolled flight
//! at its known constant Sg (searched once in the set-up, not timed), and the Eq. 36 share replay
//! (three motor re-evaluations per logged step) of the controlled flight.
//!
//! `CARGO_TARGET_DIR=... cargo bench -p hyflight-flight --bench hybrid_flight`
//!
//! ## Reference
//! The paper §V–VI (Fig. 8, Eq. 34–36); docs/model.md §9–12.

use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, Criterion, SamplingMode};
use hyflight_flight::cases::APPENDIX_A_K_CD;
use hyflight_flight::hybrid::flight::{fly_hybrid, HybridCase, OfControl};
use hyflight_flight::hybrid::paper_system;
use hyflight_flight::hybrid::share::estimate_shares;
use hyflight_thermo::Products;

fn bench(c: &mut Criterion) {
    let system = paper_system(&Products::Paper).expect("paper thermochemistry");
    let controlled = HybridCase::paper(2100.0, 1.9, OfControl::Controlled, APPENDIX_A_K_CD);
    let searched = fly_hybrid(
        &HybridCase::paper(2100.0, 1.9, OfControl::Uncontrolled, APPENDIX_A_K_CD),
        &system,
    )
    .expect("uncontrolled flight");
    let sg = searched.metrics.constant_swirl.expect("constant Sg");
    let uncontrolled = HybridCase {
        constant_swirl: Some(sg),
        ..HybridCase::paper(2100.0, 1.9, OfControl::Uncontrolled, APPENDIX_A_K_CD)
    };
    let flown = fly_hybrid(&controlled, &system).expect("controlled flight");
    eprintln!(
        "uncontrolled constant Sg {sg:.6} ({} search flights); controlled flight {} powered steps",
        searched.metrics.flights_flown,
        flown.powered_steps()
    );

    let mut g = c.benchmark_group("hybrid_flight_2100kg_of19");
    g.sample_size(10);
    g.sampling_mode(SamplingMode::Flat);
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(6));
    g.bench_function("controlled", |b| {
        b.iter(|| fly_hybrid(black_box(&controlled), &system).unwrap())
    });
    g.bench_function("uncontrolled_constant_sg", |b| {
        b.iter(|| fly_hybrid(black_box(&uncontrolled), &system).unwrap())
    });
    g.bench_function("share_replay_controlled", |b| {
        b.iter(|| estimate_shares(black_box(&flown), &system).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
