//! Tests of `identify`: bounded nonlinear least squares with linearised statistics.
//!
//! Every estimate is checked against a closed form or an independent route: the normal
//! equations of linear regression, the constrained least-squares solution on a bound, the
//! one-dimensional least-squares slope of a product model, the closed-form Cauchy (ν = 1)
//! and ν = 2 quantiles, and published t quantiles. Statistical checks (coverage of the
//! intervals) use a binomial band; the seeds are fixed, so each test is deterministic.

use std::sync::atomic::{AtomicUsize, Ordering};

use suspension::identify::{
    fit, student_t_quantile, Fit, FitError, FitOptions, Identifiability, Parameter, ParameterScale,
    ResidualError, Residuals, Termination,
};
use suspension::random::Rng;

/// A residual model from a closure.
struct Model<F>
where
    F: Fn(&[f64], &mut [f64]) -> Result<(), ResidualError> + Sync,
{
    m: usize,
    f: F,
}

impl<F> Residuals for Model<F>
where
    F: Fn(&[f64], &mut [f64]) -> Result<(), ResidualError> + Sync,
{
    fn len(&self) -> usize {
        self.m
    }
    fn evaluate(&self, parameters: &[f64], residuals: &mut [f64]) -> Result<(), ResidualError> {
        (self.f)(parameters, residuals)
    }
}

fn linear(name: &str, initial: f64, lower: f64, upper: f64) -> Parameter {
    Parameter {
        name: name.into(),
        initial,
        lower,
        upper,
        scale: ParameterScale::Linear,
    }
}

fn logarithmic(name: &str, initial: f64, lower: f64, upper: f64) -> Parameter {
    Parameter {
        name: name.into(),
        initial,
        lower,
        upper,
        scale: ParameterScale::Logarithmic,
    }
}

