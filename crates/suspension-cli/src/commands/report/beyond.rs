//! Sections 4 and 5 of the report: the force-loop diagnosis and valve sizing, and the
//! comparison on ISO 8608 roads with ISO 2631 comfort.
//!
//! Glue only: the diagnosis is `suspension::hydraulic::force_loop_diagnosis`, the sizing
//! and its simulated check `suspension::analysis::valve_sizing`, the ride metrics
//! `suspension::analysis::compare`. A library error inside a section (a law whose force
//! loop cannot be closed, a road no valve can serve, a run that never settles) does not
//! fail the page: the section says what could not be computed, and why, in a note.

use suspension::analysis::actuator::desired_force;
use suspension::analysis::compare::{
    compare, rescaled_rows, ComparisonRow, ComparisonSettings, MetricsSource, SimulationSettings,
};
use suspension::analysis::frequency::{
    frequency_response, magnitude_db, per_road_velocity, FrequencyGrid, FrequencyResponse, Spacing,
};
use suspension::analysis::hydraulic_runs::{rest_stability, RunSettings};
use suspension::analysis::parallel::parallel_map;
use suspension::analysis::periodic::PeriodicOptions;
use suspension::analysis::valve_sizing::{
    check_valve, check_valve_from_points, rated_flow_m3_per_s, size_valve, SizingCriterion,
    ValveCheck, ValveCheckRequest, ValveSizing, ValveSizingRequest, CATALOGUE_RATED_FLOW_LPM,
    LPM_PER_M3_PER_S, TRACKING_TOLERANCE_DB,
};
use suspension::analysis::{linear_closed_loop, AnalysisError, Controller, Output};
use suspension::comfort::{ComfortReaction, Weighting};
use suspension::hydraulic::{
    force_loop_diagnosis, DesiredForce, ForceLoopDiagnosis, HydraulicError,
};
use suspension::road::{IsoRoad, RoadClass};
use suspension_plot::{
    Axis, Color, Figure, LegendPosition, LineStyle, Marker, Panel, Series, PALETTE, STYLE_CYCLE,
};

use super::data::DataSink;
use super::{
    aligned_table, escape, figure_html, heading, heading_with_id, not_computed, paragraph,
    table_html, Context, Finding, Section,
};
use crate::config::Config;
use crate::error::CliError;
use crate::error::{analysis_error, hydraulic_error, road_error};
use crate::output::{fmt_shortest, fmt_sig};
use crate::plots::Plot;
use crate::stderr::{undamped_at_rest, unstable_at_rest};
use crate::tables::{mode_rows, MODE_COLUMNS, MODE_UNITS};
use suspension::lqr::thesis::SERVO_GAIN_INCREASE_FACTOR as THESIS_GAIN_FACTOR;

// ------------------------------------------------------------------------ shared helpers

/// A paragraph whose `lead` is bold.
fn lead_paragraph(lead: &str, text: &str) -> String {
    format!(
        "<p><strong>{}</strong> {}</p>\n",
        escape(lead),
        escape(text)
    )
}

/// `text` in the `ok` or `bad` colour.
fn verdict_span(good: bool, text: &str) -> String {
    format!(
        "<span class=\"{}\">{}</span>",
        if good { "ok" } else { "bad" },
        escape(text)
    )
}

/// Signed percentage change of `value` against `reference`, e.g. `−31.8 %`.
fn percent_change(value: f64, reference: f64) -> String {
    if !(value.is_finite() && reference.is_finite() && reference != 0.0) {
        return "—".into();
    }
    let p = 100.0 * (value / reference - 1.0);
    let text = format!("{p:+.1}");
    text.replacen('-', "−", 1)
}

// ------------------------------------------------------------ section 4: the force loop

/// The law the rig ran (thesis chapter 5), whose acceleration feedback gives γ.
const RIG_CONTROLLER: Controller = Controller::SubOptimal;
/// The simulated check: 1–15 Hz (the thesis's range) at 0.25 Hz.
const CHECK_FROM_HZ: f64 = suspension::lqr::thesis::FREQUENCY_BAND_HZ.0;
const CHECK_TO_HZ: f64 = suspension::lqr::thesis::FREQUENCY_BAND_HZ.1;
const CHECK_POINTS: usize = 57;

/// The simulated check of both valves.
struct Checks {
    recommended: ValveCheck,
    configured: ValveCheck,
    /// The ideal actuator's exact response on a fine grid (for the dashed curves).
    ideal: FrequencyResponse,
}

/// Section 4: why the rig locked up and what valve would fix it.
pub fn force_loop_section(ctx: &Context<'_>) -> Result<Section, CliError> {
    let config = ctx.config;
    let study = config.study();
    let a = &study.actuator;
    let mut body = String::new();
    body.push_str(&paragraph(&format!(
        "The rig's actuator produces the desired force of the {} law through an inner force loop: the load-cell error (Klc = {} V/N) drives the servo valve's spool (Kf = {} m/V, limit Xmax = {} mm), and the spool meters oil into the cylinder. Linearised at null (docs/model.md section 3.6; Merritt 1967), the loop has the numbers below. The loop factor γ comes from the law's acceleration feedback, which feeds the actuator's own force back into the desired force.",
        RIG_CONTROLLER.name(),
        fmt_shortest(a.load_cell_gain),
        fmt_shortest(a.spool_gain),
        fmt_shortest(1e3 * a.spool_limit),
    )));

    let diagnosis = desired_force(RIG_CONTROLLER, study, ctx.design)
        .map_err(|e| analysis_error(config, &e))
        .and_then(|law| {
            force_loop_diagnosis(a, &study.vehicle, law.loop_factor(&study.vehicle))
                .map(|d| (law, d))
                .map_err(|e| hydraulic_error(config, &e))
        });
    let (law, d) = match diagnosis {
        Ok(pair) => pair,
        Err(e) => {
            body.push_str(&not_computed("The force-loop diagnosis", &e));
            return Ok(force_loop(body, 0, Vec::new()));
        }
    };
    let servo_gain = a.servo_gain();
    body.push_str(&heading_with_id(
        "force-loop-diagnosis",
        "4.1 The force loop linearised at null",
    ));
    body.push_str(&diagnosis_table(&ctx.data, &d, servo_gain));
    body.push_str(&modes_text(ctx, law, d.damping_ratio_to_critical >= 0.5));

    // The sizing and the check; either may fail without failing the diagnosis.
    let request = ValveSizingRequest::DEFAULT;
    let sizing = size_valve(study, ctx.design, RIG_CONTROLLER, &request)
        .map_err(|e| sizing_error(config, &e));
    let checks = match &sizing {
        Ok(s) => Some(run_checks(ctx, s)),
        Err(_) => None,
    };
    let check_ok = checks.as_ref().and_then(|c| c.as_ref().ok());
    body.push_str(&lockup_text(&d, check_ok));
    let mut findings = vec![lockup_finding(&d, check_ok)];

    body.push_str(&heading_with_id("valve-sizing", "4.2 Valve sizing"));
    let s = match &sizing {
        Ok(s) => s,
        Err(e) => {
            body.push_str(&not_computed("The valve sizing", e));
            return Ok(force_loop(body, 0, findings));
        }
    };
    body.push_str(&sizing_text(&ctx.data, config, &d, s));
    findings.push(valve_finding(&d, s, check_ok));

    body.push_str(&heading("4.3 Simulated check"));
    let mut figures = 0;
    match checks {
        Some(Ok(c)) => {
            body.push_str(&check_text(&ctx.data, config, s, &c));
            match check_figure(config, &c) {
                Ok(plot) => {
                    let (caption, notes) = check_caption(config, &c);
                    body.push_str(&figure_html(
                        &ctx.data,
                        "fig-valve-check",
                        &caption,
                        &notes,
                        &plot,
                    )?);
                    figures += 1;
                }
                Err(e) => body.push_str(&not_computed("The figure of the check", &e)),
            }
        }
        Some(Err(e)) => body.push_str(&not_computed("The simulated check", &e)),
        None => {}
    }
    Ok(force_loop(body, figures, findings))
}

