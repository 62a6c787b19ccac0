//! `suspension force-loop`: the force loop of the hydraulic actuator linearised at null
//! (docs/model.md section 3.6): flow gain, hydraulic stiffness, the equivalent series damper
//! c_eq against the body's critical damping (the lock-up diagnosis), the force bandwidth,
//! and the gain increase that brings c_eq to a chosen fraction of critical damping.
//!
//! Every number comes from `suspension::hydraulic::force_loop_diagnosis`; this module
//! formats.

use crate::tables::mode_rows;
use crate::tables::MODE_COLUMNS;
use crate::tables::MODE_UNITS;

use suspension::analysis::actuator::desired_force;
use suspension::analysis::hydraulic_runs::rest_stability;
use suspension::hydraulic::{force_loop_diagnosis, RestStability};

use crate::cli::ForceLoopArgs;
use crate::config::load;
use crate::config::Config;
use crate::controllers::{design_report, parse_controller};
use crate::error::CliError;
use crate::error::{analysis_error, hydraulic_error};
use crate::model::force_loop::{force_loop_json, Diagnosis};
use crate::output::{fmt_shortest, fmt_sig, json_text};
use crate::stderr::{undamped_at_rest, unstable_at_rest};
use crate::tables::table;

use suspension::lqr::thesis::SERVO_GAIN_INCREASE_FACTOR as THESIS_GAIN_FACTOR;

/// Run `suspension force-loop` and return the text to print.
pub fn run(args: &ForceLoopArgs) -> Result<String, CliError> {
    let config = load(&args.config)?;
    let controller = parse_controller(&args.controller, "--controller", true)?;
    if !(args.fraction.is_finite() && args.fraction > 0.0) {
        return Err(CliError::input(format!(
            "--fraction {} is not accepted: a finite fraction > 0 of the body's critical damping",
            fmt_shortest(args.fraction)
        ))
        .with_hint("for example --fraction 0.1 (c_eq at a tenth of critical damping)"));
    }
    let report = design_report(&config)?;
    let study = config.study();
    let law = desired_force(controller, study, &report).map_err(|e| analysis_error(&config, &e))?;
    let gamma = law.loop_factor(&study.vehicle);
    let rest = rest_stability(study, law).map_err(|e| analysis_error(&config, &e).message);
    let loop_ = force_loop_diagnosis(&study.actuator, &study.vehicle, gamma)
        .map_err(|e| hydraulic_error(&config, &e))?;
    let gain_factor = loop_
        .gain_factor_to_reach(args.fraction)
        .map_err(|e| hydraulic_error(&config, &e))?;
    let d = Diagnosis {
        controller,
        loop_,
        servo_gain: study.actuator.servo_gain(),
        flow_coefficient: study.actuator.flow_coefficient,
        fraction: args.fraction,
        gain_factor,
        damping_at_thesis_factor: loop_.equivalent_damping_at_gain_factor(THESIS_GAIN_FACTOR),
        rest,
    };
    Ok(if args.json {
        json_text(&force_loop_json(&d)?)
    } else {
        report_text(&config, &d)
    })
}

fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or(String::new(), |c| c.to_uppercase().chain(chars).collect())
}

fn rest_text(rest: &RestStability) -> String {
    let mut out = format!(
        "\nThe whole closed loop at rest: the model with its configured options linearised at null ({} states), least damped first:\n",
        rest.linearisation.eigenvalues.len()
    );
    let header = vec![
        MODE_COLUMNS.iter().map(|c| c.to_string()).collect(),
        MODE_UNITS.iter().map(|c| c.to_string()).collect(),
    ];
    let rows = mode_rows(rest);
    out.push_str(&table(&header, &rows, &[0, 5], "  "));
    if let Some(line) = unstable_at_rest(rest) {
        out.push_str(&format!(
            "\n{}. A lag in the error path (hydraulic.drive_filter_cutoff, hydraulic.valve_time_constant) can turn the loop's damping of the hydraulic mode negative; piston leakage (hydraulic.leakage) damps it.\n",
            capitalised(&line)
        ));
    } else if let Some(line) = undamped_at_rest(rest) {
        out.push_str(&format!("\nNo mode grows, but {line}.\n"));
    } else {
        let least = rest
            .least_damped()
            .map(|m| {
                format!(
                    " The least damped mode: {} Hz with damping ratio {}.",
                    fmt_sig(m.natural_frequency_hz, 4),
                    fmt_sig(m.damping_ratio, 3)
                )
            })
            .unwrap_or_default();
        let neutral = rest.modes.iter().filter(|m| m.neutral).count();
        let neutral_note = if neutral > 0 {
            format!(
                " {neutral} neutral real mode{} (|Re λ| ≤ {} /s; with a closed, leak-free valve the mean chamber pressure neither grows nor decays).",
                if neutral == 1 { "" } else { "s" },
                fmt_sig(rest.rounding_per_s, 2)
            )
        } else {
            String::new()
        };
        out.push_str(&format!(
            "\nStable at rest: no mode grows.{least}{neutral_note}\n"
        ));
    }
    out
}