fn relative_error(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Straight-line data y = 2 + 0.5 x + 0.3 ε on x ∈ [0, 10], 25 points.
fn line_data(seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Rng::new(seed);
    let x: Vec<f64> = (0..25).map(|i| 10.0 * i as f64 / 24.0).collect();
    let y = x
        .iter()
        .map(|&x| 2.0 + 0.5 * x + 0.3 * rng.standard_normal())
        .collect();
    (x, y)
}

/// Ordinary least squares of y = a + b x by the normal equations: (a, b, se_a, se_b,
/// corr(a, b), s).
struct Ols {
    a: f64,
    b: f64,
    se_a: f64,
    se_b: f64,
    correlation: f64,
    s: f64,
}

fn ols(x: &[f64], y: &[f64]) -> Ols {
    let m = x.len() as f64;
    let xbar = x.iter().sum::<f64>() / m;
    let ybar = y.iter().sum::<f64>() / m;
    let sxx: f64 = x.iter().map(|x| (x - xbar).powi(2)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(x, y)| (x - xbar) * (y - ybar)).sum();
    let b = sxy / sxx;
    let a = ybar - b * xbar;
    let rss: f64 = x.iter().zip(y).map(|(x, y)| (y - a - b * x).powi(2)).sum();
    let s = (rss / (m - 2.0)).sqrt();
    Ols {
        a,
        b,
        se_a: s * (1.0 / m + xbar * xbar / sxx).sqrt(),
        se_b: s / sxx.sqrt(),
        correlation: -xbar / (sxx / m + xbar * xbar).sqrt(),
        s,
    }
}

fn line_model(x: Vec<f64>, y: Vec<f64>) -> impl Residuals {
    Model {
        m: x.len(),
        f: move |p: &[f64], r: &mut [f64]| {
            for ((r, x), y) in r.iter_mut().zip(&x).zip(&y) {
                *r = p[0] + p[1] * x - y;
            }
            Ok(())
        },
    }
}

// 1. Linear regression.
//
// Tolerance 1e−8 relative. For a linear model the forward-difference Jacobian in u is
// exact up to rounding: each difference r(u + h) − r(u) of residuals of size ~10 carries
// an error ~ε·10 ≈ 2e−15 against a change h·(hi − lo)·x ≈ 2e−4·x, so the Jacobian, and
// the fixed point Jᵀr = 0 of the iteration, differ from the normal equations by ~1e−11
// relative. The iteration stops when a step reduces the cost by less than 1e−10 of it;
// each damped step (μ ≤ 1e−3 of the largest scaled curvature, decreasing) contracts the
// error by μ/(σ² + μ) ≲ 1e−2, so the remaining error is ≲ 1e−2·√(2e−10·c)/σ_min, about
// 1e−6 standard errors, i.e. ~1e−8 of the estimates (se/|p| ≈ 0.05). The standard
// errors come from a central-difference Jacobian with relative error ~1e−11.
#[test]
fn linear_regression_equals_the_normal_equations() {
    let (x, y) = line_data(11);
    let expected = ols(&x, &y);
    let model = line_model(x.clone(), y.clone());
    let parameters = [
        linear("a", 0.0, -100.0, 100.0),
        linear("b", 0.0, -100.0, 100.0),
    ];
    let result = fit(&model, &parameters, &FitOptions::DEFAULT).unwrap();
    assert!(result.converged, "{:?}", result.termination);
    assert_eq!(result.degrees_of_freedom, 23);
    assert!(
        relative_error(result.estimates[0], expected.a) < 1e-8,
        "{} vs {}",
        result.estimates[0],
        expected.a
    );
    assert!(
        relative_error(result.estimates[1], expected.b) < 1e-8,
        "{} vs {}",
        result.estimates[1],
        expected.b
    );
    let se_a = result.standard_errors[0].unwrap();
    let se_b = result.standard_errors[1].unwrap();
    assert!(
        relative_error(se_a, expected.se_a) < 1e-8,
        "{se_a} vs {}",
        expected.se_a
    );
    assert!(
        relative_error(se_b, expected.se_b) < 1e-8,
        "{se_b} vs {}",
        expected.se_b
    );
    assert!((result.correlation[0][1] - expected.correlation).abs() < 1e-8);
    assert!((result.correlation[1][0] - expected.correlation).abs() < 1e-8);
    assert_eq!(result.correlation[0][0], 1.0);
    assert!(relative_error(result.residual_standard_deviation, expected.s) < 1e-8);
    // 95 % interval: ± t_{0.975, 23} se, t_{0.975, 23} = 2.068657610419 (tables).
    let (lo, hi) = result.confidence_intervals[1].unwrap();
    let half = 0.5 * (hi - lo);
    assert!(relative_error(half, 2.068_657_610_419_041 * expected.se_b) < 1e-8);
    assert!(relative_error(0.5 * (hi + lo), result.estimates[1]) < 1e-14);
    assert!(
        result.identifiability.is_empty(),
        "{:?}",
        result.identifiability
    );
    assert_eq!(result.at_bound, vec![false, false]);
    // The residuals and cost are those at the estimates.
    let recomputed: f64 = x
        .iter()
        .zip(&y)
        .map(|(x, y)| (result.estimates[0] + result.estimates[1] * x - y).powi(2))
        .sum();
    assert!(relative_error(result.cost, 0.5 * recomputed) < 1e-12);
    println!(
        "linear regression: a {:.3e} b {:.3e} rel. error; se {:.3e} {:.3e}; {} iterations, {} evaluations",
        relative_error(result.estimates[0], expected.a),
        relative_error(result.estimates[1], expected.b),
        relative_error(se_a, expected.se_a),
        relative_error(se_b, expected.se_b),
        result.iterations,
        result.evaluations
    );
}

/// y = A e^{−k t} on 30 points t ∈ [0, 5] with noise σ ε.
fn decay_data(a: f64, k: f64, sigma: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Rng::new(seed);
    let t: Vec<f64> = (0..30).map(|i| 5.0 * i as f64 / 29.0).collect();
    let y = t
        .iter()
        .map(|&t| a * (-k * t).exp() + sigma * rng.standard_normal())
        .collect();
    (t, y)
}

fn decay_model(t: Vec<f64>, y: Vec<f64>) -> impl Residuals {
    Model {
        m: t.len(),
        f: move |p: &[f64], r: &mut [f64]| {
            for ((r, t), y) in r.iter_mut().zip(&t).zip(&y) {
                *r = p[0] * (-p[1] * t).exp() - y;
            }
            Ok(())
        },
    }
}

fn decay_parameters() -> Vec<Parameter> {
    vec![
        Parameter::new("A", 1.0, 0.1, 100.0),
        Parameter::new("k", 0.1, 0.01, 10.0),
    ]
}

// 2. Exponential decay: exact recovery without noise, and the coverage of the 95 %
// intervals with noise.
#[test]
fn exponential_decay_is_recovered_without_noise() {
    // Zero residual: Gauss–Newton converges quadratically, and the iteration stops on a
    // step below 1e−8 in u, i.e. ≤ 1e−8·ln(1000) ≈ 7e−8 relative in p; the error after
    // that step is the square of it, so 1e−7 relative is a safe bound.
    let (t, y) = decay_data(3.0, 0.8, 0.0, 1);
    let parameters = decay_parameters();
    assert_eq!(parameters[0].scale, ParameterScale::Logarithmic);
    let result = fit(&decay_model(t, y), &parameters, &FitOptions::DEFAULT).unwrap();
    // Both parameters identifiable: no combination is reported.
    assert!(result.combinations.is_empty(), "{:?}", result.combinations);
    assert!(result.converged, "{:?}", result.termination);
    assert!(
        relative_error(result.estimates[0], 3.0) < 1e-7,
        "{}",
        result.estimates[0]
    );
    assert!(
        relative_error(result.estimates[1], 0.8) < 1e-7,
        "{}",
        result.estimates[1]
    );
    assert!(result.cost < 1e-20, "{}", result.cost);
}

#[test]
fn exponential_decay_intervals_cover_the_truth_at_their_level() {
    // 200 replications at σ = 0.05. The linearised intervals are exact for a linear model
    // and nearly so here (the curvature of A e^{−kt} over the interval is small at this
    // noise), so the number of intervals containing the truth is Binomial(200, 0.95):
    // mean 190, sd 3.1. The band [0.90, 0.99] is −3.2 sd to +2.6 sd (exact binomial tail
    // probabilities 1.2e−3 and 4e−4), wide enough for a correct method and narrow enough to
    // catch a standard error 25 % too small (coverage 0.86) or 40 % too large (0.994).
    let (truth_a, truth_k) = (3.0, 0.8);
    let replications = 200;
    let mut covered = [0usize; 2];
    let mut options = FitOptions::DEFAULT;
    options.starts = 2;
    for replication in 0..replications {
        let (t, y) = decay_data(truth_a, truth_k, 0.05, 1000 + replication);
        let result = fit(&decay_model(t, y), &decay_parameters(), &options).unwrap();
        assert!(
            result.converged,
            "replication {replication}: {:?}",
            result.termination
        );
        for (i, truth) in [truth_a, truth_k].into_iter().enumerate() {
            let (lo, hi) = result.confidence_intervals[i].unwrap();
            if lo <= truth && truth <= hi {
                covered[i] += 1;
            }
        }
    }
    let coverage = covered.map(|c| c as f64 / replications as f64);
    println!(
        "coverage of the 95 % intervals: A {:.3}, k {:.3}",
        coverage[0], coverage[1]
    );
    for c in coverage {
        assert!((0.90..=0.99).contains(&c), "coverage {coverage:?}");
    }
}

#[test]
fn intervals_of_logarithmic_parameters_are_wald_intervals_in_the_logarithm() {
    // Both decay parameters are logarithmic (bounds over three decades). The interval is
    // ln p̂ ± t·se/p̂ (delta method), so it is positive, lo·hi = p̂² and ln(hi/p̂) = t·se/p̂,
    // to rounding of exp and ln (1e−14 relative). The same fit with linear scales gives
    // the symmetric p̂ ± t·se. (Coverage with the logarithmic form: the test above.)
    let (t, y) = decay_data(3.0, 0.8, 0.2, 77);
    let result = fit(
        &decay_model(t.clone(), y.clone()),
        &decay_parameters(),
        &FitOptions::DEFAULT,
    )
    .unwrap();
    let dof = (result.residuals.len() - 2) as f64;
    let quantile = student_t_quantile(0.975, dof);
    for i in 0..2 {
        let p = result.estimates[i];
        let se = result.standard_errors[i].unwrap();
        let (lo, hi) = result.confidence_intervals[i].unwrap();
        assert!(lo > 0.0 && lo < p && p < hi, "{lo} {p} {hi}");
        assert!(relative_error(lo * hi, p * p) < 1e-14, "{lo} {hi} {p}");
        assert!(relative_error((hi / p).ln(), quantile * se / p) < 1e-13);
    }
    let linear_parameters: Vec<Parameter> = decay_parameters()
        .into_iter()
        .map(|p| linear(&p.name, p.initial, p.lower, p.upper))
        .collect();
    let result = fit(&decay_model(t, y), &linear_parameters, &FitOptions::DEFAULT).unwrap();
    for i in 0..2 {
        let p = result.estimates[i];
        let se = result.standard_errors[i].unwrap();
        let (lo, hi) = result.confidence_intervals[i].unwrap();
        assert!(relative_error(0.5 * (lo + hi), p) < 1e-14);
        assert!(relative_error(0.5 * (hi - lo), quantile * se) < 1e-13);
    }
}

// 3. Product model: only a·b is determined.
#[test]
fn product_model_is_rank_deficient_but_the_product_is_recovered() {
    let mut rng = Rng::new(5);
    let x: Vec<f64> = (1..=20).map(|i| i as f64 / 4.0).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|x| 6.0 * x + 0.01 * rng.standard_normal())
        .collect();
    // The one-dimensional least-squares slope c = Σxy/Σx² is the independent route.
    let slope =
        x.iter().zip(&y).map(|(x, y)| x * y).sum::<f64>() / x.iter().map(|x| x * x).sum::<f64>();
    let (xs, ys) = (x.clone(), y.clone());
    let model = Model {
        m: x.len(),
        f: move |p: &[f64], r: &mut [f64]| {
            for ((r, x), y) in r.iter_mut().zip(&xs).zip(&ys) {
                *r = p[0] * p[1] * x - y;
            }
            Ok(())
        },
    };
    let parameters = [
        logarithmic("a", 1.0, 0.1, 100.0),
        logarithmic("b", 1.0, 0.1, 100.0),
    ];
    let result = fit(&model, &parameters, &FitOptions::DEFAULT).unwrap();
    assert!(result.converged, "{:?}", result.termination);
    let flagged = result.identifiability.iter().find(|i| {
        matches!(
            i,
            Identifiability::RankDeficient { .. } | Identifiability::StronglyCorrelated { .. }
        )
    });
    let flagged = flagged.unwrap_or_else(|| panic!("{:?}", result.identifiability));
    // The Jacobian columns of a·b·x are exactly proportional, so it is RankDeficient.
    let Identifiability::RankDeficient {
        direction,
        condition_number,
    } = flagged
    else {
        panic!("{flagged:?}");
    };
    assert!(*condition_number > 1e8, "{condition_number}");
    // Equal ranges in log scale: moving ln a up and ln b down by the same amount leaves
    // a·b unchanged, so the direction is (1, −1)/√2 (to the 1e−8 relative noise of the
    // Jacobian's singular vectors, bounded here by 1e−6).
    let r = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (direction[0] - r).abs() < 1e-6 && (direction[1] + r).abs() < 1e-6,
        "{direction:?}"
    );
    let sentence = flagged.describe(&["rig.a", "rig.b"]);
    assert!(
        sentence.contains("rig.a") && sentence.contains("rig.b"),
        "{sentence}"
    );
    let with_scales = flagged.describe_for(&parameters);
    assert!(with_scales.contains("product a·b"), "{with_scales}");
    assert_eq!(result.describe_identifiability()[0], with_scales);
    assert_eq!(result.standard_errors, vec![None, None]);
    assert!(result.correlation[0][1].is_nan());
    // The product is determined as accurately as a one-parameter linear fit: 1e−8
    // relative (the same argument as for the linear regression).
    let product = result.estimates[0] * result.estimates[1];
    assert!(
        relative_error(product, slope) < 1e-8,
        "{product} vs {slope}"
    );
    println!(
        "product model: a = {}, b = {}, a·b rel. error {:.2e}; {sentence}",
        result.estimates[0],
        result.estimates[1],
        relative_error(product, slope)
    );

    // The determined combination a·b^β: β = 1 (the null direction is (1, −1) in ln a,
    // ln b to the 1e−8 noise of the singular vectors), the value is the slope, and its
    // relative standard error is that of the one-parameter fit y = c x with the fit's
    // m − 2 degrees of freedom: se(c)/c = s/(c sqrt(Σx²)), s² = Σr²/(m − 2). The route
    // through the other singular directions avoids the cancellation of the huge
    // variances of a and b; agreement to 1e−6 relative (the Jacobian's difference noise).
    assert_eq!(result.combinations.len(), 1, "{:?}", result.combinations);
    let c = &result.combinations[0];
    assert_eq!((c.first, c.second), (0, 1));
    assert!((c.exponent - 1.0).abs() < 1e-6, "{}", c.exponent);
    assert!(
        relative_error(c.value, slope) < 1e-6,
        "{} vs {slope}",
        c.value
    );
    let rss: f64 = x.iter().zip(&y).map(|(x, y)| (slope * x - y).powi(2)).sum();
    let s = (rss / (x.len() - 2) as f64).sqrt();
    let sum_x2: f64 = x.iter().map(|x| x * x).sum();
    let expected = s / (slope * sum_x2.sqrt());
    assert!(
        relative_error(c.relative_standard_error, expected) < 1e-6,
        "{} vs {expected}",
        c.relative_standard_error
    );
    let (lo, hi) = c.confidence_interval;
    let t = student_t_quantile(0.975, (x.len() - 2) as f64);
    assert!(relative_error((hi / c.value).ln(), t * expected) < 1e-6);
    assert!(relative_error(lo * hi, c.value * c.value) < 1e-12);
}

