//! `suspension design`: every LQR design of the study, as a table beside the thesis's
//! printed values, or as one JSON object.
//!
//! Everything shown is computed by `suspension::lqr::design`; this module only formats.

use crate::error::design_error;

use serde_json::{json, Value};
use suspension::lqr::{
    design, ActuatorForceLaw, ClosedLoopPole, DesignError, DesignReport, FiveSignalLaw,
    PhysicalSignalLaw,
};
use suspension::params::Study;
use suspension::riccati::CareSolution;

use crate::cli::DesignArgs;
use crate::config::load;
use crate::config::Config;
use crate::error::CliError;
use crate::output::{fmt_shortest, fmt_sig, json_text, matrix_json, num, vector_json};

/// Run `suspension design` and return the text to print.
pub fn run(args: &DesignArgs) -> Result<String, CliError> {
    let config = load(&args.config)?;
    let report = design(config.study()).map_err(|e| design_error(&config, &e))?;
    Ok(if args.json {
        json_text(&report_json(&config, &report))
    } else {
        report_text(&config, &report)
    })
}

// ----------------------------------------------------------------------------------- JSON

fn pole_json(p: &ClosedLoopPole) -> Value {
    json!({
        "re": num(p.re),
        "im": num(p.im),
        "natural_frequency_rad_per_s": num(p.natural_frequency_rad_per_s),
        "natural_frequency_hz": num(p.natural_frequency_hz()),
        "damping_ratio": num(p.damping_ratio),
    })
}

fn poles_json(poles: &[ClosedLoopPole]) -> Value {
    Value::Array(poles.iter().map(pole_json).collect())
}

fn riccati_json(s: &CareSolution) -> Value {
    let d = &s.diagnostics;
    json!({
        "relative_residual": num(d.relative_residual),
        "symmetry_error": num(d.symmetry_error),
        "iterations": d.iterations,
        "refinement_steps": d.refinement_steps,
        "p": matrix_json(&s.x),
    })
}

fn actuator_json(a: &ActuatorForceLaw) -> Value {
    json!({
        "axle_velocity_gain": num(a.axle_velocity_gain),
        "body_velocity_gain": num(a.body_velocity_gain),
        "body_acceleration_gain": num(a.body_acceleration_gain),
        "axle_acceleration_gain": num(a.axle_acceleration_gain),
    })
}

fn five_signal_json(law: &FiveSignalLaw) -> Value {
    let c = &law.coefficients;
    json!({
        "ks": num(c.spring_stiffness),
        "ka": num(c.body_acceleration_gain),
        "kb": num(c.axle_acceleration_gain),
        "kd": num(c.relative_velocity_gain),
        "kv": num(c.axle_velocity_gain),
        "loop_factor": num(law.loop_factor),
        "actuator": actuator_json(&law.actuator),
        "equivalent_gain": vector_json(&law.equivalent_gain),
        "poles": poles_json(&law.closed_loop_poles),
        "performance_index": num(law.performance_index),
        "optimal_performance_index": num(law.optimal_performance_index),
        "increase_percent": num(law.increase_percent),
    })
}

fn physical_law_json(law: &PhysicalSignalLaw) -> Value {
    json!({
        "c": vector_json(&law.coefficients),
        "loop_factor": num(law.loop_factor),
        "equivalent_gain": vector_json(&law.equivalent_gain),
        "actuator_relative_displacement_coefficient":
            num(law.actuator_relative_displacement_coefficient),
        "poles": poles_json(&law.closed_loop_poles),
        "performance_index": num(law.performance_index),
        "optimal_performance_index": num(law.optimal_performance_index),
        "increase_percent": num(law.increase_percent),
    })
}

fn error_json(e: &DesignError) -> Value {
    json!({ "error": e.to_string() })
}