fn force_loop(body: String, figures: usize, findings: Vec<Finding>) -> Section {
    Section {
        id: "force-loop",
        title: "4. Force loop and valve sizing".into(),
        body,
        figures,
        findings,
    }
}

/// The simulated body peak of the configured valve: (dB, Hz, the ideal actuator's dB).
fn configured_peak(checks: Option<&Checks>) -> Option<(f64, f64, f64)> {
    let c = checks?;
    let p = c
        .configured
        .points
        .iter()
        .find(|p| p.frequency_hz == c.configured.peak_body_frequency_hz)?;
    Some((p.body_db, p.frequency_hz, p.ideal_body_db))
}

/// The summary's lock-up line: the same c_eq, critical damping and simulated peak as
/// [`lockup_text`].
fn lockup_finding(d: &ForceLoopDiagnosis, checks: Option<&Checks>) -> Finding {
    let ratio = d.damping_ratio_to_critical;
    let damper = format!(
        "the closed force loop is a damper c_eq = {} N·s/m between axle and body, {} × the body's critical damping ({} N·s/m)",
        fmt_sig(d.equivalent_damping_n_s_per_m, 4),
        fmt_sig(ratio, 3),
        fmt_sig(d.body_critical_damping_n_s_per_m, 4),
    );
    let peak = configured_peak(checks)
        .map(|(db, hz, ideal)| {
            format!(
                "; simulated body peak {db:+.2} dB at {} Hz (ideal actuator {ideal:+.2} dB)",
                fmt_sig(hz, 3)
            )
        })
        .unwrap_or_default();
    let text = if ratio >= 0.5 {
        format!("The thesis's rig locked up near 3.3–3.4 Hz. Cause: {damper}, so the axle moves with the body{peak}.")
    } else {
        let state = if ratio >= 0.1 {
            "a large part of critical, so the lock-up is only partly cured"
        } else {
            "small against critical, so this valve does not lock the axle to the body"
        };
        format!("With the configured valve {damper}: {state}{peak}.")
    };
    Finding::new("Lock-up.", text, "force-loop-diagnosis", "section 4.1")
}

/// The governing criterion in two words, for the summary (its full description is in
/// the sizing's table).
fn criterion_name(c: SizingCriterion) -> &'static str {
    match c {
        SizingCriterion::LockUpDamping => "lock-up damping",
        SizingCriterion::ForceBandwidth => "force bandwidth",
        SizingCriterion::FlowCapacity => "flow capacity",
        SizingCriterion::ConfiguredValve => "the configured valve",
    }
}

/// The summary's valve line: the sizing's factor and valve against the thesis's 50-fold,
/// and the simulated check's verdict when it ran.
fn valve_finding(d: &ForceLoopDiagnosis, s: &ValveSizing, checks: Option<&Checks>) -> Finding {
    let thesis = d.equivalent_damping_at_gain_factor(THESIS_GAIN_FACTOR);
    let check = checks
        .map(|c| {
            format!(
                "; simulated, it {} the ideal law at {}–{} Hz (max |Δ| {} dB)",
                if c.recommended.tracks_ideal() {
                    "tracks"
                } else {
                    "does not track"
                },
                fmt_shortest(CHECK_FROM_HZ),
                fmt_shortest(CHECK_TO_HZ),
                fmt_sig(c.recommended.max_abs_difference_db, 3)
            )
        })
        .unwrap_or_default();
    let thesis_text = format!(
        "The thesis asks for a valve about {}-fold larger (c_eq {} of critical)",
        fmt_shortest(THESIS_GAIN_FACTOR),
        fmt_sig(thesis / d.body_critical_damping_n_s_per_m, 2),
    );
    if s.governing_criterion == SizingCriterion::ConfiguredValve {
        return Finding::new(
            "The valve the rig needs.",
            format!(
                "{thesis_text}; the configured valve already meets every criterion of the sizing: Csp·Kf = {} m³/(s·V·√Pa), {} L/min rated at 70 bar{check}.",
                fmt_sig(s.current_flow_gain, 3),
                fmt_sig(s.current_rated_flow_lpm(), 3),
            ),
            "valve-sizing",
            "section 4.2",
        );
    }
    Finding::new(
        "The valve the rig needs.",
        format!(
            "{thesis_text}; the sizing finds {}-fold ({} governs): Csp·Kf = {} m³/(s·V·√Pa), {} L/min rated at 70 bar ({} × the catalogue Moog 077-101){check}.",
            fmt_sig(s.gain_factor, 3),
            criterion_name(s.governing_criterion),
            fmt_sig(s.required_flow_gain, 3),
            fmt_sig(s.required_rated_flow_lpm(), 3),
            fmt_sig(s.required_rated_flow_lpm() / CATALOGUE_RATED_FLOW_LPM, 3),
        ),
        "valve-sizing",
        "section 4.2",
    )
}

/// The library's sizing errors; the report has no flags, so hints name the keys.
fn sizing_error(config: &Config, e: &AnalysisError) -> CliError {
    match e {
        AnalysisError::Hydraulic(HydraulicError::UnreachableDamping { .. }) => CliError::input(
            e.to_string(),
        )
        .with_hint(
            "the leakage alone keeps c_eq below the target: no larger valve is needed for lock-up",
        ),
        other => analysis_error(config, other),
    }
}

fn diagnosis_table(data: &DataSink, d: &ForceLoopDiagnosis, servo_gain: f64) -> String {
    let row = |quantity: &str, symbol: &str, value: f64, unit: &str| {
        vec![
            quantity.to_string(),
            symbol.to_string(),
            fmt_sig(value, 4),
            unit.to_string(),
        ]
    };
    let rows = vec![
        row(
            "loop factor 1 − g_a2/M2 + g_a1/M1",
            "γ",
            d.loop_factor_gamma,
            "dimensionless",
        ),
        row("piston area (Ay + Az)/2", "A", d.piston_area_m2, "m²"),
        row(
            "root of the edge drop at null, sqrt((Ps − Pe)/2)",
            "d",
            d.valve_drop_root_sqrt_pa,
            "√Pa",
        ),
        row("servo gain", "Csp·Kf", servo_gain, "m³/(s·V·√Pa)"),
        row("flow gain at null, Csp·d", "Kq", d.flow_gain_kq, "m²/s"),
        row(
            "flow–pressure coefficient (leakage)",
            "Kce",
            d.flow_pressure_coefficient_kce,
            "m³/(s·Pa)",
        ),
        row(
            "hydraulic stiffness β (Ay²/Vy0 + Az²/Vz0)",
            "k_h",
            d.hydraulic_stiffness_n_per_m,
            "N/m",
        ),
        row(
            "hydraulic frequency with the body, sqrt(k_h/M2)/2π",
            "",
            d.hydraulic_natural_frequency_body_hz,
            "Hz",
        ),
        row(
            "hydraulic frequency with the axle, sqrt(k_h/M1)/2π",
            "",
            d.hydraulic_natural_frequency_axle_hz,
            "Hz",
        ),
        row(
            "relative hydraulic mode, sqrt(k_h (1/M1 + 1/M2))/2π",
            "",
            d.hydraulic_natural_frequency_relative_hz,
            "Hz",
        ),
        row(
            "equivalent series damping A²/(Kce + γ A Kq Kf Klc)",
            "c_eq",
            d.equivalent_damping_n_s_per_m,
            "N·s/m",
        ),
        row(
            "body critical damping 2 sqrt(ks M2)",
            "c_crit",
            d.body_critical_damping_n_s_per_m,
            "N·s/m",
        ),
        row(
            "ratio c_eq / c_crit",
            "",
            d.damping_ratio_to_critical,
            "dimensionless",
        ),
        row(
            "force bandwidth, load blocked, k_h/(2π c_eq)",
            "f_F",
            d.force_bandwidth_hz,
            "Hz",
        ),
        row(
            "force time constant, load blocked, c_eq/k_h",
            "τ_F",
            d.force_time_constant_s,
            "s",
        ),
    ];
    aligned_table(
        data,
        "tab-4-force-loop",
        &["quantity", "symbol", "value", "unit"],
        &rows,
        &[0, 1, 3],
    )
}