#[test]
fn a_ratio_is_named_as_a_ratio() {
    // y = (a/b) x: the fit is unchanged when ln a and ln b move together.
    let x: Vec<f64> = (1..=10).map(|i| i as f64).collect();
    let xs = x.clone();
    let model = Model {
        m: x.len(),
        f: move |p: &[f64], r: &mut [f64]| {
            for (i, (r, x)) in r.iter_mut().zip(&xs).enumerate() {
                *r = p[0] / p[1] * x - 2.0 * x - 0.01 * (i as f64 - 4.5);
            }
            Ok(())
        },
    };
    let parameters = [
        logarithmic("a", 1.0, 0.1, 100.0),
        logarithmic("b", 1.0, 0.1, 100.0),
    ];
    let result = fit(&model, &parameters, &FitOptions::DEFAULT).unwrap();
    let sentences = result.describe_identifiability();
    assert!(
        sentences.iter().any(|s| s.contains("ratio a/b")),
        "{sentences:?}"
    );
    // The determined combination is a·b^−1 = a/b, with the one-parameter least-squares
    // value c = 2 + Σ x e / Σ x² (e = 0.01 (i − 4.5)), to the Jacobian's 1e−6.
    let c = &result.combinations[0];
    assert!((c.exponent + 1.0).abs() < 1e-6, "{}", c.exponent);
    let sum_xe: f64 = x
        .iter()
        .enumerate()
        .map(|(i, x)| x * 0.01 * (i as f64 - 4.5))
        .sum();
    let sum_x2: f64 = x.iter().map(|x| x * x).sum();
    let expected = 2.0 + sum_xe / sum_x2;
    assert!(
        relative_error(c.value, expected) < 1e-6,
        "{} vs {expected}",
        c.value
    );
}

#[test]
fn a_sum_is_named_as_a_sum() {
    // y = (a + b) x on linear scales of equal range: only a + b is determined.
    let x: Vec<f64> = (1..=10).map(|i| i as f64).collect();
    let xs = x.clone();
    let model = Model {
        m: x.len(),
        f: move |p: &[f64], r: &mut [f64]| {
            for (i, (r, x)) in r.iter_mut().zip(&xs).enumerate() {
                *r = (p[0] + p[1]) * x - 3.0 * x - 0.01 * (i as f64 - 4.5);
            }
            Ok(())
        },
    };
    let parameters = [linear("a", 0.0, -10.0, 10.0), linear("b", 0.0, -10.0, 10.0)];
    let result = fit(&model, &parameters, &FitOptions::DEFAULT).unwrap();
    // A sum of linear parameters is named, but a·b^β is only formed for logarithmic ones.
    assert!(result.combinations.is_empty(), "{:?}", result.combinations);
    let sentences = result.describe_identifiability();
    assert!(
        sentences.iter().any(|s| s.contains("sum a + b")),
        "{sentences:?}"
    );
    // The sum is the one-parameter least-squares slope Σxy/Σx² (test 1's tolerance).
    let y: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, x)| 3.0 * x + 0.01 * (i as f64 - 4.5))
        .collect();
    let slope =
        x.iter().zip(&y).map(|(x, y)| x * y).sum::<f64>() / x.iter().map(|x| x * x).sum::<f64>();
    assert!(relative_error(result.estimates[0] + result.estimates[1], slope) < 1e-8);
}

