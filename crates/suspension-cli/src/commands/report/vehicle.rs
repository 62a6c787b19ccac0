//! Section 6 of the report, on the half and full car only (`vehicle.model = half | full`):
//! the whole vehicle. The modes of the passive car, the frequency responses of the
//! centralised and decentralised LQR beside the passive car, the ride comfort of every
//! law on ISO 8608 classes A–D at 10, 20 and 30 m/s, the actuators' demands against the
//! sized valve, and the corners' invariant points.
//!
//! Glue only: the modes are `suspension::vehicle::modes`, the responses
//! `vehicle::response`, the ride metrics `vehicle::ride` (one evaluation per law and
//! speed, carried to the other classes by `vehicle::findings::scale_ride_metrics`), the
//! demands and the capacity `analysis::car_valve_sizing`, the invariant points
//! `vehicle::findings`. A library error inside a part does not fail the page: the part
//! says what could not be computed, and why, in a note.

use suspension::analysis::car_valve_sizing::{
    size_car_actuator, ActuatorCapacity, CarSizingRequest, CarValveSizing,
};
use suspension::analysis::frequency::{magnitude_db, FrequencyGrid, Spacing};
use suspension::analysis::parallel::parallel_map;
use suspension::road::{IsoRoad, RoadClass};
use suspension::vehicle::design::{car_law, closed_loop_matrix, CarController};
use suspension::vehicle::findings::{
    class_rms_factor, corner_invariant_points, decoupled, scale_ride_metrics, CornerInvariant,
};
use suspension::vehicle::model::CarModel;
use suspension::vehicle::modes::{modes, CarMode};
use suspension::vehicle::response::{car_frequency_response, CarInput, CarOutput, CarOutputKind};
use suspension::vehicle::ride::{car_ride_metrics, CarRideMetrics, CarRoad};
use suspension::vehicle::VehicleModel;
use suspension_plot::Axis;

use super::data::DataSink;
use super::{
    figure_html, heading, heading_with_id, not_computed, paragraph, table_html, Context, Finding,
    Section,
};
use crate::config::Config;
use crate::error::{analysis_error, design_error, CliError};
use crate::output::{fmt_shortest, fmt_sig};
use crate::plots::{panels_svg, CurvePanel};
use crate::vehicle::closed_loops;

/// The speed of the frequency responses and the invariant points (m/s): the `compare`
/// default, as section 5.
pub const SPEED_M_PER_S: f64 = 20.0;
/// The speeds of the comfort table (m/s).
pub const SPEEDS_M_PER_S: [f64; 3] = [10.0, 20.0, 30.0];
/// The classes of the comfort table.
pub const CLASSES: [RoadClass; 4] = [RoadClass::A, RoadClass::B, RoadClass::C, RoadClass::D];
/// The class every law is evaluated on; the others are scaled from it.
pub const EVALUATED_CLASS: RoadClass = RoadClass::C;
/// The laws of the figures and the invariant-point table.
const COMPARED: [CarController; 3] = [
    CarController::Centralised,
    CarController::Decentralised,
    CarController::Passive,
];
/// The frequency grid of the figures: 0.1–30 Hz, logarithmic.
const GRID: (f64, f64, usize) = (0.1, 30.0, 301);

/// The section's anchor.
pub const ID: &str = "vehicle";

/// True when the page has this section: the configuration is a half or full car.
pub fn applies(config: &Config) -> bool {
    config.study().car.model.is_whole_vehicle()
}

fn sig(x: f64) -> String {
    fmt_sig(x, 4)
}