/// The whole closed loop's modes at rest (the lock-up pair as an eigenvalue, and any mode
/// a lag in the drive makes grow), or a note if the linearisation fails.
/// `locked`: c_eq is comparable to critical damping, so the least damped mode is the
/// lock-up resonance.
fn modes_text(ctx: &Context<'_>, law: DesiredForce, locked: bool) -> String {
    let config = ctx.config;
    let rest = rest_stability(config.study(), law).map_err(|e| analysis_error(config, &e));
    let rest = match rest {
        Ok(r) => r,
        Err(e) => return not_computed("The closed loop's modes at rest", &e),
    };
    let mut out = String::new();
    let states = rest.linearisation.eigenvalues.len();
    let lead = match (
        unstable_at_rest(&rest),
        undamped_at_rest(&rest),
        rest.least_damped(),
    ) {
        (None, Some(undamped), _) => format!(
            "Linearised at rest with every configured option ({states} states), no mode of the closed loop grows, but {undamped}."
        ),
        (Some(line), _, _) => format!(
            "The first-order loop above cannot show what a lag in the drive does; the whole closed loop can. Linearised at rest with every configured option ({states} states), {line}. A lag in the error path (hydraulic.drive_filter_cutoff, hydraulic.valve_time_constant) can turn the loop's damping of the hydraulic mode negative; piston leakage (hydraulic.leakage) damps it."
        ),
        (None, None, Some(m)) => format!(
            "Linearised at rest with every configured option ({states} states), no mode of the whole closed loop grows{}. Its least damped mode, λ = {} ± {}i /s, is {} Hz with damping ratio {}{}.",
            if rest.modes.iter().any(|m| m.neutral) {
                " (the neutral real mode is the mean chamber pressure, which a closed, leak-free valve neither raises nor lowers)"
            } else {
                ""
            },
            fmt_sig(m.eigenvalue.re, 4),
            fmt_sig(m.eigenvalue.im, 4),
            fmt_sig(m.natural_frequency_hz, 3),
            fmt_sig(m.damping_ratio, 3),
            if locked {
                ": the lock-up resonance as an eigenvalue pair (the thesis's rig locked up near 3.3–3.4 Hz)"
            } else {
                ""
            }
        ),
        (None, None, None) => format!(
            "Linearised at rest ({states} states), every mode of the closed loop is neutral."
        ),
    };
    out.push_str(&paragraph(&lead));
    let header: Vec<String> = MODE_COLUMNS
        .iter()
        .zip(MODE_UNITS)
        .map(|(c, u)| {
            if c.is_empty() {
                String::new()
            } else {
                format!("{c} ({u})")
            }
        })
        .collect();
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    out.push_str(&aligned_table(
        &ctx.data,
        "tab-4-modes",
        &header,
        &mode_rows(&rest),
        &[0, 5],
    ));
    out
}

/// The lock-up explanation, with the simulated peak of the configured valve when known.
fn lockup_text(d: &ForceLoopDiagnosis, checks: Option<&Checks>) -> String {
    let ratio = d.damping_ratio_to_critical;
    let c_eq = fmt_sig(d.equivalent_damping_n_s_per_m, 4);
    let c_crit = fmt_sig(d.body_critical_damping_n_s_per_m, 4);
    let bandwidth = fmt_sig(d.force_bandwidth_hz, 3);
    let mut out = String::new();
    let series = format!(
        "Seen from the two masses, the closed force loop is a damper c_eq = A²/(Kce + γ A Kq Kf Klc) in series with the oil spring k_h. Well below the force bandwidth ({bandwidth} Hz here; the road excites 1–15 Hz) the oil spring is rigid, so what the axle and the body feel is the damper c_eq = {c_eq} N·s/m: {} × the body's critical damping 2 sqrt(ks M2) = {c_crit} N·s/m.",
        fmt_sig(ratio, 3)
    );
    let peak = checks.and_then(|c| {
        let p = c
            .configured
            .points
            .iter()
            .find(|p| p.frequency_hz == c.configured.peak_body_frequency_hz)?;
        Some(format!(
            " The simulated response of the configured valve has the single sharp peak of a locked suspension: {:+.2} dB at {} Hz (Report figure 4.1), where the ideal actuator gives {:+.2} dB.",
            p.body_db,
            fmt_sig(p.frequency_hz, 3),
            p.ideal_body_db
        ))
    });
    let thesis = d.equivalent_damping_at_gain_factor(THESIS_GAIN_FACTOR);
    let cure = format!(
        " c_eq falls as 1/(Csp·Kf): the thesis (section 5.4) concludes that a valve about {}-fold larger is needed (Csp·Kf from 3e-9 to 150e-9 on the rig); applied to this configuration, that factor would give c_eq = {} N·s/m, {} of critical.",
        fmt_shortest(THESIS_GAIN_FACTOR),
        fmt_sig(thesis, 3),
        fmt_sig(thesis / d.body_critical_damping_n_s_per_m, 2)
    );
    if ratio >= 0.5 {
        out.push_str(&format!(
            "<p class=\"note\"><strong>Why the rig locked up.</strong> {}</p>\n",
            escape(&format!(
                "{series} A damper that stiff between axle and body locks the axle to the body: the two masses move together on the tyre, and the controller's law no longer reaches the body.{}{cure}",
                peak.unwrap_or_default()
            ))
        ));
    } else {
        let state = if ratio >= 0.1 {
            "A large part of critical: the lock-up is only partly cured."
        } else {
            "Small against critical: this valve does not lock the axle to the body."
        };
        out.push_str(&lead_paragraph(
            "Lock-up.",
            &format!("{series} {state}{}{cure}", peak.unwrap_or_default()),
        ));
    }
    out
}

