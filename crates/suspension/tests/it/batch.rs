//! Batch studies: the distributions' sample moments within their statistical error, the
//! grid's order, shards that partition the runs, runs that depend only on their index,
//! a refused value as a row error, and a run's outputs against a second route.

use suspension::analysis::frequency::{magnitude_db, transfer_at};
use suspension::analysis::{linear_closed_loop, Controller, Output};
use suspension::batch::{
    run_one, run_range, BatchError, BatchRunError, Distribution, Job, Plan, RunOutputs, Shard, Vary,
};
use suspension::lqr::design;
use suspension::params::Study;

fn sample(text: &str, n: u64, seed: u64) -> Vec<f64> {
    let plan = Plan::new(vec![Vary::parse(text).unwrap()], Some(n), seed).unwrap();
    (0..n).map(|i| plan.inputs(i)[0]).collect()
}

fn mean_var(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v)
}

/// The sample mean is within 5 standard errors σ/√n of the mean, and the sample variance
/// within 5 standard errors √((μ₄ − σ⁴)/n) of the variance (μ₄ the fourth central
/// moment: 3σ⁴ for a normal, (b − a)⁴/80 for a uniform). A 5σ bound fails by chance with
/// probability below 1e−6 for a fixed seed, which is fixed here.
fn assert_moments(x: &[f64], mean: f64, var: f64, mu4: f64, what: &str) {
    let n = x.len() as f64;
    let (m, v) = mean_var(x);
    let se_mean = (var / n).sqrt();
    let se_var = ((mu4 - var * var) / n).sqrt();
    assert!(
        (m - mean).abs() < 5.0 * se_mean,
        "{what}: mean {m} vs {mean}"
    );
    assert!(
        (v - var).abs() < 5.0 * se_var,
        "{what}: variance {v} vs {var}"
    );
}

#[test]
fn normal_draws_have_the_mean_and_sd_given() {
    let x = sample("vehicle.body_mass=normal(72.3,5)", 4000, 1);
    assert_moments(&x, 72.3, 25.0, 3.0 * 625.0, "normal(72.3,5)");
}

#[test]
fn uniform_draws_stay_in_range_with_the_right_moments() {
    let x = sample("vehicle.body_mass=uniform(60,80)", 4000, 2);
    assert!(x.iter().all(|v| (60.0..80.0).contains(v)));
    let w: f64 = 20.0;
    assert_moments(&x, 70.0, w * w / 12.0, w.powi(4) / 80.0, "uniform(60,80)");
}

/// The logarithm of a lognormal(mu_log, sigma_log) draw is normal(mu_log, sigma_log).
#[test]
fn lognormal_draws_have_a_normal_logarithm() {
    let x = sample("hydraulic.spool_gain=lognormal(-9.2,0.3)", 4000, 3);
    assert!(x.iter().all(|&v| v > 0.0));
    let logs: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    assert_moments(&logs, -9.2, 0.09, 3.0 * 0.09 * 0.09, "ln of lognormal");
}

/// Run i's values depend on (seed, i) only: the same with more runs, and other with
/// another seed.
#[test]
fn a_runs_values_depend_on_the_seed_and_index_only() {
    let a = sample("vehicle.body_mass=normal(72.3,5)", 10, 7);
    let b = sample("vehicle.body_mass=normal(72.3,5)", 30, 7);
    assert_eq!(a[..], b[..10]);
    let c = sample("vehicle.body_mass=normal(72.3,5)", 10, 8);
    assert!(a.iter().zip(&c).all(|(x, y)| x != y));
}

#[test]
fn a_grid_is_the_cartesian_product_with_the_last_key_fastest() {
    let varies = vec![
        Vary::parse("vehicle.body_mass=1,2").unwrap(),
        Vary::parse("vehicle.axle_mass=10:20:3").unwrap(),
    ];
    let plan = Plan::new(varies, None, 0).unwrap();
    assert_eq!(plan.runs, 6);
    let all: Vec<Vec<f64>> = (0..6).map(|i| plan.inputs(i)).collect();
    let expected = [
        [1.0, 10.0],
        [1.0, 15.0],
        [1.0, 20.0],
        [2.0, 10.0],
        [2.0, 15.0],
        [2.0, 20.0],
    ];
    for (got, want) in all.iter().zip(expected) {
        assert_eq!(got[..], want[..]);
    }
    assert_eq!(
        Vary::parse("vehicle.body_mass=5:6:1").unwrap().distribution,
        Distribution::Range {
            lo: 5.0,
            hi: 6.0,
            count: 1
        }
    );
}