/// The whole report as one JSON object (SI units, see the README for each field).
pub fn report_json(config: &Config, r: &DesignReport) -> Value {
    let v = &r.vehicle;
    let s = &r.standard;
    let t = &r.thesis;
    let sub = &r.sub_optimal;
    let sc = &sub.coefficients;
    let five = &r.five_signal.optimal;
    let fs = &r.frequency_shaped.optimal;
    let settings = &fs.settings;
    let mut five_json = five_signal_json(five);
    if let Value::Object(map) = &mut five_json {
        map.insert(
            "with_thesis_kb".into(),
            match &r.five_signal.with_thesis_axle_acceleration_gain {
                Ok(law) => five_signal_json(law),
                Err(e) => error_json(e),
            },
        );
        map.insert(
            "thesis".into(),
            json!({
                "ka_printed": t.five_signal_body_acceleration_gain_printed,
                "kb": num(t.five_signal_axle_acceleration_gain),
                "kd": num(t.five_signal_relative_velocity_gain),
                "kv": num(t.five_signal_axle_velocity_gain),
            }),
        );
    }
    json!({
        "configuration": {
            "sources": config.describe_sources(),
            "preset": config.preset,
            "file": config.file,
            "set": config.sets,
            "is_thesis_rig": *config.study() == Study::THESIS_RIG,
        },
        "vehicle": {
            "axle_mass": num(v.axle_mass),
            "body_mass": num(v.body_mass),
            "tyre_stiffness": num(v.tyre_stiffness),
            "spring_stiffness": num(v.spring_stiffness),
            "wheel_hop_angular_frequency": num(v.wheel_hop_angular_frequency()),
            "wheel_hop_frequency_hz":
                num(v.wheel_hop_angular_frequency() / (2.0 * std::f64::consts::PI)),
        },
        "lqr": {
            "weights": {
                "q1": num(s.weights.road_holding),
                "q2": num(s.weights.suspension_travel),
                "r": num(s.weights.control),
            },
            "k": vector_json(&s.gain),
            "poles": poles_json(&s.closed_loop_poles),
            "performance_index": num(s.performance_index),
            "initial_state": vector_json(&s.initial_state),
            "riccati": riccati_json(&s.riccati),
            "thesis": { "k": vector_json(&t.standard_gain) },
        },
        "sub_optimal": {
            "ks": num(sc.spring_stiffness),
            "ka": num(sc.body_acceleration_gain),
            "kd": num(sc.relative_velocity_gain),
            "kv": num(sc.body_velocity_gain),
            "loop_factor": num(sub.loop_factor),
            "actuator": actuator_json(&sub.actuator),
            "equivalent_gain": vector_json(&sub.equivalent_gain),
            "poles": poles_json(&sub.closed_loop_poles),
            "performance_index": num(sub.performance_index),
            "optimal_performance_index": num(sub.optimal_performance_index),
            "increase_percent": num(sub.increase_percent),
            "thesis": {
                "ks": num(t.spring_stiffness),
                "ka": num(t.sub_optimal_body_acceleration_gain),
                "kd": num(t.sub_optimal_relative_velocity_gain),
                "kv": num(t.sub_optimal_body_velocity_gain),
                "actuator_body_velocity_gain": num(t.sub_optimal_actuator_body_velocity_gain),
            },
        },
        "five_signal": five_json,
        "frequency_shaped": {
            "settings": {
                "kp": num(settings.filter.proportional),
                "ki": num(settings.filter.integral),
                "kd": num(settings.filter.derivative),
                "q1": num(settings.road_holding),
                "q2": num(settings.suspension_travel),
                "q3": num(settings.filtered_travel),
                "r": num(settings.control),
            },
            "k": vector_json(&fs.gain),
            "c": vector_json(&fs.coefficients),
            "phi": num(fs.phi),
            "actuator_relative_displacement_coefficient":
                num(fs.actuator_relative_displacement_coefficient),
            "filter_output_vector": vector_json(&fs.filter_output_vector),
            "poles": poles_json(&fs.closed_loop_poles),
            "performance_index": num(fs.performance_index),
            "initial_state": vector_json(&fs.initial_state),
            "riccati": riccati_json(&fs.riccati),
            "thesis_printed": match &r.frequency_shaped.thesis_printed {
                Ok(law) => physical_law_json(law),
                Err(e) => error_json(e),
            },
            "thesis": {
                "k": vector_json(&t.frequency_shaped_gain),
                "c": vector_json(&t.frequency_shaped_coefficients),
                "r": num(t.frequency_shaped_control_weight),
            },
        },
        "errata": t.errata.iter().map(|e| json!({
            "id": e.id,
            "equations": e.equations,
            "summary": e.summary,
            "explanation": e.explanation,
        })).collect::<Vec<_>>(),
    })
}

// ---------------------------------------------------------------------------------- Table