#[test]
fn nearly_collinear_regressors_are_strongly_correlated() {
    // y = a + b x with x ∈ [100, 101]: the intercept and slope are determined (the
    // column-scaled Jacobian has condition 6.6e2, far from the 1e8 of rank deficiency)
    // but their correlation is −x̄/√(Sxx/m + x̄²) = −0.999995 (closed form), so
    // StronglyCorrelated fires.
    let mut rng = Rng::new(3);
    let x: Vec<f64> = (0..20).map(|i| 100.0 + i as f64 / 19.0).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|x| 1.0 + 0.5 * x + 0.01 * rng.standard_normal())
        .collect();
    let expected = ols(&x, &y);
    let model = line_model(x, y);
    let parameters = [
        linear("rig.intercept", 0.0, -1000.0, 1000.0),
        linear("rig.slope", 0.0, -10.0, 10.0),
    ];
    let result = fit(&model, &parameters, &FitOptions::DEFAULT).unwrap();
    assert!(result.converged, "{:?}", result.termination);
    let Some(Identifiability::StronglyCorrelated {
        first,
        second,
        correlation,
    }) = result.identifiability.first()
    else {
        panic!("{:?}", result.identifiability);
    };
    assert_eq!((*first, *second), (0, 1));
    println!(
        "collinear regressors: condition number {:.3e}, correlation {correlation}, error {:.2e}",
        result.condition_number,
        correlation - expected.correlation
    );
    // With two parameters ρ = −cos θ, θ the angle between the two Jacobian columns, so
    // a relative column error δ moves ρ by ≲ sin θ · δ ≈ 3e−3 δ. The central differences
    // of residuals of size ~50 (rounding ~1e−14) over a change of ~4e−3 give δ ~ 3e−12,
    // so 1e−8 absolute is ample (measured: 3e−16).
    assert!(
        (correlation - expected.correlation).abs() < 1e-8,
        "{correlation} vs {}",
        expected.correlation
    );
    let sentence = result.identifiability[0].describe(&["rig.intercept", "rig.slope"]);
    assert_eq!(
        sentence,
        "rig.intercept and rig.slope are not separately identifiable from these data \
         (correlation -1.000): only a combination of them is determined"
    );
    // The standard errors are still the OLS ones (test 1).
    assert!(relative_error(result.standard_errors[0].unwrap(), expected.se_a) < 1e-8);
    assert!(relative_error(result.standard_errors[1].unwrap(), expected.se_b) < 1e-8);
}

// 4. A parameter that does not enter the model.
#[test]
fn a_parameter_without_effect_has_no_sensitivity() {
    let (x, y) = line_data(21);
    let expected = ols(&x, &y);
    let inner = line_model(x, y);
    let model = Model {
        m: inner.len(),
        f: move |p: &[f64], r: &mut [f64]| inner.evaluate(&p[..2], r),
    };
    let parameters = [
        linear("a", 0.0, -100.0, 100.0),
        linear("b", 0.0, -100.0, 100.0),
        linear("unused", 0.5, 0.0, 1.0),
    ];
    let result = fit(&model, &parameters, &FitOptions::DEFAULT).unwrap();
    assert!(result.converged);
    assert_eq!(
        result.identifiability,
        vec![Identifiability::NoSensitivity { parameter: 2 }]
    );
    let sentence = result.identifiability[0].describe(&["a", "b", "unused"]);
    assert!(sentence.contains("unused"), "{sentence}");
    assert_eq!(result.standard_errors[2], None);
    assert_eq!(result.confidence_intervals[2], None);
    assert!(result.correlation[2].iter().all(|v| v.is_nan()));
    assert_eq!(result.condition_number, f64::INFINITY);
    // The others are unaffected: the OLS values (see test 1 for the tolerance); the
    // degrees of freedom count every parameter, m − 3, so the standard errors are the
    // OLS ones times √((m − 2)/(m − 3)).
    assert!(relative_error(result.estimates[0], expected.a) < 1e-8);
    assert!(relative_error(result.estimates[1], expected.b) < 1e-8);
    let dof_factor = (23.0_f64 / 22.0).sqrt();
    assert!(
        relative_error(
            result.standard_errors[0].unwrap(),
            expected.se_a * dof_factor
        ) < 1e-8
    );
    assert!(
        relative_error(
            result.standard_errors[1].unwrap(),
            expected.se_b * dof_factor
        ) < 1e-8
    );
}

// 5. Bounds.
#[test]
fn an_optimum_outside_the_box_gives_an_estimate_on_the_bound() {
    let (x, y) = line_data(31);
    let m = x.len() as f64;
    let xbar = x.iter().sum::<f64>() / m;
    let ybar = y.iter().sum::<f64>() / m;
    // True slope ≈ 0.5. With b ∈ [1, 2] the constrained minimum is b = 1 and then
    // a = ȳ − x̄ (the least-squares intercept for a fixed slope); with b ∈ [−1, 0.2] it
    // is b = 0.2, a = ȳ − 0.2 x̄. Tolerance as in test 1.
    for (lower, upper, bound) in [(1.0, 2.0, 1.0), (-1.0, 0.2, 0.2)] {
        let model = line_model(x.clone(), y.clone());
        let parameters = [
            linear("a", 0.0, -100.0, 100.0),
            linear("b", 1.5_f64.clamp(lower, upper), lower, upper),
        ];
        let result = fit(&model, &parameters, &FitOptions::DEFAULT).unwrap();
        assert!(result.converged, "{:?}", result.termination);
        assert_eq!(result.estimates[1], bound);
        assert_eq!(result.at_bound, vec![false, true]);
        let a = ybar - bound * xbar;
        assert!(
            relative_error(result.estimates[0], a) < 1e-8,
            "{} vs {a}",
            result.estimates[0]
        );
        for start in &result.starts {
            for (value, p) in start.estimates.iter().zip(&parameters) {
                assert!(p.lower <= *value && *value <= p.upper);
            }
        }
    }
    // A logarithmic parameter whose optimum (k = 0.8) is below its lower bound 1.5.
    let (t, y) = decay_data(3.0, 0.8, 0.01, 2);
    let parameters = [
        Parameter::new("A", 1.0, 0.1, 100.0),
        Parameter::new("k", 5.0, 1.5, 200.0),
    ];
    assert_eq!(parameters[1].scale, ParameterScale::Logarithmic);
    let result = fit(&decay_model(t, y), &parameters, &FitOptions::DEFAULT).unwrap();
    assert!(result.converged, "{:?}", result.termination);
    assert_eq!(result.estimates[1], 1.5);
    assert_eq!(result.at_bound, vec![false, true]);
}