fn sizing_text(
    data: &DataSink,
    config: &Config,
    d: &ForceLoopDiagnosis,
    s: &ValveSizing,
) -> String {
    let f = &s.flow_capacity;
    let mut out = paragraph(&format!(
        "Kf = {} m/V and Xmax = {} mm are kept; the valve is resized through its flow coefficient Csp, so Csp·Kf and the loop gain scale by one factor m (dimensionless). Each criterion is a lower bound on m; the largest governs (docs/model.md section 3.6; Merritt 1967). Flow capacity is checked on the sine road of amplitude {} m from 1 to 15 Hz at 0.05 Hz.",
        fmt_shortest(s.spool_gain_m_per_v),
        fmt_shortest(1e3 * s.spool_limit_m),
        fmt_shortest(f.road_amplitude_m),
    ));
    let rows = crate::tables::criteria_rows(s);
    out.push_str(&aligned_table(
        data,
        "tab-4-criteria",
        &[
            "criterion",
            "requirement",
            "factor m on Csp·Kf (dimensionless)",
            "status",
        ],
        &rows,
        &[0, 1, 3],
    ));
    out.push_str(&paragraph(&format!(
        "Governing criterion: {}.",
        s.governing_criterion.description()
    )));

    // The valves side by side: configured, catalogue, the thesis's 50-fold, recommended.
    let csp = s.current_flow_coefficient;
    let k_h = d.hydraulic_stiffness_n_per_m;
    let c_crit = d.body_critical_damping_n_s_per_m;
    let catalogue_csp =
        CATALOGUE_RATED_FLOW_LPM / LPM_PER_M3_PER_S / rated_flow_m3_per_s(1.0, s.spool_limit_m);
    let valve_row = |name: &str, flow_coefficient: f64| {
        let factor = flow_coefficient / csp;
        let c_eq = d.equivalent_damping_at_gain_factor(factor);
        vec![
            name.to_string(),
            fmt_sig(flow_coefficient, 4),
            fmt_sig(flow_coefficient * s.spool_gain_m_per_v, 4),
            fmt_sig(factor, 4),
            fmt_sig(
                rated_flow_m3_per_s(flow_coefficient, s.spool_limit_m) * LPM_PER_M3_PER_S,
                4,
            ),
            fmt_sig(c_eq, 4),
            fmt_sig(c_eq / c_crit, 3),
            fmt_sig(k_h / c_eq / (2.0 * std::f64::consts::PI), 4),
        ]
    };
    let rows = vec![
        valve_row("configured", csp),
        valve_row(
            &format!(
                "catalogue Moog 077-101 (rated {} L/min)",
                fmt_shortest(CATALOGUE_RATED_FLOW_LPM)
            ),
            catalogue_csp,
        ),
        valve_row(
            &format!("the thesis's {}-fold", fmt_shortest(THESIS_GAIN_FACTOR)),
            THESIS_GAIN_FACTOR * csp,
        ),
        valve_row("recommended", s.required_flow_coefficient),
    ];
    out.push_str(&table_html(
        data,
        "tab-4-valves",
        &[
            "valve",
            "Csp (m³/(s·m·√Pa))",
            "Csp·Kf (m³/(s·V·√Pa))",
            "factor on the configured (dimensionless)",
            "rated flow at 70 bar (L/min)",
            "c_eq (N·s/m)",
            "c_eq / c_crit (dimensionless)",
            "force bandwidth, load blocked (Hz)",
        ],
        &rows,
        1,
    ));
    out.push_str(&format!(
        "<p><strong>Recommended valve:</strong> {}</p>\n",
        escape(&format!(
            "Csp·Kf = {} m³/(s·V·√Pa), {} × the configured {} (set hydraulic.flow_coefficient = {} at hydraulic.spool_gain = {}). Rated flow at 70 bar (35 bar per metering edge, Q_R = Csp·Xmax·sqrt(35e5 Pa)): {} L/min, against {} L/min configured and the catalogue's {} L/min ({} × the catalogue valve). With it c_eq = {} N·s/m ({} of critical) and the force bandwidth with the load blocked is {} Hz.",
            fmt_sig(s.required_flow_gain, 4),
            fmt_sig(s.gain_factor, 4),
            fmt_sig(s.current_flow_gain, 4),
            fmt_sig(s.required_flow_coefficient, 4),
            fmt_shortest(config.study().actuator.spool_gain),
            fmt_sig(s.required_rated_flow_lpm(), 4),
            fmt_sig(s.current_rated_flow_lpm(), 4),
            fmt_shortest(CATALOGUE_RATED_FLOW_LPM),
            fmt_sig(s.required_rated_flow_lpm() / CATALOGUE_RATED_FLOW_LPM, 3),
            fmt_sig(s.required_equivalent_damping_n_s_per_m, 4),
            fmt_sig(s.required_damping_ratio_to_critical, 3),
            fmt_sig(s.required_force_bandwidth_hz, 4),
        ))
    ));
    out
}

fn run_checks(ctx: &Context<'_>, s: &ValveSizing) -> Result<Checks, CliError> {
    let config = ctx.config;
    let study = config.study();
    let grid = FrequencyGrid::new(CHECK_FROM_HZ, CHECK_TO_HZ, CHECK_POINTS, Spacing::Linear)
        .map_err(|e| analysis_error(config, &e))?;
    let threads = ctx.threads.max(1);
    let request = ValveCheckRequest {
        frequencies_hz: grid.frequencies_hz(),
        threads,
        ..ValveCheckRequest::thesis(threads)
    };
    let run = |csp: f64| {
        check_valve(study, ctx.design, RIG_CONTROLLER, csp, &request)
            .map_err(|e| sizing_error(config, &e))
    };
    let recommended = run(s.required_flow_coefficient)?;
    // The configured valve's sweep is Figure 5.8's (the same rig, law, grid and
    // settings), run once before the sections.
    let shared = ctx.rig_sweep.as_deref().filter(|points| {
        s.current_flow_coefficient.to_bits() == study.actuator.flow_coefficient.to_bits()
            && points.len() == request.frequencies_hz.len()
            && points
                .iter()
                .zip(&request.frequencies_hz)
                .all(|(p, f)| p.frequency_hz.to_bits() == f.to_bits())
            && request.settings == RunSettings::DEFAULT
            && request.periodic == PeriodicOptions::DEFAULT
    });
    let configured = match shared {
        Some(points) => check_valve_from_points(
            study,
            ctx.design,
            RIG_CONTROLLER,
            s.current_flow_coefficient,
            &request,
            points,
        )
        .map_err(|e| sizing_error(config, &e))?,
        None => run(s.current_flow_coefficient)?,
    };
    let ideal = linear_closed_loop(RIG_CONTROLLER, study, ctx.design)
        .and_then(|l| {
            frequency_response(
                &l,
                &FrequencyGrid::THESIS.frequencies_hz(),
                &[Output::BodyDisplacement, Output::AxleDisplacement],
            )
        })
        .map_err(|e| analysis_error(config, &e))?;
    Ok(Checks {
        recommended,
        configured,
        ideal,
    })
}

fn check_text(data: &DataSink, config: &Config, s: &ValveSizing, c: &Checks) -> String {
    let tol = fmt_shortest(TRACKING_TOLERANCE_DB);
    let line = |name: &str, v: &ValveCheck| {
        vec![
            name.to_string(),
            fmt_sig(v.flow_gain, 4),
            fmt_sig(v.max_abs_body_difference_db, 3),
            fmt_sig(v.max_abs_axle_difference_db, 3),
            format!("{:+.2}", v.peak_body_db),
            fmt_sig(v.peak_body_frequency_hz, 3),
            format!("{:.1}", 100.0 * v.max_spool_saturated_fraction),
            if v.tracks_ideal() {
                format!("yes (within {tol} dB)")
            } else {
                format!("no (beyond {tol} dB)")
            },
        ]
    };
    let mut out = paragraph(&format!(
        "The nonlinear hydraulic model (thesis chapter 5, docs/model.md chapter 2) with the {} law on the sine road of amplitude {} m, at {} frequencies from {} to {} Hz, each run until it is periodic, beside the ideal actuator's exact linear response. Δ = hydraulic − ideal, both as 20 log10(peak to peak / road peak to peak) in dB.",
        RIG_CONTROLLER.name(),
        fmt_shortest(config.study().road.amplitude),
        c.recommended.points.len(),
        fmt_shortest(CHECK_FROM_HZ),
        fmt_shortest(CHECK_TO_HZ),
    ));
    out.push_str(&aligned_table(
        data,
        "tab-4-check",
        &[
            "valve",
            "Csp·Kf (m³/(s·V·√Pa))",
            "max |Δ| body (dB)",
            "max |Δ| axle (dB)",
            "largest body response (dB)",
            "at (Hz)",
            "spool saturated, most (% of a period)",
            "tracks the ideal law",
        ],
        &[
            line("recommended", &c.recommended),
            line("configured", &c.configured),
        ],
        &[0, 7],
    ));
    out.push_str(&format!(
        "<p>The recommended valve {} the ideal law from 1 to 15 Hz (max |Δ| {} dB); the configured valve {} (max |Δ| {} dB). {}</p>\n",
        verdict_span(
            c.recommended.tracks_ideal(),
            if c.recommended.tracks_ideal() {
                "tracks"
            } else {
                "does not track"
            }
        ),
        escape(&fmt_sig(c.recommended.max_abs_difference_db, 3)),
        verdict_span(
            c.configured.tracks_ideal(),
            if c.configured.tracks_ideal() {
                "does too"
            } else {
                "does not"
            }
        ),
        escape(&fmt_sig(c.configured.max_abs_difference_db, 3)),
        escape(&format!(
            "The sizing asked {} × the configured Csp·Kf.",
            fmt_sig(s.gain_factor, 4)
        ))
    ));
    out
}

