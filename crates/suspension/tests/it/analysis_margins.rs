//! Stability margins at the force input (analysis::margins), checked by an independent
//! dense frequency sweep of the loop transfer and by the closed loop's eigenvalues.

use suspension::analysis::margins::{disk_margin, loop_transfer, stability_margins, LoopTransfer};
use suspension::estimation::SensorSet;
use suspension::lqr::design;
use suspension::{Complex, Controller, DMatrix, Study};

/// L(jω) by its own route: x = (jωI − A)⁻¹ b by nalgebra's complex QR (the library
/// uses LU), then c x + d.
fn l_at(l: &LoopTransfer, w: f64) -> Option<Complex<f64>> {
    let n = l.a.nrows();
    let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
        Complex::new(0.0, if i == j { w } else { 0.0 }) - Complex::new(l.a[(i, j)], 0.0)
    });
    let rhs = l.b.map(|v| Complex::new(v, 0.0));
    let x = m.qr().solve(&rhs)?;
    let mut v = Complex::new(l.d, 0.0);
    for j in 0..n {
        v += x[j] * l.c[(0, j)];
    }
    Some(v)
}

/// A dense sweep, 4000 points per decade over 1e−4 … 1e4 Hz, with linear interpolation
/// between samples: the crossovers (Hz) of the negative real axis and of the unit circle,
/// and max |S − T|.
struct DenseSweep {
    phase_crossings: Vec<(f64, f64)>,
    gain_crossings: Vec<(f64, f64)>,
    max_s_minus_t: f64,
}

fn dense_sweep(l: &LoopTransfer) -> DenseSweep {
    let decades = 8.0;
    let count = (4000.0 * decades) as usize;
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut prev: Option<(f64, Complex<f64>)> = None;
    let mut out = DenseSweep {
        phase_crossings: vec![],
        gain_crossings: vec![],
        max_s_minus_t: 0.0,
    };
    for i in 0..=count {
        let f = 1e-4 * 10f64.powf(decades * i as f64 / count as f64);
        let Some(v) = l_at(l, two_pi * f) else {
            continue;
        };
        let one = Complex::new(1.0, 0.0);
        out.max_s_minus_t = out.max_s_minus_t.max(((one - v) / (one + v)).norm());
        if let Some((f0, v0)) = prev {
            // Negative real axis: Im changes sign with Re < 0 on both sides (a jump across a
            // pole on the axis flips the sign of Im with |L| huge: excluded by |L| < 1e6).
            if (v0.im > 0.0) != (v.im > 0.0) && v0.re < 0.0 && v.re < 0.0 && v.norm() < 1e6 {
                let t = v0.im / (v0.im - v.im);
                let re = v0.re + t * (v.re - v0.re);
                out.phase_crossings.push((f0 + t * (f - f0), -re));
            }
            let (m0, m1) = (v0.norm().ln(), v.norm().ln());
            if (m0 > 0.0) != (m1 > 0.0) {
                let t = m0 / (m0 - m1);
                let ph = v0.arg() + t * wrap(v.arg() - v0.arg());
                out.gain_crossings
                    .push((f0 + t * (f - f0), ph.to_degrees() + 180.0));
            }
        }
        prev = Some((f, v));
    }
    out
}

fn wrap(mut x: f64) -> f64 {
    let pi = std::f64::consts::PI;
    while x > pi {
        x -= 2.0 * pi;
    }
    while x <= -pi {
        x += 2.0 * pi;
    }
    x
}

fn wrap_deg(mut x: f64) -> f64 {
    while x > 180.0 {
        x -= 360.0;
    }
    while x <= -180.0 {
        x += 360.0;
    }
    x
}

fn laws() -> Vec<Controller> {
    Controller::NAMED
        .iter()
        .copied()
        .filter(|c| !c.is_nonlinear())
        .collect()
}

