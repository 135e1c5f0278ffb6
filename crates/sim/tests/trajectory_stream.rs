//! `Scenario::fly_writing_trajectory` (the table written while the rocket flies) flies the same
//! flight and writes the same bytes as `fly` then `Flight::write_trajectory_csv`, for every kind
//! of case: streamed (constant Isp, `.eng`, N2O) or written after (planar, hybrid).

use hyflight_sim::Scenario;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn streamed_table_is_the_table_of_the_flight() {
    for case in [
        "cases/appendix_a.toml",
        "cases/appendix_a_eng.toml",
        "cases/n2o/halcyon_flight.toml",
        "cases/planar_small.toml",
        "cases/paper/m233_of1.9_controlled.toml",
    ] {
        let s = Scenario::load(root().join(case)).unwrap();
        let (streamed, written) = s.fly_writing_trajectory(Vec::new()).unwrap();
        let text = written.unwrap();
        let flown = s.fly().unwrap();
        assert_eq!(streamed.summary(), flown.summary(), "{case}");
        let mut after = Vec::new();
        flown.write_trajectory_csv(&mut after).unwrap();
        assert!(text == after, "{case}: the streamed table differs");
        let rows = text.iter().filter(|&&b| b == b'\n').count();
        assert_eq!(rows, flown.samples().len() + 1, "{case}");
    }
}

/// A flight that fails is the error; nothing is said of the table.
#[test]
fn a_failing_flight_is_the_error() {
    let text = std::fs::read_to_string(root().join("cases/appendix_a.toml"))
        .unwrap()
        .replace("max_time = \"3600 s\"", "max_time = \"20 s\"");
    let s = Scenario::from_toml_str(&text, root()).unwrap();
    let e = s.fly_writing_trajectory(Vec::new()).unwrap_err();
    assert_eq!(
        hyflight_sim::error_chain(&e),
        hyflight_sim::error_chain(&s.fly().unwrap_err())
    );
}

/// From inside a pool whose one thread is the caller, the writer's task runs after the flight
/// (nothing waits on anything): the same table.
#[test]
fn streamed_table_from_the_only_worker_of_a_pool() {
    let s = Scenario::load(root().join("cases/appendix_a.toml")).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (f, written) = pool.install(|| s.fly_writing_trajectory(Vec::new()).unwrap());
    let mut after = Vec::new();
    f.write_trajectory_csv(&mut after).unwrap();
    assert!(written.unwrap() == after);
}
