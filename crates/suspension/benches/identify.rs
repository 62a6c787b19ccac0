//! The identification benchmark: a two-parameter fit (Csp and Kf, the saturating
//! reading Kf = 3e−4, Csp = 1e−5 so that both are identifiable) to a 15-point nonlinear
//! frequency response 1–15 Hz with 0.1 dB of seeded noise, as `suspension fit` runs it
//! (4 starts, forward differences of 1e−3, periodic tolerance 1e−6 dB), on one and two
//! threads per sweep. Target: under 2 s.
//!
//! Run: `cargo bench -p suspension --bench identify`.

use suspension::analysis::actuator::desired_force;
use suspension::analysis::hydraulic_runs::RunSettings;
use suspension::analysis::identification::{
    synthetic_frequency_response, MeasurementNoise, RigData, RigResiduals, SignalWeights,
};
use suspension::analysis::Controller;
use suspension::identify::{fit, FitOptions, Parameter, ParameterScale};
use suspension::lqr::design;
use suspension::params::Study;

fn main() {
    divan::main();
}

#[divan::bench(args = [1, 2], sample_count = 5)]
fn fit_csp_kf_to_15_points(bencher: divan::Bencher, threads: usize) {
    let mut truth = Study::THESIS_RIG;
    truth.actuator.flow_coefficient = 1e-5;
    truth.actuator.spool_gain = 3e-4;
    let law = desired_force(Controller::SubOptimal, &truth, &design(&truth).unwrap()).unwrap();
    let frequencies: Vec<f64> = (1..=15).map(f64::from).collect();
    let noise = MeasurementNoise {
        db: 0.1,
        displacement_m: 0.0,
        force_n: 0.0,
        seed: 1,
    };
    let data = RigData {
        frequency: Some(
            synthetic_frequency_response(
                &truth,
                law,
                &frequencies,
                &noise,
                &RunSettings::DEFAULT,
                2,
            )
            .unwrap(),
        ),
        step: None,
    };
    let apply = move |p: &[f64]| -> Result<Study, String> {
        let mut s = truth;
        s.actuator.flow_coefficient = p[0];
        s.actuator.spool_gain = p[1];
        Ok(s)
    };
    let mut residuals = RigResiduals::new(&apply, law, &data, SignalWeights::DEFAULT).unwrap();
    residuals.threads = threads;
    // Started from the preset's split (3e−5, 1e−4), as `suspension fit` would be.
    let parameters = [
        Parameter {
            name: "hydraulic.flow_coefficient".into(),
            initial: 3e-5,
            lower: 3e-6,
            upper: 3e-4,
            scale: ParameterScale::Logarithmic,
        },
        Parameter {
            name: "hydraulic.spool_gain".into(),
            initial: 1e-4,
            lower: 1e-5,
            upper: 1e-3,
            scale: ParameterScale::Logarithmic,
        },
    ];
    let options = FitOptions {
        difference_step: 1e-3,
        ..FitOptions::DEFAULT
    };
    bencher.bench_local(|| {
        let r = fit(&residuals, &parameters, &options).unwrap();
        assert!(r.converged);
        divan::black_box(r);
    });
}
