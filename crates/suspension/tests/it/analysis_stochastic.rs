//! Exact stochastic metrics: the passive closed forms of docs/model.md section 3.5, the frequency-domain
//! integral, the step-integral equivalence of docs/model.md section 3.1, and the Wk-weighted value.

use suspension::analysis::frequency::frequency_response;
use suspension::analysis::robustness::{grid_plants, perturbed_closed_loop, RobustnessSettings};
use suspension::analysis::stochastic::{
    gaussian_mean_abs_product, stationary_covariance, stochastic_metrics,
    stochastic_metrics_augmented, RideMetrics,
};
use suspension::analysis::time::{time_response, RoadInput};
use suspension::analysis::{linear_closed_loop, Controller, LinearClosedLoop, Output};
use suspension::comfort::{frequency_response as wk_response, Weighting};
use suspension::lqr::design;
use suspension::params::Study;

fn loop_of(study: &Study, c: Controller) -> LinearClosedLoop {
    let report = design(study).unwrap();
    linear_closed_loop(c, study, &report).unwrap()
}

fn variance(l: &LinearClosedLoop, q: f64, o: Output) -> f64 {
    let p = stationary_covariance(l, q).unwrap();
    let (c, _) = l.output_map(o);
    (&c * p * c.transpose())[(0, 0)]
}

#[test]
fn passive_variances_match_the_closed_forms() {
    // docs/model.md section 3.5; the Lyapunov solve is backward stable, so agreement to ~1e−12
    // relative is expected; 1e−10 leaves room for the conditioning of the 4×4 problem.
    for (ms, mu, ks, cs, kt) in [
        (72.3, 11.9, 17_480.0, 675.0, 31_500.0),
        (300.0, 60.0, 16_000.0, 1000.0, 190_000.0),
        (320.0, 40.0, 18_000.0, 1000.0, 200_000.0),
        (315.0, 37.5, 29_500.0, 1500.0, 208_000.0),
    ] {
        let mut study = Study::THESIS_RIG;
        study.vehicle.body_mass = ms;
        study.vehicle.axle_mass = mu;
        study.vehicle.spring_stiffness = ks;
        study.vehicle.tyre_stiffness = kt;
        study.sub_optimal_spring_stiffness = ks;
        study.baselines.passive_damping = cs;
        let l = loop_of(&study, Controller::Passive);
        let q = 3.7e-4;
        let m = ms + mu;
        let acc = q / 2.0 * (kt * cs * cs + ks * ks * m) / (cs * ms * ms);
        let travel = q / 2.0 * m / cs;
        let tyre = q / 2.0
            * (cs * cs * kt * m * m + ks * ks * m.powi(3) - 2.0 * ks * kt * ms * mu * m
                + kt * kt * ms * ms * mu)
            / (cs * kt * kt * ms * ms);
        for (o, e) in [
            (Output::BodyAcceleration, acc),
            (Output::SuspensionTravel, travel),
            (Output::TyreDeflection, tyre),
        ] {
            let v = variance(&l, q, o);
            assert!((v / e - 1.0).abs() < 1e-10, "{ms} kg {o:?}: {v} vs {e}");
        }
    }
}