/// Poles with conjugate pairs written once, `re ± im j`.
fn fmt_pole_list(poles: &[ClosedLoopPole], digits: usize) -> String {
    let mut parts = Vec::new();
    let mut i = 0;
    while i < poles.len() {
        let p = poles[i];
        let pair = poles
            .get(i + 1)
            .is_some_and(|q| p.im > 0.0 && q.re == p.re && q.im == -p.im);
        if pair {
            parts.push(format!(
                "{} ± {}j",
                fmt_sig(p.re, digits),
                fmt_sig(p.im, digits)
            ));
            i += 2;
        } else if p.im == 0.0 {
            parts.push(fmt_sig(p.re, digits));
            i += 1;
        } else {
            let sign = if p.im < 0.0 { '-' } else { '+' };
            parts.push(format!(
                "{} {sign} {}j",
                fmt_sig(p.re, digits),
                fmt_sig(p.im.abs(), digits)
            ));
            i += 1;
        }
    }
    parts.join(", ")
}

/// A table with columns quantity, unit, computed, thesis, note.
struct Table {
    rows: Vec<[String; 5]>,
}

impl Table {
    fn new() -> Self {
        Self {
            rows: vec![[
                "quantity".into(),
                "unit".into(),
                "computed".into(),
                "thesis".into(),
                "note".into(),
            ]],
        }
    }

    fn row(&mut self, quantity: &str, unit: &str, computed: String, thesis: String, note: &str) {
        self.rows.push([
            quantity.to_string(),
            unit.to_string(),
            computed,
            thesis,
            note.to_string(),
        ]);
    }

    fn render(&self, out: &mut String) {
        let mut widths = [0usize; 4];
        for row in &self.rows {
            for (w, cell) in widths.iter_mut().zip(row.iter()) {
                *w = (*w).max(cell.chars().count());
            }
        }
        for row in &self.rows {
            let mut line = String::from("  ");
            for (k, (w, cell)) in widths.iter().zip(row.iter()).enumerate() {
                let pad = w - cell.chars().count();
                if k >= 2 {
                    // Numbers right-aligned.
                    line.push_str(&" ".repeat(pad));
                    line.push_str(cell);
                } else {
                    line.push_str(cell);
                    line.push_str(&" ".repeat(pad));
                }
                line.push_str("  ");
            }
            line.push_str(&row[4]);
            out.push_str(line.trim_end());
            out.push('\n');
        }
    }
}

const DIGITS: usize = 6;

fn c(v: f64) -> String {
    fmt_sig(v, DIGITS)
}

fn printed(v: f64) -> String {
    // The thesis's printed values, as printed (shortest representation).
    fmt_shortest(v)
}

fn none() -> String {
    "—".to_string()
}

