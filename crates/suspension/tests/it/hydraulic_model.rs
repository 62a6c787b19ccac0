//! The nonlinear rig model (docs/model.md sections 2.1–2.5): the derivative against an
//! independent transcription of the thesis's Pascal code (Figure 4.1 a, 5.11), fluid
//! conservation, initial conditions, options, state guards and validation errors.

use crate::support::hydraulic::{actuator, model, random_state, rig_vehicle, thesis_law};
use crate::support::Rng;
use suspension::hydraulic::{
    AccumulatorCycle, BandPassIntegrator, DesiredForce, HydraulicError, HydraulicModel,
    HydraulicOptions, LeakageForm, RoadInput, StateLayout, SupplyPressure, VelocityEstimation,
};
use suspension::ode::OdeSystem;
use suspension::params::HydraulicActuator;

const PI: f64 = std::f64::consts::PI;

/// The thesis's `derivs` procedure (Figure 4.1 a), transcribed literally with the
/// constants of Figure 4.1 b, except that x4dot is the current value (docs/model.md section 2.2) and Cp
/// and the leakage form of Figure 5.11 are parameters. Written independently of the
/// library (edge by edge, as the Pascal does).
fn pascal_derivs(t: f64, y: &[f64], f_hz: f64, cp: f64, figure_511: bool) -> [f64; 8] {
    let (bmod, ps, pe) = (1500.0e6, 9.93e6, 0.1e6);
    let (csp, kf, ay, az) = (3.0e-5, 1.0e-4, 0.285e-3, 0.285e-3);
    let (m1, m2, vy0, vz0) = (11.9, 72.3, 0.05e-3, 0.05e-3);
    let (klc, klp, la, ks) = (0.01, 0.1932, 31450.0, 17480.0);
    let (ka, kd, kv) = (-0.5408, 8.79, -15.625);
    let (klpfilter, a1, a2) = (2.1, 20.0, 10.0);
    let sign = |v: f64| {
        if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    let (py, pz, x1, x2, x3, x4, vlpd, vlpout) = (y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]);
    let mut dydt = [0.0; 8];
    let x0 = 0.0041 * (2.0 * PI * f_hz * t).sin();
    let fa = py * ay - pz * az;
    let vlc = klc * fa;
    let vposn = klp * x2;
    dydt[6] = vposn - a1 * vlpd - a2 * vlpout;
    dydt[7] = vlpd;
    let dy = x1 - x2;
    let x4dot = (fa + ks * dy) / m2;
    let vdesire = kd * x3 + (kv - kd) * x4 + ka * x4dot + klpfilter * vlpout;
    let verr = vdesire - vlc;
    let mut xsp = kf * verr;
    if xsp.abs() > 1.0e-3 {
        xsp = sign(xsp) * 1.0e-3;
    }
    let dpsy = ps - py;
    let dpze = pz - pe;
    let (qsy, qze) = if xsp < 0.0 {
        (0.0, 0.0)
    } else {
        (
            sign(dpsy) * xsp * csp * dpsy.abs().sqrt(),
            sign(dpze) * xsp * csp * dpze.abs().sqrt(),
        )
    };
    let dpsz = ps - pz;
    let dpye = py - pe;
    let (qsz, qye) = if xsp > 0.0 {
        (0.0, 0.0)
    } else {
        (
            sign(dpsz) * xsp * csp * dpsz.abs().sqrt(),
            sign(dpye) * xsp * csp * dpye.abs().sqrt(),
        )
    };
    let qy = qsy + qye;
    let qz = qsz + qze;
    let (dqy, dqz) = if figure_511 {
        let ql = cp * (py - pz);
        let qya = (x4 - x3) * ay - ql;
        let qza = (x4 - x3) * az + ql;
        (qy - qya, qza - qz)
    } else {
        let ql = cp * (py - pz);
        (qy - (x4 - x3) * ay - ql, (x4 - x3) * az - qz + ql)
    };
    let cy = (vy0 - ay * dy) / bmod;
    let cz = (vz0 + az * dy) / bmod;
    dydt[0] = dqy / cy;
    dydt[1] = dqz / cz;
    let x3dot = (la * (x0 - x1) - fa - ks * dy) / m1;
    dydt[5] = x4dot;
    dydt[4] = x3dot;
    dydt[3] = x4;
    dydt[2] = x3;
    dydt
}

/// Size of each term of component i, for a relative comparison.
fn scales() -> [f64; 8] {
    // Py', Pz' are sums of terms up to β·Q/C ~ 1e10 Pa/s; accelerations ~ 1e3 m/s².
    [1e9, 1e9, 1.0, 1.0, 1e2, 1e2, 1e-1, 1e-1]
}