/// (q/π) ∫0^∞ |H_v(jω)|² dω with H_v = H_x0 / (jω), by the trapezoid rule on a fine
/// logarithmic grid (in ln ω the integrand is smooth), with the tails beyond the grid
/// added to leading order: below it |H_v|² tends to a constant (outputs whose response to
/// the road displacement vanishes like ω) or faster to 0, so the lower tail is at most
/// ω_lo |H_v(ω_lo)|²; above it |H_v|² falls at least as ω^−2, so the upper tail is at
/// most ω_hi |H_v(ω_hi)|².
fn spectral_variance(l: &LinearClosedLoop, q: f64, o: Output, weight: bool) -> f64 {
    let n = 200_001;
    let (f_lo, f_hi): (f64, f64) = (1e-4, 1e5);
    let grid: Vec<f64> = (0..n)
        .map(|i| f_lo * (f_hi / f_lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    let r = frequency_response(l, &grid, &[o]).unwrap();
    let integrand: Vec<f64> = grid
        .iter()
        .zip(&r.values[0])
        .map(|(&f, h)| {
            let w = 2.0 * std::f64::consts::PI * f;
            let mut s = h.norm_sqr() / (w * w);
            if weight {
                s *= wk_response(Weighting::Wk, f).unwrap().norm_sqr();
            }
            s * w // dω = ω d(ln ω)
        })
        .collect();
    let d = (f_hi / f_lo).ln() / (n - 1) as f64;
    let mut sum: f64 = integrand.windows(2).map(|p| 0.5 * (p[0] + p[1]) * d).sum();
    // integrand = |H_v|² ω, so the tails are integrand(ends) (see above).
    sum += integrand[0] + integrand[n - 1];
    q / std::f64::consts::PI * sum
}

#[test]
fn lyapunov_variances_equal_the_frequency_domain_integral() {
    // The trapezoid rule in ln ω with 2e5 points over 21 decades resolves the resonances
    // (half-power width ≥ 2ζ ≈ 0.1 in ln ω, 1e4 points per unit) to ~1e−8; the tails
    // beyond the grid carry < 1e−6 of the total for these outputs.
    let study = Study::THESIS_RIG;
    let q = 1e-3;
    for c in [
        Controller::Optimal,
        Controller::SubOptimal,
        Controller::FrequencyShaped,
        Controller::Passive,
        Controller::Skyhook,
    ] {
        let l = loop_of(&study, c);
        let m = stochastic_metrics(&l, q).unwrap();
        for (o, rms) in [
            (Output::BodyAcceleration, m.body_acceleration_rms),
            (Output::SuspensionTravel, m.suspension_travel_rms),
            (Output::TyreDeflection, m.tyre_deflection_rms),
            (Output::ActuatorForce, m.force_rms),
        ] {
            let v = spectral_variance(&l, q, o, false);
            if c == Controller::Passive && o == Output::ActuatorForce {
                assert_eq!((rms, v), (0.0, 0.0), "the passive car has no actuator");
                continue;
            }
            assert!(
                (rms * rms / v - 1.0).abs() < 1e-5,
                "{c} {o:?}: {} vs {v}",
                rms * rms
            );
        }
        let v = spectral_variance(&l, q, Output::BodyAcceleration, true);
        let aw = m.weighted_acceleration_rms;
        assert!(
            (aw * aw / v - 1.0).abs() < 1e-5,
            "{c} a_w: {} vs {v}",
            aw * aw
        );
    }
}

#[test]
fn variance_equals_intensity_times_the_step_integral() {
    // docs/model.md section 3.1: E[y²] = q ∫0^∞ y_step(t)² dt for outputs that settle to 0.
    // The step response is exact at the samples; the trapezoid rule at h = 1e−5 s has a
    // relative error ~ (h ω_max)²/12 ≈ 1e−7 (ω_max ≈ 300 rad/s for the frequency-shaped law).
    let study = Study::THESIS_RIG;
    let q = 2.0;
    for c in [
        Controller::Optimal,
        Controller::FrequencyShaped,
        Controller::Passive,
    ] {
        let l = loop_of(&study, c);
        let outputs = [
            Output::BodyAcceleration,
            Output::SuspensionTravel,
            Output::TyreDeflection,
        ];
        let h = 1e-5;
        let r = time_response(
            &l,
            &RoadInput::Step { amplitude_m: 1.0 },
            h,
            12.0,
            None,
            &outputs,
        )
        .unwrap();
        for (o, y) in outputs.iter().zip(&r.values) {
            let integral: f64 = y
                .windows(2)
                .map(|p| 0.5 * h * (p[0] * p[0] + p[1] * p[1]))
                .sum();
            let v = variance(&l, q, *o);
            assert!(
                (q * integral / v - 1.0).abs() < 1e-5,
                "{c} {o:?}: {} vs {v}",
                q * integral
            );
        }
    }
}

#[test]
fn gaussian_mean_absolute_product_limits() {
    // ρ = 1: E|X²| = σ²; ρ = 0: E|X| E|Y| = (2/π) σx σy; ρ = −1 as ρ = 1.
    assert!((gaussian_mean_abs_product(4.0, 4.0, 4.0) - 4.0).abs() < 1e-12);
    assert!((gaussian_mean_abs_product(4.0, 9.0, -6.0) - 6.0).abs() < 1e-12);
    let e = 2.0 / std::f64::consts::PI * 2.0 * 3.0;
    assert!((gaussian_mean_abs_product(4.0, 9.0, 0.0) - e).abs() < 1e-12);
}

#[test]
fn unstable_loops_and_bad_intensity_are_errors() {
    let study = Study::THESIS_RIG;
    let mut l = loop_of(&study, Controller::Passive);
    assert!(stochastic_metrics(&l, -1.0).is_err());
    assert!(stochastic_metrics(&l, f64::NAN).is_err());
    l.state_matrix[(3, 3)] = 50.0;
    assert!(stochastic_metrics(&l, 1.0).is_err());
}

#[test]
fn every_law_dissipates_the_power_the_road_puts_in() {
    // Energy balance in the stationary state: the road does work λ (x0 − x1) x0' on the
    // tyre, whose mean for a white velocity of intensity q is λ q / 2 (the Itô correction
    // of E[x̂1 v] = −q/2); the spring energies are stationary, so the whole force between
    // the masses must take out exactly that: E[u (x4 − x3)] = −λ q / 2, for every law.
    let study = Study::THESIS_RIG;
    let q = 1.3e-3;
    let expected = -study.vehicle.tyre_stiffness * q / 2.0;
    for c in Controller::ALL.iter().filter(|c| !c.is_nonlinear()) {
        let l = loop_of(&study, *c);
        let p = stationary_covariance(&l, q).unwrap();
        let (cv, _) = l.output_map(Output::RelativeVelocity);
        let power = (&l.force_gain * &p * cv.transpose())[(0, 0)];
        assert!(
            (power / expected - 1.0).abs() < 1e-9,
            "{c}: {power} W vs {expected} W"
        );
    }
}

/// The block route of `stochastic_metrics` (the loop's n × n Schur form, a Sylvester
/// equation and the Wk filter's Gramian) against the reference route (the eigenvalues,
/// then one Lyapunov solve of the loop augmented with the Wk filter): every linear law of
/// both presets on every plant of the robustness grid. Both routes are backward stable
/// solves of the same equations, so they agree to the conditioning of the Lyapunov
/// operator times ε: 1e−10 relative for the loops of up to a dozen states. The preview
/// law's 44-state delay chain is ill-conditioned: on the thesis rig both routes are
/// within 1e−7 of the frequency-domain integral of `spectral_variance` (measured during
/// development: a_w 1.504660515 by the integral, 1.504660515 by the blocks, 1.504660375
/// augmented; travel 11.84414828, 11.84414830 and 11.84415189 mm), and the mean power, a
/// cross moment with cancellation, differs by 1.1e−6 between them: 1e−5 for it.
#[test]
fn the_block_route_equals_the_augmented_lyapunov_solve() {
    let fields = |m: &RideMetrics| {
        [
            m.body_acceleration_rms,
            m.weighted_acceleration_rms,
            m.suspension_travel_rms,
            m.tyre_deflection_rms,
            m.tyre_load_ratio_rms,
            m.force_rms,
            m.power_mean,
            m.power_abs_mean,
        ]
    };
    let mut compared = 0;
    for study in [Study::THESIS_RIG, Study::PASSENGER_CAR] {
        let report = design(&study).unwrap();
        let plants = grid_plants(&RobustnessSettings::DEFAULT).unwrap();
        for c in Controller::NAMED.iter().filter(|c| !c.is_nonlinear()) {
            for p in &plants {
                let l = perturbed_closed_loop(*c, &study, &report, p).unwrap();
                let (fast, reference) = (
                    stochastic_metrics(&l, 2.7e-3),
                    stochastic_metrics_augmented(&l, 2.7e-3),
                );
                let (Ok(fast), Ok(reference)) = (fast.clone(), reference.clone()) else {
                    assert_eq!(fast, reference, "{c} on {p:?}: the same error");
                    continue;
                };
                let tolerance = if *c == Controller::Preview {
                    1e-5
                } else {
                    1e-10
                };
                for (a, b) in fields(&fast).iter().zip(fields(&reference)) {
                    assert!(
                        (a - b).abs() <= tolerance * b.abs(),
                        "{c} on {p:?}: {a} vs {b}"
                    );
                }
                assert_eq!(fast.comfort, reference.comfort);
                compared += 1;
            }
        }
    }
    assert!(compared > 500, "only {compared} loops compared");
}

/// An unstable loop and a loop on the stability boundary get the reference route's
/// errors.
#[test]
fn the_block_route_leaves_unstable_loops_to_the_reference_route() {
    let study = Study::THESIS_RIG;
    let mut l = loop_of(&study, Controller::Optimal);
    l.state_matrix[(3, 3)] += 500.0;
    let e = stochastic_metrics(&l, 1.0).unwrap_err();
    assert_eq!(Err(e), stochastic_metrics_augmented(&l, 1.0));
    // A spring with no damping on a free mass: eigenvalues ±j ω, marginal.
    let mut m = loop_of(&study, Controller::Passive);
    m.state_matrix.fill(0.0);
    m.state_matrix[(0, 2)] = 1.0;
    m.state_matrix[(2, 0)] = -4.0;
    m.state_matrix[(1, 3)] = 1.0;
    m.state_matrix[(3, 1)] = -9.0;
    assert_eq!(
        stochastic_metrics(&m, 1.0),
        stochastic_metrics_augmented(&m, 1.0)
    );
    assert!(stochastic_metrics(&m, 1.0).is_err());
}