fn report_text(config: &Config, d: &Diagnosis) -> String {
    let l = &d.loop_;
    let study = config.study();
    let mut out = format!(
        "Force loop of the hydraulic actuator linearised at null (docs/model.md section 3.6, thesis section 5.4; configuration: {}).\n",
        config.describe_sources()
    );
    out.push_str(&format!(
        "Loop factor γ = 1 − g_a2/M2 + g_a1/M1 = {} (dimensionless), from the acceleration feedback of the {} controller.\n\n",
        fmt_sig(l.loop_factor_gamma, 5),
        d.controller.name()
    ));
    let row = |quantity: &str, symbol: &str, unit: &str, value: f64| {
        vec![
            quantity.to_string(),
            symbol.to_string(),
            unit.to_string(),
            fmt_sig(value, 5),
        ]
    };
    let rows = vec![
        row("piston area (Ay + Az)/2", "A", "m²", l.piston_area_m2),
        row(
            "total chamber volume Vy0 + Vz0",
            "Vt",
            "m³",
            l.total_volume_m3,
        ),
        row(
            "root of the edge drop at null, sqrt((Ps − Pe)/2)",
            "d",
            "√Pa",
            l.valve_drop_root_sqrt_pa,
        ),
        row("servo gain Csp·Kf", "Csp·Kf", "m³/(s·V·√Pa)", d.servo_gain),
        row("flow gain at null Csp·d", "Kq", "m²/s", l.flow_gain_kq),
        row(
            "flow–pressure coefficient (leakage)",
            "Kce",
            "m³/s/Pa",
            l.flow_pressure_coefficient_kce,
        ),
        row(
            "force-loop flow gain Kq·Kf·Klc",
            "",
            "m³/s/N",
            l.loop_flow_gain_m3_per_s_per_n,
        ),
        row(
            "hydraulic stiffness β (Ay²/Vy0 + Az²/Vz0)",
            "k_h",
            "N/m",
            l.hydraulic_stiffness_n_per_m,
        ),
        row(
            "hydraulic frequency with the body, sqrt(k_h/M2)/2π",
            "",
            "Hz",
            l.hydraulic_natural_frequency_body_hz,
        ),
        row(
            "hydraulic frequency with the axle, sqrt(k_h/M1)/2π",
            "",
            "Hz",
            l.hydraulic_natural_frequency_axle_hz,
        ),
        row(
            "relative hydraulic mode, sqrt(k_h (1/M1 + 1/M2))/2π",
            "",
            "Hz",
            l.hydraulic_natural_frequency_relative_hz,
        ),
        row(
            "equivalent series damping A²/(Kce + γ A Kq Kf Klc)",
            "c_eq",
            "N·s/m",
            l.equivalent_damping_n_s_per_m,
        ),
        row(
            "body critical damping 2 sqrt(ks M2)",
            "c_crit",
            "N·s/m",
            l.body_critical_damping_n_s_per_m,
        ),
        row(
            "c_eq / c_crit",
            "",
            "dimensionless",
            l.damping_ratio_to_critical,
        ),
        row(
            "force bandwidth, load blocked, k_h/c_eq/2π",
            "f_F",
            "Hz",
            l.force_bandwidth_hz,
        ),
        row(
            "force time constant, load blocked, c_eq/k_h",
            "τ_F",
            "s",
            l.force_time_constant_s,
        ),
    ];
    let header = vec![vec![
        "quantity".to_string(),
        "symbol".into(),
        "unit".into(),
        "value".into(),
    ]];
    out.push_str(&table(&header, &rows, &[0, 1, 2], "  "));
    let ratio = l.damping_ratio_to_critical;
    let verdict = if ratio >= 0.5 {
        "comparable to it, so the actuator acts as a stiff damper that locks the axle to the body (the thesis's lock-up, Figure 5.2)"
    } else if ratio >= 0.1 {
        "a large part of it: the lock-up is only partly cured"
    } else {
        "small against it: no lock-up"
    };
    out.push_str(&format!(
        "\nc_eq = {} × the body's critical damping: {verdict}.\n",
        fmt_sig(ratio, 3)
    ));
    out.push_str(&format!(
        "To bring c_eq to {} of critical ({} N·s/m), multiply the loop gain Csp·Kf by {}: Csp·Kf = {} (e.g. hydraulic.flow_coefficient = {} at hydraulic.spool_gain = {}).\n",
        fmt_shortest(d.fraction),
        fmt_sig(d.fraction * l.body_critical_damping_n_s_per_m, 4),
        fmt_sig(d.gain_factor, 4),
        fmt_sig(d.gain_factor * d.servo_gain, 3),
        fmt_sig(d.gain_factor * study.actuator.flow_coefficient, 3),
        fmt_shortest(study.actuator.spool_gain)
    ));
    out.push_str(&format!(
        "The thesis's {}-fold increase (Csp·Kf from 3e-9 to 150e-9 on the rig) gives c_eq = {} N·s/m, {} of critical.\n",
        fmt_shortest(THESIS_GAIN_FACTOR),
        fmt_sig(d.damping_at_thesis_factor, 4),
        fmt_sig(l.damping_ratio_at_gain_factor(THESIS_GAIN_FACTOR), 3)
    ));
    match &d.rest {
        Ok(rest) => out.push_str(&rest_text(rest)),
        Err(e) => out.push_str(&format!(
            "\nThe whole closed loop at rest could not be linearised: {e}\n"
        )),
    }
    out
}