#[test]
fn derivative_matches_the_thesis_pascal_code() {
    // Two independent codings of the same arithmetic differ by rounding only: a few ε of
    // the largest term in each component. 1e−12 of the scale is ~5000 ε, and still far
    // below any modelling change (a sign error or a missing term is ≥ 1e−3 of the scale).
    let mut rng = Rng::new(0x5eed_0001);
    for (cp, form) in [
        (0.0, LeakageForm::MassConserving),
        (3e-11, LeakageForm::MassConserving),
        (3e-11, LeakageForm::ThesisFigure511),
    ] {
        let a = HydraulicActuator {
            leakage_coefficient: cp,
            ..actuator(3.0e-5, 1.0e-4)
        };
        let options = HydraulicOptions {
            leakage_form: form,
            ..HydraulicOptions::THESIS
        };
        let mut m = model(a, options, RoadInput::sine(0.0041, 3.4).unwrap());
        let layout = m.state_layout();
        assert_eq!(layout.dimension, 8);
        let mut saturated = 0;
        for _ in 0..500 {
            let mut x = random_state(&mut rng, &layout, 1e-3);
            // Half the states have a small load pressure and slow motion, so that the
            // spool is inside its limit; the others mostly saturate it.
            if rng.uniform_in(0.0, 1.0) < 0.5 {
                x[1] = x[0] + rng.uniform_in(-3e5, 3e5);
                x[4] *= 0.2;
                x[5] *= 0.2;
            }
            let t = rng.uniform_in(0.0, 2.0);
            let mut dxdt = vec![0.0; 8];
            m.derivative(t, &x, &mut dxdt);
            let reference = pascal_derivs(t, &x, 3.4, cp, form == LeakageForm::ThesisFigure511);
            for i in 0..8 {
                let tol = 1e-12 * scales()[i].max(reference[i].abs());
                assert!(
                    (dxdt[i] - reference[i]).abs() <= tol,
                    "component {i} ({}) at t = {t}: model {} vs Pascal {} (Cp = {cp}, {form:?})",
                    layout.name(i),
                    dxdt[i],
                    reference[i]
                );
            }
            if m.outputs(t, &x).unwrap().spool_saturated {
                saturated += 1;
            }
        }
        assert!(
            saturated > 20 && saturated < 480,
            "both spool regimes sampled: {saturated}"
        );
    }
}

/// dVy/dt and dVz/dt (m³/s) from the state, computed from the constants here.
fn volume_rates(a: &HydraulicActuator, x: &[f64]) -> (f64, f64, f64, f64) {
    let dy = x[StateLayout::X1] - x[StateLayout::X2];
    let dy_rate = x[StateLayout::X3] - x[StateLayout::X4];
    let vy = a.chamber_volume_y - a.piston_area_y * dy;
    let vz = a.chamber_volume_z + a.piston_area_z * dy;
    (
        vy,
        vz,
        -a.piston_area_y * dy_rate,
        a.piston_area_z * dy_rate,
    )
}

fn option_sets() -> Vec<HydraulicOptions> {
    let t = HydraulicOptions::THESIS;
    vec![
        t,
        HydraulicOptions {
            spool_lap_m: -2e-5,
            ..t
        },
        HydraulicOptions {
            spool_lap_m: 3e-5,
            valve_time_constant_s: 2e-3,
            coulomb_friction_n: 5.0,
            ..t
        },
        HydraulicOptions {
            drive_filter_cutoff_hz: Some(10.0),
            velocity_estimation: VelocityEstimation::BandPass,
            velocity_filter: BandPassIntegrator::THESIS_MEASURED_GAIN,
            supply: SupplyPressure::AccumulatorCycle,
            accumulator: AccumulatorCycle::THESIS,
            drive_limit_m: Some(0.6e-3),
            flow_smoothing_pressure_pa: 1e3,
            ..t
        },
    ]
}

#[test]
fn mass_conserving_leakage_conserves_fluid_and_figure_511_does_not() {
    // With the linearised density ρ = ρ0 (1 + P/β) the fluid in the chambers changes only
    // by the valve flows: Cy Py' + Cz Pz' + Vy' + Vz' = Qy − Qz whatever Cp is (docs/model.md section 2.2).
    // Figure 5.11 adds Ql to both chambers, so the same balance is off by exactly 2 Ql.
    // Tolerance: each term is computed with a handful of roundings, so 1e−12 of the sum
    // of the magnitudes of the terms (~5000 ε); 2 Ql is ≥ 1e−6 of that sum here.
    let mut rng = Rng::new(0x5eed_0002);
    let cp = 3e-11;
    for options in option_sets() {
        for form in [LeakageForm::MassConserving, LeakageForm::ThesisFigure511] {
            let a = HydraulicActuator {
                leakage_coefficient: cp,
                ..actuator(3.0e-5, 1.0e-4)
            };
            let opts = HydraulicOptions {
                leakage_form: form,
                ..options
            };
            let mut m = model(a, opts, RoadInput::sine(0.0041, 2.0).unwrap());
            let layout = m.state_layout();
            for _ in 0..200 {
                let x = random_state(&mut rng, &layout, a.spool_limit);
                let t = rng.uniform_in(0.0, 10.0);
                let mut dxdt = vec![0.0; layout.dimension];
                m.derivative(t, &x, &mut dxdt);
                let out = m.outputs(t, &x).unwrap();
                let (vy, vz, vy_rate, vz_rate) = volume_rates(&a, &x);
                let (cy, cz) = (vy / a.bulk_modulus, vz / a.bulk_modulus);
                let stored =
                    cy * dxdt[StateLayout::PY] + cz * dxdt[StateLayout::PZ] + vy_rate + vz_rate;
                let inflow = out.flow_y_m3_per_s - out.flow_z_m3_per_s;
                let ql = cp * (x[StateLayout::PY] - x[StateLayout::PZ]);
                let size = (cy * dxdt[0]).abs()
                    + (cz * dxdt[1]).abs()
                    + vy_rate.abs()
                    + vz_rate.abs()
                    + out.flow_y_m3_per_s.abs()
                    + out.flow_z_m3_per_s.abs()
                    + ql.abs();
                let expected_gap = match form {
                    LeakageForm::MassConserving => 0.0,
                    LeakageForm::ThesisFigure511 => 2.0 * ql,
                };
                assert!(
                    (stored - inflow - expected_gap).abs() <= 1e-12 * size,
                    "{form:?}: stored {stored:e} − inflow {inflow:e} = {:e}, expected {expected_gap:e}",
                    stored - inflow
                );
                if form == LeakageForm::ThesisFigure511 {
                    assert!(
                        expected_gap.abs() > 1e-6 * size,
                        "the test state has leakage"
                    );
                }
                // The supply and return flows close the same balance: Qs − Qr = Qy − Qz.
                let port = out.supply_flow_m3_per_s - out.return_flow_m3_per_s;
                assert!((port - inflow).abs() <= 1e-12 * size);
            }
        }
    }
}