/// The readable report.
pub fn report_text(config: &Config, r: &DesignReport) -> String {
    let v = &r.vehicle;
    let s = &r.standard;
    let t = &r.thesis;
    let mut out = String::new();
    out.push_str(&format!(
        "LQR designs of the quarter car ({}).\n",
        config.describe_sources()
    ));
    if *config.study() != Study::THESIS_RIG {
        out.push_str(
            "Note: the configuration differs from the thesis rig; the thesis column is the thesis's rig.\n",
        );
    }
    out.push_str(&format!(
        "\nVehicle: M1 = {} kg, M2 = {} kg, λ = {} N/m, ks = {} N/m; wheel hop sqrt(λ/M1) = {} rad/s ({} Hz)\n",
        fmt_shortest(v.axle_mass),
        fmt_shortest(v.body_mass),
        fmt_shortest(v.tyre_stiffness),
        fmt_shortest(v.spring_stiffness),
        fmt_sig(v.wheel_hop_angular_frequency(), 5),
        fmt_sig(v.wheel_hop_angular_frequency() / (2.0 * std::f64::consts::PI), 4),
    ));

    // Standard LQR.
    out.push_str(&format!(
        "\nStandard LQR (thesis eq 2.12, 4.1–4.3): q1 = {} 1/m², q2 = {} 1/m², r = {} 1/N²; u = +K x̂, x̂ = [x1 − x0, x2 − x0, x3, x4]\n",
        fmt_shortest(s.weights.road_holding),
        fmt_shortest(s.weights.suspension_travel),
        fmt_shortest(s.weights.control),
    ));
    let mut table = Table::new();
    let labels = [
        ("k1 (on x1 − x0)", "N/m"),
        ("k2 (on x2 − x0)", "N/m"),
        ("k3 (on x3)", "N·s/m"),
        ("k4 (on x4)", "N·s/m"),
    ];
    for (i, (label, unit)) in labels.iter().enumerate() {
        let computed = s.gain.get(i).map_or_else(none, |g| c(*g));
        let thesis = t.standard_gain.get(i).map_or_else(none, |g| printed(*g));
        table.row(
            label,
            unit,
            computed,
            thesis,
            if i == 0 { "eq 4.3" } else { "" },
        );
    }
    table.row(
        "performance index J",
        "s",
        c(s.performance_index),
        none(),
        "x̂(0)ᵀ P x̂(0), unit road step, no ½",
    );
    table.row(
        "Riccati relative residual",
        "",
        format!("{:.2e}", s.riccati_relative_residual()),
        none(),
        "",
    );
    table.render(&mut out);
    out.push_str(&format!(
        "  closed-loop poles (rad/s): {}\n",
        fmt_pole_list(&s.closed_loop_poles, 5)
    ));

    // Sub-optimal law.
    let sub = &r.sub_optimal;
    let sc = &sub.coefficients;
    out.push_str(
        "\nSub-optimal law, no road signal (thesis eq 2.18, 4.4, 4.5): u = ks (x1 − x2) + kd (x3 − x4) + kv x4 + ka x2''\n",
    );
    let mut table = Table::new();
    table.row(
        "ks",
        "N/m",
        c(sc.spring_stiffness),
        printed(t.spring_stiffness),
        "chosen",
    );
    table.row(
        "ka",
        "kg",
        c(sc.body_acceleration_gain),
        printed(t.sub_optimal_body_acceleration_gain),
        "",
    );
    table.row(
        "kd",
        "N·s/m",
        c(sc.relative_velocity_gain),
        printed(t.sub_optimal_relative_velocity_gain),
        "",
    );
    table.row(
        "kv",
        "N·s/m",
        c(sc.body_velocity_gain),
        printed(t.sub_optimal_body_velocity_gain),
        "",
    );
    table.row(
        "actuator body-velocity gain kv − kd",
        "N·s/m",
        c(sub.actuator.body_velocity_gain),
        printed(t.sub_optimal_actuator_body_velocity_gain),
        "eq 4.5, springs supply ks",
    );
    table.row("loop factor 1 − ka/M2", "", c(sub.loop_factor), none(), "");
    table.row(
        "performance index J",
        "s",
        c(sub.performance_index),
        none(),
        "",
    );
    table.row(
        "increase over the optimum",
        "%",
        fmt_sig(sub.increase_percent, 4),
        none(),
        "",
    );
    table.render(&mut out);
    out.push_str(&format!(
        "  closed-loop poles (rad/s): {}\n",
        fmt_pole_list(&sub.closed_loop_poles, 5)
    ));

    // Five-signal law.
    let five = &r.five_signal.optimal;
    let fc = &five.coefficients;
    out.push_str(
        "\nFive-signal optimal law (thesis eq 2.22–2.25, 4.7): u = ks (x1 − x2) + kd (x3 − x4) + kv x3 + ka x2'' + kb x1''\n",
    );
    let mut table = Table::new();
    table.row(
        "ks",
        "N/m",
        c(fc.spring_stiffness),
        printed(t.spring_stiffness),
        "chosen",
    );
    table.row(
        "ka",
        "kg",
        c(fc.body_acceleration_gain),
        t.five_signal_body_acceleration_gain_printed.to_string(),
        "last digit lost in the OCR",
    );
    table.row(
        "kb",
        "kg",
        c(fc.axle_acceleration_gain),
        printed(t.five_signal_axle_acceleration_gain),
        "erratum five-signal-kb",
    );
    table.row(
        "kd",
        "N·s/m",
        c(fc.relative_velocity_gain),
        printed(t.five_signal_relative_velocity_gain),
        "",
    );
    table.row(
        "kv",
        "N·s/m",
        c(fc.axle_velocity_gain),
        printed(t.five_signal_axle_velocity_gain),
        "",
    );
    table.row(
        "loop factor 1 − ka/M2 + kb/M1",
        "",
        c(five.loop_factor),
        none(),
        "",
    );
    table.row(
        "performance index J",
        "s",
        c(five.performance_index),
        none(),
        "",
    );
    table.row(
        "increase over the optimum",
        "%",
        fmt_sig(five.increase_percent, 4),
        none(),
        "",
    );
    table.render(&mut out);
    out.push_str(&format!(
        "  closed-loop poles (rad/s): {}\n",
        fmt_pole_list(&five.closed_loop_poles, 5)
    ));
    match &r.five_signal.with_thesis_axle_acceleration_gain {
        Ok(law) => out.push_str(&format!(
            "  with the thesis's kb = {} kg: J = {} s, {} % above the optimum\n",
            printed(law.coefficients.axle_acceleration_gain),
            c(law.performance_index),
            fmt_sig(law.increase_percent, 4)
        )),
        Err(e) => out.push_str(&format!("  with the thesis's kb: not evaluated ({e})\n")),
    }

    // Frequency-shaped LQR.
    let fs = &r.frequency_shaped.optimal;
    let st = &fs.settings;
    out.push_str(&format!(
        "\nFrequency-shaped LQR (thesis eq 2.39, 4.8–4.10): filter ({} s² + {} s + {})/s, q1 = {}, q2 = {}, q3 = {} 1/m², R = {} 1/N²\n",
        fmt_shortest(st.filter.derivative),
        fmt_shortest(st.filter.proportional),
        fmt_shortest(st.filter.integral),
        fmt_shortest(st.road_holding),
        fmt_shortest(st.suspension_travel),
        fmt_shortest(st.filtered_travel),
        fmt_shortest(st.control),
    ));
    let mut table = Table::new();
    let k_labels = [
        ("K1 (on x1 − x0)", "N/m"),
        ("K2 (on x2 − x0)", "N/m"),
        ("K3 (on x3)", "N·s/m"),
        ("K4 (on x4)", "N·s/m"),
        ("K5 (on ∫(x2 − x1) dt)", "N/(m·s)"),
    ];
    for (i, (label, unit)) in k_labels.iter().enumerate() {
        table.row(
            label,
            unit,
            fs.gain.get(i).map_or_else(none, |g| c(*g)),
            t.frequency_shaped_gain
                .get(i)
                .map_or_else(none, |g| printed(*g)),
            if i == 0 {
                "erratum frequency-shaped-gain"
            } else {
                ""
            },
        );
    }
    let c_labels = [
        ("C1 (on x1'')", "kg"),
        ("C2 (on x2 − x1)", "N/m"),
        ("C3 (on x3)", "N·s/m"),
        ("C4 (on x4 − x3)", "N·s/m"),
        ("C5 (on ∫(x2 − x1) dt)", "N/(m·s)"),
    ];
    for (i, (label, unit)) in c_labels.iter().enumerate() {
        table.row(
            label,
            unit,
            fs.coefficients.get(i).map_or_else(none, |g| c(*g)),
            t.frequency_shaped_coefficients
                .get(i)
                .map_or_else(none, |g| printed(*g)),
            if i == 0 {
                "erratum frequency-shaped-coefficients"
            } else {
                ""
            },
        );
    }
    table.row(
        "actuator (x2 − x1) coefficient C2 + ks",
        "N/m",
        c(fs.actuator_relative_displacement_coefficient),
        none(),
        "erratum frequency-shaped-whole-force",
    );
    table.row("φ = λ + K1 + K2", "N/m", c(fs.phi), none(), "");
    table.row(
        "performance index J",
        "s",
        c(fs.performance_index),
        none(),
        "eq 2.39 cost, unit road step",
    );
    table.row(
        "Riccati relative residual",
        "",
        format!("{:.2e}", fs.riccati_relative_residual()),
        none(),
        "",
    );
    table.render(&mut out);
    out.push_str(&format!(
        "  closed-loop poles (rad/s): {}\n",
        fmt_pole_list(&fs.closed_loop_poles, 5)
    ));
    match &r.frequency_shaped.thesis_printed {
        Ok(law) => out.push_str(&format!(
            "  the thesis's printed law (eq 4.10): poles {}; J = {} s, {} % above the optimum\n",
            fmt_pole_list(&law.closed_loop_poles, 4),
            c(law.performance_index),
            fmt_sig(law.increase_percent, 4)
        )),
        Err(e) => out.push_str(&format!(
            "  the thesis's printed law (eq 4.10): not evaluated ({e})\n"
        )),
    }

    // Errata.
    if !t.errata.is_empty() {
        out.push_str("\nErrata of the printed thesis:\n");
        for e in t.errata {
            out.push_str(&format!("  {} ({}): {}\n", e.id, e.equations, e.summary));
        }
    }
    out
}
