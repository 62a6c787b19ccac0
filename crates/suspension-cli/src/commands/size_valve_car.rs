//! `suspension size-valve` on the half and full car (vehicle.model = half | full): the
//! actuator of every corner sized for the law's demand on an ISO 8608 road, and the
//! nonlinear check of the sized and the configured actuator on a seeded road of that
//! spectrum. Every number comes from `suspension::analysis::car_valve_sizing`; this
//! module formats.

use suspension::analysis::car_valve_sizing::{
    check_car_actuator, size_car_actuator, CarActuatorCheck, CarCheckRequest, CarSizingRequest,
    CarValveSizing,
};
use suspension::analysis::valve_sizing::LPM_PER_M3_PER_S;
use suspension::road::{IsoRoad, RoadClass};
use suspension::vehicle::design::{car_law, CarController};
use suspension::vehicle::model::CarModel;
use suspension::vehicle::VehicleModel;

use crate::cli::SizeValveArgs;
use crate::config::Config;
use crate::error::{analysis_error, design_error, road_error, CliError};
use crate::model::car::car_size_valve_json;
use crate::output::{fmt_shortest, fmt_sig, json_text};
use crate::tables::table;

/// The design road's default class and speed (m/s): the benchmark road.
const DEFAULT_CLASS: RoadClass = RoadClass::C;
const DEFAULT_SPEED_M_PER_S: f64 = 20.0;

/// Run `size-valve` on the half or full car.
pub fn run(config: &Config, args: &SizeValveArgs, kind: VehicleModel) -> Result<String, CliError> {
    let controller = CarController::from_name(&args.controller).ok_or_else(|| {
        CliError::input(format!(
            "unknown controller '{}' for the {kind} car",
            args.controller
        ))
        .with_hint(format!(
            "give --controller one of: {}",
            CarController::names()
        ))
    })?;
    if controller == CarController::Passive {
        return Err(CliError::input(
            "the passive car asks no force of the actuator: there is nothing to size",
        )
        .with_hint(format!(
            "give --controller one of: {}",
            CarController::names()
        )));
    }
    let class = match &args.road_class {
        Some(c) => c.parse::<RoadClass>().map_err(|e| road_error(&e))?,
        None => DEFAULT_CLASS,
    };
    let speed = args.speed.unwrap_or(DEFAULT_SPEED_M_PER_S);
    if !(speed.is_finite() && speed > 0.0) {
        return Err(CliError::input(format!(
            "--speed {} m/s is not accepted: a finite speed > 0 m/s",
            fmt_shortest(speed)
        ))
        .with_hint("for example --speed 20"));
    }
    let study = config.study();
    let model = CarModel::of_kind(&study.car, kind);
    let law = car_law(study, &model, controller, None).map_err(|e| design_error(config, &e))?;
    let request = CarSizingRequest {
        road: IsoRoad::from_class(class),
        speed_m_per_s: speed,
        target_fraction_of_critical: args.target_fraction,
        bandwidth_hz: args.bandwidth,
        ..CarSizingRequest::DEFAULT
    };
    let sizing =
        size_car_actuator(study, &model, &law, &request).map_err(|e| analysis_error(config, &e))?;
    let check = CarCheckRequest::of(&request);
    let checks = if args.no_check {
        None
    } else {
        let run = |a| {
            check_car_actuator(study, &model, &law, a, &check)
                .map_err(|e| analysis_error(config, &e))
        };
        Some((run(&sizing.sized)?, run(&sizing.configured)?))
    };
    let checks = checks.as_ref().map(|(s, c)| (&check, s, c));
    if args.json {
        let document = car_size_valve_json(config, kind, controller, class, &sizing, checks)?;
        return Ok(json_text(&document));
    }
    Ok(report_text(
        config, kind, controller, class, &sizing, checks,
    ))
}