#[test]
fn sine_initial_state_is_an_equilibrium_at_rest() {
    // Zero state with Py = Pz = Py0, road x0(0) = 0: every derivative is exactly 0.
    let mut m = model(
        actuator(3.0e-5, 1.0e-4),
        HydraulicOptions::THESIS,
        RoadInput::sine(RoadInput::THESIS_AMPLITUDE_M, 5.0).unwrap(),
    );
    let x = m.initial_state_sine();
    assert_eq!(x.len(), 8);
    assert_eq!(x[0], 4.915e6);
    assert_eq!(x[1], 4.915e6);
    let mut dxdt = vec![1.0; 8];
    m.derivative(0.0, &x, &mut dxdt);
    assert!(dxdt.iter().all(|v| *v == 0.0), "{dxdt:?}");
}

#[test]
fn body_acceleration_is_zero_at_rest_with_equal_pressures() {
    // x4' = (Fa + ks dy)/M2 with Fa = P Ay − P Az = 0 (Ay = Az) and dy = 0: exactly 0,
    // whatever the common pressure, velocities, road or filter states.
    let mut rng = Rng::new(0x5eed_0003);
    let mut m = model(
        actuator(3.0e-5, 1.0e-4),
        HydraulicOptions::THESIS,
        RoadInput::sine(0.0041, 3.0).unwrap(),
    );
    for _ in 0..100 {
        let mut x = random_state(&mut rng, &m.state_layout(), 1e-3);
        x[StateLayout::PZ] = x[StateLayout::PY];
        x[StateLayout::X2] = x[StateLayout::X1];
        let mut dxdt = vec![0.0; 8];
        m.derivative(rng.uniform_in(0.0, 1.0), &x, &mut dxdt);
        assert_eq!(dxdt[StateLayout::X4], 0.0);
    }
}

#[test]
fn step_initial_state_balances_the_body_spring() {
    // docs/model.md section 2.4: Py Ay − Pz Az = −ks x1(0), (Py + Pz)/2 = Py0, so x4'(0) = 0. Rounding:
    // Fa is a difference of two ~1.4 kN terms (error ~1e−12 N), so |x4'| ≤ 1e−12 m/s².
    let m = model(
        actuator(3.0e-5, 1.0e-4),
        HydraulicOptions::THESIS,
        RoadInput::flat(),
    );
    let offset = 0.0106;
    let x = m
        .initial_state_step(HydraulicModel::THESIS_STEP_AXLE_OFFSET_M)
        .unwrap();
    let ks = rig_vehicle().spring_stiffness;
    assert_eq!(x[StateLayout::X1], offset);
    assert!(x[2..].iter().skip(1).all(|v| *v == 0.0), "{x:?}");
    // The mean of P0 ± δ is P0 to a few ε·P0 (≈ 1e−9 Pa).
    assert!(((x[0] + x[1]) / 2.0 - 4.915e6).abs() <= 1e-8);
    let out = m.outputs(0.0, &x).unwrap();
    assert!((out.fa_n + ks * offset).abs() <= 1e-9, "Fa = {}", out.fa_n);
    assert!(out.body_acceleration_m_per_s2.abs() <= 1e-12);
    // The axle is released: x3' = −λ x1/M1 (the actuator cancels the spring on both).
    let v = rig_vehicle();
    let expected = -v.tyre_stiffness * offset / v.axle_mass;
    assert!((out.axle_acceleration_m_per_s2 - expected).abs() <= 1e-9 * expected.abs());
    // The valve error is not zero (Fd = 0, F = −185 N): Verr = Klc·185 N.
    assert!((out.force_error_v - 0.01 * ks * offset).abs() <= 1e-9);

    // The pre-balanced variant zeroes the valve error through the position filter.
    let xb = m.initial_state_step_balanced(offset).unwrap();
    let ob = m.outputs(0.0, &xb).unwrap();
    assert!(
        ob.force_error_v.abs() <= 1e-12,
        "Verr = {}",
        ob.force_error_v
    );
    assert!(ob.spool_m.abs() <= 1e-16);
    assert!(ob.body_acceleration_m_per_s2.abs() <= 1e-12);
    // Vlpout = F(0)·Klc/Klpfilter = −185.288 N × 0.01/2.1.
    let expected_vlpout = -ks * offset * 0.01 / 2.1;
    assert!((xb[StateLayout::VLPOUT] - expected_vlpout).abs() <= 1e-12);
}