fn rosenbrock() -> impl Residuals {
    // c = ½ (100 (x₂ − x₁²)² + (1 − x₁)²); a third, constant residual makes m > n.
    Model {
        m: 3,
        f: |p: &[f64], r: &mut [f64]| {
            r[0] = 10.0 * (p[1] - p[0] * p[0]);
            r[1] = 1.0 - p[0];
            r[2] = 0.0;
            Ok(())
        },
    }
}

// 6. Iteration limit and Rosenbrock's valley.
#[test]
fn one_iteration_from_a_far_start_does_not_converge() {
    let parameters = [linear("x1", -1.2, -2.0, 2.0), linear("x2", 1.0, -2.0, 2.0)];
    let options = FitOptions {
        max_iterations: 1,
        starts: 1,
        ..FitOptions::DEFAULT
    };
    let result = fit(&rosenbrock(), &parameters, &options).unwrap();
    assert!(!result.converged);
    assert_eq!(result.termination, Termination::MaxIterations);
    assert_eq!(result.iterations, 1);
    assert!(!Termination::MaxIterations.converged());
}

#[test]
fn rosenbrock_converges_to_its_minimum() {
    // The minimum (1, 1) is a zero-residual point: quadratic convergence, stopped by a
    // step below 1e−8 in u (4e−8 in x), so the error after it is ~1e−15; 1e−6 is the
    // required accuracy.
    let parameters = [linear("x1", -1.2, -2.0, 2.0), linear("x2", 1.0, -2.0, 2.0)];
    let result = fit(&rosenbrock(), &parameters, &FitOptions::DEFAULT).unwrap();
    assert!(result.converged, "{:?}", result.termination);
    assert!(
        (result.estimates[0] - 1.0).abs() < 1e-6,
        "{:?}",
        result.estimates
    );
    assert!(
        (result.estimates[1] - 1.0).abs() < 1e-6,
        "{:?}",
        result.estimates
    );
    let start0 = &result.starts[0];
    assert!(start0.termination.unwrap().converged());
    assert!((start0.estimates[0] - 1.0).abs() < 1e-6 && (start0.estimates[1] - 1.0).abs() < 1e-6);
    println!(
        "Rosenbrock from (−1.2, 1): {} iterations, {:?}",
        start0.iterations, start0.termination
    );
}

// 7. Model failures and invalid input.
#[test]
fn a_model_that_fails_above_a_value_still_converges_from_below() {
    let (t, y) = decay_data(3.0, 0.8, 0.02, 7);
    let reference = fit(
        &decay_model(t.clone(), y.clone()),
        &decay_parameters(),
        &FitOptions::DEFAULT,
    )
    .unwrap();
    let failures = AtomicUsize::new(0);
    let (ts, ys) = (t.clone(), y.clone());
    let model = Model {
        m: t.len(),
        f: |p: &[f64], r: &mut [f64]| {
            if p[1] > 1.2 {
                failures.fetch_add(1, Ordering::SeqCst);
                return Err(ResidualError::new(format!(
                    "k = {} is beyond the model's range",
                    p[1]
                )));
            }
            for ((r, t), y) in r.iter_mut().zip(&ts).zip(&ys) {
                *r = p[0] * (-p[1] * t).exp() - y;
            }
            Ok(())
        },
    };
    let options = FitOptions {
        starts: 8,
        ..FitOptions::DEFAULT
    };
    let result = fit(&model, &decay_parameters(), &options).unwrap();
    assert!(result.converged, "{:?}", result.termination);
    // Some starts lie where the model fails (k > 1.2 is u > 0.71 of the log range).
    let failed = result.starts.iter().filter(|s| s.error.is_some()).count();
    assert!(failed >= 1, "{:?}", result.starts);
    for s in result.starts.iter().filter(|s| s.error.is_some()) {
        assert!(s
            .error
            .as_ref()
            .unwrap()
            .contains("beyond the model's range"));
        assert_eq!(s.termination, None);
        assert_eq!(s.cost, f64::INFINITY);
    }
    println!(
        "failing model: {failed} of 8 starts failed, {} failed evaluations in all",
        failures.load(Ordering::SeqCst)
    );
    // The same minimum as without the failure region: both runs stop within their
    // convergence tolerances of it, far below a standard error (1e−4 of one).
    for i in 0..2 {
        let se = reference.standard_errors[i].unwrap();
        assert!((result.estimates[i] - reference.estimates[i]).abs() < 1e-4 * se);
    }
}

#[test]
fn rejected_trial_steps_at_failing_points_are_retried_with_more_damping() {
    // From k = 0.05 the first Gauss–Newton steps of a decay overshoot in k; the model
    // fails beyond k = 1.0 (the optimum is at 0.8), so those trial steps are rejected and
    // the damping is increased. Same minimum as the unrestricted fit (1e−4 se, as above).
    let (t, y) = decay_data(3.0, 0.8, 0.02, 8);
    let parameters = [
        Parameter::new("A", 0.5, 0.1, 100.0),
        Parameter::new("k", 0.05, 0.01, 10.0),
    ];
    let options = FitOptions {
        starts: 1,
        ..FitOptions::DEFAULT
    };
    let reference = fit(&decay_model(t.clone(), y.clone()), &parameters, &options).unwrap();
    for non_finite in [false, true] {
        let failures = AtomicUsize::new(0);
        let (ts, ys) = (t.clone(), y.clone());
        let model = Model {
            m: t.len(),
            f: |p: &[f64], r: &mut [f64]| {
                if p[1] > 1.0 {
                    failures.fetch_add(1, Ordering::SeqCst);
                    if non_finite {
                        r.fill(f64::NAN);
                        return Ok(());
                    }
                    return Err(ResidualError::new("unstable"));
                }
                for ((r, t), y) in r.iter_mut().zip(&ts).zip(&ys) {
                    *r = p[0] * (-p[1] * t).exp() - y;
                }
                Ok(())
            },
        };
        let result = fit(&model, &parameters, &options).unwrap();
        assert!(result.converged, "{:?}", result.termination);
        let count = failures.load(Ordering::SeqCst);
        println!("trial steps into the failing region (non-finite: {non_finite}): {count}");
        assert!(count >= 1, "the test does not exercise a rejected step");
        for i in 0..2 {
            let se = reference.standard_errors[i].unwrap();
            assert!((result.estimates[i] - reference.estimates[i]).abs() < 1e-4 * se);
        }
    }
}