/// Every margin of every law agrees with the dense sweep. Tolerances: the sweep's
/// linear interpolation over a spacing of ln(10)/4000 = 5.8e−4 in ln f has an error of
/// order the spacing squared times the curvature, so crossovers agree to 1e−5
/// relative, and max|S − T| (no refinement in the sweep) to 1e−5.
#[test]
fn margins_agree_with_an_independent_dense_sweep() {
    let mut travel_only = Study::THESIS_RIG;
    travel_only.sensors.set = SensorSet::Travel;
    for study in [Study::THESIS_RIG, travel_only] {
        let report = design(&study).unwrap();
        for c in laws() {
            let l = loop_transfer(c, &study, &report).unwrap();
            let m = stability_margins(&l).unwrap();
            let d = dense_sweep(&l);
            assert_eq!(
                m.phase_crossovers_hz.len(),
                d.phase_crossings.len(),
                "{c}: {:?} vs {:?}",
                m.phase_crossovers_hz,
                d.phase_crossings
            );
            for (f, (g, _)) in m.phase_crossovers_hz.iter().zip(&d.phase_crossings) {
                assert!((f - g).abs() < 1e-5 * g, "{c}: {f} vs {g}");
            }
            assert_eq!(m.gain_crossovers_hz.len(), d.gain_crossings.len(), "{c}");
            for (f, (g, _)) in m.gain_crossovers_hz.iter().zip(&d.gain_crossings) {
                assert!((f - g).abs() < 1e-5 * g, "{c}: {f} vs {g}");
            }
            // The phase margin is the crossover's phase of smallest magnitude.
            let pm = d
                .gain_crossings
                .iter()
                .map(|(_, p)| wrap_deg(*p))
                .min_by(|a, b| a.abs().total_cmp(&b.abs()));
            match (m.phase_margin, pm) {
                (Some(p), Some(q)) => assert!((p.degrees - q).abs() < 1e-3, "{c}: {p:?} {q}"),
                (None, None) => {}
                other => panic!("{c}: {other:?}"),
            }
            // Gain margins from the sweep's crossings of the negative real axis.
            let factors: Vec<f64> = d.phase_crossings.iter().map(|(_, r)| 1.0 / r).collect();
            let up = factors
                .iter()
                .copied()
                .filter(|k| *k > 1.0)
                .fold(f64::INFINITY, f64::min);
            let lo = factors
                .iter()
                .copied()
                .filter(|k| *k < 1.0)
                .fold(0.0, f64::max);
            match m.gain_margin_upper {
                Some(g) => assert!((g.factor - up).abs() < 1e-5 * up, "{c}: {g:?} {up}"),
                None => assert!(up.is_infinite(), "{c}: {up}"),
            }
            match m.gain_margin_lower {
                Some(g) => assert!((g.factor - lo).abs() < 1e-5 * lo, "{c}: {g:?} {lo}"),
                None => assert!(lo == 0.0, "{c}: {lo}"),
            }
            let alpha = 2.0 / d.max_s_minus_t;
            assert!(
                m.disk_margin.alpha <= alpha * (1.0 + 1e-12)
                    && m.disk_margin.alpha > alpha * (1.0 - 1e-5),
                "{c}: {} vs sweep {alpha}",
                m.disk_margin.alpha
            );
        }
    }
}

/// The gain margins by the closed loop's eigenvalues: stable just inside each margin,
/// unstable just beyond it (a relative step of 1e−6, far above the margins' accuracy and
/// far below any other crossing); and stable at the disk's gain interval just inside.
#[test]
fn gain_margins_are_where_the_closed_loop_goes_unstable() {
    let mut travel_only = Study::THESIS_RIG;
    travel_only.sensors.set = SensorSet::Travel;
    let mut checked = 0;
    for study in [Study::THESIS_RIG, travel_only] {
        let report = design(&study).unwrap();
        for c in laws() {
            let l = loop_transfer(c, &study, &report).unwrap();
            let m = stability_margins(&l).unwrap();
            assert!(l.is_closed_loop_stable(1.0), "{c}");
            if let Some(g) = m.gain_margin_upper {
                assert!(l.is_closed_loop_stable(g.factor * (1.0 - 1e-6)), "{c}");
                assert!(!l.is_closed_loop_stable(g.factor * (1.0 + 1e-6)), "{c}");
                checked += 1;
            } else {
                assert!(l.is_closed_loop_stable(1e6), "{c}: no upper margin");
            }
            if let Some(g) = m.gain_margin_lower {
                assert!(l.is_closed_loop_stable(g.factor * (1.0 + 1e-6)), "{c}");
                assert!(!l.is_closed_loop_stable(g.factor * (1.0 - 1e-6)), "{c}");
                checked += 1;
            }
            let dm = m.disk_margin;
            assert!(l.is_closed_loop_stable(dm.gain_lower.max(0.0) * (1.0 + 1e-9) + 1e-12));
            if let Some(u) = dm.gain_upper {
                assert!(l.is_closed_loop_stable(u * (1.0 - 1e-9)), "{c}");
            }
        }
    }
    // groundhook, frequency-shaped (lower) and the travel-only LQG have finite margins.
    assert!(checked >= 3, "{checked}");
}