/// The caption of Report figure 4.1 (what to see) and its notes (the numbers).
fn check_caption(config: &Config, c: &Checks) -> (String, String) {
    let caption = format!(
        "Report figure 4.1. Simulated check of the valve sizing: body and axle response of the {} law through the nonlinear hydraulic actuator, with the recommended and the configured valve, against the ideal actuator (dashed, exact). See which valve's curves follow the ideal ones and where the configured valve's lock-up peak sits.",
        RIG_CONTROLLER.name(),
    );
    let notes = format!(
        "Magnitudes are 20 log10 of peak to peak over road peak to peak (dB), on the sine road of amplitude {} m, {} frequencies from 1 to 15 Hz; recommended valve Csp·Kf = {} m³/(s·V·√Pa), configured valve {}. Max |Δ| over body and axle: recommended valve {} dB, configured valve {} dB (largest body response {:+.2} dB at {} Hz).",
        fmt_shortest(config.study().road.amplitude),
        c.recommended.points.len(),
        fmt_sig(c.recommended.flow_gain, 4),
        fmt_sig(c.configured.flow_gain, 4),
        fmt_sig(c.recommended.max_abs_difference_db, 3),
        fmt_sig(c.configured.max_abs_difference_db, 3),
        c.configured.peak_body_db,
        fmt_sig(c.configured.peak_body_frequency_hz, 3),
    );
    (caption, notes)
}

fn check_figure(config: &Config, c: &Checks) -> Result<Plot, CliError> {
    let mut figure = Figure::new(
        format!(
            "Valve sizing, simulated: {} law, road amplitude {} m",
            RIG_CONTROLLER.name(),
            fmt_shortest(config.study().road.amplitude)
        ),
        Axis::linear("frequency (Hz)").with_range(CHECK_FROM_HZ, CHECK_TO_HZ),
    );
    let recommended_label = format!(
        "recommended valve, Csp·Kf = {}",
        fmt_sig(c.recommended.flow_gain, 4)
    );
    let configured_label = format!(
        "configured valve, Csp·Kf = {}",
        fmt_sig(c.configured.flow_gain, 4)
    );
    type Pick = fn(&suspension::analysis::valve_sizing::ValveCheckPoint) -> f64;
    let panels: [(Output, &str, Pick); 2] = [
        (
            Output::BodyDisplacement,
            "body x2: p-p x2 / p-p x0 (dB)",
            |p| p.body_db,
        ),
        (
            Output::AxleDisplacement,
            "axle x1: p-p x1 / p-p x0 (dB)",
            |p| p.axle_db,
        ),
    ];
    for (output, label, pick) in panels {
        let mut panel = Panel::new(output.description(), Axis::linear(label));
        let curve = |v: &ValveCheck| -> Vec<(f64, f64)> {
            v.points.iter().map(|p| (p.frequency_hz, pick(p))).collect()
        };
        panel.series.push(
            Series::new(recommended_label.clone(), curve(&c.recommended))
                .with_style(LineStyle::Solid)
                .with_color(PALETTE[2]),
        );
        panel.series.push(
            Series::new(configured_label.clone(), curve(&c.configured))
                .with_style(LineStyle::Solid)
                .with_color(PALETTE[1]),
        );
        if let Some(values) = c.ideal.of(output) {
            let points = c
                .ideal
                .frequency_hz
                .iter()
                .zip(values)
                .map(|(&f, &h)| (f, magnitude_db(h)))
                .collect();
            panel.series.push(
                Series::new("ideal actuator (exact, linear)", points)
                    .with_style(LineStyle::Dashed)
                    .with_color(Color::BLACK),
            );
        }
        if output == Output::BodyDisplacement && c.configured.peak_body_db.is_finite() {
            panel.markers.push(Marker::new(
                c.configured.peak_body_frequency_hz,
                c.configured.peak_body_db,
                format!(
                    "lock-up peak {:+.2} dB at {} Hz",
                    c.configured.peak_body_db,
                    fmt_sig(c.configured.peak_body_frequency_hz, 3)
                ),
            ));
        }
        figure.panels.push(panel);
    }
    figure.width_px = 900;
    figure.height_px = 760;
    figure.legend = LegendPosition::Below;
    Plot::of_figure(&figure)
}

// ------------------------------------------------------------- section 5: ISO roads

/// The road classes of the comparison; the main table is class C (the `compare` default).
const CLASSES: [RoadClass; 3] = [RoadClass::B, RoadClass::C, RoadClass::D];
const MAIN_CLASS: RoadClass = RoadClass::C;
/// The `compare` default speed (m/s).
const SPEED_M_PER_S: f64 = 20.0;
/// The linear laws drawn in the figure.
const FIGURE_CONTROLLERS: [Controller; 6] = [
    Controller::Passive,
    Controller::Skyhook,
    Controller::Hybrid,
    Controller::Optimal,
    Controller::SubOptimal,
    Controller::FrequencyShaped,
];

fn comparison(body: String, figures: usize, findings: Vec<Finding>) -> Section {
    Section {
        id: "comparison",
        title: "5. Beyond the thesis: ISO 8608 roads and ISO 2631 comfort".into(),
        body,
        figures,
        findings,
    }
}

fn settings_for(class: RoadClass) -> ComparisonSettings {
    ComparisonSettings {
        road: IsoRoad::from_class(class),
        speed_m_per_s: SPEED_M_PER_S,
        simulation: SimulationSettings::DEFAULT,
        simulate_linear: false,
    }
}

fn is_simulated(row: &ComparisonRow) -> bool {
    matches!(row.source, MetricsSource::Simulated { .. })
}