fn check_text(label: &str, c: &CarActuatorCheck) -> String {
    let mut out = format!(
        "\n{label} (A = {} m², Csp = {} m³/s/(m·√Pa)):\n",
        fmt_sig(c.actuator.piston_area_y, 4),
        fmt_sig(c.actuator.flow_coefficient, 4)
    );
    if let Some(why) = &c.left_range {
        out.push_str(&format!(
            "the run left the model's range: {why}. It does NOT track the law.\n"
        ));
        return out;
    }
    let header = vec![
        vec![
            "corner".to_string(),
            "RMS u".into(),
            "RMS u − F".into(),
            "ratio".into(),
            "peak F".into(),
            "peak u − F".into(),
            "spool clamped".into(),
            "pressures".into(),
            "tracks".into(),
        ],
        vec![
            String::new(),
            "N".into(),
            "N".into(),
            "%".into(),
            "N".into(),
            "N".into(),
            "% of samples".into(),
            "MPa".into(),
            String::new(),
        ],
    ];
    let rows: Vec<Vec<String>> = c
        .corners
        .iter()
        .map(|k| {
            vec![
                k.summary.corner.to_string(),
                fmt_sig(k.rms_desired_force_n, 4),
                fmt_sig(k.rms_force_error_n, 4),
                format!("{:.2}", 100.0 * k.relative_rms_force_error),
                fmt_sig(k.summary.peak_force_n, 4),
                fmt_sig(k.summary.peak_force_error_n, 4),
                format!("{:.2}", 100.0 * k.summary.spool_saturation_fraction),
                format!(
                    "{}–{}",
                    fmt_sig(k.summary.min_pressure_pa / 1e6, 4),
                    fmt_sig(k.summary.max_pressure_pa / 1e6, 4)
                ),
                if k.tracks { "yes" } else { "NO" }.to_string(),
            ]
        })
        .collect();
    out.push_str(&table(&header, &rows, &[0, 8], "  "));
    if let Some(p) = &c.plan {
        out.push_str(&format!(
            "Integrator: {} ({} steps). {}\n",
            p.kind.name(),
            c.steps,
            if c.tracks {
                "Every corner tracks the law."
            } else {
                "It does NOT track the law."
            }
        ));
    }
    out
}