/// Safonov & Athans (1977): the LQR's return difference |1 + L(jω)| ≥ 1 (Kalman 1964)
/// gives the gain margin [−6 dB, +∞) and PM ≥ 60°: no upper margin, no lower margin
/// above 1/2, every phase crossover's PM ≥ 60°, and the sensitivity disk (σ = 1) α ≥ 1.
/// The return difference is checked on the dense sweep too.
#[test]
fn the_lqr_has_its_guaranteed_margins() {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    for c in [Controller::Optimal, Controller::FiveSignal] {
        let l = loop_transfer(c, &study, &report).unwrap();
        let m = stability_margins(&l).unwrap();
        assert!(m.gain_margin_upper.is_none(), "{c}");
        assert!(m.gain_margin_lower.is_none_or(|g| g.factor <= 0.5), "{c}");
        assert!(m.phase_margin.unwrap().degrees >= 60.0, "{c}");
        let d = disk_margin(&l, 1.0).unwrap();
        assert!(d.alpha >= 1.0 - 1e-9, "{c}: {}", d.alpha);
        assert!(
            d.gain_lower <= 0.5 + 1e-9 && d.gain_upper.is_none(),
            "{d:?}"
        );
        assert!(d.phase_degrees >= 60.0 - 1e-6, "{d:?}");
        for i in 0..=20_000 {
            let w = 2.0 * std::f64::consts::PI * 1e-3 * 10f64.powf(7.0 * i as f64 / 20_000.0);
            if let Some(v) = l_at(&l, w) {
                assert!(
                    (v + 1.0).norm() >= 1.0 - 1e-9,
                    "{c} at {w}: {}",
                    (v + 1.0).norm()
                );
            }
        }
    }
}

/// The symmetric disk margin's gain and phase follow from α (Seiler et al. 2020, σ = 0):
/// [(2 − α)/(2 + α), (2 + α)/(2 − α)] and 2 atan(α/2).
#[test]
fn symmetric_disk_closed_forms() {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    for c in laws() {
        let l = loop_transfer(c, &study, &report).unwrap();
        let d = stability_margins(&l).unwrap().disk_margin;
        let a = d.alpha;
        assert!((d.gain_lower - (2.0 - a) / (2.0 + a)).abs() < 1e-14, "{c}");
        if a < 2.0 {
            let up = (2.0 + a) / (2.0 - a);
            assert!((d.gain_upper.unwrap() - up).abs() < 1e-12 * up, "{c}");
        }
        let ph = (2.0 * (a / 2.0).atan()).to_degrees();
        assert!(
            (d.phase_degrees - ph).abs() < 1e-9,
            "{c}: {} vs {ph}",
            d.phase_degrees
        );
    }
}