/// Section 5: every controller on ISO 8608 roads, with ISO 2631 comfort.
pub fn comparison_section(ctx: &Context<'_>) -> Result<Section, CliError> {
    let config = ctx.config;
    let study = config.study();
    let controllers = Controller::ALL;
    let main = settings_for(MAIN_CLASS);
    let q = main
        .road
        .velocity_intensity(SPEED_M_PER_S)
        .map_err(|e| road_error(&e))?;
    let sim = &main.simulation;
    let mut body = paragraph(&format!(
        "The thesis judged its laws on a road step and on sines. Here every controller of `suspension compare` rides a random road: the four LQR laws, the passive car (spring and damper), the ideal active skyhook, groundhook and hybrid baselines, and the semi-active skyhook dampers (on–off and clipped). The road is ISO 8608 class {MAIN_CLASS} (Gd(n0) = {} m³ at n0 = 0.1 cycles/m, waviness 2) at {} m/s, so the road velocity is white with two-sided intensity q = 2π² n0² Gd(n0) V = {} m²/s. Comfort is the ISO 2631-1 frequency-weighted (Wk) RMS vertical acceleration a_w, read against the reactions of Annex C; the bands overlap, so a value can get two.",
        fmt_sig(main.road.displacement_psd_at_reference_m3, 3),
        fmt_shortest(SPEED_M_PER_S),
        fmt_sig(q, 4),
    ));
    body.push_str(&paragraph(&format!(
        "Which rows are exact: the linear laws (method exact) come from one Lyapunov equation A P + P Aᵀ + q g gᵀ = 0 of the loop augmented with the 8-state Wk filter, with no simulation error. The semi-active laws have no transfer function and are simulated (method simulated): {} s on a seeded white-velocity road of the same q (seed {}, sampled every {} s, after a {} s warm-up), RK4 with the damping held over each sample; their RMS values scatter by 1–3 % between seeds. The vibration dose value needs a time record, so only the simulated rows have one.",
        fmt_shortest(sim.duration_s),
        sim.seed,
        fmt_shortest(sim.time_step_s),
        fmt_shortest(sim.warm_up_s),
    )));

    // Every law once, on the main class, the laws in parallel (the two semi-active
    // simulations are nearly all of the work); the other classes are those rows rescaled,
    // which is exact (`rescaled_rows`: the classes' roads are the main road times a
    // power of two, and every law's response scales with its road).
    let per_law: Vec<Result<Vec<ComparisonRow>, CliError>> = parallel_map(
        &controllers,
        ctx.threads.max(1),
        |_, &c| compare(study, ctx.design, &[c], &main).map_err(|e| analysis_error(config, &e)),
        |_, _| {},
    );
    let main_rows: Result<Vec<ComparisonRow>, CliError> =
        per_law.into_iter().try_fold(Vec::new(), |mut rows, r| {
            rows.extend(r?);
            Ok(rows)
        });
    let results: Vec<Result<Vec<ComparisonRow>, CliError>> = CLASSES
        .iter()
        .map(|&class| {
            let rows = main_rows.clone()?;
            if class == MAIN_CLASS {
                return Ok(rows);
            }
            let ratio = settings_for(class)
                .road
                .velocity_intensity(SPEED_M_PER_S)
                .map_err(|e| road_error(&e))?
                / q;
            rescaled_rows(&rows, ratio).map_err(|e| analysis_error(config, &e))
        })
        .collect();
    let mut by_class: Vec<(RoadClass, Vec<ComparisonRow>)> = Vec::new();
    for (class, r) in CLASSES.iter().zip(results) {
        match r {
            Ok(rows) => by_class.push((*class, rows)),
            Err(e) => body.push_str(&not_computed(
                &format!("The comparison on class {class}"),
                &e,
            )),
        }
    }

    body.push_str(&heading_with_id(
        "roads-main-class",
        &format!(
            "5.1 Class {MAIN_CLASS} at {} m/s",
            fmt_shortest(SPEED_M_PER_S)
        ),
    ));
    let mut summary = Vec::new();
    if let Some((_, rows)) = by_class.iter().find(|(c, _)| *c == MAIN_CLASS) {
        body.push_str(&main_table(&ctx.data, rows));
        body.push_str(&findings(rows));
        summary.extend(comfort_finding(rows));
    }

    if by_class.len() > 1 {
        body.push_str(&heading("5.2 Smoother and rougher roads"));
        body.push_str(&classes_table(&ctx.data, &by_class));
        body.push_str(&scaling_text(&by_class));
    }

    body.push_str(&heading("ISO 2631-1 Annex C comfort reactions"));
    body.push_str(&bands_table(&ctx.data));

    let mut figures = 0;
    match acceleration_figure(ctx) {
        Ok(plot) => {
            body.push_str(&figure_html(
                &ctx.data,
                "fig-ride-body-acceleration",
                "Report figure 5.1. Body acceleration per road velocity, 20 log10 |X2''/X0'| (dB re 1 (m/s²)/(m/s)), of the linear laws (exact), above without and below with the ISO 2631-1 Wk weighting. Where a law sits low in the lower panel, it is comfortable.",
                &format!(
                    "On an ISO 8608 road the road velocity is white (class {MAIN_CLASS} at {} m/s: two-sided intensity q = {} m²/s), so the mean-square body acceleration is 2q times the area under |X2''/X0'|² on a linear frequency axis, and a_w² the same with the Wk-weighted curve.",
                    fmt_shortest(SPEED_M_PER_S),
                    fmt_sig(q, 4)
                ),
                &plot,
            )?);
            figures += 1;
        }
        Err(e) => body.push_str(&not_computed("The figure of the body acceleration", &e)),
    }
    Ok(comparison(body, figures, summary))
}

/// The summary's line on the roads: the best and the passive comfort on the main class,
/// the same rows as [`findings`].
fn comfort_finding(rows: &[ComparisonRow]) -> Option<Finding> {
    let a_w = |r: &ComparisonRow| r.metrics.weighted_acceleration_rms;
    let finite = || rows.iter().filter(|r| a_w(r).is_finite());
    let best = finite().min_by(|a, b| a_w(a).total_cmp(&a_w(b)))?;
    // Laws that tie to rounding (the five-signal law is the optimal one), as [`findings`].
    let names = finite()
        .filter(|r| (a_w(r) - a_w(best)).abs() <= 1e-9 * a_w(best).abs())
        .map(|r| r.controller.name())
        .collect::<Vec<_>>()
        .join(" and ");
    let passive = rows
        .iter()
        .find(|r| r.controller == Controller::Passive)
        .map(|p| {
            format!(
                ", {} % against the passive car's {} m/s² ({})",
                percent_change(a_w(best), a_w(p)),
                fmt_sig(a_w(p), 3),
                p.metrics.comfort
            )
        })
        .unwrap_or_default();
    Some(Finding::new(
        "On the roads.",
        format!(
            "The thesis judged its laws on a step and sines; on an ISO 8608 class {MAIN_CLASS} road at {} m/s the most comfortable of {} laws: {names}, ISO 2631 a_w = {} m/s² ({}){passive}.",
            fmt_shortest(SPEED_M_PER_S),
            rows.len(),
            fmt_sig(a_w(best), 3),
            best.metrics.comfort,
        ),
        "roads-main-class",
        "section 5.1",
    ))
}

fn method_name(row: &ComparisonRow) -> &'static str {
    if is_simulated(row) {
        "simulated"
    } else {
        "exact"
    }
}

fn main_table(data: &DataSink, rows: &[ComparisonRow]) -> String {
    let passive = rows
        .iter()
        .find(|r| r.controller == Controller::Passive)
        .map(|r| r.metrics.weighted_acceleration_rms);
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let m = &r.metrics;
            vec![
                r.controller.name().to_string(),
                method_name(r).to_string(),
                fmt_sig(m.weighted_acceleration_rms, 4),
                passive.map_or_else(
                    || "—".to_string(),
                    |p| percent_change(m.weighted_acceleration_rms, p),
                ),
                m.comfort.clone(),
                fmt_sig(m.body_acceleration_rms, 4),
                fmt_sig(1e3 * m.suspension_travel_rms, 4),
                fmt_sig(100.0 * m.tyre_load_ratio_rms, 3),
                fmt_sig(m.force_rms, 4),
                fmt_sig(m.power_abs_mean, 3),
                m.vibration_dose_value
                    .map_or_else(|| "—".to_string(), |v| fmt_sig(v, 4)),
            ]
        })
        .collect();
    aligned_table(
        data,
        "tab-5-ride",
        &[
            "controller",
            "method",
            "a_w, Wk-weighted RMS (m/s²)",
            "a_w against passive (%)",
            "comfort (ISO 2631-1 Annex C)",
            "body acceleration RMS (m/s²)",
            "suspension travel RMS (mm)",
            "dynamic tyre load RMS (% of static)",
            "actuator force RMS (N)",
            "mean |power| (W)",
            "VDV (m/s^1.75)",
        ],
        &body,
        &[0, 1, 4],
    )
}