/// Section 6: the whole vehicle.
pub fn vehicle_section(ctx: &Context<'_>) -> Result<Section, CliError> {
    let config = ctx.config;
    let study = config.study();
    let Some(model) = CarModel::new(&study.car) else {
        return Err(CliError::internal(
            "the whole-vehicle section was asked for a quarter car",
        ));
    };
    let full = model.kind == VehicleModel::Full;
    let car = &study.car;
    let g = &car.geometry;
    let mut body = paragraph(&format!(
        "The configuration's vehicle is the {} car (vehicle.model = \"{}\"): sprung mass {} kg, pitch inertia {} kg·m²{}, the centre of gravity {} m behind the front axle and {} m ahead of the rear one (wheelbase L = {} m){}, the seat {} m ahead of the centre of gravity{}. Every corner has its passive spring and damper and an ideal actuator in parallel. Sections 1–5 analyse the thesis's quarter car of the keys vehicle.* (the passenger-car preset sets them to its front-left corner); this section analyses the whole vehicle through the laws of `suspension design`: the centralised LQR (one Riccati equation for the whole car, every state fed back to every actuator), the decentralised LQR (each corner's own LQR on its own measurements), the sub-optimal law, skyhook, modal skyhook and the passive car.",
        model.kind,
        model.kind,
        fmt_shortest(if full { car.body.mass } else { 0.5 * car.body.mass }),
        fmt_shortest(if full {
            car.body.pitch_inertia
        } else {
            0.5 * car.body.pitch_inertia
        }),
        if full {
            format!(", roll inertia {} kg·m²", fmt_shortest(car.body.roll_inertia))
        } else {
            String::new()
        },
        fmt_shortest(g.front_axle_to_cg),
        fmt_shortest(g.rear_axle_to_cg),
        fmt_shortest(model.wheelbase_m),
        if full {
            format!(
                ", tracks {} m front and {} m rear",
                fmt_shortest(g.front_track),
                fmt_shortest(g.rear_track)
            )
        } else {
            String::new()
        },
        fmt_shortest(g.seat_x),
        if full {
            format!(" and {} m to its left", fmt_shortest(g.seat_y))
        } else {
            String::new()
        },
    ));
    if !full {
        body.push_str(&paragraph(
            "vehicle.model = \"half\": the pitch-plane half car, with half the body mass and half the pitch inertia of the full car and one front and one rear corner. It has no roll, so the anti-phase input, the roll rows and the roll acceleration are absent (the roll acceleration counts 0 in the point vibration total value); --set vehicle.model=full gives the four-corner car.",
        ));
    }
    let mut figures = 0;

    body.push_str(&heading("6.1 Modes of the passive car"));
    match modes_part(&ctx.data, config, &model) {
        Ok(html) => body.push_str(&html),
        Err(e) => body.push_str(&not_computed("The modes", &e)),
    }

    body.push_str(&heading(&format!(
        "6.2 Frequency responses at {} m/s",
        fmt_shortest(SPEED_M_PER_S)
    )));
    match responses_part(&ctx.data, config, &model) {
        Ok((html, n)) => {
            body.push_str(&html);
            figures += n;
        }
        Err(e) => body.push_str(&not_computed("The frequency responses", &e)),
    }

    body.push_str(&heading_with_id(
        "vehicle-comfort",
        "6.3 Ride comfort on ISO 8608 roads",
    ));
    let mut findings = Vec::new();
    match comfort_part(ctx, &model) {
        Ok((html, finding)) => {
            body.push_str(&html);
            findings.extend(finding);
        }
        Err(e) => body.push_str(&not_computed("The comfort table", &e)),
    }

    body.push_str(&heading("6.4 The actuators' demands against the valve"));
    match demands_part(ctx, &model) {
        Ok(html) => body.push_str(&html),
        Err(e) => body.push_str(&not_computed("The actuators' demands", &e)),
    }

    body.push_str(&heading("6.5 The corners' invariant points"));
    match invariant_part(&ctx.data, config, &model) {
        Ok(html) => body.push_str(&html),
        Err(e) => body.push_str(&not_computed("The invariant points", &e)),
    }

    Ok(Section {
        id: ID,
        title: format!("6. The whole vehicle: the {} car", model.kind),
        body,
        figures,
        findings,
    })
}

// ------------------------------------------------------------------------------- modes

/// The modes of the passive car, as the library computes them.
pub fn passive_modes(config: &Config, model: &CarModel) -> Result<Vec<CarMode>, CliError> {
    let study = config.study();
    let law = car_law(study, model, CarController::Passive, None)
        .map_err(|e| design_error(config, &e))?;
    modes(model, &closed_loop_matrix(model, &law)).map_err(|e| analysis_error(config, &e))
}