fn report_text(
    config: &Config,
    kind: VehicleModel,
    controller: CarController,
    class: RoadClass,
    s: &CarValveSizing,
    checks: Option<(&CarCheckRequest, &CarActuatorCheck, &CarActuatorCheck)>,
) -> String {
    let r = &s.request;
    let a = &s.sized;
    let c = &s.configured;
    let mut out = format!(
        "Actuator sizing of the {kind} car for the {controller} law (configuration: {}).\n",
        config.describe_sources()
    );
    out.push_str(&format!(
        "Design road: ISO 8608 class {} at {} m/s over {}–{} cycles/m (rear wheels L/V later; the larger of coherent and independent tracks). Exact RMS values of the linear loop; design peaks at {} × RMS.\n",
        class.letter(),
        fmt_shortest(r.speed_m_per_s),
        fmt_shortest(r.band_cycles_per_m.0),
        fmt_shortest(r.band_cycles_per_m.1),
        fmt_shortest(r.peak_factor)
    ));
    out.push_str(&format!(
        "Criteria: peak force at ≤ {} of Ps − Pe = {} MPa; Csp for the peak load flow at the peak load pressure, for an RMS force error ≤ {} % of the RMS force, for c_eq ≤ {} × each corner's critical damping, and for a force bandwidth ≥ {} Hz. Kf = {} m/V, Klc = {} V/N and Xmax = {} mm are kept.\n\n",
        fmt_sig(r.load_pressure_fraction, 3),
        fmt_sig((c.supply_pressure - c.return_pressure) / 1e6, 4),
        fmt_shortest(100.0 * r.tracking_fraction),
        fmt_shortest(r.target_fraction_of_critical),
        fmt_shortest(r.bandwidth_hz),
        fmt_shortest(c.spool_gain),
        fmt_shortest(c.load_cell_gain),
        fmt_shortest(1e3 * c.spool_limit)
    ));
    let header = vec![
        vec![
            "corner".to_string(),
            "RMS u".into(),
            "peak u".into(),
            "RMS extension rate".into(),
            "RMS travel".into(),
            "area needed".into(),
            "peak load flow".into(),
            "Csp flow".into(),
            "Csp tracking".into(),
            "Csp lock-up".into(),
            "Csp bandwidth".into(),
        ],
        vec![
            String::new(),
            "N".into(),
            "N".into(),
            "m/s".into(),
            "mm".into(),
            "m²".into(),
            "L/min".into(),
            "m³/s/(m·√Pa)".into(),
            "m³/s/(m·√Pa)".into(),
            "m³/s/(m·√Pa)".into(),
            "m³/s/(m·√Pa)".into(),
        ],
    ];
    let rows: Vec<Vec<String>> = s
        .corners
        .iter()
        .map(|d| {
            vec![
                d.corner.to_string(),
                fmt_sig(d.rms_force_n, 4),
                fmt_sig(d.peak_force_n, 4),
                fmt_sig(d.rms_extension_rate_m_per_s, 4),
                fmt_sig(1e3 * d.rms_travel_m, 4),
                fmt_sig(d.required_piston_area_m2, 4),
                fmt_sig(d.peak_load_flow_m3_per_s * LPM_PER_M3_PER_S, 4),
                fmt_sig(d.flow_coefficient_for_flow, 4),
                fmt_sig(d.flow_coefficient_for_tracking, 4),
                fmt_sig(d.flow_coefficient_for_lock_up, 4),
                fmt_sig(d.flow_coefficient_for_bandwidth, 4),
            ]
        })
        .collect();
    out.push_str(&table(&header, &rows, &[0], "  "));
    out.push_str(&format!(
        "\nCylinder: A = {} m² (corner {}; configured {} m²), chamber volumes {} and {} m³ (the configured chamber lengths kept).\n",
        fmt_sig(s.piston_area_m2, 6),
        s.area_corner,
        fmt_sig(0.5 * (c.piston_area_y + c.piston_area_z), 4),
        fmt_sig(s.chamber_volume_y_m3, 6),
        fmt_sig(s.chamber_volume_z_m3, 6)
    ));
    out.push_str(&format!(
        "Valve: Csp = {} m³/s/(m·√Pa) (corner {}, {} criterion; configured {}), rated flow at 70 bar {} L/min (configured {} L/min).\n",
        fmt_sig(s.flow_coefficient, 6),
        s.flow_coefficient_corner,
        s.flow_coefficient_criterion.key(),
        fmt_sig(c.flow_coefficient, 4),
        fmt_sig(s.rated_flow_m3_per_s * LPM_PER_M3_PER_S, 4),
        fmt_sig(
            suspension::analysis::valve_sizing::rated_flow_m3_per_s(
                c.flow_coefficient,
                c.spool_limit
            ) * LPM_PER_M3_PER_S,
            4
        )
    ));
    if let Some(d) = s.corners.first() {
        out.push_str(&format!(
            "With it: c_eq = {} N·s/m, force bandwidth (load blocked) {} Hz.\n",
            fmt_sig(d.sized_equivalent_damping_n_s_per_m, 4),
            fmt_sig(d.sized_force_bandwidth_hz, 4)
        ));
    }
    out.push_str(&format!(
        "Sized actuator: --set hydraulic.piston_area_y={} --set hydraulic.piston_area_z={} --set hydraulic.chamber_volume_y={} --set hydraulic.chamber_volume_z={} --set hydraulic.flow_coefficient={}\n",
        fmt_sig(a.piston_area_y, 6),
        fmt_sig(a.piston_area_z, 6),
        fmt_sig(a.chamber_volume_y, 6),
        fmt_sig(a.chamber_volume_z, 6),
        fmt_sig(a.flow_coefficient, 6)
    ));
    let Some((check, sized, configured)) = checks else {
        out.push_str("\nSimulated check skipped (--no-check).\n");
        return out;
    };
    out.push_str(&format!(
        "\nSimulated check: the nonlinear actuator at every corner for {} s on a seeded class {} road at {} m/s (seed {}, one track on both sides, sampled every {} s): RMS force error ≤ {} % of the RMS force, spool clamped ≤ {} % of the samples, no cavitation.\n",
        fmt_shortest(check.duration_s),
        class.letter(),
        fmt_shortest(check.speed_m_per_s),
        check.seed,
        fmt_shortest(check.output_step_s),
        fmt_shortest(100.0 * sized.criterion.max_relative_rms_force_error),
        fmt_shortest(100.0 * sized.criterion.max_spool_saturation_fraction)
    ));
    out.push_str(&check_text("Sized actuator", sized));
    out.push_str(&check_text("Configured actuator", configured));
    out.push_str(&format!(
        "\nThe sized actuator {} the law; the configured one {}.\n",
        if sized.tracks {
            "tracks"
        } else {
            "does NOT track"
        },
        if configured.tracks {
            "does too"
        } else {
            "does not"
        }
    ));
    out
}
