//! `suspension design` on a half or full car: the centralised LQR of the whole vehicle
//! (its gain with named rows and columns, and its measured-signal form) and every law of
//! [`suspension::vehicle::design::design_model`], scored, as a table or one JSON object.

use suspension::lqr::ClosedLoopPole;
use suspension::vehicle::design::{design_model, CarDesign};
use suspension::vehicle::model::CarModel;
use suspension::DMatrix;

use crate::cli::DesignArgs;
use crate::config::Config;
use crate::error::{design_error, CliError};
use crate::model::car::car_design_json;
use crate::output::{fmt_shortest, fmt_sig, json_text};
use crate::tables::table;

/// Run `suspension design` for the configuration's half or full car.
pub fn run(config: &Config, args: &DesignArgs, model: &CarModel) -> Result<String, CliError> {
    let design = design_model(config.study(), model).map_err(|e| design_error(config, &e))?;
    Ok(if args.json {
        json_text(&car_design_json(config, &design)?)
    } else {
        report_text(config, model, &design)
    })
}

/// The slowest and the fastest mode (smallest and largest natural frequency).
fn extreme_modes(poles: &[ClosedLoopPole]) -> Option<(ClosedLoopPole, ClosedLoopPole)> {
    let by_frequency = |a: &&ClosedLoopPole, b: &&ClosedLoopPole| {
        a.natural_frequency_rad_per_s
            .total_cmp(&b.natural_frequency_rad_per_s)
    };
    let slow = poles.iter().min_by(by_frequency)?;
    let fast = poles.iter().max_by(by_frequency)?;
    Some((*slow, *fast))
}

/// A gain matrix as a table with named rows and columns.
fn gain_table(rows: &[String], columns: &[String], m: &DMatrix<f64>) -> String {
    let mut header = vec![String::new()];
    header.extend(columns.iter().cloned());
    let body: Vec<Vec<String>> = rows
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let mut row = vec![name.clone()];
            row.extend((0..m.ncols()).map(|j| fmt_sig(m[(i, j)], 5)));
            row
        })
        .collect();
    table(&[header], &body, &[0], "  ")
}

/// The readable report.
fn report_text(config: &Config, model: &CarModel, d: &CarDesign) -> String {
    let study = config.study();
    let car = &study.car;
    let g = &car.geometry;
    let mut out = format!(
        "LQR designs of the {} car ({}): corners {}, {} states.\n",
        d.model,
        config.describe_sources(),
        d.corners.join(", "),
        model.states()
    );
    out.push_str(&format!(
        "Body: m_s = {} kg, I_θ = {} kg·m², I_φ = {} kg·m²; a = {} m, b = {} m (wheelbase {} m); tracks {} m (front), {} m (rear); seat at x = {} m, y = {} m.\n",
        fmt_shortest(car.body.mass),
        fmt_shortest(car.body.pitch_inertia),
        fmt_shortest(car.body.roll_inertia),
        fmt_shortest(g.front_axle_to_cg),
        fmt_shortest(g.rear_axle_to_cg),
        fmt_shortest(g.wheelbase()),
        fmt_shortest(g.front_track),
        fmt_shortest(g.rear_track),
        fmt_shortest(g.seat_x),
        fmt_shortest(g.seat_y),
    ));
    if d.model == suspension::vehicle::VehicleModel::Half {
        out.push_str("The half car carries half the body mass and half the pitch inertia.\n");
    }
    let w = &study.weights;
    let aw = &car.acceleration_weights;
    // The body-acceleration terms only when weighted (the text is otherwise unchanged).
    let accelerations = if aw.is_none() {
        String::new()
    } else {
        let full = d.model == suspension::vehicle::VehicleModel::Full;
        format!(
            " + ∫ (w_z z̈² + w_θ θ̈²{}) dt with w_z = {} s⁴/m², w_θ = {} s⁴/rad²{} (body accelerations: a cross term between state and force)",
            if full { " + w_φ φ̈²" } else { "" },
            fmt_shortest(aw.heave),
            fmt_shortest(aw.pitch),
            if full {
                format!(", w_φ = {} s⁴/rad²", fmt_shortest(aw.roll))
            } else {
                String::new()
            },
        )
    };
    out.push_str(&format!(
        "Cost: J = ∫ Σ_i (q1 d_ti² + q2 d_si² + r u_i²) dt with q1 = {}, q2 = {}, r = {} 1/N²{}; scored for a 1 m road step under every wheel.\n\n",
        fmt_shortest(w.road_holding),
        fmt_shortest(w.suspension_travel),
        fmt_shortest(w.control),
        accelerations
    ));
    let header = vec![
        vec![
            "law".to_string(),
            "slowest mode".into(),
            String::new(),
            "fastest mode".into(),
            String::new(),
            "J".into(),
            "increase".into(),
            "signals".into(),
        ],
        vec![
            String::new(),
            "Hz".into(),
            "ζ".into(),
            "Hz".into(),
            "ζ".into(),
            "s".into(),
            "%".into(),
            String::new(),
        ],
    ];
    let mut notes = Vec::new();
    let rows: Vec<Vec<String>> = d
        .laws
        .iter()
        .map(|l| {
            let (slow, fast) = match extreme_modes(&l.closed_loop_poles) {
                Some((s, f)) => (
                    [
                        fmt_sig(s.natural_frequency_hz(), 4),
                        format!("{:.3}", s.damping_ratio),
                    ],
                    [
                        fmt_sig(f.natural_frequency_hz(), 4),
                        format!("{:.3}", f.damping_ratio),
                    ],
                ),
                None => (
                    ["—".to_string(), "—".to_string()],
                    ["—".to_string(), "—".to_string()],
                ),
            };
            if let Some(note) = &l.note {
                notes.push(format!("{}: {note}", l.controller));
            }
            vec![
                l.controller.name().to_string(),
                slow[0].clone(),
                slow[1].clone(),
                fast[0].clone(),
                fast[1].clone(),
                l.performance_index
                    .map_or("—".to_string(), |j| fmt_sig(j, 6)),
                l.increase_percent
                    .map_or("—".to_string(), |p| format!("{p:.2}")),
                l.signals.to_string(),
            ]
        })
        .collect();
    out.push_str(&table(&header, &rows, &[0, 7], "  "));
    for note in notes {
        out.push_str(&format!("  note: {note}\n"));
    }
    let c = &d.centralised;
    out.push_str(&format!(
        "\nCentralised LQR gain F (u = F x; rows the actuator forces in N, columns the states: N/m, N/rad, N·s/m, N·s/rad):\n{}",
        gain_table(&c.inputs, &c.states, &c.state_gain)
    ));
    out.push_str(&format!(
        "\nThe same law on the measured signals (tyre deflections and travels in m, velocities in m/s and rad/s; u = G d + K_v q̇):\n{}",
        gain_table(&c.inputs, &c.measured, &c.measured_gain)
    ));
    out.push_str(&format!(
        "\nRiccati relative residual {}; warp sensitivity |G ŵ|/|G| = {}{}.\n",
        fmt_sig(c.riccati_relative_residual, 3),
        fmt_sig(c.warp_sensitivity, 3),
        if d.model == suspension::vehicle::VehicleModel::Full {
            " (the law does not react to road warp)"
        } else {
            " (the half car has no warp)"
        }
    ));
    out
}