#[test]
fn balancing_needs_position_feedback() {
    let law = DesiredForce {
        position_feedback: false,
        ..DesiredForce::from_actuator_law(&thesis_law())
    };
    let m = HydraulicModel::new(
        actuator(3e-5, 1e-4),
        rig_vehicle(),
        law,
        HydraulicOptions::THESIS,
        RoadInput::flat(),
    )
    .unwrap();
    assert!(matches!(
        m.initial_state_step_balanced(0.0106),
        Err(HydraulicError::CannotBalance { .. })
    ));
    let no_gain = HydraulicActuator {
        position_filter_gain: 0.0,
        ..actuator(3e-5, 1e-4)
    };
    let m = model(no_gain, HydraulicOptions::THESIS, RoadInput::flat());
    assert!(matches!(
        m.initial_state_step_balanced(0.0106),
        Err(HydraulicError::CannotBalance { .. })
    ));
}

#[test]
fn spool_clamps_at_its_limit_and_at_the_drive_limit() {
    let base = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions::THESIS,
        RoadInput::flat(),
    );
    let mut x = base.initial_state_sine();
    // Py − Pz = 4 MPa: Fa = 1140 N, Fd = ka Fa/M2 = −853 N, Verr = Klc (Fd − Fa) = −19.9 V,
    // so Kf·Verr = −2.0 mm: beyond the 1 mm limit.
    x[StateLayout::PY] += 2e6;
    x[StateLayout::PZ] -= 2e6;
    let out = base.outputs(0.0, &x).unwrap();
    assert!(out.spool_saturated);
    assert_eq!(out.spool_m, -1e-3);
    assert!(out.spool_command_m < -1e-3);
    // Flows of the negative spool: Qy = Csp Xsp S(Py − Pe) (out of y), Qz = Csp Xsp S(Ps − Pz).
    let csp = 3e-5;
    let qy = csp * -1e-3 * (x[0] - 0.1e6).sqrt();
    let qz = csp * -1e-3 * (9.93e6 - x[1]).sqrt();
    assert!((out.flow_y_m3_per_s - qy).abs() <= 1e-15);
    assert!((out.flow_z_m3_per_s - qz).abs() <= 1e-15);

    let limited = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions {
            drive_limit_m: Some(0.4e-3),
            ..HydraulicOptions::THESIS
        },
        RoadInput::flat(),
    );
    let out = limited.outputs(0.0, &x).unwrap();
    assert_eq!(out.spool_m, -0.4e-3);
    assert!(out.spool_saturated);
}

#[test]
fn reverse_flow_when_the_chamber_is_above_supply() {
    // sgnsqrt allows reverse flow (docs/model.md section 2.2): Py > Ps with the spool open to supply drives
    // oil back into the supply, Qy = −Csp Xsp sqrt(Py − Ps).
    let m = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions::THESIS,
        RoadInput::flat(),
    );
    let mut x = m.initial_state_sine();
    x[StateLayout::PY] = 10.5e6;
    x[StateLayout::PZ] = 10.5e6 - 1e3;
    // A positive spool: ask for force through the position filter.
    x[StateLayout::VLPOUT] = 0.01;
    let out = m.outputs(0.0, &x).unwrap();
    assert!(out.spool_m > 0.0 && !out.spool_saturated, "{}", out.spool_m);
    let expected = -3e-5 * out.spool_m * (10.5e6_f64 - 9.93e6).sqrt();
    assert!((out.flow_y_m3_per_s - expected).abs() <= 1e-12 * expected.abs());
    assert!(out.flow_y_m3_per_s < 0.0);
}