/// The best and worst rows in words, computed.
fn findings(rows: &[ComparisonRow]) -> String {
    let by = |value: fn(&ComparisonRow) -> f64| {
        let finite = rows.iter().filter(|r| value(r).is_finite());
        let min = finite.clone().min_by(|a, b| value(a).total_cmp(&value(b)));
        let max = finite.max_by(|a, b| value(a).total_cmp(&value(b)));
        (min, max)
    };
    let (best, worst) = by(|r| r.metrics.weighted_acceleration_rms);
    let (least_travel, _) = by(|r| r.metrics.suspension_travel_rms);
    let (best_grip, _) = by(|r| r.metrics.tyre_load_ratio_rms);
    let passive = rows.iter().find(|r| r.controller == Controller::Passive);
    let (Some(best), Some(worst), Some(least_travel), Some(best_grip)) =
        (best, worst, least_travel, best_grip)
    else {
        return String::new();
    };
    let ties = |pick: &ComparisonRow, value: fn(&ComparisonRow) -> f64| {
        rows.iter()
            .filter(|r| (value(r) - value(pick)).abs() <= 1e-9 * value(pick).abs())
            .map(|r| r.controller.name())
            .collect::<Vec<_>>()
            .join(" and ")
    };
    let mut text = format!(
        "Best comfort: {} with a_w = {} m/s² ({}).",
        ties(best, |r| r.metrics.weighted_acceleration_rms),
        fmt_sig(best.metrics.weighted_acceleration_rms, 4),
        best.metrics.comfort
    );
    if let Some(p) = passive {
        text.push_str(&format!(
            " The passive car has {} m/s² ({}); the best law changes a_w by {} % and the suspension travel by {} %.",
            fmt_sig(p.metrics.weighted_acceleration_rms, 4),
            p.metrics.comfort,
            percent_change(
                best.metrics.weighted_acceleration_rms,
                p.metrics.weighted_acceleration_rms
            ),
            percent_change(
                best.metrics.suspension_travel_rms,
                p.metrics.suspension_travel_rms
            ),
        ));
    }
    text.push_str(&format!(
        " Worst comfort: {} with {} m/s² ({}). Least suspension travel: {} ({} mm RMS). Steadiest tyre load: {} ({} % of the static load RMS).",
        worst.controller.name(),
        fmt_sig(worst.metrics.weighted_acceleration_rms, 4),
        worst.metrics.comfort,
        ties(least_travel, |r| r.metrics.suspension_travel_rms),
        fmt_sig(1e3 * least_travel.metrics.suspension_travel_rms, 4),
        ties(best_grip, |r| r.metrics.tyre_load_ratio_rms),
        fmt_sig(100.0 * best_grip.metrics.tyre_load_ratio_rms, 3),
    ));
    paragraph(&text)
}

fn classes_table(data: &DataSink, by_class: &[(RoadClass, Vec<ComparisonRow>)]) -> String {
    let mut header: Vec<String> = vec!["controller".into(), "method".into()];
    for (class, _) in by_class {
        header.push(format!("class {class}: a_w (m/s²)"));
        header.push(format!("class {class}: comfort (ISO 2631-1)"));
    }
    let first = &by_class[0].1;
    let rows: Vec<Vec<String>> = first
        .iter()
        .map(|r0| {
            let mut line = vec![
                r0.controller.name().to_string(),
                method_name(r0).to_string(),
            ];
            for (_, rows) in by_class {
                match rows.iter().find(|r| r.controller == r0.controller) {
                    Some(r) => {
                        line.push(fmt_sig(r.metrics.weighted_acceleration_rms, 4));
                        line.push(r.metrics.comfort.clone());
                    }
                    None => line.extend(["—".to_string(), "—".into()]),
                }
            }
            line
        })
        .collect();
    let refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let left: Vec<usize> = [0, 1]
        .into_iter()
        .chain((0..by_class.len()).map(|k| 3 + 2 * k))
        .collect();
    aligned_table(data, "tab-5-classes", &refs, &rows, &left)
}

/// How the RMS values scale between the classes, measured (not assumed).
fn scaling_text(by_class: &[(RoadClass, Vec<ComparisonRow>)]) -> String {
    let Some((_, main)) = by_class.iter().find(|(c, _)| *c == MAIN_CLASS) else {
        return String::new();
    };
    let mut parts = Vec::new();
    let mut homogeneous = true;
    for (class, rows) in by_class.iter().filter(|(c, _)| *c != MAIN_CLASS) {
        let ratios: Vec<f64> = rows
            .iter()
            .filter_map(|r| {
                let m = main.iter().find(|x| x.controller == r.controller)?;
                let ratio =
                    r.metrics.weighted_acceleration_rms / m.metrics.weighted_acceleration_rms;
                ratio.is_finite().then_some(ratio)
            })
            .collect();
        if ratios.is_empty() {
            continue;
        }
        let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let gd = IsoRoad::from_class(*class).displacement_psd_at_reference_m3
            / IsoRoad::from_class(MAIN_CLASS).displacement_psd_at_reference_m3;
        let root = gd.sqrt();
        homogeneous &= (lo - root).abs() <= 1e-6 * root && (hi - root).abs() <= 1e-6 * root;
        parts.push(format!(
            "class {class} (Gd(n0) × {}, sqrt = {}): a_w × {}{}",
            fmt_shortest(gd),
            fmt_sig(gd.sqrt(), 3),
            fmt_sig(lo, 4),
            if (hi - lo).abs() > 5e-4 * lo.abs() {
                format!(" to {}", fmt_sig(hi, 4))
            } else {
                String::new()
            }
        ));
    }
    if parts.is_empty() {
        return String::new();
    }
    let why = if homogeneous {
        " Every law here is positively homogeneous (linear, or a semi-active damper that switches on the signs of velocities), and the simulated roads are the same seeded record scaled, so every RMS value scales with sqrt(Gd(n0)) (the travel too): the rows keep their order, and what changes is the comfort band."
    } else {
        " The ratios differ between the laws: a nonlinear law ranks differently on a rougher road."
    };
    paragraph(&format!(
        "Against class {MAIN_CLASS}, measured: {}.{why}",
        parts.join("; ")
    ))
}

fn bands_table(data: &DataSink) -> String {
    let rows: Vec<Vec<String>> = ComfortReaction::ALL
        .iter()
        .map(|r| {
            let range = match (r.lower_bound_m_per_s2(), r.upper_bound_m_per_s2()) {
                (None, Some(hi)) => format!("< {}", fmt_shortest(hi)),
                (Some(lo), None) => format!("> {}", fmt_shortest(lo)),
                (Some(lo), Some(hi)) => format!("{} – {}", fmt_shortest(lo), fmt_shortest(hi)),
                (None, None) => "—".into(),
            };
            vec![r.label().to_string(), range]
        })
        .collect();
    table_html(
        data,
        "tab-5-comfort-reactions",
        &["reaction", "a_w (m/s²)"],
        &rows,
        1,
    )
}