/// The shards 0..N−1 are consecutive, disjoint and cover 0..runs, for N below, at and
/// above the runs.
#[test]
fn shards_partition_the_runs() {
    for runs in [0u64, 1, 2, 7, 100, 1 << 40] {
        for count in [1u64, 2, 3, 7, 8, 101] {
            let mut next = 0;
            for index in 0..count {
                let r = Shard { index, count }.range(runs);
                assert_eq!(r.start, next, "{runs} runs, shard {index}/{count}");
                assert!(r.end >= r.start);
                next = r.end;
            }
            assert_eq!(next, runs);
        }
    }
    assert!(matches!(Shard::parse("3/3"), Err(BatchError::Shard { .. })));
    assert!(matches!(Shard::parse("0/0"), Err(BatchError::Shard { .. })));
    assert!(matches!(
        Shard::parse("-1/2"),
        Err(BatchError::Shard { .. })
    ));
    assert_eq!(Shard::parse("2/5").unwrap(), Shard { index: 2, count: 5 });
}

#[test]
fn ambiguous_or_malformed_plans_are_refused() {
    let v = |t: &str| Vary::parse(t).unwrap();
    assert!(matches!(
        Plan::new(
            vec![
                v("vehicle.body_mass=1,2"),
                v("vehicle.axle_mass=normal(1,1)")
            ],
            Some(3),
            1
        ),
        Err(BatchError::Mixed { .. })
    ));
    assert!(matches!(
        Plan::new(vec![v("vehicle.axle_mass=normal(1,1)")], None, 1),
        Err(BatchError::SampleWithoutCount)
    ));
    assert!(matches!(
        Plan::new(vec![v("vehicle.axle_mass=1,2")], Some(2), 1),
        Err(BatchError::GridWithCount { runs: 2 })
    ));
    assert!(matches!(
        Plan::new(vec![v("vehicle.axle_mass=normal(1,1)")], Some(0), 1),
        Err(BatchError::Runs { runs: 0 })
    ));
    for bad in [
        "vehicle.body_mass",
        "vehicle.body_mass=normal(1)",
        "vehicle.body_mass=normal(1,-1)",
        "vehicle.body_mass=uniform(2,1)",
        "vehicle.body_mass=lognormal(1,-1)",
        "vehicle.body_mass=gamma(1,1)",
        "vehicle.body_mass=1:2",
        "vehicle.body_mass=1:2:0",
        "vehicle.body_mass=1,nan",
        "vehicle.model=1",
        "vehicle.nothing=1",
    ] {
        assert!(Vary::parse(bad).is_err(), "{bad}");
    }
}

/// A value the study refuses is that run's error, naming the key and the unit; the rest
/// of the range is computed, in index order.
#[test]
fn a_refused_value_is_a_row_error() {
    let plan = Plan::new(
        vec![Vary::parse("vehicle.body_mass=-1,72.3,80").unwrap()],
        None,
        0,
    )
    .unwrap();
    let job = Job::Freq {
        controller: Controller::Optimal,
        frequencies_hz: vec![2.0],
    };
    let rows = run_range(&Study::THESIS_RIG, &plan, &job, 0..3, 2, |_, _| {});
    assert_eq!(rows.iter().map(|r| r.index).collect::<Vec<_>>(), [0, 1, 2]);
    match &rows[0].result {
        Err(e @ BatchRunError::Config(_)) => {
            let text = e.to_string();
            assert!(
                text.contains("vehicle.body_mass") && text.contains("kg"),
                "{text}"
            );
        }
        other => panic!("expected a configuration error, got {other:?}"),
    }
    assert!(rows[1].result.is_ok() && rows[2].result.is_ok());
}

/// A `freq` run's magnitudes equal the closed loop's transfer function evaluated one
/// frequency at a time (`transfer_at`, a second route) on the study set by key, to the
/// rounding of the two complex solves (1e−9 dB: both solve the same 4 × 4 system).
#[test]
fn freq_outputs_match_the_transfer_function() {
    let plan = Plan::new(
        vec![Vary::parse("vehicle.axle_mass=9,14").unwrap()],
        None,
        0,
    )
    .unwrap();
    let frequencies_hz = vec![1.5, 9.0];
    let job = Job::Freq {
        controller: Controller::SubOptimal,
        frequencies_hz: frequencies_hz.clone(),
    };
    let row = run_one(&Study::THESIS_RIG, &plan, &job, 1);
    let study = Study::THESIS_RIG.with("vehicle.axle_mass", 14.0).unwrap();
    let report = design(&study).unwrap();
    let closed_loop = linear_closed_loop(Controller::SubOptimal, &study, &report).unwrap();
    let Ok(RunOutputs::Freq {
        frequency_hz,
        magnitudes_db,
        ..
    }) = row.result
    else {
        panic!("{:?}", row.result)
    };
    assert_eq!(frequency_hz, frequencies_hz);
    assert_eq!(magnitudes_db.len(), Output::ALL.len());
    for (output, db) in magnitudes_db {
        for (&f, &got) in frequencies_hz.iter().zip(&db) {
            let want = magnitude_db(transfer_at(&closed_loop, f, output).unwrap());
            assert!(
                (got - want).abs() < 1e-9,
                "{output:?} at {f} Hz: {got} vs {want}"
            );
        }
    }
}
