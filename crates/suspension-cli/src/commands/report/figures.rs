//! Section 3 of the report: the thesis's figures, recomputed.
//!
//! Every figure is computed here from the configured model, with the library: the linear
//! "theoretical" loops exactly (`analysis::frequency`, complex solves), the rig's
//! hydraulic loop as periodic steady states of the nonlinear model
//! (`analysis::hydraulic_runs::hydraulic_frequency_response`) and as time runs
//! (`simulate_hydraulic`, through [`crate::runs`]). The charts come from
//! [`crate::plots`]; the captions say what the thesis's figure showed, what the
//! recomputation shows, in numbers, and why they differ where they do.

use suspension::analysis::actuator::desired_force;
use suspension::analysis::frequency::{
    frequency_response, invariant_points, FrequencyGrid, FrequencyResponse, InvariantPoint,
};
use suspension::analysis::hydraulic_runs::{
    hydraulic_frequency_response, HydraulicPoint, RunSettings,
};
use suspension::analysis::periodic::PeriodicOptions;
use suspension::analysis::{linear_closed_loop, Controller, LinearClosedLoop, Output};
use suspension::hydraulic::{force_loop_diagnosis, DesiredForce, ForceLoopDiagnosis};
use suspension_plot::{Color, LineStyle, PALETTE};

use super::data::DataSink;
use super::{escape, figure_html, paragraph, table_html, Context, Section};
use crate::config::{find_key, Config};
use crate::error::design_error;
use crate::error::{analysis_error, hydraulic_error};
use crate::error::{CliError, Kind};
use crate::output::{fmt_shortest, fmt_sig};
use crate::plots::{self, BodyAxleCurve, TimeCurve, TimePanel};
use crate::responses::{ideal_db, ideal_response};
use crate::runs::{hydraulic_run, ideal_run, InputForm, RunSpec, SimRun};

/// Points of the hydraulic sweeps from 1 to 15 Hz: 0.25 Hz steps (the grid of the shared
/// rig sweep, [`super::Context::rig_sweep`]).
const HYDRAULIC_POINTS: usize = super::RIG_SWEEP_POINTS;
/// Step of the extra points around a hydraulic sweep's body peak (Hz), four each side.
const REFINE_STEP_HZ: f64 = 0.05;
/// Csp·Kf of the thesis's "high gain" runs, Figures 5.3 and 5.4 (m³/(s·V·√Pa)).
const HIGH_GAIN_PRODUCT: f64 = 150e-9;
/// The servo-gain study of Figures 5.12 and 5.13: multiples of the configured Csp (for
/// the preset 3e−5, 1.5e−4, 3e−4 and 1.5e−3, i.e. Csp·Kf = 3e−9 … 150e−9).
const CSP_FACTORS: [f64; 4] = [1.0, 5.0, 10.0, 50.0];
/// The second reading of the rig's valve (docs/model.md section 2.5): Kf this many
/// times larger and Csp as many times smaller (for the preset Kf = 3e−4 m/V, Csp = 1e−5).
const SPLIT_FACTOR: f64 = 3.0;
/// Piston leakage of Figure 5.10 (m³/s/Pa): the largest value the thesis studied.
const LEAKAGE: f64 = 1e-10;
/// Length of the step runs (s) and their sampling (s).
const STEP_DURATION_S: f64 = 2.0;
const STEP_OUTPUT_S: f64 = 0.0025;
/// The thesis's claims the captions test: Fig 5.1 (sub-optimal within 2 dB of optimal,
/// 1–10 Hz) and the high-gain loop within 0.75 dB of the theory (README, tested).
const FIG_5_1_BAND_DB: f64 = 2.0;
const HIGH_GAIN_BAND_DB: f64 = 0.75;

/// Section 3: figures 5.1, 5.2, 5.3/5.4, 5.8/5.9, 5.10, 5.12/5.13.
pub fn figures_section(ctx: &Context<'_>) -> Result<Section, CliError> {
    let mut body = String::new();
    body.push_str(&intro(ctx));
    let mut figures = 0;
    let mut push = |number: &str, r: Result<(String, usize), CliError>| match or_note(r) {
        Ok(Ok((html, count))) => {
            body.push_str(&html);
            figures += count;
            Ok(())
        }
        Ok(Err(e)) => {
            body.push_str(&missing(number, &e));
            Ok(())
        }
        Err(e) => Err(in_figure(number, e)),
    };
    push("5.1", figure_5_1(ctx))?;
    push("5.2", figure_5_2(ctx))?;
    push("5.3–5.9", hydraulic_figures(ctx))?;
    push("5.10", figure_5_10(ctx))?;
    push("5.12 and 5.13", figures_5_12_5_13(ctx))?;
    Ok(Section {
        id: "figures",
        title: "3. The thesis's figures, recomputed".into(),
        body,
        figures,
        findings: Vec::new(),
    })
}

// ----------------------------------------------------------------------------- shared

/// Say which figure an error comes from.
fn in_figure(number: &str, e: CliError) -> CliError {
    CliError {
        message: format!("report figure {number}: {}", e.message),
        ..e
    }
}

/// A highlighted paragraph of plain text.
fn note(text: &str) -> String {
    format!("<p class=\"note\">{}</p>\n", escape(text))
}

/// A dB value with two decimals (— when not finite).
fn db(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        "—".to_string()
    }
}

/// A frequency (Hz) with 3 significant digits.
fn hz(f: f64) -> String {
    fmt_sig(f, 3)
}

/// A length in mm from metres, 3 significant digits.
fn mm(m: f64) -> String {
    fmt_sig(1e3 * m, 3)
}

/// Colour `i` of the palette.
fn color(i: usize) -> Color {
    PALETTE[i % PALETTE.len()]
}

/// The configuration with the numeric key `dotted` set to `value`, validated.
fn with_key(config: &Config, dotted: &str, value: f64) -> Result<Config, CliError> {
    let (_, key) = find_key(dotted)
        .ok_or_else(|| CliError::internal(format!("the report names an unknown key {dotted}")))?;
    config.with_value(key, value, &fmt_shortest(value))
}

/// The configuration with the choice key `dotted` set to `choice`, validated.
fn with_choice(config: &Config, dotted: &str, choice: &str) -> Result<Config, CliError> {
    let (_, key) = find_key(dotted)
        .ok_or_else(|| CliError::internal(format!("the report names an unknown key {dotted}")))?;
    let index = key.choice_index(choice).ok_or_else(|| {
        CliError::internal(format!(
            "the report names an unknown choice {dotted} = {choice}"
        ))
    })?;
    config.with_value(key, index, choice)
}

/// The thesis's 1–15 Hz range on a 0.05 Hz grid, for the exact responses.
fn fine_grid() -> FrequencyGrid {
    FrequencyGrid::THESIS
}

/// The 1–15 Hz grid of the hydraulic sweeps (0.25 Hz).
fn hydraulic_grid(config: &Config) -> Result<FrequencyGrid, CliError> {
    super::rig_sweep_grid().map_err(|e| analysis_error(config, &e))
}

/// One linear loop's body and axle response with its invariant points.
fn linear_response(
    config: &Config,
    closed_loop: &LinearClosedLoop,
    frequencies: &[f64],
) -> Result<(FrequencyResponse, Vec<InvariantPoint>), CliError> {
    let error = |e| analysis_error(config, &e);
    let response = frequency_response(
        closed_loop,
        frequencies,
        &[Output::BodyDisplacement, Output::AxleDisplacement],
    )
    .map_err(error)?;
    let invariants = invariant_points(closed_loop).map_err(error)?;
    Ok((response, invariants))
}

/// The invariant point of `output`.
fn invariant(points: &[InvariantPoint], output: Output) -> Option<&InvariantPoint> {
    points.iter().find(|p| p.output == output)
}

/// The (f, dB) values of `output` of an exact response.
fn db_values(response: &FrequencyResponse, output: Output) -> Vec<(f64, f64)> {
    (0..response.frequency_hz.len())
        .map(|i| (response.frequency_hz[i], ideal_db(response, output, i)))
        .collect()
}