/// A mode's shape for people: every coordinate within a tenth of the largest, largest
/// first, with its relative amplitude and its phase as a sign (in phase +, opposed −)
/// or in degrees.
fn shape_text(mode: &CarMode) -> String {
    let mut parts: Vec<&(String, f64, f64)> =
        mode.shape.iter().filter(|(_, m, _)| *m >= 0.1).collect();
    parts.sort_by(|a, b| b.1.total_cmp(&a.1));
    parts
        .iter()
        .map(|(name, m, phase)| {
            let p = phase.abs();
            let sign = if p <= 10.0 {
                String::new()
            } else if p >= 170.0 {
                "−".to_string()
            } else {
                format!(" ∠{}°", phase.round())
            };
            if sign.starts_with(' ') {
                format!("{name} {}{sign}", fmt_sig(*m, 2))
            } else {
                format!("{name} {sign}{}", fmt_sig(*m, 2))
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn modes_part(data: &DataSink, config: &Config, model: &CarModel) -> Result<String, CliError> {
    let modes = passive_modes(config, model)?;
    let rows: Vec<Vec<String>> = modes
        .iter()
        .map(|m| {
            vec![
                m.name.clone(),
                sig(m.natural_frequency_hz),
                fmt_sig(m.damping_ratio, 3),
                format!("{:.0} %", 100.0 * m.energy_share),
                shape_text(m),
            ]
        })
        .collect();
    let mut out = paragraph(
        "The eigenvalues of the passive car (springs and dampers only, every actuator force zero), one row per oscillatory pair, named after the coordinate with the largest share of the mode's kinetic energy. The shape lists every coordinate within a tenth of the largest, relative to it (heave and wheel hops in m, pitch and roll in rad: 0.5 pitch is 0.5 rad per m of the largest coordinate), with − where it moves against it.",
    );
    out.push_str(&table_html(
        data,
        "tab-6-modes",
        &[
            "mode",
            "natural frequency (Hz)",
            "damping ratio",
            "energy share",
            "shape (relative amplitude)",
        ],
        &rows,
        1,
    ));
    let (body, wheels): (Vec<&CarMode>, Vec<&CarMode>) =
        modes.iter().partition(|m| !m.name.starts_with("wheel hop"));
    let range = |v: &[&CarMode], f: fn(&CarMode) -> f64| {
        let lo = v.iter().map(|m| f(m)).fold(f64::INFINITY, f64::min);
        let hi = v.iter().map(|m| f(m)).fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    if !body.is_empty() && !wheels.is_empty() {
        let (bf0, bf1) = range(&body, |m| m.natural_frequency_hz);
        let (bz0, bz1) = range(&body, |m| m.damping_ratio);
        let (wf0, wf1) = range(&wheels, |m| m.natural_frequency_hz);
        out.push_str(&paragraph(&format!(
            "What it means: the body floats, pitches and rolls at {}–{} Hz with damping ratios {}–{}, the slow motions a passenger sees and feels (the We weighting of pitch and roll is largest there); the wheels hop at {}–{} Hz, an octave and more above, where the tyre load varies and road holding is decided. Between the two lies the 4–8 Hz band that the Wk weighting of the seat's vertical acceleration weighs most, which neither group damps: a law that damps the body's modes moves the first group, one that holds the wheels the second.",
            fmt_sig(bf0, 3),
            fmt_sig(bf1, 3),
            fmt_sig(bz0, 2),
            fmt_sig(bz1, 2),
            fmt_sig(wf0, 3),
            fmt_sig(wf1, 3),
        )));
    }
    Ok(out)
}

// --------------------------------------------------------------------------- responses

/// The outputs drawn for an input: what the input moves (in phase: heave and pitch;
/// anti-phase: roll; the other two are exactly zero on the left–right symmetric car),
/// the seat's acceleration and the first corner's travel and tyre deflection.
fn figure_outputs(input: CarInput) -> Vec<CarOutput> {
    let body = |kind| CarOutput { kind, corner: None };
    let mut v = match input {
        CarInput::AntiPhase => vec![body(CarOutputKind::Roll)],
        _ => vec![body(CarOutputKind::Heave), body(CarOutputKind::Pitch)],
    };
    v.push(body(CarOutputKind::SeatAcceleration));
    for kind in [CarOutputKind::Travel, CarOutputKind::Tyre] {
        v.push(CarOutput {
            kind,
            corner: Some(0),
        });
    }
    v
}

fn responses_part(
    data: &DataSink,
    config: &Config,
    model: &CarModel,
) -> Result<(String, usize), CliError> {
    let loops = closed_loops(config, model, &COMPARED)?;
    let grid = FrequencyGrid::new(GRID.0, GRID.1, GRID.2, Spacing::Logarithmic)
        .map_err(|e| analysis_error(config, &e))?;
    let frequencies = grid.frequencies_hz();
    let mut inputs = vec![CarInput::InPhase];
    if model.kind == VehicleModel::Full {
        inputs.push(CarInput::AntiPhase);
    }
    let mut out = paragraph(&format!(
        "Exact responses (complex solves of the closed loops, the rear wheels meeting the road L/V = {} s after the front ones) per metre of road at the front wheels, of the centralised LQR, the decentralised LQR and the passive car, in dB (20 log10 of the magnitude).",
        fmt_sig(model.wheelbase_m / SPEED_M_PER_S, 4)
    ));
    let mut figures = 0;
    for (k, input) in inputs.iter().enumerate() {
        let outputs = figure_outputs(*input);
        let mut responses = Vec::with_capacity(loops.len());
        for cl in &loops {
            responses.push(
                car_frequency_response(cl, &outputs, *input, Some(SPEED_M_PER_S), &frequencies)
                    .map_err(|e| analysis_error(config, &e))?,
            );
        }
        let panels = outputs
            .iter()
            .enumerate()
            .map(|(j, o)| CurvePanel {
                title: format!("{} ({})", o.kind.description(), o.key(model)),
                y_label: format!("magnitude (dB re 1 {})", o.kind.per_road_unit()),
                series: COMPARED
                    .iter()
                    .zip(&responses)
                    .map(|(c, r)| {
                        (
                            c.name().to_string(),
                            r.frequencies_hz
                                .iter()
                                .zip(&r.values[j])
                                .map(|(&f, &h)| (f, magnitude_db(h)))
                                .collect(),
                        )
                    })
                    .collect(),
            })
            .collect();
        let name = input.name(model);
        let svg = panels_svg(
            &format!(
                "The {} car, {name} road at {} m/s: 20 log10 |Y/Z_r|",
                model.kind,
                fmt_shortest(SPEED_M_PER_S)
            ),
            Axis::log10("frequency (Hz)").with_range(GRID.0, GRID.1),
            panels,
            false,
        )?;
        let what = match input {
            CarInput::AntiPhase => "the right wheels meet the negative of the left wheels' road: it excites roll and warp only (heave and pitch stay exactly zero on this left–right symmetric car, so they are not drawn)",
            _ => "every wheel meets the same road: heave and pitch (roll stays exactly zero on this left–right symmetric car, so it is not drawn)",
        };
        out.push_str(&figure_html(
            data,
            &format!("fig-6-{}", k + 1),
            &format!(
                "Report figure 6.{}. The {name} input at {} m/s: body motions, the seat's vertical acceleration and the {} corner's suspension travel and tyre deflection, per metre of road, for the centralised LQR, the decentralised LQR and the passive car. Compare the three laws panel by panel.",
                k + 1,
                fmt_shortest(SPEED_M_PER_S),
                model.corners[0].name
            ),
            &format!("The {name} input: {what}."),
            &svg,
        )?);
        figures += 1;
    }
    Ok((out, figures))
}

// ----------------------------------------------------------------------------- comfort

/// One law's ride metrics at one speed on the evaluated class.
pub struct Evaluated {
    /// The law.
    pub controller: CarController,
    /// The speed (m/s).
    pub speed_m_per_s: f64,
    /// Its metrics on [`EVALUATED_CLASS`].
    pub metrics: CarRideMetrics,
}

/// The road of a class at a speed, with the car's mean track.
pub fn road(model: &CarModel, config: &Config, class: RoadClass, speed: f64) -> CarRoad {
    let g = &config.study().car.geometry;
    CarRoad {
        road: IsoRoad::from_class(class),
        speed_m_per_s: speed,
        track_width_m: if model.kind == VehicleModel::Full {
            0.5 * (g.front_track + g.rear_track)
        } else {
            // Unused by the half car (one track); any positive value passes its check.
            1.0
        },
    }
}

/// Every law at every speed on [`EVALUATED_CLASS`], in parallel: the evaluations, and
/// each law that could not be evaluated with why (its first failure).
pub fn evaluate(
    ctx: &Context<'_>,
    model: &CarModel,
) -> Result<(Vec<Evaluated>, Vec<Failed>), CliError> {
    let config = ctx.config;
    let laws = CarController::ALL;
    let loops = closed_loops(config, model, &laws)?;
    let items: Vec<(usize, f64)> = (0..laws.len())
        .flat_map(|i| SPEEDS_M_PER_S.iter().map(move |&v| (i, v)))
        .collect();
    let results = parallel_map(
        &items,
        ctx.threads.max(1),
        |_, &(i, v)| car_ride_metrics(&loops[i], &road(model, config, EVALUATED_CLASS, v)),
        |_, _| {},
    );
    let mut evaluated = Vec::with_capacity(items.len());
    let mut failed: Vec<(CarController, CliError)> = Vec::new();
    for (&(i, v), r) in items.iter().zip(results) {
        match r {
            Ok(metrics) => evaluated.push(Evaluated {
                controller: laws[i],
                speed_m_per_s: v,
                metrics,
            }),
            Err(e) => {
                if !failed.iter().any(|(c, _)| *c == laws[i]) {
                    failed.push((laws[i], analysis_error(config, &e)));
                }
            }
        }
    }
    // A law is shown at every speed or not at all.
    evaluated.retain(|e| !failed.iter().any(|(c, _)| *c == e.controller));
    Ok((evaluated, failed))
}

/// A law that could not be computed, with why.
pub type Failed = (CarController, CliError);

/// One law's corners at their invariant frequency, or why they have none.
pub type LawInvariants = Result<Vec<CornerInvariant>, CliError>;

/// One note per law that could not be computed.
fn law_notes(what: &str, failed: &[(CarController, CliError)]) -> String {
    failed
        .iter()
        .map(|(c, e)| not_computed(&format!("{what} of the {} law", c.name()), e))
        .collect()
}

/// The metrics of `e` carried to `class`.
pub fn on_class(e: &Evaluated, class: RoadClass) -> Result<CarRideMetrics, CliError> {
    scale_ride_metrics(
        &e.metrics,
        &IsoRoad::from_class(EVALUATED_CLASS),
        &IsoRoad::from_class(class),
    )
    .map_err(|err| CliError::internal(format!("cannot scale the ride metrics: {err}")))
}

fn worst(
    m: &CarRideMetrics,
    value: fn(&suspension::vehicle::ride::CornerRide) -> f64,
) -> (f64, &'static str) {
    m.corners
        .iter()
        .map(|c| (value(c), c.corner))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap_or((f64::NAN, ""))
}

fn comfort_part(
    ctx: &Context<'_>,
    model: &CarModel,
) -> Result<(String, Option<Finding>), CliError> {
    let (evaluated, failed) = evaluate(ctx, model)?;
    if evaluated.is_empty() {
        return Ok((law_notes("The ride metrics", &failed), None));
    }
    let worst_error = evaluated
        .iter()
        .map(|e| e.metrics.relative_error_estimate)
        .fold(0.0, f64::max);
    let mut out = paragraph(&format!(
        "Exact ride metrics (spectral integrals of the closed loops' responses over the road's spectra: the two wheel tracks of an isotropic surface {}, the rear wheels L/V later) of every law on ISO 8608 classes A–D at {} m/s. The model is linear, and the classes differ only by their level Gd(n0) (waviness 2 for all), each 4 times the one before: every RMS value scales by exactly 2 per class, and a mean power by 4. So each law is evaluated once per speed, on class {EVALUATED_CLASS} ({} evaluations, largest relative error estimate of the integrals {}), and carried to the other classes by the factor sqrt(Gd/Gd_{EVALUATED_CLASS}) (×{} to class A, ×{} to class D); the test suite checks that this equals a direct evaluation on another class to the integrals' tolerance.",
        if model.kind == VehicleModel::Full {
            "the mean track apart"
        } else {
            "(the half car rides one)"
        },
        SPEEDS_M_PER_S
            .iter()
            .map(|v| fmt_shortest(*v))
            .collect::<Vec<_>>()
            .join(", "),
        evaluated.len(),
        fmt_sig(worst_error, 2),
        fmt_shortest(class_rms_factor(EVALUATED_CLASS, RoadClass::A)),
        fmt_shortest(class_rms_factor(EVALUATED_CLASS, RoadClass::D)),
    ));
    let mut rows = Vec::new();
    for class in CLASSES {
        for &v in &SPEEDS_M_PER_S {
            for e in evaluated.iter().filter(|e| e.speed_m_per_s == v) {
                let m = on_class(e, class)?;
                let (tyre, tyre_corner) = worst(&m, |c| c.tyre_load_ratio_rms);
                let (travel, travel_corner) = worst(&m, |c| c.travel_rms_m);
                let power: f64 = m.corners.iter().map(|c| c.power_abs_mean_w).sum();
                rows.push(vec![
                    class.to_string(),
                    fmt_shortest(v),
                    e.controller.name().to_string(),
                    sig(m.seat_weighted_rms),
                    sig(m.point_vibration_total_value),
                    format!("{} {tyre_corner}", fmt_sig(100.0 * tyre, 3)),
                    format!("{} {travel_corner}", fmt_sig(1e3 * travel, 3)),
                    sig(power),
                    m.comfort.clone(),
                ]);
            }
        }
    }
    out.push_str(&table_html(
        &ctx.data,
        "tab-6-comfort",
        &[
            "class",
            "speed (m/s)",
            "law",
            "seat a_wz, Wk (m/s²)",
            "a_v (m/s²)",
            "tyre load RMS / static, worst corner (%)",
            "travel RMS, worst corner (mm)",
            "Σ mean |power| of the actuators (W)",
            "comfort (ISO 2631-1 Annex C)",
        ],
        &rows,
        3,
    ));
    out.push_str(&paragraph(
        "a_wz: the Wk-weighted RMS vertical acceleration at the seat; a_v: the point vibration total value at the seat, sqrt(a_wz² + (0.63 a_wrx)² + (0.40 a_wry)²) with the We-weighted roll and pitch accelerations (ISO 2631-1 clause 8.2), whose Annex C reaction is the last column; tyre load: the RMS dynamic tyre load over the static wheel load at the corner where it is largest (road holding: at 100 % the wheel would leave the road about a third of the time); power: the mean |u (ż_b − ż_u)| of each actuator, summed over the corners (0 for the passive car).",
    ));
    out.push_str(&law_notes("The ride metrics", &failed));
    Ok((out, comfort_finding(model, &evaluated)))
}

/// The summary's line on the whole vehicle: the law with the least seat a_wz on the
/// evaluated class at [`SPEED_M_PER_S`] (a row of the comfort table), against the passive
/// car.
fn comfort_finding(model: &CarModel, evaluated: &[Evaluated]) -> Option<Finding> {
    let at_speed = || {
        evaluated
            .iter()
            .filter(|e| e.speed_m_per_s == SPEED_M_PER_S && e.metrics.seat_weighted_rms.is_finite())
    };
    let best = at_speed().min_by(|a, b| {
        a.metrics
            .seat_weighted_rms
            .total_cmp(&b.metrics.seat_weighted_rms)
    })?;
    let passive = at_speed()
        .find(|e| e.controller == CarController::Passive)
        .map(|p| {
            format!(
                ", against the passive car's a_wz = {} m/s² and a_v = {} m/s² ({})",
                fmt_sig(p.metrics.seat_weighted_rms, 3),
                fmt_sig(p.metrics.point_vibration_total_value, 3),
                p.metrics.comfort
            )
        })
        .unwrap_or_default();
    Some(Finding::new(
        "The whole vehicle.",
        format!(
            "On the {} car, on class {EVALUATED_CLASS} at {} m/s, the most comfortable seat is the {} law's: a_wz = {} m/s², point vibration total a_v = {} m/s² ({}){passive}.",
            model.kind,
            fmt_shortest(SPEED_M_PER_S),
            best.controller.name(),
            fmt_sig(best.metrics.seat_weighted_rms, 3),
            fmt_sig(best.metrics.point_vibration_total_value, 3),
            best.metrics.comfort,
        ),
        "vehicle-comfort",
        "section 6.3",
    ))
}

// ----------------------------------------------------------------------------- demands

/// The law the actuator is sized for: `size-valve`'s default (the sub-optimal law, the
/// most demanding of the preset's).
const SIZING_LAW: CarController = CarController::SubOptimal;

/// The active laws' demands on the worst road of the comfort table.
pub struct Demands {
    /// The sized actuator (`size-valve`'s default road and law).
    pub sizing: CarValveSizing,
    /// Its capacity.
    pub capacity: ActuatorCapacity,
    /// The worst class and speed (m/s) of the table.
    pub road: (RoadClass, f64),
    /// Each active law's demand there.
    pub laws: Vec<(CarController, CarValveSizing)>,
    /// The active laws whose demand could not be computed, with why.
    pub failed: Vec<(CarController, CliError)>,
}

/// The demands of every active law on class D at the table's top speed, and the actuator
/// sized by `size-valve`'s defaults.
pub fn demands(config: &Config, model: &CarModel) -> Result<Demands, CliError> {
    let study = config.study();
    let law = |c| car_law(study, model, c, None).map_err(|e| design_error(config, &e));
    let sizing = size_car_actuator(study, model, &law(SIZING_LAW)?, &CarSizingRequest::DEFAULT)
        .map_err(|e| analysis_error(config, &e))?;
    let capacity = ActuatorCapacity::of(&sizing.sized).map_err(|e| analysis_error(config, &e))?;
    // The roughest class and the fastest speed: every RMS demand grows with both (the
    // road's velocity spectrum is proportional to Gd(n0) V for waviness 2).
    let class = CLASSES[CLASSES.len() - 1];
    let speed = SPEEDS_M_PER_S[SPEEDS_M_PER_S.len() - 1];
    let request = CarSizingRequest {
        road: IsoRoad::from_class(class),
        speed_m_per_s: speed,
        ..CarSizingRequest::DEFAULT
    };
    let (mut laws, mut failed) = (Vec::new(), Vec::new());
    for c in CarController::ALL {
        if c == CarController::Passive {
            continue;
        }
        match law(c).and_then(|l| {
            size_car_actuator(study, model, &l, &request).map_err(|e| analysis_error(config, &e))
        }) {
            Ok(s) => laws.push((c, s)),
            Err(e) => failed.push((c, e)),
        }
    }
    Ok(Demands {
        sizing,
        capacity,
        road: (class, speed),
        laws,
        failed,
    })
}

fn demands_part(ctx: &Context<'_>, model: &CarModel) -> Result<String, CliError> {
    let config = ctx.config;
    let d = demands(config, model)?;
    let cap = &d.capacity;
    let k_p = CarSizingRequest::DEFAULT.peak_factor;
    let (class, speed) = d.road;
    let request = &d.sizing.request;
    let mut out = paragraph(&format!(
        "The actuator of `suspension size-valve` (its defaults: the {} law on class {} at {} m/s, peaks {}σ at ≤ 2/3 of the drop) has A = {} m² and Csp = {} m³/s/(m·√Pa) (the configured actuator: A = {} m², Csp = {}). Its force capacity is the stall force A (Ps − Pe) = {} N, its velocity capacity the no-load flow of the fully open valve over the area, Csp Xmax sqrt((Ps − Pe)/2)/A = {} m/s; between the two the valve's flow–pressure limit allows v_max sqrt(1 − |F|/F_max). Each active law's demand below is on the roughest and fastest road of the table, class {class} at {} m/s: the exact RMS force and extension rate of each corner (as the sizing computes them: the road's band 0.01–10 cycles/m, the larger of coherent and independent tracks) and their {}σ peaks, against that actuator.",
        SIZING_LAW.name(),
        RoadClass::classify(request.road.displacement_psd_at_reference_m3)
            .map(|c| c.to_string())
            .unwrap_or_else(|_| "?".into()),
        fmt_shortest(request.speed_m_per_s),
        fmt_shortest(k_p),
        sig(d.sizing.piston_area_m2),
        sig(d.sizing.flow_coefficient),
        sig(d.sizing.configured.piston_area_y),
        sig(d.sizing.configured.flow_coefficient),
        sig(cap.force_n),
        sig(cap.velocity_m_per_s),
        fmt_shortest(speed),
        fmt_shortest(k_p),
    ));
    let mut rows = Vec::new();
    let mut over: Vec<&'static str> = Vec::new();
    let mut within: Vec<&'static str> = Vec::new();
    for (c, s) in &d.laws {
        let mut any = false;
        for corner in &s.corners {
            let peak_rate = k_p * corner.rms_extension_rate_m_per_s;
            let force_ok = corner.peak_force_n <= cap.force_n;
            let rate_ok = peak_rate <= cap.velocity_m_per_s;
            let both_ok = cap.holds(corner.peak_force_n, peak_rate);
            any |= !both_ok;
            let verdict = match (force_ok, rate_ok, both_ok) {
                (true, true, true) => "within".to_string(),
                (true, true, false) => "beyond the flow–pressure limit".to_string(),
                (false, true, _) => "force exceeds".to_string(),
                (true, false, _) => "rate exceeds".to_string(),
                (false, false, _) => "force and rate exceed".to_string(),
            };
            rows.push(vec![
                c.name().to_string(),
                corner.corner.to_string(),
                sig(corner.rms_force_n),
                sig(corner.peak_force_n),
                format!("{:.0} %", 100.0 * corner.peak_force_n / cap.force_n),
                sig(corner.rms_extension_rate_m_per_s),
                sig(peak_rate),
                format!("{:.0} %", 100.0 * peak_rate / cap.velocity_m_per_s),
                verdict,
            ]);
        }
        if any {
            over.push(c.name());
        } else {
            within.push(c.name());
        }
    }
    out.push_str(&table_html(
        &ctx.data,
        "tab-6-demands",
        &[
            "law",
            "corner",
            "RMS force (N)",
            "peak force (N)",
            "of F_max",
            "RMS extension rate (m/s)",
            "peak rate (m/s)",
            "of v_max",
            "peaks together",
        ],
        &rows,
        2,
    ));
    let list = |v: &[&str]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    out.push_str(&paragraph(&format!(
        "On class {class} at {} m/s the actuator serves {} within its limits; {} ask(s) more at some corner (a peak force beyond F_max, a peak rate beyond v_max, or both peaks together beyond the flow–pressure limit, which is conservative: the peaks are not in phase). \"Peaks together\" says which. A law beyond the limits needs a larger actuator on such roads, or is saturated there.",
        fmt_shortest(speed),
        list(&within),
        list(&over),
    )));
    out.push_str(&law_notes("The demand", &d.failed));
    Ok(out)
}

// --------------------------------------------------------------------------- invariant

/// Each compared law's corners at the invariant frequency, for `model` (a law whose
/// loop has no response there, e.g. an undamped mode at f₁, with why).
pub fn invariants(
    config: &Config,
    model: &CarModel,
) -> Result<Vec<(CarController, LawInvariants)>, CliError> {
    let loops = closed_loops(config, model, &COMPARED)?;
    Ok(COMPARED
        .iter()
        .zip(&loops)
        .map(|(c, cl)| {
            (
                *c,
                corner_invariant_points(cl, Some(SPEED_M_PER_S))
                    .map_err(|e| analysis_error(config, &e)),
            )
        })
        .collect())
}

fn invariant_part(data: &DataSink, config: &Config, model: &CarModel) -> Result<String, CliError> {
    let car = &config.study().car;
    let loose = decoupled(car);
    let decoupled_model = CarModel::of_kind(&loose, model.kind);
    let a = car.geometry.front_axle_to_cg;
    let b = car.geometry.rear_axle_to_cg;
    let mut out = paragraph(&format!(
        "In the quarter car any force between the masses leaves one point of the body's acceleration response unchanged: at f₁ = sqrt(k_t/m_u)/2π the axle's equation forces the suspension force to k_t Z_r, so the body's acceleration is k_t/m_b per metre of road whatever the law. In the whole car each corner's force moves the whole body, so the body point above a corner also feels the other axle's forces, which are not fixed at this corner's f₁ (the front and rear f₁ differ); they enter through the coupling 1/m_s − a b/I_θ of the body's inertia, which vanishes only for a pitch inertia I_θ = m_s a b (here {} kg·m² against the configured {}), with the in-phase road (no roll). The table gives the acceleration of the body point above each corner, |z̈_b/Z_r| at its f₁ under the in-phase road at {} m/s, for the configured car and for the same car with I_θ = m_s a b, beside the quarter car's k_t/m_b (m_b the body mass the corner carries: m_s b/L at the front, m_s a/L at the rear, over the axle's wheels).",
        sig(car.body.mass * a * b),
        sig(car.body.pitch_inertia),
        fmt_shortest(SPEED_M_PER_S)
    ));
    let mut rows = Vec::new();
    // Per car: the largest spread across the laws and the largest distance from k_t/m_b,
    // both relative to k_t/m_b.
    let mut worst = Vec::new();
    let mut failures = String::new();
    for (label, m) in [("configured", model), ("I_θ = m_s a b", &decoupled_model)] {
        // The laws take the car from the model and the weights from the study.
        let per_law = invariants(config, m)?;
        let mut notes = String::new();
        for (c, r) in &per_law {
            if let Err(e) = r {
                notes.push_str(&not_computed(
                    &format!("The invariant points of the {} law ({label})", c.name()),
                    e,
                ));
            }
        }
        failures.push_str(&notes);
        let ok: Vec<&Vec<CornerInvariant>> = per_law
            .iter()
            .filter_map(|(_, r)| r.as_ref().ok())
            .collect();
        let Some(first) = ok.first() else {
            continue;
        };
        let (mut spread_max, mut off_max) = (0.0_f64, 0.0_f64);
        for (k, p) in first.iter().enumerate() {
            let values: Vec<f64> = ok.iter().map(|v| v[k].body_acceleration).collect();
            let reference = p.decoupled_prediction;
            let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            let spread = (hi - lo) / reference;
            let off = values
                .iter()
                .map(|v| (v - reference).abs() / reference)
                .fold(0.0, f64::max);
            spread_max = spread_max.max(spread);
            off_max = off_max.max(off);
            let mut row = vec![
                label.to_string(),
                p.corner.to_string(),
                sig(p.frequency_hz),
                sig(reference),
            ];
            row.extend(per_law.iter().map(|(_, r)| match r {
                Ok(v) => sig(v[k].body_acceleration),
                Err(_) => "—".to_string(),
            }));
            row.push(format!("{} %", fmt_sig(100.0 * spread, 2)));
            row.push(format!("{} %", fmt_sig(100.0 * off, 2)));
            rows.push(row);
        }
        worst.push((spread_max, off_max));
    }
    let mut header = vec!["car", "corner", "f₁ (Hz)", "quarter car k_t/m_b ((m/s²)/m)"];
    let names: Vec<String> = COMPARED
        .iter()
        .map(|c| format!("{} ((m/s²)/m)", c.name()))
        .collect();
    header.extend(names.iter().map(String::as_str));
    header.push("spread across the laws, of k_t/m_b");
    header.push("largest distance from k_t/m_b");
    out.push_str(&table_html(data, "tab-6-corners", &header, &rows, 2));
    out.push_str(&failures);
    if let [(spread_c, off_c), (spread_d, off_d)] = worst[..] {
        out.push_str(&paragraph(&format!(
        "The finding: with I_θ = m_s a b every law gives the quarter car's k_t/m_b at every corner (spread across the laws at most {} %, distance at most {} %: the complex solves' rounding), so the invariant point, and with it the quarter car's limit on what any law can do at f₁, holds corner by corner. On the configured car it does not: the value moves up to {} % off k_t/m_b, and the laws no longer meet exactly (spread up to {} %, {}); how far they part depends on how much the other axle's forces differ between the laws at this frequency.",
        fmt_sig(100.0 * spread_d, 2),
        fmt_sig(100.0 * off_d, 2),
        fmt_sig(100.0 * off_c, 2),
        fmt_sig(100.0 * spread_c, 2),
        if spread_d > 0.0 {
            format!("{} times the decoupled car's", fmt_sig(spread_c / spread_d, 1))
        } else {
            "where the decoupled car has none".to_string()
        },
    )));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::design_report;

    fn config(preset: &str, sets: &[&str]) -> Config {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Config::load(Some(preset), None, &sets).expect("the configuration")
    }

    fn section(config: &Config) -> Section {
        let design = design_report(config).expect("the designs");
        let ctx = Context {
            config,
            design: &design,
            threads: 2,
            command: "suspension report".into(),
            data: super::super::data::DataSink::new(false),
            rig_sweep: None,
        };
        let started = std::time::Instant::now();
        let s = vehicle_section(&ctx).expect("section 6");
        eprintln!(
            "section 6 ({}) in {:.3} s",
            config.describe_sources(),
            started.elapsed().as_secs_f64()
        );
        s
    }

    /// The cells of the table that follows `marker` in `html`, row by row.
    fn table_after<'a>(html: &'a str, marker: &str) -> Vec<Vec<&'a str>> {
        let start = html.find(marker).expect("the marker");
        let rest = &html[start..];
        let body = &rest[rest.find("<tbody>").expect("a table")..];
        let body = &body[..body.find("</tbody>").expect("its end")];
        body.split("<tr>")
            .skip(1)
            .map(|row| {
                row.split("<td class=\"")
                    .skip(1)
                    .map(|cell| {
                        let cell = &cell[cell.find('>').expect("a cell") + 1..];
                        &cell[..cell.find("</td>").expect("its end")]
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn the_section_is_on_the_page_of_the_half_and_full_car_only() {
        let has = |c: &Config| {
            super::super::sections_for(c)
                .iter()
                .any(|(name, _)| *name == "the whole vehicle")
        };
        assert!(!has(&config("thesis-rig", &[])));
        assert!(has(&config("passenger-car", &[])));
        assert!(has(&config("passenger-car", &["vehicle.model=half"])));
        assert!(!has(&config("passenger-car", &["vehicle.model=quarter"])));
        // Before the provenance (section 7) and the appendix, which are last either way.
        let v = super::super::sections_for(&config("passenger-car", &[]));
        assert_eq!(v.len(), 8);
        assert_eq!(v[5].0, "the whole vehicle");
        assert_eq!(v[6].0, "provenance");
        assert_eq!(v[7].0, "parameters");
        // The quarter car has the controller benchmark as its section 6 instead.
        let q = super::super::sections_for(&config("thesis-rig", &[]));
        assert_eq!(q.len(), 8);
        assert_eq!(q[5].0, "the controller benchmark");
        assert_eq!(q[6].0, "provenance");
        assert_eq!(q[7].0, "parameters");
    }

    /// The full car's section is checked on the page (tests/it/cli_report.rs), where the
    /// whole report runs anyway; the half car's here.
    #[test]
    fn the_half_car_section_has_no_roll() {
        let c = config("passenger-car", &["vehicle.model=half"]);
        let s = section(&c);
        assert_eq!(s.figures, 1, "in-phase only");
        assert!(s.title.contains("half car"));
        assert!(s
            .body
            .contains("vehicle.model = &quot;half&quot;: the pitch-plane half car"));
        let rows = table_after(&s.body, "6.1 Modes");
        assert_eq!(rows.len(), 4, "heave, pitch and two wheel hops");
        assert!(rows.iter().all(|r| r[0] != "roll"));
        assert_eq!(table_after(&s.body, "6.5 The corners").len(), 4);
        for bad in ["NaN", "inf", "could not be computed"] {
            assert!(!s.body.contains(bad), "{bad} in the section");
        }
    }

    /// A law that cannot be evaluated (no spring and no damper: the passive car's wheels
    /// hop undamped) becomes a note; the other laws keep their rows.
    #[test]
    fn a_law_that_cannot_be_evaluated_is_a_note() {
        let c = config(
            "passenger-car",
            &[
                "vehicle.model=half",
                "front.spring_stiffness=0",
                "front.damping=0",
                "rear.spring_stiffness=0",
                "rear.damping=0",
            ],
        );
        let s = section(&c);
        assert!(s
            .body
            .contains("The ride metrics of the passive law could not be computed"));
        let comfort = table_after(&s.body, "6.3 Ride comfort");
        assert!(comfort.iter().all(|r| r[2] != "passive"));
        assert!(comfort.iter().any(|r| r[2] == "centralised"));
        assert!(!s.body.contains("NaN"));
    }
}