#[test]
fn spool_lap_gives_a_dead_band_or_a_null_flow() {
    let mut x;
    // Overlap 0.1 mm: a command inside the band passes no flow.
    let over = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions {
            spool_lap_m: 1e-4,
            ..HydraulicOptions::THESIS
        },
        RoadInput::flat(),
    );
    x = over.initial_state_sine();
    x[StateLayout::VLPOUT] = 0.01; // Fd = 2.1 N → Kf·Klc·2.1 = 2.1e−6 m < 1e−4 m
    let out = over.outputs(0.0, &x).unwrap();
    assert!(out.spool_m > 0.0 && out.spool_m < 1e-4);
    assert_eq!(out.flow_y_m3_per_s, 0.0);
    assert_eq!(out.flow_z_m3_per_s, 0.0);
    // Underlap 20 µm at null: all four edges open by 20 µm (Merritt); with Py = Pz = P
    // Qy = Csp U (S(Ps − P) − S(P − Pe)) and Qz = Csp U (S(P − Pe) − S(Ps − P)) = −Qy.
    let under = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions {
            spool_lap_m: -2e-5,
            ..HydraulicOptions::THESIS
        },
        RoadInput::flat(),
    );
    x = under.initial_state_sine();
    let out = under.outputs(0.0, &x).unwrap();
    let p = 4.915e6_f64;
    let qy = 3e-5 * 2e-5 * ((9.93e6 - p).sqrt() - (p - 0.1e6).sqrt());
    assert!((out.flow_y_m3_per_s - qy).abs() <= 1e-12 * qy.abs());
    assert!((out.flow_z_m3_per_s + qy).abs() <= 1e-12 * qy.abs());
    // The centred spool passes oil supply → chambers → return: Qs = 2 Csp U S(Ps − P),
    // Qr = 2 Csp U S(P − Pe) (the chambers fill until P reaches (Ps + Pe)/2).
    let supply = 2.0 * 3e-5 * 2e-5 * (9.93e6 - p).sqrt();
    let ret = 2.0 * 3e-5 * 2e-5 * (p - 0.1e6).sqrt();
    assert!((out.supply_flow_m3_per_s - supply).abs() <= 1e-12 * supply);
    assert!((out.return_flow_m3_per_s - ret).abs() <= 1e-12 * ret);
    assert!(out.hydraulic_power_w > 0.0);
}

#[test]
fn valve_lag_relaxes_the_spool_to_its_target() {
    let tau = 2e-3;
    let mut m = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions {
            valve_time_constant_s: tau,
            ..HydraulicOptions::THESIS
        },
        RoadInput::flat(),
    );
    let layout = m.state_layout();
    let i = layout.spool.unwrap();
    assert_eq!(layout.dimension, 9);
    assert_eq!(layout.name(i), "spool");
    let mut x = m.initial_state_sine();
    x[StateLayout::VLPOUT] = 0.01;
    x[i] = 1e-6;
    let target = 1e-4 * 0.01 * 2.1 * 0.01 / 0.01; // Kf·Klpfilter·Vlpout
    let mut dxdt = vec![0.0; 9];
    m.derivative(0.0, &x, &mut dxdt);
    assert!((dxdt[i] - (target - 1e-6) / tau).abs() <= 1e-12 * (target / tau));
    assert_eq!(m.outputs(0.0, &x).unwrap().spool_m, 1e-6);
}

#[test]
fn accumulator_cycle_is_a_triangle_about_the_mean() {
    let m = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions {
            supply: SupplyPressure::AccumulatorCycle,
            accumulator: AccumulatorCycle::THESIS,
            ..HydraulicOptions::THESIS
        },
        RoadInput::flat(),
    );
    let period = 7.3;
    let cases = [
        (0.0, 9.9e6),
        (0.25 * period, 9.3e6),
        (0.5 * period, 9.9e6),
        (0.75 * period, 10.5e6),
        (period, 9.9e6),
        (0.125 * period, 9.6e6),
        (3.0 * period + 0.75 * period, 10.5e6),
    ];
    for (t, p) in cases {
        assert!(
            (m.supply_pressure_pa(t) - p).abs() <= 1e-6,
            "t = {t}: {} vs {p}",
            m.supply_pressure_pa(t)
        );
    }
    let constant = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions::THESIS,
        RoadInput::flat(),
    );
    assert_eq!(constant.supply_pressure_pa(3.0), 9.93e6);
}

#[test]
fn coulomb_friction_is_a_smooth_tanh() {
    let fc = 5.0;
    let veps = 1e-3;
    let m = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions {
            coulomb_friction_n: fc,
            friction_velocity_scale_m_per_s: veps,
            ..HydraulicOptions::THESIS
        },
        RoadInput::flat(),
    );
    let mut x = m.initial_state_sine();
    for v in [-0.1, -1e-3, 0.0, 2e-4, 0.05] {
        x[StateLayout::X4] = v; // body moving up relative to the axle
        let out = m.outputs(0.0, &x).unwrap();
        let expected = -fc * (v / veps).tanh();
        assert!((out.friction_force_n - expected).abs() <= 1e-14);
        assert_eq!(out.actuator_force_n, out.fa_n + out.friction_force_n);
    }
}

#[test]
fn estimated_velocities_replace_the_true_ones() {
    let mut m = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions {
            velocity_estimation: VelocityEstimation::BandPass,
            velocity_filter: BandPassIntegrator::THESIS_MEASURED_GAIN,
            ..HydraulicOptions::THESIS
        },
        RoadInput::flat(),
    );
    let layout = m.state_layout();
    // The sub-optimal law uses x3 and x4 (x2'' is measured directly): two estimates.
    assert_eq!(layout.dimension, 12);
    let (ia, ib) = (
        layout.axle_velocity_filter.unwrap(),
        layout.body_velocity_filter.unwrap(),
    );
    let mut x = m.initial_state_sine();
    x[StateLayout::X3] = 0.2; // true velocities, not seen by the law
    x[StateLayout::X4] = -0.1;
    let f_true_zero = m.outputs(0.0, &x).unwrap().desired_force_n;
    assert_eq!(f_true_zero, 0.0);
    x[ia + 1] = 0.1;
    x[ib + 1] = 0.05;
    let out = m.outputs(0.0, &x).unwrap();
    let expected = 1.04 * (879.0 * 0.1 + (-2441.5) * 0.05);
    assert!((out.desired_force_n - expected).abs() <= 1e-12 * expected.abs());
    // q2' of each filter is the measured acceleration − α q2 − β q1.
    x[ia] = 0.01;
    let mut dxdt = vec![0.0; 12];
    m.derivative(0.0, &x, &mut dxdt);
    let out = m.outputs(0.0, &x).unwrap();
    let expected = out.axle_acceleration_m_per_s2 - 0.5 * 0.1 - 0.0625 * 0.01;
    assert!((dxdt[ia + 1] - expected).abs() <= 1e-12);
    assert_eq!(dxdt[ia], 0.1);
}