/// Doyle (1978) on this plant: with the travel sensor alone the LQG law keeps none of the
/// LQR's guarantees (a finite upper gain margin, PM below 60°, a smaller disk), and
/// loop-transfer recovery (Doyle & Stein 1979) brings them back as q grows: the upper gain
/// margin, the phase margin and the disk margin rise with every tenfold increase of ρ_q
/// (travel noise 1e−4 m/√Hz; measured 11.5 → 18.9 → 27.6 → 37.3 → 47.2 dB, PM 47.8° →
/// 68.8°, α 0.80 → 1.31 against the LQR's 1.32).
#[test]
fn lqg_loses_the_margins_and_ltr_recovers_them() {
    let mut study = Study::THESIS_RIG;
    study.sensors.set = SensorSet::Travel;
    study.sensors.travel_noise = 1e-4;
    let report = design(&study).unwrap();
    let lqr =
        stability_margins(&loop_transfer(Controller::Optimal, &study, &report).unwrap()).unwrap();
    let mut last: Option<(f64, f64, f64)> = None;
    for rho in [0.0, 1e2, 1e3, 1e4, 1e5] {
        study.estimation.ltr_force_noise = rho;
        let m =
            stability_margins(&loop_transfer(Controller::Lqg, &study, &report).unwrap()).unwrap();
        let gm = m.gain_margin_upper.expect("finite upper margin").db;
        let pm = m.phase_margin.unwrap().degrees;
        let alpha = m.disk_margin.alpha;
        assert!(alpha < lqr.disk_margin.alpha, "{rho}: {alpha}");
        if rho == 0.0 {
            assert!(pm < 60.0 && gm < 20.0, "{pm} {gm}");
        }
        if let Some((g0, p0, a0)) = last {
            assert!(gm > g0 && pm > p0 && alpha > a0, "{rho}: {gm} {pm} {alpha}");
        }
        last = Some((gm, pm, alpha));
    }
    let (_, pm, alpha) = last.unwrap();
    assert!(pm > 68.0 && alpha > 1.3, "{pm} {alpha}");
}

/// An unstable loop has no margins: a typed error.
#[test]
fn an_unstable_loop_is_an_error() {
    let a = DMatrix::from_row_slice(1, 1, &[1.0]);
    let b = DMatrix::from_row_slice(1, 1, &[1.0]);
    // u = +0.5 x: the loop stays unstable.
    let l = LoopTransfer::of_state_feedback(&a, &b, &[0.5]).unwrap();
    assert!(stability_margins(&l).is_err());
    // u = −3 x (L = 3/(s − 1)): stable, lower gain margin 1/3 at ω = 0 (−9.54 dB).
    let l = LoopTransfer::of_state_feedback(&a, &b, &[-3.0]).unwrap();
    let m = stability_margins(&l).unwrap();
    let lo = m.gain_margin_lower.unwrap();
    assert!(
        (lo.factor - 1.0 / 3.0).abs() < 1e-14 && lo.frequency_hz == 0.0,
        "{lo:?}"
    );
    assert!(m.gain_margin_upper.is_none());
    // |L| = 1 at ω = √8: PM = 180° + ∠(3/(j√8 − 1)) = 180 − (180 − atan √8) = atan √8.
    let pm = m.phase_margin.unwrap();
    assert!(
        (pm.degrees - 8f64.sqrt().atan().to_degrees()).abs() < 1e-9,
        "{pm:?}"
    );
    assert!((pm.frequency_hz - 8f64.sqrt() / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
}

/// The delay margin: the loop with the delay τ, L(jω) e^{−jωτ}, reaches −1 at the
/// crossover that sets it (checked on the refined crossovers): |L| = 1 there and
/// ∠L − ω τ ≡ −180°; and no crossover gives a smaller delay.
#[test]
fn the_delay_margin_is_the_smallest_destabilising_delay() {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    for c in laws() {
        let l = loop_transfer(c, &study, &report).unwrap();
        let m = stability_margins(&l).unwrap();
        let tau = m.delay_margin_s.unwrap();
        let mut hit = false;
        for f in &m.gain_crossovers_hz {
            let w = 2.0 * std::f64::consts::PI * f;
            let v = l_at(&l, w).unwrap();
            assert!((v.norm() - 1.0).abs() < 1e-9, "{c}: |L| = {}", v.norm());
            let lag = (v.arg() + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI);
            let t = lag / w;
            assert!(t >= tau * (1.0 - 1e-12), "{c}: {t} < {tau}");
            let delayed = v * Complex::from_polar(1.0, -w * tau);
            hit |= (delayed + 1.0).norm() < 1e-9;
        }
        assert!(hit, "{c}: no crossover reaches −1 with τ = {tau}");
    }
}
