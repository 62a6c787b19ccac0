//! Benchmarks of the linear analysis (issue targets: a 10 000-point frequency response of
//! the 4-state loop in under 5 ms; `compare` over all controllers on one road in under
//! 50 ms of process time).
//!
//! Run: `cargo bench -p suspension --bench analysis`.

use suspension::analysis::compare::{compare, ComparisonSettings, SimulationSettings};
use suspension::analysis::frequency::{frequency_response, FrequencyGrid, Spacing};
use suspension::analysis::stochastic::stochastic_metrics;
use suspension::analysis::{linear_closed_loop, Controller, Output};
use suspension::lqr::design;
use suspension::params::Study;
use suspension::road::{IsoRoad, RoadClass};

fn main() {
    divan::main();
}

#[divan::bench]
fn frequency_response_10000_points_all_outputs(bencher: divan::Bencher) {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let l = linear_closed_loop(Controller::Optimal, &study, &report).unwrap();
    let grid = FrequencyGrid::new(0.1, 100.0, 10_000, Spacing::Logarithmic)
        .unwrap()
        .frequencies_hz();
    bencher.bench(|| frequency_response(&l, divan::black_box(&grid), &Output::ALL).unwrap());
}

#[divan::bench]
fn stochastic_metrics_optimal(bencher: divan::Bencher) {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let l = linear_closed_loop(Controller::Optimal, &study, &report).unwrap();
    bencher.bench(|| stochastic_metrics(&l, divan::black_box(1e-4)).unwrap());
}

#[divan::bench]
fn design_all_laws(bencher: divan::Bencher) {
    let study = Study::THESIS_RIG;
    bencher.bench(|| design(divan::black_box(&study)).unwrap());
}

fn settings(simulate_linear: bool) -> ComparisonSettings {
    ComparisonSettings {
        road: IsoRoad::from_class(RoadClass::C),
        speed_m_per_s: 20.0,
        simulation: SimulationSettings::DEFAULT,
        simulate_linear,
    }
}

#[divan::bench(sample_count = 20)]
fn compare_all_controllers_including_design(bencher: divan::Bencher) {
    let study = Study::THESIS_RIG;
    bencher.bench(|| {
        let report = design(&study).unwrap();
        compare(&study, &report, &Controller::ALL, &settings(false)).unwrap()
    });
}

#[divan::bench(sample_count = 20)]
fn compare_linear_controllers_exact(bencher: divan::Bencher) {
    let study = Study::THESIS_RIG;
    let linear: Vec<Controller> = Controller::ALL
        .iter()
        .copied()
        .filter(|c| !c.is_nonlinear())
        .collect();
    bencher.bench(|| {
        let report = design(&study).unwrap();
        compare(&study, &report, &linear, &settings(false)).unwrap()
    });
}