#[test]
fn integral_and_road_signals_enter_the_desired_force() {
    let law = DesiredForce {
        relative_displacement_gain: 100.0,
        tyre_deflection_gain: 200.0,
        body_to_road_gain: -300.0,
        axle_acceleration_gain: 5.0,
        relative_displacement_integral_gain: -7000.0,
        ..DesiredForce::ZERO
    };
    let mut m = HydraulicModel::new(
        actuator(3e-5, 1e-4),
        rig_vehicle(),
        law,
        HydraulicOptions::THESIS,
        RoadInput::step(0.01, 0.0).unwrap(),
    )
    .unwrap();
    let layout = m.state_layout();
    let i = layout.integral.unwrap();
    assert_eq!(layout.dimension, 9);
    let mut x = m.initial_state_sine();
    x[StateLayout::X1] = 0.002;
    x[StateLayout::X2] = -0.001;
    x[i] = 1e-4;
    let out = m.outputs(1.0, &x).unwrap();
    let x0 = 0.01;
    let v = rig_vehicle();
    let x1dd = (v.tyre_stiffness * (x0 - 0.002) - 0.0 - v.spring_stiffness * 0.003) / v.axle_mass;
    let expected =
        100.0 * 0.003 + 200.0 * (0.002 - x0) - 300.0 * (-0.001 - x0) + 5.0 * x1dd - 7000.0 * 1e-4;
    assert!((out.desired_force_n - expected).abs() <= 1e-12 * 10.0);
    let mut dxdt = vec![0.0; 9];
    m.derivative(1.0, &x, &mut dxdt);
    assert_eq!(dxdt[i], -0.001 - 0.002);
}

#[test]
fn check_state_reports_non_physical_states() {
    let mut m = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions::THESIS,
        RoadInput::flat(),
    );
    let mut x = m.initial_state_sine();
    assert!(m.check_state(0.0, &x).is_ok());
    // dy = Vy0/Ay = 0.175 m empties chamber y.
    x[StateLayout::X1] = 0.2;
    match m.check_state(0.0, &x) {
        Err(HydraulicError::ChamberVolume {
            chamber: 'y',
            volume_m3,
            relative_displacement_m,
        }) => {
            assert!(volume_m3 <= 0.0);
            assert_eq!(relative_displacement_m, 0.2);
        }
        other => panic!("{other:?}"),
    }
    // The derivative cannot return the error: it writes NaN pressure rates instead.
    let mut dxdt = vec![0.0; 8];
    m.derivative(0.0, &x, &mut dxdt);
    assert!(dxdt[0].is_nan() && dxdt[1].is_nan());
    assert!(m.outputs(0.0, &x).is_err());
    x[StateLayout::X1] = -0.2;
    assert!(matches!(
        m.check_state(0.0, &x),
        Err(HydraulicError::ChamberVolume { chamber: 'z', .. })
    ));
    x[StateLayout::X1] = 0.0;
    x[StateLayout::PZ] = -1.0;
    assert!(matches!(
        m.check_state(0.0, &x),
        Err(HydraulicError::NegativePressure { chamber: 'z', pressure_pa }) if pressure_pa == -1.0
    ));
    x[StateLayout::PZ] = 1e6;
    x[StateLayout::X4] = f64::NAN;
    assert!(matches!(
        m.check_state(0.0, &x),
        Err(HydraulicError::NonFiniteState {
            index: 5,
            name: "x4",
            ..
        })
    ));
    assert!(matches!(
        m.check_state(0.0, &x[..7]),
        Err(HydraulicError::DimensionMismatch {
            expected: 8,
            found: 7,
            ..
        })
    ));
    assert!(matches!(
        m.check_state(f64::INFINITY, &m.initial_state_sine()),
        Err(HydraulicError::NonFiniteTime { .. })
    ));
    // A short slice never panics the derivative.
    let mut short = vec![0.0; 3];
    m.derivative(0.0, &x[..3], &mut short);
    assert!(short.iter().all(|v| v.is_nan()));
    assert!(m.initial_state_step(f64::NAN).is_err());
    // An offset that empties a chamber is refused.
    assert!(matches!(
        m.initial_state_step(0.3),
        Err(HydraulicError::ChamberVolume { .. }) | Err(HydraulicError::NegativePressure { .. })
    ));
}