fn acceleration_figure(ctx: &Context<'_>) -> Result<Plot, CliError> {
    let config = ctx.config;
    let study = config.study();
    let grid = FrequencyGrid::new(0.3, 30.0, 241, Spacing::Logarithmic)
        .map_err(|e| analysis_error(config, &e))?;
    let freqs = grid.frequencies_hz();
    let mut unweighted = Panel::new(
        "body acceleration per road velocity",
        Axis::linear("|X2''/X0'| (dB re 1 (m/s²)/(m/s))"),
    );
    let mut weighted = Panel::new(
        "the same, ISO 2631-1 Wk-weighted (what a_w integrates)",
        Axis::linear("|Wk X2''/X0'| (dB re 1 (m/s²)/(m/s))"),
    );
    for (i, &controller) in FIGURE_CONTROLLERS.iter().enumerate() {
        let response = linear_closed_loop(controller, study, ctx.design)
            .and_then(|l| frequency_response(&l, &freqs, &[Output::BodyAcceleration]))
            .map_err(|e| analysis_error(config, &e))?;
        let shape = |weighting| {
            per_road_velocity(&response, Output::BodyAcceleration, weighting)
                .map_err(|e| analysis_error(config, &e))
        };
        let (Some(plain), Some(weighted_values)) = (shape(None)?, shape(Some(Weighting::Wk))?)
        else {
            continue;
        };
        let style = STYLE_CYCLE[i % STYLE_CYCLE.len()];
        let color = PALETTE[i % PALETTE.len()];
        let db = |v: f64| 20.0 * v.log10();
        let curve = |values: &[f64]| -> Vec<(f64, f64)> {
            freqs
                .iter()
                .zip(values)
                .map(|(&f, &v)| (f, db(v)))
                .collect()
        };
        unweighted.series.push(
            Series::new(controller.name(), curve(&plain))
                .with_style(style)
                .with_color(color),
        );
        weighted.series.push(
            Series::new(controller.name(), curve(&weighted_values))
                .with_style(style)
                .with_color(color),
        );
    }
    let mut figure = Figure::new(
        "Linear laws: body acceleration per road velocity (exact)",
        Axis::log10("frequency (Hz)").with_range(grid.from_hz, grid.to_hz),
    );
    figure.panels.push(unweighted);
    figure.panels.push(weighted);
    figure.width_px = 900;
    figure.height_px = 800;
    Plot::of_figure(&figure)
}

#[cfg(test)]
mod tests {
    use super::*;
    use suspension::analysis::stochastic::stochastic_metrics;

    fn context(config: &Config, design: &suspension::lqr::DesignReport) -> String {
        let ctx = Context {
            config,
            design,
            threads: 2,
            command: "suspension report".into(),
            data: super::super::data::DataSink::new(false),
            rig_sweep: None,
        };
        let a = force_loop_section(&ctx).expect("section 4");
        let b = comparison_section(&ctx).expect("section 5");
        format!("{}\n{}", a.body, b.body)
    }

    /// The caption of Report figure 5.1: the mean square is 2q times the area under the
    /// square of the plotted curve (and a_w² under the Wk-weighted one).
    #[test]
    fn figure_5_1_caption_holds() {
        use suspension::comfort::magnitude;
        let study = suspension::params::Study::THESIS_RIG;
        let report = suspension::lqr::design(&study).unwrap();
        let loop_ = linear_closed_loop(Controller::Passive, &study, &report).unwrap();
        let q = IsoRoad::from_class(RoadClass::C)
            .velocity_intensity(SPEED_M_PER_S)
            .unwrap();
        let exact = stochastic_metrics(&loop_, q).unwrap();
        let grid = FrequencyGrid::new(1e-3, 2e3, 40_001, Spacing::Logarithmic).unwrap();
        let f = grid.frequencies_hz();
        let r = frequency_response(&loop_, &f, &[Output::BodyAcceleration]).unwrap();
        let h = r.of(Output::BodyAcceleration).unwrap();
        let (mut plain, mut weighted) = (0.0, 0.0);
        for i in 1..f.len() {
            let v = |k: usize| h[k].norm() / (2.0 * std::f64::consts::PI * f[k]);
            let w = |k: usize| magnitude(Weighting::Wk, f[k]).unwrap();
            let df = f[i] - f[i - 1];
            plain += 0.5 * df * (v(i).powi(2) + v(i - 1).powi(2));
            weighted += 0.5 * df * ((v(i) * w(i)).powi(2) + (v(i - 1) * w(i - 1)).powi(2));
        }
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(rel((2.0 * q * plain).sqrt(), exact.body_acceleration_rms) < 1e-3);
        assert!(rel((2.0 * q * weighted).sqrt(), exact.weighted_acceleration_rms) < 1e-3);
    }

    /// The summary's lines of section 4: on the preset the lock-up with the diagnosis's
    /// c_eq = 2451 N·s/m, 1.09 × the critical 2248 N·s/m (the numbers the section's test
    /// below finds in its body) and the sizing's 54.52-fold valve; with a valve twice the
    /// recommended one (Csp = 0.00327 > 0.001635), no lock-up and no larger valve.
    #[test]
    fn summary_lines_of_the_force_loop() {
        let findings = |sets: &[String]| {
            let config = Config::load(None, None, sets).unwrap();
            let design = suspension::lqr::design(config.study()).unwrap();
            let ctx = Context {
                config: &config,
                design: &design,
                threads: 2,
                command: "suspension report".into(),
                data: super::super::data::DataSink::new(false),
                rig_sweep: None,
            };
            force_loop_section(&ctx).expect("section 4").findings
        };
        let preset = findings(&[]);
        assert_eq!(preset.len(), 2);
        let (lock, valve) = (&preset[0], &preset[1]);
        assert_eq!(lock.lead, "Lock-up.");
        assert_eq!(lock.link, "force-loop-diagnosis");
        for needle in ["locked up", "c_eq = 2451 N·s/m", "1.09 ×", "(2248 N·s/m)"] {
            assert!(lock.text.contains(needle), "{needle}: {}", lock.text);
        }
        assert_eq!(valve.link, "valve-sizing");
        for needle in ["50-fold", "finds 54.5-fold", "tracks the ideal law"] {
            assert!(valve.text.contains(needle), "{needle}: {}", valve.text);
        }
        let large = findings(&["hydraulic.flow_coefficient=0.00327".to_string()]);
        assert_eq!(large.len(), 2);
        assert!(
            large[0].text.contains("does not lock the axle to the body"),
            "{}",
            large[0].text
        );
        assert!(
            large[1].text.contains("already meets every criterion"),
            "{}",
            large[1].text
        );
    }

    #[test]
    fn sections_of_the_preset_show_the_lock_up_and_every_controller() {
        let config = Config::load(None, None, &[]).unwrap();
        let design = suspension::lqr::design(config.study()).unwrap();
        let html = context(&config, &design);
        for needle in ["2451", "2248", "1.09", "54.52", "183.6", "3.367", "316.4"] {
            assert!(html.contains(needle), "{needle} missing");
        }
        for c in Controller::ALL {
            assert!(html.contains(&format!("<td class=\"l\">{}</td>", c.name())));
        }
        assert!(html.contains("fig-valve-check") && html.contains("fig-ride-body-acceleration"));
        assert!(!html.contains("could not be computed"));
    }

    #[test]
    fn a_road_no_valve_can_serve_is_a_note_not_a_failure() {
        let sets = ["road.amplitude=0.5".to_string()];
        let config = Config::load(None, None, &sets).unwrap();
        let design = suspension::lqr::design(config.study()).unwrap();
        let html = context(&config, &design);
        assert!(html.contains("The valve sizing could not be computed"));
        assert!(html.contains("c_eq"));
    }
}