/// The largest finite value of (f, v) points: (f, v).
fn peak(points: impl IntoIterator<Item = (f64, f64)>) -> Option<(f64, f64)> {
    points
        .into_iter()
        .filter(|(f, v)| f.is_finite() && v.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// The largest |a − b| of two curves on the same frequencies, within `from..=to` Hz:
/// (f, |a − b|).
fn max_difference(a: &[(f64, f64)], b: &[(f64, f64)], from: f64, to: f64) -> Option<(f64, f64)> {
    peak(
        a.iter()
            .zip(b)
            .filter(|((f, _), _)| *f >= from - 1e-9 && *f <= to + 1e-9)
            .map(|(&(f, x), &(_, y))| (f, (x - y).abs())),
    )
}

/// "X dB at F Hz", or "—".
fn at(p: Option<(f64, f64)>) -> String {
    p.map_or("—".to_string(), |(f, v)| {
        format!("{} dB at {} Hz", db(v), hz(f))
    })
}

/// The first lines of the section: how the figures were computed.
fn intro(ctx: &Context<'_>) -> String {
    let study = ctx.config.study();
    let mut out = paragraph(&format!(
        "Each figure of the thesis's chapter 5 is recomputed from the configured model ({}). The thesis ran its simulation at every whole hertz from 1 to 15 Hz and drew splines through the points; here the linear (\"theoretical\", ideal-actuator) loops are exact complex solves every 0.05 Hz, and the hydraulic loop is the periodic steady state of the nonlinear model every 0.25 Hz ({HYDRAULIC_POINTS} points from 1 to 15 Hz), plus the invariant point's frequency and eight points 0.05 Hz apart around the body peak, on a road sine of amplitude X0 = {} mm (road.amplitude, {} mm peak to peak; the rig's cam gave 8.2 mm). Magnitudes are 20 log10 of peak-to-peak output over peak-to-peak road (thesis eq 5.1), which for a linear loop is |X/X0| in dB. The step runs are the thesis's step test: the axle held {} mm up and released at t = 0 on a flat road.",
        ctx.config.describe_sources(),
        mm(study.road.amplitude),
        mm(2.0 * study.road.amplitude),
        mm(suspension::hydraulic::HydraulicModel::THESIS_STEP_AXLE_OFFSET_M),
    ));
    out.push_str(&paragraph(
        "The thesis's Figures 5.8 and 5.9 also carry points measured on the rig, and Figure 5.10 a recorded step; no measurements ship with the toolkit, so only the modelled curves are recomputed. Solid lines are the hydraulic model (or the law itself in Figures 5.1 and 5.2), dashed lines the ideal actuator, which produces the law's force exactly.",
    ));
    out
}

// ------------------------------------------------------------------------ Figure 5.1

fn figure_5_1(ctx: &Context<'_>) -> Result<(String, usize), CliError> {
    let config = ctx.config;
    let grid = fine_grid();
    let frequencies = grid.frequencies_hz();
    let error = |e| analysis_error(config, &e);
    let optimal_loop =
        linear_closed_loop(Controller::Optimal, config.study(), ctx.design).map_err(error)?;
    let sub_loop =
        linear_closed_loop(Controller::SubOptimal, config.study(), ctx.design).map_err(error)?;
    let (optimal, invariants) = linear_response(config, &optimal_loop, &frequencies)?;
    let (sub, sub_invariants) = linear_response(config, &sub_loop, &frequencies)?;
    let curves = [
        BodyAxleCurve::ideal("optimal LQR", LineStyle::Solid, color(0), &optimal),
        BodyAxleCurve::ideal("sub-optimal LQR", LineStyle::Dashed, color(1), &sub),
    ];
    let body_invariant = invariant(&invariants, Output::BodyDisplacement);
    let svg = plots::body_axle_frequency_svg(
        "Figure 5.1: optimal and sub-optimal LQR, ideal actuator",
        &curves,
        body_invariant,
        &grid,
        0.0,
    )?;

    let (ob, oa) = (
        db_values(&optimal, Output::BodyDisplacement),
        db_values(&optimal, Output::AxleDisplacement),
    );
    let (sb, sa) = (
        db_values(&sub, Output::BodyDisplacement),
        db_values(&sub, Output::AxleDisplacement),
    );
    let body_diff = max_difference(&sb, &ob, 1.0, 10.0);
    let axle_diff = max_difference(&sa, &oa, 1.0, 10.0);
    let caption = "Figure 5.1. Body x2 and axle x1 response to the road displacement x0 of the optimal (full-state) and the sub-optimal (four-signal) LQR law, with the force u produced exactly, 1–15 Hz. Compare the dashed sub-optimal curves with the solid optimal ones; both body curves pass through the invariant point (the circle).";
    let mut notes = format!(
        "The thesis's figure shows the two laws' curves \"within 2 dB over the range 1 Hertz to 10 Hertz\" and the body curves through the invariant point. Recomputed: from 1 to 10 Hz the sub-optimal law differs from the optimal by at most {} on the body and {} on the axle",
        diff_at(body_diff),
        diff_at(axle_diff),
    );
    let over: Vec<f64> = sa
        .iter()
        .zip(&oa)
        .filter(|((f, x), (_, y))| *f <= 10.0 + 1e-9 && (x - y).abs() > FIG_5_1_BAND_DB)
        .map(|((f, _), _)| *f)
        .collect();
    let body_over = sb
        .iter()
        .zip(&ob)
        .any(|((f, x), (_, y))| *f <= 10.0 + 1e-9 && (x - y).abs() > FIG_5_1_BAND_DB);
    if let Some(first) = over.first() {
        let whole = over.iter().find(|f| (*f - f.round()).abs() < 1e-9).map_or(
            "at none of the thesis's whole-hertz points".to_string(),
            |f| {
                format!(
                    "among the thesis's whole-hertz points first at {} Hz",
                    hz(*f)
                )
            },
        );
        notes.push_str(&format!(
            ": the axle curves part by more than 2 dB first at {} Hz ({whole}), so the thesis's 2 dB holds for the body{} and for the axle below about {} Hz.",
            hz(*first),
            if body_over { " only in part" } else { "" },
            hz(*first)
        ));
    } else if body_over {
        notes.push_str(
            ": the body curves part by more than the thesis's 2 dB somewhere below 10 Hz.",
        );
    } else {
        notes.push_str(", as the thesis says.");
    }
    if let (Some(o), Some(s)) = (
        body_invariant,
        invariant(&sub_invariants, Output::BodyDisplacement),
    ) {
        notes.push_str(&format!(
            " Both body responses pass through the invariant point |X2/X0| = M1/M2 = {} dB at sqrt(λ/M1)/2π = {} Hz (computed {} dB and {} dB), whatever the law.",
            db(o.predicted_db()),
            fmt_sig(o.frequency_hz, 4),
            db(o.computed_db()),
            db(s.computed_db())
        ));
    }
    Ok((figure_html(&ctx.data, "fig-5-1", caption, &notes, &svg)?, 1))
}

/// "X dB (at F Hz)".
fn diff_at(p: Option<(f64, f64)>) -> String {
    p.map_or("—".to_string(), |(f, d)| {
        format!("{} dB (at {} Hz)", db(d), hz(f))
    })
}

// ------------------------------------------------------------------------ Figure 5.2

fn figure_5_2(ctx: &Context<'_>) -> Result<(String, usize), CliError> {
    let config = ctx.config;
    let grid = fine_grid();
    let frequencies = grid.frequencies_hz();
    let error = |e| analysis_error(config, &e);
    let shaped_loop = linear_closed_loop(Controller::FrequencyShaped, config.study(), ctx.design)
        .map_err(error)?;
    let optimal_loop =
        linear_closed_loop(Controller::Optimal, config.study(), ctx.design).map_err(error)?;
    let (shaped, invariants) = linear_response(config, &shaped_loop, &frequencies)?;
    let (optimal, _) = linear_response(config, &optimal_loop, &frequencies)?;
    // The thesis's printed eq-4.10 law (labelled as the thesis's), where it stabilises.
    let fs = &ctx.design.frequency_shaped;
    let printed = match &fs.thesis_printed {
        Ok(law) => {
            let l = LinearClosedLoop::from_augmented_feedback(
                &ctx.design.vehicle,
                &fs.optimal.state_matrix,
                &fs.optimal.input_matrix,
                &law.equivalent_gain,
                config.study().vehicle.spring_stiffness,
                0.0,
            )
            .map_err(|e| design_error(config, &e))?;
            Some(linear_response(config, &l, &frequencies)?.0)
        }
        Err(_) => None,
    };
    let mut curves = vec![BodyAxleCurve::ideal(
        "frequency-shaped LQR (computed, stabilising)",
        LineStyle::Solid,
        color(2),
        &shaped,
    )];
    if let Some(p) = &printed {
        curves.push(BodyAxleCurve::ideal(
            "thesis's printed eq 4.10 law",
            LineStyle::DashDot,
            color(3),
            p,
        ));
    }
    curves.push(BodyAxleCurve::ideal(
        "optimal LQR (reference)",
        LineStyle::Dotted,
        color(0),
        &optimal,
    ));
    let svg = plots::body_axle_frequency_svg(
        "Figure 5.2: the frequency-shaped LQR against the optimal one, ideal actuator",
        &curves,
        invariant(&invariants, Output::BodyDisplacement),
        &grid,
        0.0,
    )?;

    let shaped_body = db_values(&shaped, Output::BodyDisplacement);
    let shaped_axle = db_values(&shaped, Output::AxleDisplacement);
    let optimal_body = db_values(&optimal, Output::BodyDisplacement);
    let body_peak = peak(shaped_body.iter().copied());
    let axle_peak = peak(shaped_axle.iter().copied());
    let optimal_peak = peak(optimal_body.iter().copied());
    let combined = invariant(&invariants, Output::SuspensionTravel).map(|p| p.frequency_hz);
    let caption = "Figure 5.2. Body x2 and axle x1 response of the frequency-shaped LQR (PID filter on the suspension travel, with the integral ∫(x2 − x1) dt as a fifth state), ideal actuator, beside the optimal LQR. Compare the frequency-shaped law's body and axle resonance with the optimal law's curves; every body curve passes through the invariant point (the circle).";
    let mut notes = format!(
        "The thesis's figure shows the frequency-shaped law's body and axle curves (the OCR of its scale is unreadable); its law is the printed eq 4.10, whose gains are a non-stabilising Riccati solution turned into C1..C5 with the wrong φ (docs/errata.md erratum 1.5). Recomputed with the stabilising design: the integral term makes the suspension stiff at low frequency, so body and axle move together on the tyre spring and resonate: the body peaks at {} and the axle at {}, near sqrt(λ/(M1 + M2))/2π = {} Hz, where the optimal law's largest body response is {}.",
        at(body_peak),
        at(axle_peak),
        combined.map_or("—".to_string(), |f| fmt_sig(f, 4)),
        at(optimal_peak),
    );
    match &printed {
        Some(p) => notes.push_str(&format!(
            " The printed law (dash-dot) peaks at {} on the body.",
            at(peak(db_values(p, Output::BodyDisplacement)))
        )),
        None => {
            notes.push_str(" The printed law does not stabilise this vehicle and is not drawn.")
        }
    }
    notes.push_str(" Every body curve passes through the invariant point.");
    Ok((figure_html(&ctx.data, "fig-5-2", caption, &notes, &svg)?, 1))
}

// ------------------------------------------------------- Figures 5.3, 5.4, 5.8, 5.9

/// A hydraulic frequency response beside its ideal loop.
struct HydraulicFigure {
    /// The configuration it ran.
    config: Config,
    /// The controller.
    controller: Controller,
    /// The steady states, sorted by frequency.
    points: Vec<HydraulicPoint>,
    /// The ideal loop at the same frequencies.
    ideal_same: FrequencyResponse,
    /// The ideal loop on the 0.05 Hz grid (the dashed curve).
    ideal_fine: FrequencyResponse,
    /// The ideal loop's invariant points.
    invariants: Vec<InvariantPoint>,
    /// The linearised force loop (docs/model.md section 3.6).
    force_loop: ForceLoopDiagnosis,
}

/// The numbers a caption quotes.
struct HydraulicNumbers {
    body_peak: Option<(f64, f64)>,
    axle_peak: Option<(f64, f64)>,
    ideal_at_body_peak: f64,
    body_diff: Option<(f64, f64)>,
    axle_diff: Option<(f64, f64)>,
    /// The hydraulic body response at the invariant point's frequency (dB).
    body_at_invariant: Option<(f64, f64)>,
    /// max |Xsp| over the sweep (m).
    peak_spool_m: f64,
    /// The frequencies (Hz) with the spool clamped during part of the period.
    clamped_hz: Option<(f64, f64)>,
}

impl HydraulicFigure {
    fn numbers(&self) -> HydraulicNumbers {
        let body: Vec<(f64, f64)> = self
            .points
            .iter()
            .map(|p| (p.frequency_hz, p.body_db))
            .collect();
        let axle: Vec<(f64, f64)> = self
            .points
            .iter()
            .map(|p| (p.frequency_hz, p.axle_db))
            .collect();
        let ideal_body = db_values(&self.ideal_same, Output::BodyDisplacement);
        let ideal_axle = db_values(&self.ideal_same, Output::AxleDisplacement);
        let body_peak = peak(body.iter().copied());
        let ideal_at_body_peak = body_peak
            .and_then(|(f, _)| ideal_body.iter().find(|(g, _)| *g == f))
            .map_or(f64::NAN, |(_, v)| *v);
        let body_at_invariant =
            invariant(&self.invariants, Output::BodyDisplacement).and_then(|p| {
                body.iter()
                    .find(|(f, _)| (f - p.frequency_hz).abs() < 1e-9)
                    .copied()
            });
        let clamped: Vec<f64> = self
            .points
            .iter()
            .filter(|p| p.spool_saturated_fraction > 0.0)
            .map(|p| p.frequency_hz)
            .collect();
        HydraulicNumbers {
            body_peak,
            axle_peak: peak(axle.iter().copied()),
            ideal_at_body_peak,
            body_diff: max_difference(&body, &ideal_body, 1.0, 15.0),
            axle_diff: max_difference(&axle, &ideal_axle, 1.0, 15.0),
            body_at_invariant,
            peak_spool_m: self
                .points
                .iter()
                .map(|p| p.peak_spool_m)
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max),
            clamped_hz: clamped.first().zip(clamped.last()).map(|(a, b)| (*a, *b)),
        }
    }

    fn spool_limit_m(&self) -> f64 {
        self.config.study().actuator.spool_limit
    }

    /// Csp·Kf (m³/(s·V·√Pa)).
    fn product(&self) -> f64 {
        let a = &self.config.study().actuator;
        a.servo_gain()
    }

    fn svg(&self, title: &str) -> Result<plots::Plot, CliError> {
        let label = format!("{}, hydraulic actuator", self.controller.name());
        hydraulic_svg(title, &[(self, label)])
    }
}

/// Hydraulic responses (solid, one colour each) beside the first one's ideal loop
/// (dashed black), with the invariant point and the peak spool position.
fn hydraulic_svg(
    title: &str,
    runs: &[(&HydraulicFigure, String)],
) -> Result<plots::Plot, CliError> {
    let Some((first, _)) = runs.first() else {
        return Err(CliError::internal("a hydraulic figure without runs"));
    };
    let mut curves: Vec<BodyAxleCurve> = runs
        .iter()
        .enumerate()
        .map(|(i, (f, label))| {
            BodyAxleCurve::hydraulic(label.clone(), LineStyle::Solid, color(i + 1), &f.points)
        })
        .collect();
    curves.push(BodyAxleCurve::ideal(
        format!("{}, ideal actuator (theory)", first.controller.name()),
        LineStyle::Dashed,
        color(0),
        &first.ideal_fine,
    ));
    plots::body_axle_frequency_svg(
        title,
        &curves,
        invariant(&first.invariants, Output::BodyDisplacement),
        &fine_grid(),
        first.spool_limit_m(),
    )
}

/// The nonlinear response of `law` at `frequencies` (no progress bar: the report has
/// its own line).
fn sweep(
    config: &Config,
    law: DesiredForce,
    frequencies: &[f64],
    threads: usize,
) -> Result<Vec<HydraulicPoint>, CliError> {
    hydraulic_frequency_response(
        config.study(),
        law,
        frequencies,
        &RunSettings::DEFAULT,
        &PeriodicOptions::DEFAULT,
        threads,
        |_, _| {},
    )
    .map_err(|e| analysis_error(config, &e))
}

/// The hydraulic response of `controller` for `config`: the 0.25 Hz grid with the
/// invariant point's frequency, then eight points around the body peak.
fn hydraulic_figure(
    ctx: &Context<'_>,
    config: Config,
    controller: Controller,
    shared: Option<&[HydraulicPoint]>,
) -> Result<HydraulicFigure, CliError> {
    // Only [hydraulic] keys differ from the report's configuration, so its designs hold.
    let law = desired_force(controller, config.study(), ctx.design)
        .map_err(|e| analysis_error(&config, &e))?;
    let study = config.study();
    let force_loop = force_loop_diagnosis(
        &study.actuator,
        &study.vehicle,
        law.loop_factor(&study.vehicle),
    )
    .map_err(|e| hydraulic_error(&config, &e))?;
    let fine = fine_grid().frequencies_hz();
    let (ideal_fine, invariants) = ideal_response(&config, ctx.design, controller, &fine)?;
    let grid = hydraulic_grid(&config)?.frequencies_hz();
    // The sweep already run on this grid for the same rig and law (each point depends on
    // its own frequency only), or this one's own.
    let mut points = match shared.filter(|s| {
        s.len() == grid.len()
            && s.iter()
                .zip(&grid)
                .all(|(p, f)| p.frequency_hz.to_bits() == f.to_bits())
    }) {
        Some(s) => s.to_vec(),
        None => sweep(&config, law, &grid, ctx.threads)?,
    };
    if let Some(p) = invariant(&invariants, Output::BodyDisplacement) {
        if (1.0..=15.0).contains(&p.frequency_hz)
            && grid.iter().all(|f| (f - p.frequency_hz).abs() > 1e-9)
        {
            points.extend(sweep(&config, law, &[p.frequency_hz], ctx.threads)?);
        }
    }
    if let Some(top) = points
        .iter()
        .filter(|p| p.body_db.is_finite())
        .max_by(|a, b| a.body_db.total_cmp(&b.body_db))
        .map(|p| p.frequency_hz)
    {
        let extra: Vec<f64> = (1..=4)
            .flat_map(|k| {
                let d = k as f64 * REFINE_STEP_HZ;
                [top - d, top + d]
            })
            .filter(|f| (1.0..=15.0).contains(f))
            .filter(|f| points.iter().all(|p| (p.frequency_hz - f).abs() > 1e-6))
            .collect();
        if !extra.is_empty() {
            points.extend(sweep(&config, law, &extra, ctx.threads)?);
        }
    }
    points.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    let same: Vec<f64> = points.iter().map(|p| p.frequency_hz).collect();
    let (ideal_same, _) = ideal_response(&config, ctx.design, controller, &same)?;
    Ok(HydraulicFigure {
        config,
        controller,
        points,
        ideal_same,
        ideal_fine,
        invariants,
        force_loop,
    })
}

/// A value with 4 significant digits, written shortest (`1.5e-3`, `3e-9`).
fn sig(v: f64) -> String {
    let rounded: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    fmt_shortest(rounded)
}

/// A signed dB difference, `+1.23` or `−0.45`.
fn signed(v: f64) -> String {
    if v.is_finite() && v >= 0.0 {
        format!("+{v:.2}")
    } else {
        db(v)
    }
}

/// A signed frequency difference (Hz), 2 significant digits.
fn signed_sig(v: f64) -> String {
    if v.abs() < 1e-9 {
        "0".to_string()
    } else if v.is_finite() && v > 0.0 {
        format!("+{}", fmt_sig(v, 2))
    } else {
        fmt_sig(v, 2)
    }
}

/// The legend text of one reading of the valve constants.
fn reading_label(config: &Config, what: &str) -> String {
    let a = &config.study().actuator;
    format!(
        "hydraulic, Kf = {} m/V, Csp = {} ({what})",
        sig(a.spool_gain),
        sig(a.flow_coefficient)
    )
}

/// `Kf = … m/V, Csp = …` in words.
fn split_text(config: &Config) -> String {
    let a = &config.study().actuator;
    format!(
        "Kf = {} m/V, Csp = {} m³/s/(m·√Pa)",
        sig(a.spool_gain),
        sig(a.flow_coefficient)
    )
}

/// The flow of the fully open valve at its rated drop (L/min): Csp·Xmax·sqrt(Δp/2), the
/// library's rating.
fn open_valve_l_per_min(config: &Config) -> f64 {
    let a = &config.study().actuator;
    suspension::analysis::valve_sizing::rated_flow_m3_per_s(a.flow_coefficient, a.spool_limit)
        * suspension::analysis::valve_sizing::LPM_PER_M3_PER_S
}

/// The largest |change| of the axle response between two hydraulic runs, at the
/// frequencies both have within `from..=to` Hz: (f, |Δ| dB).
fn curve_change(
    a: &HydraulicFigure,
    b: &HydraulicFigure,
    from: f64,
    to: f64,
) -> Option<(f64, f64)> {
    peak(a.points.iter().filter_map(|p| {
        let q = b
            .points
            .iter()
            .find(|q| (q.frequency_hz - p.frequency_hz).abs() < 1e-9)?;
        (p.frequency_hz >= from - 1e-9 && p.frequency_hz <= to + 1e-9)
            .then(|| (p.frequency_hz, (q.axle_db - p.axle_db).abs()))
    }))
}

/// `Csp = …, Kf = …, Csp·Kf = …` of a configuration.
fn gains_text(config: &Config) -> String {
    let a = &config.study().actuator;
    format!(
        "Csp = {} m³/s/(m·√Pa), Kf = {} m/V, Csp·Kf = {} m³/(s·V·√Pa)",
        sig(a.flow_coefficient),
        sig(a.spool_gain),
        sig(a.servo_gain())
    )
}

/// The spool in words: its peak against the limit, and where it is clamped.
fn spool_text(n: &HydraulicNumbers, limit_m: f64) -> String {
    match n.clamped_hz {
        Some((a, b)) => format!(
            "the spool reaches its {} mm limit (clamped during part of the period) from {} to {} Hz",
            mm(limit_m),
            hz(a),
            hz(b)
        ),
        None => format!(
            "the spool peaks at {} mm and never reaches its {} mm limit",
            mm(n.peak_spool_m),
            mm(limit_m)
        ),
    }
}

/// The force loop's equivalent damper between the masses, in words (thesis section 5.4,
/// docs/model.md section 3.6).
fn damping_text(d: &ForceLoopDiagnosis) -> String {
    let ratio = d.damping_ratio_to_critical;
    format!(
        "Linearised, the force loop puts a damper c_eq = A²/(Kce + γ·A·Kq·Kf·Klc) = {} N·s/m between the masses (in series with the {:.2e} N/m hydraulic spring), {} times the body's critical damping 2·sqrt(ks·M2) = {} N·s/m: {}",
        fmt_sig(d.equivalent_damping_n_s_per_m, 3),
        d.hydraulic_stiffness_n_per_m,
        fmt_sig(ratio, 2),
        fmt_sig(d.body_critical_damping_n_s_per_m, 4),
        if ratio >= 0.5 {
            "a stiff damper that locks the axle to the body (the thesis's diagnosis: too little gain in the inner force loop)."
        } else if ratio >= 0.1 {
            "enough to couple the masses noticeably."
        } else {
            "too soft to couple the masses, so the actuator force follows the desired force."
        }
    )
}

fn hydraulic_figures(ctx: &Context<'_>) -> Result<(String, usize), CliError> {
    let base = ctx.config;
    let kf = base.study().actuator.spool_gain;
    let csp = base.study().actuator.flow_coefficient;
    let run = |config: Result<Config, CliError>, controller| {
        or_note(config.and_then(|c| hydraulic_figure(ctx, c, controller, None)))
    };
    let high = || with_key(base, "hydraulic.flow_coefficient", HIGH_GAIN_PRODUCT / kf);
    // The second reading of the rig's constants (docs/model.md section 2.5): the same
    // Csp·Kf with Kf three times larger, which limits the spool near the lock-up peak.
    let split = |k: f64| {
        with_key(base, "hydraulic.spool_gain", k * SPLIT_FACTOR * kf)
            .and_then(|c| with_key(&c, "hydraulic.flow_coefficient", csp / SPLIT_FACTOR))
    };
    let f53 = run(high(), Controller::SubOptimal)?;
    let f54 = run(high(), Controller::FrequencyShaped)?;
    // The rig as configured: the sweep run once for this figure and the valve check.
    let f58 = or_note(hydraulic_figure(
        ctx,
        base.clone(),
        Controller::SubOptimal,
        ctx.rig_sweep.as_deref(),
    ))?;
    let f59 = run(
        with_key(base, "hydraulic.spool_gain", 2.0 * kf),
        Controller::SubOptimal,
    )?;
    let f58s = run(split(1.0), Controller::SubOptimal)?;
    let f59s = run(split(2.0), Controller::SubOptimal)?;

    let mut out = String::new();
    let mut count = 0;
    for (number, id, f) in [("5.3", "fig-5-3", &f53), ("5.4", "fig-5-4", &f54)] {
        match f {
            Ok(f) => {
                out.push_str(&high_gain_figure(&ctx.data, number, id, f)?);
                count += 1;
            }
            Err(e) => out.push_str(&missing(number, e)),
        }
    }
    match &f58 {
        Ok(f) => {
            out.push_str(&figure_5_8(&ctx.data, f, f58s.as_ref())?);
            count += 1;
        }
        Err(e) => out.push_str(&missing("5.8", e)),
    }
    match &f59 {
        Ok(f) => {
            out.push_str(&figure_5_9(
                &ctx.data,
                f,
                f58.as_ref().ok(),
                f59s.as_ref(),
                f58s.as_ref().ok(),
            )?);
            count += 1;
        }
        Err(e) => out.push_str(&missing("5.9", e)),
    }
    let runs: Vec<(&str, &HydraulicFigure)> = [
        ("5.3", &f53),
        ("5.4", &f54),
        ("5.8", &f58),
        ("5.8, same Csp·Kf", &f58s),
        ("5.9", &f59),
        ("5.9, same Csp·Kf", &f59s),
    ]
    .into_iter()
    .filter_map(|(n, f)| f.as_ref().ok().map(|f| (n, f)))
    .collect();
    if !runs.is_empty() {
        out.push_str(&hydraulic_table(&ctx.data, &runs));
    }
    Ok((out, count))
}

/// An error the configuration explains (the model leaving its range, a response that
/// does not settle, a derived value out of bounds) is kept, to be shown as a note in
/// place of its figure; any other error stops the report.
fn or_note<T>(r: Result<T, CliError>) -> Result<Result<T, CliError>, CliError> {
    match r {
        Err(e) if e.kind != Kind::Input => Err(e),
        other => Ok(other),
    }
}

/// The note in place of a figure that could not be computed.
fn missing(number: &str, e: &CliError) -> String {
    note(&format!(
        "Figure {number} could not be recomputed for this configuration: {}{}",
        e.message,
        e.hint
            .as_deref()
            .map_or(String::new(), |h| format!(" (hint: {h})"))
    ))
}

/// Figures 5.3 and 5.4: the high-gain loop against the theory.
fn high_gain_figure(
    data: &DataSink,
    number: &str,
    id: &str,
    f: &HydraulicFigure,
) -> Result<String, CliError> {
    let thesis_law = f.controller.name();
    let n = f.numbers();
    let svg = f.svg(&format!(
        "Figure {number}: {thesis_law} LQR, hydraulic actuator at Csp·Kf = {}, against the theory",
        sig(f.product())
    ))?;
    let worst = n
        .body_diff
        .map(|d| d.1)
        .into_iter()
        .chain(n.axle_diff.map(|d| d.1))
        .fold(0.0_f64, f64::max);
    let caption = format!(
        "Figure {number}. The {thesis_law} LQR through the rig's hydraulic actuator with the servo-valve gain raised to Csp·Kf = 150e−9 ({}), against the theoretical loop (the same law with an ideal actuator). See how closely the solid hydraulic curves follow the dashed ideal ones: the largest gap from 1 to 15 Hz is {} on the body and {} on the axle.",
        gains_text(&f.config),
        diff_at(n.body_diff),
        diff_at(n.axle_diff),
    );
    let mut notes = format!(
        "The thesis's figure shows the modelled body and axle curves close to the theoretical ones (\"able to perform very similarly\"). Recomputed: from 1 to 15 Hz the largest |hydraulic − ideal| is {} on the body and {} on the axle; {}.",
        diff_at(n.body_diff),
        diff_at(n.axle_diff),
        spool_text(&n, f.spool_limit_m()),
    );
    notes.push_str(&if worst <= HIGH_GAIN_BAND_DB {
        format!(
            " That is within {} dB: at this gain the actuator force tracks the desired force.",
            HIGH_GAIN_BAND_DB
        )
    } else {
        format!(
            " That is more than {} dB: even at this gain the force loop departs from the ideal force somewhere in the range.",
            HIGH_GAIN_BAND_DB
        )
    });
    notes.push(' ');
    notes.push_str(&damping_text(&f.force_loop));
    if f.controller == Controller::FrequencyShaped {
        notes.push_str(" The law is the computed (stabilising) design with the actuator asked for u − ks·(x1 − x2), not the thesis's printed eq 4.10 (see Figure 5.2).");
    }
    if let Some((fi, v)) = n.body_at_invariant {
        notes.push_str(&format!(
            " The hydraulic body response at the invariant point ({} Hz) is {} dB.",
            fmt_sig(fi, 4),
            db(v)
        ));
    }
    figure_html(data, id, &caption, &notes, &svg)
}

/// Figure 5.8: the rig's original set-up, with the second reading when it ran.
fn figure_5_8(
    data: &DataSink,
    f58: &HydraulicFigure,
    split: Result<&HydraulicFigure, &CliError>,
) -> Result<String, CliError> {
    let n58 = f58.numbers();
    let mut runs = vec![(f58, reading_label(&f58.config, "as configured"))];
    if let Ok(s) = split {
        runs.push((s, reading_label(&s.config, "same Csp·Kf")));
    }
    let svg = hydraulic_svg(
        &format!(
            "Figure 5.8: the rig's set-up, sub-optimal LQR, Csp·Kf = {} m³/(s·V·√Pa)",
            sig(f58.product())
        ),
        &runs,
    )?;
    let in_phase = match (n58.body_peak, n58.axle_peak) {
        (Some((_, b)), Some((_, a))) => format!(", with the axle {} dB above the body", db(a - b)),
        _ => String::new(),
    };
    let combined = invariant(&f58.invariants, Output::SuspensionTravel)
        .map_or("—".to_string(), |p| fmt_sig(p.frequency_hz, 3));
    let caption = format!(
        "Figure 5.8. The rig as first set up (Csp·Kf = {} m³/(s·V·√Pa), spool limit {} mm), sub-optimal LQR, against the theory. See the resonance of the solid hydraulic curves (body peak {}) beside the dashed ideal-actuator curves, and the spool position where it reaches its limit.",
        sig(f58.product()),
        mm(f58.spool_limit_m()),
        at(n58.body_peak),
    );
    let mut notes = format!(
        "The thesis's figure shows measured points and its model with \"a sharp resonance at approximately 3.4 Hertz\", body and axle moving together like one mass on the tyre spring, and spool limiting over about 2.5–4.0 Hz, which it says raises the peak. Recomputed with the constants as configured ({}): the body peaks at {} (the ideal actuator gives {} dB there), near the frequency of both masses together on the tyre spring, sqrt(λ/(M1 + M2))/2π = {combined} Hz{in_phase}; {}. {}",
        gains_text(&f58.config),
        at(n58.body_peak),
        db(n58.ideal_at_body_peak),
        spool_text(&n58, f58.spool_limit_m()),
        damping_text(&f58.force_loop),
    );
    match split {
        Ok(s) => {
            let ns = s.numbers();
            let tension = match (n58.clamped_hz, ns.clamped_hz) {
                (None, Some(_)) => "The constants leave one thing unresolved (docs/model.md section 2.5): here the lock-up needs no spool limiting, whereas the thesis says the limit shapes the peak.",
                _ => "Only the product Csp·Kf matters while the spool is inside its limit; the split matters once it is limited (docs/model.md section 2.5).",
            };
            notes.push_str(&format!(
                " {tension} With the same product split as {} the body peaks at {} and {}; but then the fully open valve passes Csp·Xmax·sqrt({} MPa) = {} L/min at the valve's rated {} MPa drop, against its {} L/min rating ({} L/min as configured).",
                split_text(&s.config),
                at(ns.body_peak),
                spool_text(&ns, s.spool_limit_m()),
                fmt_shortest(suspension::analysis::valve_sizing::RATED_EDGE_DROP_PA / 1e6),
                fmt_sig(open_valve_l_per_min(&s.config), 2),
                fmt_shortest(suspension::analysis::valve_sizing::RATED_TOTAL_VALVE_DROP_PA / 1e6),
                fmt_shortest(suspension::analysis::valve_sizing::CATALOGUE_RATED_FLOW_LPM),
                fmt_sig(open_valve_l_per_min(&f58.config), 2),
            ));
        }
        Err(e) => notes.push_str(&format!(
            " The second reading of the constants (the same Csp·Kf with Kf × {}) could not be computed: {}.",
            fmt_shortest(SPLIT_FACTOR),
            e.message.trim_end_matches('.')
        )),
    }
    figure_html(data, "fig-5-8", &caption, &notes, &svg)
}

/// Figure 5.9: the servo loop gain doubled, beside Figure 5.8's runs where they ran.
fn figure_5_9(
    data: &DataSink,
    f59: &HydraulicFigure,
    f58: Option<&HydraulicFigure>,
    split: Result<&HydraulicFigure, &CliError>,
    split58: Option<&HydraulicFigure>,
) -> Result<String, CliError> {
    let n59 = f59.numbers();
    let mut runs = vec![(f59, reading_label(&f59.config, "Kf doubled"))];
    if let Ok(s) = split {
        runs.push((s, reading_label(&s.config, "same Csp·Kf, Kf doubled")));
    }
    let svg = hydraulic_svg(
        &format!(
            "Figure 5.9: servo loop gain doubled (Kf × 2), sub-optimal LQR, Csp·Kf = {} m³/(s·V·√Pa)",
            sig(f59.product())
        ),
        &runs,
    )?;
    // The body peak of `after` and its change from `before` (Figure 5.8's run).
    let shift = |before: Option<&HydraulicFigure>, after: &HydraulicNumbers| match (
        before.and_then(|b| b.numbers().body_peak),
        after.body_peak,
    ) {
        (Some((f8, d8)), Some((f9, d9))) => (
            format!(
                "{} ({} dB and {} Hz from Figure 5.8's)",
                at(Some((f9, d9))),
                signed(d9 - d8),
                signed_sig(f9 - f8)
            ),
            d9 - d8,
        ),
        (_, p) => (at(p), f64::NAN),
    };
    let (literal_shift, literal_change) = shift(f58, &n59);
    let caption = format!(
        "Figure 5.9. The rig with the valve drive amplified twice (Kf doubled), sub-optimal LQR, against the theory. Compare the hydraulic body peak, {literal_shift}, with Figure 5.8's, and the dashed ideal-actuator curves."
    );
    let mut notes = format!(
        "The thesis's figure shows only a slight change near the peak and at higher frequencies: body and axle still almost exactly in phase and the resonant peak near 3.4 Hz unchanged. Recomputed with the constants as configured, doubled ({}): the body peaks at {literal_shift}; {}.",
        gains_text(&f59.config),
        spool_text(&n59, f59.spool_limit_m()),
    );
    if let Some(f58) = f58 {
        notes.push_str(&format!(
            " Doubling Kf halves the force loop's equivalent damper between the masses, c_eq = {} → {} N·s/m ({} → {} times the body's critical damping){}.",
            fmt_sig(f58.force_loop.equivalent_damping_n_s_per_m, 4),
            fmt_sig(f59.force_loop.equivalent_damping_n_s_per_m, 4),
            fmt_sig(f58.force_loop.damping_ratio_to_critical, 2),
            fmt_sig(f59.force_loop.damping_ratio_to_critical, 2),
            if n59.clamped_hz.is_none() && literal_change < -1.0 {
                ": without spool limiting that damps the lock-up mode, so the peak falls, unlike the thesis's"
            } else {
                ""
            }
        ));
    }
    match split {
        Ok(s) => {
            let ns = s.numbers();
            let (split_shift, split_change) = shift(split58, &ns);
            notes.push_str(&format!(
                " With the spool-limiting split doubled ({}) the body peaks at {split_shift}{}",
                split_text(&s.config),
                if ns.clamped_hz.is_some() && split_change.abs() < 1.0 {
                    ": the clamped spool caps the flow near the peak, so the peak stays, as the thesis found"
                } else {
                    ""
                }
            ));
            match split58.and_then(|b| curve_change(b, s, 5.0, 15.0)) {
                Some(change) => notes.push_str(&format!(
                    "; the change is away from the peak, up to {} on the axle from 5 to 15 Hz.",
                    diff_at(Some(change))
                )),
                None => notes.push('.'),
            }
        }
        Err(e) => notes.push_str(&format!(
            " The second reading doubled could not be computed: {}.",
            e.message.trim_end_matches('.')
        )),
    }
    figure_html(data, "fig-5-9", &caption, &notes, &svg)
}

/// The hydraulic runs in one table.
fn hydraulic_table(data: &DataSink, runs: &[(&str, &HydraulicFigure)]) -> String {
    let rows: Vec<Vec<String>> = runs
        .iter()
        .map(|(number, f)| {
            let n = f.numbers();
            let a = &f.config.study().actuator;
            vec![
                number.to_string(),
                f.controller.name().to_string(),
                sig(a.flow_coefficient),
                sig(a.spool_gain),
                sig(f.product()),
                n.body_peak.map_or("—".into(), |p| db(p.1)),
                n.body_peak.map_or("—".into(), |p| hz(p.0)),
                db(n.ideal_at_body_peak),
                n.axle_peak.map_or("—".into(), |p| db(p.1)),
                n.body_diff.map_or("—".into(), |p| db(p.1)),
                n.axle_diff.map_or("—".into(), |p| db(p.1)),
                mm(n.peak_spool_m),
                n.clamped_hz
                    .map_or("—".into(), |(a, b)| format!("{}–{}", hz(a), hz(b))),
            ]
        })
        .collect();
    let mut out = paragraph(
        "The hydraulic frequency responses in numbers (the peaks on the 0.25 Hz grid refined to 0.05 Hz around the body peak; |Δ| against the ideal actuator from 1 to 15 Hz):",
    );
    out.push_str(&table_html(
        data,
        "tab-3-hydraulic",
        &[
            "figure",
            "controller",
            "Csp (m³/s/(m·√Pa))",
            "Kf (m/V)",
            "Csp·Kf (m³/(s·V·√Pa))",
            "body peak (dB)",
            "at (Hz)",
            "ideal there (dB)",
            "axle peak (dB)",
            "max |Δ| body (dB)",
            "max |Δ| axle (dB)",
            "peak spool (mm)",
            "spool clamped (Hz)",
        ],
        &rows,
        2,
    ));
    out
}

// ----------------------------------------------------------------------- Figure 5.10

/// The thesis step test.
fn step_spec() -> RunSpec {
    RunSpec {
        form: InputForm::ThesisStep,
        balanced: false,
        duration_s: STEP_DURATION_S,
        output_step_s: STEP_OUTPUT_S,
        seed: 0,
    }
}

/// The largest value of a run's column.
fn column_max(run: &SimRun, column: &str) -> f64 {
    run.column(column).map_or(f64::NAN, |v| {
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    })
}

/// The smallest value of a run's column.
fn column_min(run: &SimRun, column: &str) -> f64 {
    run.column(column).map_or(f64::NAN, |v| {
        v.iter().copied().fold(f64::INFINITY, f64::min)
    })
}

/// A run's integrator warning, if any, as a sentence.
fn plan_warning(label: &str, run: &SimRun) -> String {
    run.plan
        .as_ref()
        .and_then(|p| p.warning.as_deref())
        .map_or(String::new(), |w| format!(" ({label}: {w})"))
}

fn figure_5_10(ctx: &Context<'_>) -> Result<(String, usize), CliError> {
    let base = ctx.config;
    let spec = step_spec();
    let settings = RunSettings::DEFAULT;
    let controller = Controller::SubOptimal;
    let tight = with_key(base, "hydraulic.leakage", 0.0)?;
    let leaky = with_choice(
        &with_key(base, "hydraulic.leakage", LEAKAGE)?,
        "hydraulic.leakage_form",
        "mass-conserving",
    )?;
    let ideal = ideal_run(base, ctx.design, controller, &spec)?;
    let without = hydraulic_run(&tight, ctx.design, controller, &spec, &settings)?;
    let with = hydraulic_run(&leaky, ctx.design, controller, &spec, &settings)?;
    // The thesis's own (non-conserving, Figure 5.11) form at the same Cp: it may leave
    // the model's range, which is then said, not drawn.
    let thesis_form = with_choice(
        &with_key(base, "hydraulic.leakage", LEAKAGE)?,
        "hydraulic.leakage_form",
        "thesis-figure-5.11",
    )?;
    let thesis_run = or_note(hydraulic_run(
        &thesis_form,
        ctx.design,
        controller,
        &spec,
        &settings,
    ))?;
    // What the leak does to the steady state (the thesis: "no significant effect").
    let frequencies = hydraulic_grid(base)?.frequencies_hz();
    let law = |c: &Config| {
        desired_force(controller, c.study(), ctx.design).map_err(|e| analysis_error(c, &e))
    };
    let sine_change = or_note((|| {
        let tight_sine = sweep(&tight, law(&tight)?, &frequencies, ctx.threads)?;
        let leaky_sine = sweep(&leaky, law(&leaky)?, &frequencies, ctx.threads)?;
        Ok(peak(tight_sine.iter().zip(&leaky_sine).map(|(a, b)| {
            (a.frequency_hz, (b.body_db - a.body_db).abs())
        })))
    })())?;

    let cp = fmt_shortest(LEAKAGE);
    let mut curves = vec![
        TimeCurve {
            label: "hydraulic, no leakage (Cp = 0)".into(),
            run: &without,
            style: LineStyle::Solid,
            color: color(1),
        },
        TimeCurve {
            label: format!("hydraulic, Cp = {cp} m³/s/Pa, mass-conserving"),
            run: &with,
            style: LineStyle::Solid,
            color: color(2),
        },
    ];
    if let Ok(run) = &thesis_run {
        curves.push(TimeCurve {
            label: format!("hydraulic, Cp = {cp} m³/s/Pa, thesis's Figure 5.11 form"),
            run,
            style: LineStyle::DashDot,
            color: color(3),
        });
    }
    curves.push(TimeCurve {
        label: "ideal actuator".into(),
        run: &ideal,
        style: LineStyle::Dashed,
        color: color(0),
    });
    let svg = plots::time_panels_svg(
        "Figure 5.10: the step test with and without piston leakage, sub-optimal LQR",
        &curves,
        &[
            TimePanel {
                column: "body_m",
                title: "body displacement x2",
                label: "x2 (mm)",
                scale: 1e3,
            },
            TimePanel {
                column: "axle_m",
                title: "axle displacement x1",
                label: "x1 (mm)",
                scale: 1e3,
            },
        ],
    )?;
    let settle = |r: &SimRun| {
        r.summary
            .body_settling_time_s
            .map_or("beyond the run".to_string(), |t| {
                format!("{} s", fmt_sig(t, 3))
            })
    };
    let caption = format!(
        "Figure 5.10. The thesis's step test (axle released from {} mm), sub-optimal LQR at the configured gain ({}), with and without leakage across the piston, and with the ideal actuator. Compare how far the body dips and how fast it settles with and without the leak, against the dashed ideal actuator.",
        mm(suspension::hydraulic::HydraulicModel::THESIS_STEP_AXLE_OFFSET_M),
        gains_text(base),
    );
    let mut notes = format!(
        "The thesis's figure compares a simulated and a recorded step: the model was more damped than the rig, and adding leakage Cp in its Figure 5.11 form brought the model toward the recording, \"with no significant effect on the steady state response\" up to Cp = 1e−10. Recomputed without leakage: the body dips to {} mm and settles (2 %) in {}, the axle undershoots to {} mm. With Cp = {cp} m³/s/Pa in the mass-conserving form: the body dips to {} mm, overshoots to {} mm and settles in {}, the axle undershoots to {} mm; with the ideal actuator the body dips to {} mm and settles in {}, the axle undershoots to {} mm. A mass-conserving leak is a bypass across the piston: it relieves the lock-up (the axle moves relative to the body again) instead of only shifting the mean chamber pressure, as the thesis's form does (docs/model.md section 2.5), so it changes the steady state too{}.",
        mm(column_min(&without, "body_m")),
        settle(&without),
        mm(column_min(&without, "axle_m")),
        mm(column_min(&with, "body_m")),
        mm(column_max(&with, "body_m")),
        settle(&with),
        mm(column_min(&with, "axle_m")),
        mm(column_min(&ideal, "body_m")),
        settle(&ideal),
        mm(column_min(&ideal, "axle_m")),
        match &sine_change {
            Ok(change) => format!(
                ": the body's sine response (1–15 Hz, 0.25 Hz steps) moves by up to {}",
                diff_at(*change)
            ),
            Err(e) => format!(
                " (the sine responses could not be computed here: {})",
                e.message.trim_end_matches('.')
            ),
        },
    );
    match &thesis_run {
        Ok(run) => notes.push_str(&format!(
            " The thesis's form at the same Cp (dash-dot) dips to {} mm.",
            mm(column_min(run, "body_m"))
        )),
        Err(e) => notes.push_str(&format!(
            " The thesis's Figure 5.11 form at the same Cp, which creates fluid (it adds the leak to both chambers), is not drawn: its run stops with \"{}\".",
            e.message.trim_end_matches('.')
        )),
    }
    notes.push_str(&plan_warning("no leakage", &without));
    notes.push_str(&plan_warning("leakage", &with));
    Ok((
        figure_html(&ctx.data, "fig-5-10", &caption, &notes, &svg)?,
        1,
    ))
}

// -------------------------------------------------------------- Figures 5.12 and 5.13

fn figures_5_12_5_13(ctx: &Context<'_>) -> Result<(String, usize), CliError> {
    let base = ctx.config;
    let spec = step_spec();
    let settings = RunSettings::DEFAULT;
    let controller = Controller::SubOptimal;
    let csp = base.study().actuator.flow_coefficient;
    let kf = base.study().actuator.spool_gain;
    let mut runs: Vec<(f64, SimRun)> = Vec::with_capacity(CSP_FACTORS.len());
    for factor in CSP_FACTORS {
        let value = factor * csp;
        let config = with_key(base, "hydraulic.flow_coefficient", value)?;
        runs.push((
            value,
            hydraulic_run(&config, ctx.design, controller, &spec, &settings)?,
        ));
    }
    let ideal = ideal_run(base, ctx.design, controller, &spec)?;
    let mut curves: Vec<TimeCurve<'_>> = runs
        .iter()
        .enumerate()
        .map(|(i, (value, run))| TimeCurve {
            label: format!("Csp = {} (Csp·Kf = {})", sig(*value), sig(value * kf)),
            run,
            style: LineStyle::Solid,
            color: color(i + 1),
        })
        .collect();
    curves.push(TimeCurve {
        label: "ideal actuator".into(),
        run: &ideal,
        style: LineStyle::Dashed,
        color: color(0),
    });
    let axle_svg = plots::time_panels_svg(
        "Figure 5.12: axle step responses with increasing Csp (m³/s/(m·√Pa)), sub-optimal LQR",
        &curves,
        &[TimePanel {
            column: "axle_m",
            title: "axle displacement x1",
            label: "x1 (mm)",
            scale: 1e3,
        }],
    )?;
    let body_svg = plots::time_panels_svg(
        "Figure 5.13: body step responses with increasing Csp (m³/s/(m·√Pa)), sub-optimal LQR",
        &curves,
        &[TimePanel {
            column: "body_m",
            title: "body displacement x2",
            label: "x2 (mm)",
            scale: 1e3,
        }],
    )?;
    let (Some((low_csp, low)), Some((high_csp, high))) = (runs.first(), runs.last()) else {
        return Err(CliError::internal("the servo-gain study has no runs"));
    };
    let thesis = "The thesis's figure shows the sub-optimal step for increasing Csp: low values give lightly damped, oscillatory responses, and at Csp = 150e−5 (Csp·Kf = 150e−9 with Kf = 1e−4 m/V) the step is very close to the ideal.";
    let axle_caption = format!(
        "Figure 5.12. Axle x1 after the step test's release from {} mm, sub-optimal LQR through the hydraulic actuator for Csp = {} m³/s/(m·√Pa) ({} times the configured value; Kf = {} m/V), and with the ideal actuator. Compare the steps for increasing Csp with the dashed ideal-actuator step.",
        mm(suspension::hydraulic::HydraulicModel::THESIS_STEP_AXLE_OFFSET_M),
        runs.iter()
            .map(|(v, _)| sig(*v))
            .collect::<Vec<_>>()
            .join(", "),
        CSP_FACTORS
            .iter()
            .map(|f| fmt_shortest(*f))
            .collect::<Vec<_>>()
            .join(", "),
        fmt_shortest(kf),
    );
    let axle_notes = format!(
        "{thesis} Recomputed: the axle undershoots to {} mm at Csp = {} and {} mm at Csp = {}, against {} mm with the ideal actuator.",
        mm(column_min(low, "axle_m")),
        sig(*low_csp),
        mm(column_min(high, "axle_m")),
        sig(*high_csp),
        mm(column_min(&ideal, "axle_m")),
    );
    let settle = |r: &SimRun| {
        r.summary
            .body_settling_time_s
            .map_or("beyond the run".to_string(), |t| {
                format!("{} s", fmt_sig(t, 3))
            })
    };
    let body_caption = "Figure 5.13. Body x2 in the same runs. Compare the body's dip and settling for increasing Csp with the dashed ideal actuator's.";
    let body_notes = format!(
        "{thesis} Recomputed: the body dips to {} mm and settles (2 %) in {} at Csp = {}, and to {} mm in {} at Csp = {}; the ideal actuator gives {} mm in {}.",
        mm(column_min(low, "body_m")),
        settle(low),
        sig(*low_csp),
        mm(column_min(high, "body_m")),
        settle(high),
        sig(*high_csp),
        mm(column_min(&ideal, "body_m")),
        settle(&ideal),
    );
    let mut out = figure_html(&ctx.data, "fig-5-12", &axle_caption, &axle_notes, &axle_svg)?;
    out.push_str(&figure_html(
        &ctx.data,
        "fig-5-13",
        body_caption,
        &body_notes,
        &body_svg,
    )?);
    let rows: Vec<Vec<String>> = runs
        .iter()
        .map(|(value, r)| {
            vec![
                sig(*value),
                sig(value * kf),
                mm(column_min(r, "body_m")),
                mm(column_min(r, "axle_m")),
                settle(r),
                r.summary.peak_spool_m.map_or("—".to_string(), mm),
                r.plan
                    .as_ref()
                    .map_or("exact", |p| p.kind.name())
                    .to_string(),
            ]
        })
        .chain(std::iter::once(vec![
            "ideal actuator".to_string(),
            "—".into(),
            mm(column_min(&ideal, "body_m")),
            mm(column_min(&ideal, "axle_m")),
            settle(&ideal),
            "—".into(),
            "exact".into(),
        ]))
        .collect();
    out.push_str(&table_html(
        &ctx.data,
        "tab-3-servo-gain",
        &[
            "Csp (m³/s/(m·√Pa))",
            "Csp·Kf (m³/(s·V·√Pa))",
            "body minimum (mm)",
            "axle minimum (mm)",
            "body settling (2 %)",
            "peak spool (mm)",
            "integrator",
        ],
        &rows,
        1,
    ));
    let warnings: String = runs
        .iter()
        .map(|(v, r)| plan_warning(&format!("Csp = {}", sig(*v)), r))
        .collect();
    if !warnings.is_empty() {
        out.push_str(&note(warnings.trim()));
    }
    Ok((out, 2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::design_report;

    fn section(sets: &[String]) -> Section {
        let config = Config::load(None, None, sets).expect("the configuration");
        let design = design_report(&config).expect("the designs");
        let ctx = Context {
            config: &config,
            design: &design,
            threads: 2,
            command: "suspension report".into(),
            data: super::super::data::DataSink::new(false),
            rig_sweep: None,
        };
        let started = std::time::Instant::now();
        let s = figures_section(&ctx).expect("section 3");
        eprintln!(
            "section 3 ({sets:?}) in {:.3} s",
            started.elapsed().as_secs_f64()
        );
        s
    }

    #[test]
    fn every_thesis_figure_is_drawn_with_its_numbers() {
        let s = section(&[]);
        assert_eq!(s.id, "figures");
        assert_eq!(s.figures, s.body.matches("<figure").count());
        for id in [
            "5-1", "5-2", "5-3", "5-4", "5-8", "5-9", "5-10", "5-12", "5-13",
        ] {
            assert!(
                s.body.contains(&format!("<figure id=\"fig-{id}\">")),
                "figure {id}"
            );
        }
        assert_eq!(s.figures, 9);
        for bad in ["NaN", "nan dB", "inf"] {
            assert!(!s.body.contains(bad), "{bad} in the section");
        }
        // The preset's findings (README): the high-gain loop tracks the theory within
        // 0.75 dB, the rig's set-up locks up with a peak near 3.3 Hz.
        assert!(s.body.contains("That is within 0.75 dB"), "Figure 5.3/5.4");
        assert!(s.body.contains("locks the axle to the body"), "Figure 5.8");
    }

    #[test]
    fn a_run_the_model_cannot_follow_becomes_a_note() {
        // A 20 mm road sine drives a chamber below 0 Pa absolute at the rig's set-up:
        // those figures are replaced by a note, the others are still drawn.
        let s = section(&["road.amplitude=0.02".to_string()]);
        assert_eq!(s.figures, s.body.matches("<figure").count());
        assert!(s.figures < 9 && s.figures >= 4, "{} figures", s.figures);
        assert!(
            s.body
                .contains("<p class=\"note\">Figure 5.8 could not be recomputed"),
            "the note in place of Figure 5.8"
        );
        assert!(s.body.contains("<figure id=\"fig-5-1\">"));
    }

    #[test]
    fn another_vehicle_gives_the_section_too() {
        let s = section(&[
            "vehicle.body_mass=90".to_string(),
            "hydraulic.spool_gain=2e-4".to_string(),
        ]);
        assert_eq!(s.figures, 9);
    }
}