#[test]
fn a_model_that_fails_everywhere_fails_every_start() {
    let model = Model {
        m: 5,
        f: |_: &[f64], _: &mut [f64]| Err(ResidualError::new("the simulation diverged")),
    };
    let parameters = [linear("a", 0.0, -1.0, 1.0)];
    match fit(&model, &parameters, &FitOptions::DEFAULT) {
        Err(FitError::AllStartsFailed { message }) => {
            assert!(message.contains("the simulation diverged"), "{message}");
            assert!(message.contains("start 3"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // Non-finite residuals at every start name the index.
    let model = Model {
        m: 5,
        f: |_: &[f64], r: &mut [f64]| {
            r.fill(1.0);
            r[3] = f64::INFINITY;
            Ok(())
        },
    };
    match fit(&model, &parameters, &FitOptions::DEFAULT) {
        Err(FitError::AllStartsFailed { message }) => {
            assert!(message.contains("residual 3 is inf"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // A residual left unwritten is reported as non-finite (the slice is NaN-filled).
    let model = Model {
        m: 5,
        f: |_: &[f64], r: &mut [f64]| {
            r[..4].fill(1.0);
            Ok(())
        },
    };
    match fit(&model, &parameters, &FitOptions::DEFAULT) {
        Err(FitError::AllStartsFailed { message }) => {
            assert!(message.contains("residual 4 is NaN"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_start_point_with_a_non_finite_residual_is_a_failed_start() {
    let (x, y) = line_data(41);
    let (xs, ys) = (x.clone(), y.clone());
    let model = Model {
        m: x.len(),
        f: move |p: &[f64], r: &mut [f64]| {
            for ((r, x), y) in r.iter_mut().zip(&xs).zip(&ys) {
                *r = p[0] + p[1] * x - y;
            }
            if p[1] > 5.0 {
                r[7] = f64::NAN;
            }
            Ok(())
        },
    };
    let parameters = [linear("a", 0.0, -10.0, 10.0), linear("b", 0.0, -10.0, 10.0)];
    let options = FitOptions {
        starts: 16,
        ..FitOptions::DEFAULT
    };
    let result = fit(&model, &parameters, &options).unwrap();
    assert!(result.converged);
    let failed: Vec<_> = result
        .starts
        .iter()
        .filter_map(|s| s.error.as_ref())
        .collect();
    assert!(!failed.is_empty());
    for message in failed {
        assert!(message.contains("residual 7 is NaN"), "{message}");
    }
}

#[test]
fn invalid_input_gives_the_matching_error() {
    let (x, y) = line_data(1);
    let model = line_model(x, y);
    let good = [linear("a", 0.0, -1.0, 1.0), linear("b", 0.0, -1.0, 1.0)];
    let options = FitOptions::DEFAULT;
    let with = |p: Parameter| {
        let mut parameters = good.to_vec();
        parameters[1] = p;
        fit(&model, &parameters, &options)
    };
    let check = |result: Result<Fit, FitError>, expected_value: f64, words: &str| match result {
        Err(FitError::InvalidParameter {
            name,
            value,
            detail,
        }) => {
            assert_eq!(name, "b");
            assert!(
                value == expected_value || (value.is_nan() && expected_value.is_nan()),
                "{value}"
            );
            assert!(detail.contains(words), "{detail}");
        }
        other => panic!("{other:?}"),
    };
    check(
        with(linear("b", 1.0, 1.0, 1.0)),
        1.0,
        "below the upper bound",
    );
    check(
        with(linear("b", 0.0, 2.0, 1.0)),
        2.0,
        "below the upper bound",
    );
    check(with(linear("b", 3.0, 0.0, 1.0)), 3.0, "must lie in");
    check(with(linear("b", f64::NAN, 0.0, 1.0)), f64::NAN, "finite");
    check(
        with(linear("b", 0.0, 0.0, f64::INFINITY)),
        f64::INFINITY,
        "finite",
    );
    check(
        with(logarithmic("b", 0.5, 0.0, 1.0)),
        0.0,
        "positive lower bound",
    );
    check(
        with(logarithmic("b", 0.5, -1.0, 1.0)),
        -1.0,
        "positive lower bound",
    );
    check(with(linear("b", 0.0, -1e308, 1e308)), 1e308, "overflows");

    let bad_options = [
        FitOptions {
            starts: 0,
            ..options
        },
        FitOptions {
            max_iterations: 0,
            ..options
        },
        FitOptions {
            threads: 0,
            ..options
        },
        FitOptions {
            confidence_level: 1.0,
            ..options
        },
        FitOptions {
            confidence_level: f64::NAN,
            ..options
        },
        FitOptions {
            difference_step: 0.0,
            ..options
        },
        FitOptions {
            cost_tolerance: -1.0,
            ..options
        },
        FitOptions {
            step_tolerance: f64::INFINITY,
            ..options
        },
        FitOptions {
            gradient_tolerance: f64::NAN,
            ..options
        },
    ];
    for bad in bad_options {
        assert!(
            matches!(
                fit(&model, &good, &bad),
                Err(FitError::InvalidOptions { .. })
            ),
            "{bad:?}"
        );
    }
    match fit(
        &model,
        &good,
        &FitOptions {
            starts: 0,
            ..options
        },
    ) {
        Err(e @ FitError::InvalidOptions { .. }) => assert!(e.to_string().contains("starts")),
        other => panic!("{other:?}"),
    }
    // A count beyond the limit is refused before any start is built (usize::MAX would
    // otherwise overflow the start list's capacity).
    for starts in [suspension::identify::MAX_STARTS + 1, usize::MAX] {
        match fit(&model, &good, &FitOptions { starts, ..options }) {
            Err(e @ FitError::InvalidOptions { .. }) => {
                assert!(e.to_string().contains("at most 10000 starts"), "{e}")
            }
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(
        fit(&model, &[], &options).unwrap_err(),
        FitError::NoParameters
    );
    let two = Model {
        m: 2,
        f: |p: &[f64], r: &mut [f64]| {
            r[0] = p[0];
            r[1] = p[1];
            Ok(())
        },
    };
    assert_eq!(
        fit(&two, &good, &options).unwrap_err(),
        FitError::TooFewResiduals {
            residuals: 2,
            parameters: 2
        }
    );
}

// 8. Multi-start.
#[test]
fn multi_start_finds_the_global_minimum_of_a_frequency_fit() {
    // y = sin(ω t), ω = 2 rad/s, on t ∈ [0, 10]: the cost as a function of ω has a local
    // minimum near every frequency whose sine stays in phase for part of the record.
    let t: Vec<f64> = (0..60).map(|i| 10.0 * i as f64 / 59.0).collect();
    let y: Vec<f64> = t.iter().map(|t| (2.0 * t).sin()).collect();
    let (ts, ys) = (t.clone(), y.clone());
    let model = Model {
        m: t.len(),
        f: move |p: &[f64], r: &mut [f64]| {
            for ((r, t), y) in r.iter_mut().zip(&ts).zip(&ys) {
                *r = (p[0] * t).sin() - y;
            }
            Ok(())
        },
    };
    let parameters = [linear("omega", 0.5, 0.1, 5.0)];
    let single = fit(
        &model,
        &parameters,
        &FitOptions {
            starts: 1,
            ..FitOptions::DEFAULT
        },
    )
    .unwrap();
    assert!(
        (single.estimates[0] - 2.0).abs() > 0.1,
        "start 0 found the global minimum: {single:?}"
    );
    let options = FitOptions {
        starts: 8,
        ..FitOptions::DEFAULT
    };
    let result = fit(&model, &parameters, &options).unwrap();
    assert_eq!(result.starts.len(), 8);
    assert!(result.converged);
    // Noise-free: the global minimum is ω = 2 exactly (zero cost); step tolerance 1e−8 in u
    // is 5e−8 rad/s, and convergence is quadratic.
    assert!(
        (result.estimates[0] - 2.0).abs() < 1e-7,
        "{:?}",
        result.estimates
    );
    assert!(result.starts[0].cost > result.cost + 1.0);
    assert_eq!(result.starts[0].estimates, single.estimates);
    println!(
        "frequency fit: start 0 → ω = {:.4} (cost {:.3}); best ω = {}",
        single.estimates[0], single.cost, result.estimates[0]
    );
}

// 9. Determinism.
#[test]
fn the_result_depends_only_on_the_inputs_and_the_seed() {
    let (t, y) = decay_data(3.0, 0.8, 0.05, 99);
    let model = decay_model(t, y);
    let options = FitOptions {
        starts: 6,
        ..FitOptions::DEFAULT
    };
    // Debug formatting prints each f64 exactly (shortest round trip), NaN included.
    let run =
        |options: &FitOptions| format!("{:?}", fit(&model, &decay_parameters(), options).unwrap());
    let first = run(&options);
    assert_eq!(first, run(&options));
    assert_eq!(
        first,
        run(&FitOptions {
            threads: 2,
            ..options
        })
    );
    assert_eq!(
        first,
        run(&FitOptions {
            threads: 5,
            ..options
        })
    );
    let other_seed = fit(
        &model,
        &decay_parameters(),
        &FitOptions { seed: 2, ..options },
    )
    .unwrap();
    let same_seed = fit(&model, &decay_parameters(), &options).unwrap();
    assert_eq!(other_seed.starts[0].initial, same_seed.starts[0].initial);
    assert_ne!(other_seed.starts[1].initial, same_seed.starts[1].initial);
    // Start points for starts ≥ 1 lie in (0.05, 0.95) of the internal coordinates.
    for s in &same_seed.starts[1..] {
        for (value, p) in s.initial.iter().zip(decay_parameters()) {
            let u = (value / p.lower).ln() / (p.upper / p.lower).ln();
            assert!(u > 0.05 - 1e-12 && u < 0.95 + 1e-12, "{u}");
        }
    }
}

// 10. Student t quantiles.
#[test]
fn student_t_quantiles_match_tables() {
    // Published values (10 significant digits; scipy.stats.t.ppf to 16): the tolerance
    // 1e−9 absolute covers the rounding of the 9-decimal table values.
    let table = [
        (0.975, 1.0, 12.706_204_736),
        (0.975, 2.0, 4.302_652_730),
        (0.975, 10.0, 2.228_138_852),
        (0.995, 30.0, 2.749_995_654),
        (0.975, 23.0, 2.068_657_610),
        (0.95, 5.0, 2.015_048_373),
        (0.999, 3.0, 10.214_531_852),
    ];
    for (p, nu, expected) in table {
        let t = student_t_quantile(p, nu);
        assert!(
            (t - expected).abs() < 1e-9,
            "t({p}, {nu}) = {t}, table {expected}"
        );
        assert!(
            (student_t_quantile(1.0 - p, nu) + t).abs() < 1e-12 * t,
            "symmetry at {p}, {nu}"
        );
    }
    // Large ν: the normal quantile 1.959963984540054 plus (z³ + z)/(4ν) + O(ν⁻²):
    // 1.959966356 at ν = 10⁶ (the table value 1.959966 to its six decimals).
    let t = student_t_quantile(0.975, 1e6);
    assert!((t - 1.959_966).abs() < 1e-6, "{t}");
    let z = 1.959_963_984_540_054;
    assert!((t - (z + (z * z * z + z) / 4e6)).abs() < 1e-11, "{t}");
    // scipy.stats.t.ppf(0.975, 1e6) = 1.959966356814107.
    assert!(relative_error(t, 1.959_966_356_814_107) < 1e-13, "{t}");
    assert!((student_t_quantile(0.975, f64::INFINITY) - z).abs() < 1e-14);
    // Exact antisymmetry where 1 − p is exact.
    for p in [0.25, 0.125, 0.0625, 1.0 / 1024.0] {
        for nu in [0.7, 1.0, 3.5, 40.0, 1e8] {
            assert_eq!(student_t_quantile(1.0 - p, nu), -student_t_quantile(p, nu));
        }
    }
    assert_eq!(student_t_quantile(0.5, 7.0), 0.0);
}

#[test]
fn student_t_quantiles_match_the_closed_forms_for_one_and_two_degrees_of_freedom() {
    // ν = 1 (Cauchy): t = −cot(π p); ν = 2: t = (2p − 1)/√(2p(1 − p)). The closed forms
    // are accurate to a few ulp; the quantile's error is ε times the conditioning
    // P/(t f(t)) of the tail, ≤ 5 here, so 1e−12 relative is ample.
    let ps = [
        1e-300, 1e-100, 1e-12, 1e-6, 0.001, 0.01, 0.05, 0.2, 0.3, 0.45, 0.49, 0.51, 0.7, 0.9,
        0.975, 0.999,
    ];
    for p in ps {
        let cauchy = -1.0 / (std::f64::consts::PI * p).tan();
        let cauchy = if p > 0.5 {
            1.0 / (std::f64::consts::PI * (1.0 - p)).tan()
        } else {
            cauchy
        };
        let t1 = student_t_quantile(p, 1.0);
        assert!(
            relative_error(t1, cauchy) < 1e-12,
            "ν = 1, p = {p}: {t1} vs {cauchy}"
        );
        let two = (2.0 * p - 1.0) / (2.0 * p * (1.0 - p)).sqrt();
        let t2 = student_t_quantile(p, 2.0);
        assert!(
            relative_error(t2, two) < 1e-12,
            "ν = 2, p = {p}: {t2} vs {two}"
        );
    }
}

#[test]
fn student_t_routes_agree_across_the_switch_to_cornish_fisher() {
    // Just below ν = 10⁴ the beta route is used, from 10⁴ (where z² ≤ ν/100) the
    // Cornish–Fisher expansion, whose truncation is < 1e−13 there; the quantiles at
    // ν and ν(1 − 1e−12) differ by (z³ + z)/(4ν)·1e−12 < 1e−15. The beta route's rounding
    // near x = 1 is ≤ ε ν/3 ≈ 7e−13 of the tail, so the independent routes agree to 1e−11.
    for p in [0.6, 0.9, 0.975, 0.999, 1e-9] {
        let beta = student_t_quantile(p, 1e4 * (1.0 - 1e-12));
        let expansion = student_t_quantile(p, 1e4);
        assert!(
            relative_error(expansion, beta) < 1e-11,
            "p = {p}: {beta} vs {expansion}"
        );
    }
    // High-precision references (mpmath, 40 digits, root of ½ I_x(ν/2, ½) = 1 − p):
    // the beta route at ν = 1000, at ν = 10⁴ for p = 1e−30 and at 10⁵ for p = 1e−250
    // (z² > ν/100), the expansion at ν = 10⁵ and 10⁷.
    let references = [
        (0.975, 1e3, 1.962_339_080_826_408),
        (0.999_999, 1e3, 4.781_608_620_452_438),
        (1e-30, 1e4, -11.502_083_307_025_492),
        (1e-250, 1e5, -33.896_434_096_038_11),
        (0.975, 1e5, 1.959_987_707_534_609_3),
        (0.999_999, 1e7, 4.753_427_112_749_766),
    ];
    for (p, nu, expected) in references {
        let t = student_t_quantile(p, nu);
        assert!(
            relative_error(t, expected) < 1e-12,
            "t({p}, {nu}) = {t} vs {expected}"
        );
    }
    // The quantile decreases towards the normal one as ν grows.
    let mut previous = f64::INFINITY;
    for nu in [0.5, 1.0, 2.0, 5.0, 30.0, 1e3, 1e6, 1e9] {
        let t = student_t_quantile(0.975, nu);
        assert!(t < previous, "{nu}: {t}");
        previous = t;
    }
}

#[test]
fn student_t_quantile_rejects_invalid_input_with_nan() {
    for (p, nu) in [
        (0.0, 1.0),
        (1.0, 1.0),
        (-0.1, 3.0),
        (f64::NAN, 3.0),
        (0.5, 0.0),
        (0.9, -1.0),
        (0.9, f64::NAN),
    ] {
        assert!(student_t_quantile(p, nu).is_nan(), "{p} {nu}");
    }
}

// Positive parameters: the interval of a logarithmic parameter stays positive where the
// linear Wald interval crosses zero, and it is checked against two independent routes.
#[test]
fn a_poorly_determined_positive_parameter_keeps_a_positive_interval() {
    // y = e^(−k t) + noise, k = 0.8 at 30 times over 5 s, σ = 1: k is poorly determined
    // (se/k̂ ≈ 0.6), so k̂ − t·se < 0. The data and the model are cheap, so the routes
    // below can be evaluated exactly.
    let (t, y) = decay_data(1.0, 0.8, 1.0, 5);
    let cost_at = |k: f64| -> f64 {
        0.5 * t
            .iter()
            .zip(&y)
            .map(|(&t, &y)| ((-k * t).exp() - y).powi(2))
            .sum::<f64>()
    };
    let model = |t: Vec<f64>, y: Vec<f64>, log_coordinate: bool| Model {
        m: t.len(),
        f: move |p: &[f64], r: &mut [f64]| {
            let k = if log_coordinate { p[0].exp() } else { p[0] };
            for ((r, t), y) in r.iter_mut().zip(&t).zip(&y) {
                *r = (-k * t).exp() - y;
            }
            Ok(())
        },
    };
    let m = t.len();
    let options = FitOptions::DEFAULT;
    let quantile = student_t_quantile(0.975, (m - 1) as f64);
    let log_fit = fit(
        &model(t.clone(), y.clone(), false),
        &[logarithmic("k", 0.8, 0.01, 10.0)],
        &options,
    )
    .unwrap();
    let linear_fit = fit(
        &model(t.clone(), y.clone(), false),
        &[linear("k", 0.8, 0.01, 10.0)],
        &options,
    )
    .unwrap();
    assert!(log_fit.converged && linear_fit.converged);
    let k = log_fit.estimates[0];
    let (lo, hi) = log_fit.confidence_intervals[0].unwrap();
    let (linear_lo, linear_hi) = linear_fit.confidence_intervals[0].unwrap();
    println!("k̂ = {k}, log interval [{lo}, {hi}], linear [{linear_lo}, {linear_hi}]");
    // The failure this guards against: the linear interval runs below zero.
    assert!(linear_lo < 0.0, "{linear_lo}");
    assert!(0.0 < lo && lo < k && k < hi, "{lo} {k} {hi}");

    // Route 1, the delta method by another parametrisation: fit q = ln k on a linear
    // scale (the model exponentiates) and map exp(q̂ ± t·se_q) back. The Jacobians are
    // formed independently (central differences in q here, in u and the chain rule
    // there); they agree to the difference noise (~1e−10 relative) plus the two fits'
    // stopping points (step tolerance 1e−8 in u, ln(1000)·1e−8 ≈ 7e−8 in q, where the cost
    // is flat to second order): 1e−6 relative is a safe bound.
    let q_fit = fit(
        &model(t.clone(), y.clone(), true),
        &[linear("ln k", 0.8f64.ln(), 0.01f64.ln(), 10.0f64.ln())],
        &options,
    )
    .unwrap();
    assert!(q_fit.converged);
    let q = q_fit.estimates[0];
    let se_q = q_fit.standard_errors[0].unwrap();
    let (q_lo, q_hi) = ((q - quantile * se_q).exp(), (q + quantile * se_q).exp());
    assert!(relative_error(q.exp(), k) < 1e-6, "{} {k}", q.exp());
    assert!(relative_error(q_lo, lo) < 1e-6, "{q_lo} {lo}");
    assert!(relative_error(q_hi, hi) < 1e-6, "{q_hi} {hi}");

    // Route 2, the profile of the cost (Bates & Watts 1988, section 6.1): the exact
    // 95 % likelihood interval of one parameter is {k : S(k) ≤ S(k̂)(1 + t²/(m − 1))},
    // found here by bisection on S itself. The Wald interval in ln k is its linearisation,
    // so they differ by the model's curvature, which is large here (σ = 1: the decay is
    // buried in the noise after 1 s; measured: profile [0.069, 1.64], logarithmic
    // [0.097, 1.19], linear [−0.086, 0.77] around k̂ = 0.34). What must hold: the
    // logarithmic interval follows the profile's asymmetry, each end nearer the profile's
    // than the linear interval's end, and within a factor 1.5 of it (measured 1.41 and
    // 1.37).
    let s_hat = cost_at(k);
    let level = s_hat * (1.0 + quantile * quantile / (m - 1) as f64);
    let bisect = |mut inside: f64, mut outside: f64| {
        for _ in 0..200 {
            let mid = 0.5 * (inside + outside);
            if cost_at(mid) <= level {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        0.5 * (inside + outside)
    };
    let profile_lo = bisect(k, 1e-6);
    let profile_hi = bisect(k, 100.0);
    println!("profile interval [{profile_lo}, {profile_hi}], route 1 [{q_lo}, {q_hi}]");
    assert!(profile_lo > 0.0 && profile_hi - k > k - profile_lo);
    assert!((lo - profile_lo).abs() < (linear_lo - profile_lo).abs());
    assert!((hi - profile_hi).abs() < (linear_hi - profile_hi).abs());
    assert!(
        (lo / profile_lo).ln().abs() < 1.5f64.ln(),
        "{lo} vs {profile_lo}"
    );
    assert!(
        (hi / profile_hi).ln().abs() < 1.5f64.ln(),
        "{hi} vs {profile_hi}"
    );
}
