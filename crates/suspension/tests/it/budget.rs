//! The budget of a run (issue 12): the estimates bound the real work, the streamed time
//! response equals the stored one, and the online step characteristics equal the stored
//! ones bit for bit.

use std::ops::ControlFlow;

use suspension::analysis::actuator::desired_force;
use suspension::analysis::hydraulic_runs::{
    estimate_frequency_response, estimate_run, simulate_hydraulic, IntegratorKind,
    IntegratorRequest, RunInput, RunSettings,
};
use suspension::analysis::periodic::PeriodicOptions;
use suspension::analysis::time::{
    check_step_sampling, sample_count, step_metrics, time_response, time_response_into, RoadInput,
    StepMetricsAccumulator, TimeResponse,
};
use suspension::analysis::{linear_closed_loop, Controller, Output};
use suspension::budget::{Budget, Estimate, Quantity};
use suspension::lqr::design;
use suspension::params::Study;

/// Stream a step response into accumulators and compare with the stored route.
fn streamed_equals_stored(controller: Controller, h: f64, duration: f64, amplitude: f64) {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let cl = linear_closed_loop(controller, &study, &report).unwrap();
    let road = RoadInput::Step {
        amplitude_m: amplitude,
    };
    let stored = time_response(&cl, &road, h, duration, None, &Output::ALL).unwrap();
    let mut online: Vec<_> = Output::ALL
        .iter()
        .map(|&o| StepMetricsAccumulator::new(o, amplitude))
        .collect();
    let mut k = 0;
    let n = time_response_into(&cl, &road, h, duration, None, &Output::ALL, |t, x0, y| {
        // The streamed samples are the stored ones, bit for bit.
        assert_eq!(t.to_bits(), stored.time_s[k].to_bits());
        assert_eq!(x0.to_bits(), stored.road_m[k].to_bits());
        for (o, v) in y.iter().enumerate() {
            assert_eq!(v.to_bits(), stored.values[o][k].to_bits());
        }
        online.iter_mut().zip(y).for_each(|(m, v)| m.push(t, *v));
        k += 1;
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(n, stored.time_s.len());
    assert_eq!(n, sample_count(&road, h, duration).unwrap());
    for (m, a) in step_metrics(&stored, amplitude).iter().zip(&online) {
        assert_eq!(*m, a.finish(), "{controller:?} {:?}", m.output);
        assert_eq!(a.samples(), n);
    }
}

#[test]
fn streamed_step_characteristics_equal_the_stored_ones_bit_for_bit() {
    for controller in [
        Controller::Optimal,
        Controller::SubOptimal,
        Controller::FrequencyShaped,
        Controller::Passive,
    ] {
        streamed_equals_stored(controller, 1e-3, 5.0, 0.01);
        // A short run that ends before settling (settling time None) and a negative step.
        streamed_equals_stored(controller, 1e-3, 0.05, -0.02);
    }
    streamed_equals_stored(Controller::Optimal, 2.5e-4, 1.3, 0.01);
}

/// Step characteristics of arbitrary sample sequences: the accumulator against the stored
/// route (`step_metrics` on a hand-built `TimeResponse`), on seeded pseudo-random signals
/// with decays, records late in the run, plateaus, zeros and a last sample outside the band.
#[test]
fn online_step_characteristics_match_on_arbitrary_sequences() {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for case in 0..300 {
        let n = 1 + (next() * 400.0) as usize;
        let h = 1e-3;
        let mut y = Vec::with_capacity(n);
        for k in 0..n {
            let t = k as f64 * h;
            let v = match case % 5 {
                0 => (-(t * 20.0)).exp() * (t * 200.0).sin() * (1.0 + next() * 0.01),
                1 => next() - 0.5,
                2 => ((k / 7) as f64 * 0.3).sin() * 0.01,
                3 => 0.0,
                _ => 0.01 * (1.0 - (-(t * 30.0)).exp()) + 0.0005 * (next() - 0.5),
            };
            y.push(v);
        }
        if case % 11 == 0 {
            // The largest sample last: the response ends outside its band.
            let last = y.iter().fold(0.0_f64, |m, v| m.max(v.abs())) * 2.0 + 1.0;
            *y.last_mut().unwrap() = last;
        }
        let time_s: Vec<f64> = (0..n).map(|k| k as f64 * h).collect();
        for output in [Output::BodyDisplacement, Output::BodyAcceleration] {
            let stored = TimeResponse {
                time_s: time_s.clone(),
                road_m: vec![0.01; n],
                outputs: vec![output],
                values: vec![y.clone()],
            };
            let mut a = StepMetricsAccumulator::new(output, 0.01);
            for (t, v) in time_s.iter().zip(&y) {
                a.push(*t, *v);
            }
            assert_eq!(step_metrics(&stored, 0.01)[0], a.finish(), "case {case}");
        }
    }
}

#[test]
fn sample_counts_and_step_sampling_are_checked() {
    let road = RoadInput::Step { amplitude_m: 0.01 };
    assert_eq!(sample_count(&road, 1e-3, 5.0).unwrap(), 5001);
    // Beyond the hard cap of a streamed run: an error, never an overflow.
    assert!(sample_count(&road, 1e-300, 1e300).is_err());
    assert!(sample_count(&road, f64::MIN_POSITIVE, 1.0).is_err());
    // A time step longer than a tenth of the duration describes the sampling, not the
    // response: refused with the figures.
    let e = check_step_sampling(5.0, 1e3).unwrap_err().to_string();
    assert!(e.contains("at most 0.5 s"), "{e}");
    assert!(check_step_sampling(5.0, 0.5).is_ok());
    assert!(check_step_sampling(5.0, 0.6).is_err());
}

#[test]
fn the_default_budget_refuses_the_issues_runs_before_they_start() {
    // step --duration 49 --time-step 1e-6 held in memory: 3.9 GB.
    let e = Estimate::in_memory_series("step", 49e6 + 1.0, 10);
    let err = Budget::DEFAULT.check(&e).unwrap_err();
    assert_eq!(err.quantity, Quantity::MemoryBytes);
    assert!(err.raisable);
    // step --duration 1000 --time-step 1e-5 streamed: 1e8 samples, within the default.
    assert!(Budget::DEFAULT
        .check(&Estimate::streamed_series("step", 1e8 + 1.0))
        .is_ok());
}

/// The estimate of a hydraulic run bounds its real work: RK4 steps exactly, samples
/// exactly, and the adaptive and stiff estimates are at most the steps taken.
#[test]
fn hydraulic_run_estimates_bound_the_work() {
    let study = Study::THESIS_RIG;
    let law = desired_force(Controller::SubOptimal, &study, &design(&study).unwrap()).unwrap();
    let input = RunInput::ThesisStep {
        axle_offset_m: 0.0106,
        balanced: false,
    };
    for (integrator, output_step) in [
        (IntegratorRequest::Auto, 1e-3),
        (IntegratorRequest::Rk4 { step_s: Some(2e-4) }, 1e-3),
        (IntegratorRequest::Adaptive, 2e-3),
        (IntegratorRequest::Stiff, 1e-3),
    ] {
        let settings = RunSettings {
            integrator,
            ..RunSettings::DEFAULT
        };
        let e = estimate_run(&study, law, &input, 0.3, output_step, &settings).unwrap();
        let run = simulate_hydraulic(&study, law, &input, 0.3, output_step, &settings).unwrap();
        assert_eq!(e.samples_in_memory, run.time_s.len() as f64);
        let steps = run.summary.statistics.accepted_steps as f64;
        match run.plan.kind {
            IntegratorKind::Rk4 => assert_eq!(e.steps, steps, "{integrator:?}"),
            IntegratorKind::Adaptive => assert!(e.steps <= steps, "{} > {steps}", e.steps),
            // RODAS4: nominal, one step per output interval.
            IntegratorKind::Stiff => assert_eq!(e.steps, run.time_s.len() as f64 - 1.0),
        }
        // The memory estimate covers the stored columns and times.
        let stored = run.time_s.len() * (run.columns.len() + 1) * 8;
        assert!(e.memory_bytes >= stored as f64);
    }
    // simulate --duration 19999: 2e7 samples of 18 values, refused up front.
    let settings = RunSettings::DEFAULT;
    let e = estimate_run(&study, law, &input, 19999.0, 1e-3, &settings).unwrap();
    let err = Budget::DEFAULT.check(&e).unwrap_err();
    assert_eq!(err.quantity, Quantity::MemoryBytes);
    assert!(err.estimate > 2.8e9);
}

#[test]
fn the_frequency_response_estimate_grows_as_one_over_the_frequency() {
    let study = Study::THESIS_RIG;
    let law = desired_force(Controller::SubOptimal, &study, &design(&study).unwrap()).unwrap();
    let p = PeriodicOptions::DEFAULT;
    let s = RunSettings::DEFAULT;
    let low = estimate_frequency_response(&study, law, &[1e-4], &s, &p).unwrap();
    let high = estimate_frequency_response(&study, law, &[1.0], &s, &p).unwrap();
    assert_eq!(low.runs, 1.0);
    // With RK4 one sample per step: 1/(f h) steps per period, min_periods periods.
    assert!(low.steps > 1e3 * high.steps);
    assert!(Budget::DEFAULT.check(&high).is_ok());
    // 1e-5 Hz: four periods of 1e5 s at the RK4 step, over the default budget.
    let lower = estimate_frequency_response(&study, law, &[1e-5], &s, &p).unwrap();
    let err = Budget::DEFAULT.check(&lower).unwrap_err();
    assert_eq!(err.quantity, Quantity::Steps);
}