fn key_of(result: Result<HydraulicModel, HydraulicError>) -> String {
    match result {
        Err(HydraulicError::Parameter(e)) => e.key,
        other => panic!("expected a parameter error, got {other:?}"),
    }
}

fn build(a: HydraulicActuator, o: HydraulicOptions) -> Result<HydraulicModel, HydraulicError> {
    HydraulicModel::new(
        a,
        rig_vehicle(),
        DesiredForce::from_actuator_law(&thesis_law()),
        o,
        RoadInput::flat(),
    )
}

#[test]
fn parameter_errors_name_the_hydraulic_key() {
    let a = actuator(3e-5, 1e-4);
    let t = HydraulicOptions::THESIS;
    let zero_volume = HydraulicActuator {
        chamber_volume_y: 0.0,
        ..a
    };
    assert_eq!(key_of(build(zero_volume, t)), "hydraulic.chamber_volume_y");
    let inverted = HydraulicActuator {
        return_pressure: 10e6,
        ..a
    };
    assert_eq!(key_of(build(inverted, t)), "hydraulic.return_pressure");
    let equal = HydraulicActuator {
        return_pressure: a.supply_pressure,
        ..a
    };
    assert_eq!(key_of(build(equal, t)), "hydraulic.return_pressure");
    let negative_beta = HydraulicActuator {
        bulk_modulus: -1.0,
        ..a
    };
    assert_eq!(key_of(build(negative_beta, t)), "hydraulic.bulk_modulus");
    let zero_csp = HydraulicActuator {
        flow_coefficient: 0.0,
        ..a
    };
    assert!(key_of(build(zero_csp, t)).starts_with("hydraulic."));

    let bad = |o: HydraulicOptions| key_of(build(a, o));
    assert_eq!(
        bad(HydraulicOptions {
            valve_time_constant_s: -1e-3,
            ..t
        }),
        "hydraulic.valve_time_constant"
    );
    assert_eq!(
        bad(HydraulicOptions {
            spool_lap_m: 1e-3,
            ..t
        }),
        "hydraulic.spool_lap"
    );
    assert_eq!(
        bad(HydraulicOptions {
            spool_lap_m: f64::NAN,
            ..t
        }),
        "hydraulic.spool_lap"
    );
    assert_eq!(
        bad(HydraulicOptions {
            drive_filter_cutoff_hz: Some(0.0),
            ..t
        }),
        "hydraulic.drive_filter_cutoff"
    );
    assert_eq!(
        bad(HydraulicOptions {
            velocity_estimation: VelocityEstimation::BandPass,
            velocity_filter: BandPassIntegrator {
                gain: 1.0,
                damping_rate_alpha: -0.5,
                beta: 0.0625,
            },
            ..t
        }),
        "hydraulic.velocity_filter_alpha"
    );
    assert_eq!(
        bad(HydraulicOptions {
            supply: SupplyPressure::AccumulatorCycle,
            accumulator: AccumulatorCycle {
                min_pa: 10e6,
                max_pa: 9e6,
                period_s: 7.3,
            },
            ..t
        }),
        "hydraulic.accumulator_max_pressure"
    );
    assert_eq!(
        bad(HydraulicOptions {
            supply: SupplyPressure::AccumulatorCycle,
            accumulator: AccumulatorCycle {
                min_pa: 0.05e6,
                max_pa: 9e6,
                period_s: 7.3,
            },
            ..t
        }),
        "hydraulic.accumulator_min_pressure"
    );
    assert_eq!(
        bad(HydraulicOptions {
            supply: SupplyPressure::AccumulatorCycle,
            accumulator: AccumulatorCycle {
                min_pa: 9e6,
                max_pa: 10e6,
                period_s: 0.0,
            },
            ..t
        }),
        "hydraulic.accumulator_period"
    );
    assert_eq!(
        bad(HydraulicOptions {
            drive_limit_m: Some(-1.0),
            ..t
        }),
        "hydraulic.drive_limit"
    );
    assert_eq!(
        bad(HydraulicOptions {
            coulomb_friction_n: -5.0,
            ..t
        }),
        "hydraulic.coulomb_friction"
    );
    assert_eq!(
        bad(HydraulicOptions {
            friction_velocity_scale_m_per_s: 0.0,
            ..t
        }),
        "hydraulic.friction_velocity_scale"
    );
    assert_eq!(
        bad(HydraulicOptions {
            flow_smoothing_pressure_pa: f64::INFINITY,
            ..t
        }),
        "hydraulic.flow_smoothing_pressure"
    );
    // The message carries the value and the unit.
    let err = build(
        a,
        HydraulicOptions {
            coulomb_friction_n: -5.0,
            ..t
        },
    )
    .unwrap_err();
    let text = err.to_string();
    assert!(text.contains("-5") && text.contains(" N "), "{text}");

    // The desired force and the vehicle.
    let nan_law = DesiredForce {
        body_velocity_gain: f64::NAN,
        ..DesiredForce::ZERO
    };
    let err = HydraulicModel::new(a, rig_vehicle(), nan_law, t, RoadInput::flat());
    assert_eq!(key_of(err), "hydraulic.law.body_velocity_gain");
    let mut v = rig_vehicle();
    v.body_mass = 0.0;
    let err = HydraulicModel::new(a, v, DesiredForce::ZERO, t, RoadInput::flat());
    assert_eq!(key_of(err), "vehicle.body_mass");

    // The caller's prefix is used.
    let err = HydraulicModel::with_prefixes(
        zero_volume,
        rig_vehicle(),
        DesiredForce::ZERO,
        t,
        RoadInput::flat(),
        "rig",
        "car",
    );
    assert_eq!(key_of(err), "rig.chamber_volume_y");
    assert_eq!(
        HydraulicOptions {
            valve_time_constant_s: f64::NAN,
            ..t
        }
        .validate("x")
        .unwrap_err()
        .key,
        "x.valve_time_constant"
    );
    assert!(HydraulicOptions::THESIS.validate("hydraulic").is_ok());
    assert_eq!(HydraulicOptions::default(), HydraulicOptions::THESIS);
}

