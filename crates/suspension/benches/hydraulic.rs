//! The hydraulic benchmark: the 15-point nonlinear frequency response 1–15 Hz of
//! the thesis rig with the sub-optimal law, to about 1e−4 dB (periodic tolerance 1e−4 dB,
//! automatic integrator), at Csp·Kf = 3e−9 (the preset) and 150e−9, on one and two
//! threads. Targets: < 10 ms (3e−9) and < 50 ms (150e−9) on one core.
//!
//! Run: `cargo bench -p suspension --bench hydraulic`.

use suspension::analysis::actuator::desired_force;
use suspension::analysis::hydraulic_runs::{hydraulic_frequency_response, RunSettings};
use suspension::analysis::periodic::PeriodicOptions;
use suspension::analysis::Controller;
use suspension::lqr::design;
use suspension::params::Study;

fn main() {
    divan::main();
}

fn sweep(flow_coefficient: f64, threads: usize) {
    let mut study = Study::THESIS_RIG;
    study.actuator.flow_coefficient = flow_coefficient;
    let report = design(&study).unwrap();
    let law = desired_force(Controller::SubOptimal, &study, &report).unwrap();
    let grid: Vec<f64> = (1..=15).map(f64::from).collect();
    let r = hydraulic_frequency_response(
        &study,
        law,
        &grid,
        &RunSettings::DEFAULT,
        &PeriodicOptions::DEFAULT,
        threads,
        |_, _| {},
    )
    .unwrap();
    divan::black_box(r);
}

#[divan::bench(args = [1, 2], sample_count = 20)]
fn sweep_15_points_csp_kf_3e_9(threads: usize) {
    sweep(3e-5, threads);
}

#[divan::bench(args = [1, 2], sample_count = 20)]
fn sweep_15_points_csp_kf_150e_9(threads: usize) {
    sweep(1.5e-3, threads);
}