#[test]
fn road_inputs() {
    let sine = RoadInput::sine(0.0041, 2.0).unwrap();
    let t = 0.1;
    let w = 2.0 * PI * 2.0;
    assert!((sine.displacement_m(t) - 0.0041 * (w * t).sin()).abs() <= 1e-18);
    assert!((sine.velocity_m_per_s(t) - 0.0041 * w * (w * t).cos()).abs() <= 1e-16);
    assert_eq!(sine.frequency_hz(), Some(2.0));
    assert_eq!(sine.next_breakpoint_after(0.0), None);

    let step = RoadInput::step(0.01, 0.5).unwrap();
    assert_eq!(step.displacement_m(0.4999), 0.0);
    assert_eq!(step.displacement_m(0.5), 0.01);
    assert_eq!(step.velocity_m_per_s(0.7), 0.0);
    assert_eq!(step.next_breakpoint_after(0.0), Some(0.5));
    assert_eq!(step.next_breakpoint_after(0.5), None);

    let profile = RoadInput::sampled(1.0, 0.1, vec![0.0, 0.01, -0.01, 0.02]).unwrap();
    assert_eq!(profile.displacement_m(0.0), 0.0);
    assert!((profile.displacement_m(1.05) - 0.005).abs() <= 1e-15);
    assert!((profile.displacement_m(1.15) - 0.0).abs() <= 1e-15);
    assert!((profile.displacement_m(1.25) - 0.005).abs() <= 1e-15);
    assert_eq!(profile.displacement_m(5.0), 0.02);
    assert!((profile.velocity_m_per_s(1.12) - (-0.2)).abs() <= 1e-12);
    assert_eq!(profile.velocity_m_per_s(0.5), 0.0);
    assert_eq!(profile.velocity_m_per_s(2.0), 0.0);
    assert_eq!(profile.next_breakpoint_after(0.0), Some(1.0));
    let next = profile.next_breakpoint_after(1.0).unwrap();
    assert!((next - 1.1).abs() <= 1e-12);
    let next = profile.next_breakpoint_after(1.1).unwrap();
    assert!((next - 1.2).abs() <= 1e-12, "{next}");
    assert_eq!(profile.next_breakpoint_after(1.3), None);
    let single = RoadInput::sampled(0.0, 1.0, vec![0.3]).unwrap();
    assert_eq!(single.displacement_m(7.0), 0.3);

    assert!(RoadInput::flat().displacement_m(f64::NAN).is_nan());
    assert!(profile.displacement_m(f64::NAN).is_nan());
    assert!(step.displacement_m(f64::INFINITY).is_nan());
    for bad in [
        RoadInput::sine(f64::NAN, 1.0),
        RoadInput::sine(0.01, -1.0),
        RoadInput::step(0.01, f64::NAN),
        RoadInput::sampled(0.0, 0.0, vec![0.0]),
        RoadInput::sampled(0.0, 0.1, vec![]),
        RoadInput::sampled(0.0, 0.1, vec![0.0, f64::NAN]),
    ] {
        assert!(
            matches!(bad, Err(HydraulicError::InvalidRoad { .. })),
            "{bad:?}"
        );
    }
}

#[test]
fn outputs_report_power_and_forces() {
    let m = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions::THESIS,
        RoadInput::sine(0.0041, 3.0).unwrap(),
    );
    let mut rng = Rng::new(0x5eed_0004);
    for _ in 0..50 {
        let x = random_state(&mut rng, &m.state_layout(), 1e-3);
        let t = rng.uniform_in(0.0, 1.0);
        let out = m.outputs(t, &x).unwrap();
        let fa = x[0] * 0.285e-3 - x[1] * 0.285e-3;
        assert!((out.fa_n - fa).abs() <= 1e-12 * 3000.0);
        assert_eq!(
            out.hydraulic_power_w,
            out.supply_pressure_pa * out.supply_flow_m3_per_s - 0.1e6 * out.return_flow_m3_per_s
        );
        assert_eq!(
            out.mechanical_power_w,
            out.actuator_force_n * (x[StateLayout::X4] - x[StateLayout::X3])
        );
        assert_eq!(out.road_displacement_m, 0.0041 * (2.0 * PI * 3.0 * t).sin());
        assert_eq!(out.time_s, t);
    }
}
