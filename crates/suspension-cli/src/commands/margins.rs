//! `suspension margins`: gain, phase and disk margins of every linear law at the force
//! input (`suspension::analysis::margins`), with the LQG law's estimator. Every number
//! comes from the library; this module formats.

use suspension::analysis::margins::{loop_transfer, stability_margins, StabilityMargins};
use suspension::analysis::Controller;
use suspension::estimation::design_lqg;

use crate::cli::MarginsArgs;
use crate::config::load;
use crate::controllers::{design_report, parse_controllers};
use crate::error::{analysis_error, CliError};
use crate::model::margins::{margins_json, EstimatorJson, LawMarginsJson};
use crate::output::{fmt_sig, json_text};
use crate::tables::table;

/// Run `suspension margins` and return the text to print.
pub fn run(args: &MarginsArgs) -> Result<String, CliError> {
    let config = load(&args.config)?;
    let controllers = parse_controllers(&args.controller, "--controller", true)?;
    let report = design_report(&config)?;
    let study = config.study();
    let mut laws = Vec::with_capacity(controllers.len());
    let mut estimator = None;
    for &c in &controllers {
        let l = loop_transfer(c, study, &report).map_err(|e| analysis_error(&config, &e))?;
        let margins = stability_margins(&l).map_err(|e| analysis_error(&config, &e))?;
        if c == Controller::Lqg {
            let lqg = design_lqg(study, &report).map_err(|e| analysis_error(&config, &e.into()))?;
            let slowest = lqg
                .filter
                .error_poles
                .iter()
                .map(|p| p.natural_frequency_hz())
                .fold(f64::INFINITY, f64::min);
            estimator = Some(EstimatorJson {
                sensors: study.sensors.set,
                fastest_estimator_pole_hz: lqg.fastest_estimator_pole_hz,
                slowest_estimator_pole_hz: slowest,
                smallest_sensor_bandwidth_hz: lqg.smallest_sensor_bandwidth_hz,
                recovery_intensity_n2_s: lqg.filter.recovery_intensity,
            });
        }
        laws.push(LawMarginsJson {
            controller: c,
            margins,
        });
    }
    if args.json {
        return Ok(json_text(&margins_json(laws, estimator)?));
    }
    Ok(text(&laws, estimator.as_ref()))
}

fn db_or(v: Option<f64>, none: &str) -> String {
    v.map_or(none.to_string(), |x| fmt_sig(x, 4))
}

fn hz_or(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |x| fmt_sig(x, 4))
}

fn row(c: Controller, m: &StabilityMargins) -> Vec<String> {
    let d = &m.disk_margin;
    vec![
        c.name().to_string(),
        db_or(m.gain_margin_upper.map(|g| g.db), "inf"),
        hz_or(m.gain_margin_upper.map(|g| g.frequency_hz)),
        db_or(m.gain_margin_lower.map(|g| g.db), "-inf"),
        hz_or(m.gain_margin_lower.map(|g| g.frequency_hz)),
        m.phase_margin
            .map_or("none".to_string(), |p| fmt_sig(p.degrees, 4)),
        hz_or(m.phase_margin.map(|p| p.frequency_hz)),
        hz_or(m.delay_margin_s.map(|s| s * 1e3)),
        fmt_sig(d.alpha, 4),
        db_or(d.gain_lower_db, "-inf"),
        db_or(d.gain_upper_db, "inf"),
        fmt_sig(d.phase_degrees, 4),
        hz_or(d.frequency_hz),
    ]
}

fn text(laws: &[LawMarginsJson], estimator: Option<&EstimatorJson>) -> String {
    let mut out = String::from(
        "Stability margins at the force input u (the whole force between the masses; ideal actuator):\n\n",
    );
    let header = vec![
        [
            "controller",
            "GM up",
            "at",
            "GM down",
            "at",
            "PM",
            "at",
            "delay",
            "disk α",
            "disk GM",
            "",
            "disk PM",
            "at",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        [
            "", "dB", "Hz", "dB", "Hz", "deg", "Hz", "ms", "1", "dB", "dB", "deg", "Hz",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    ];
    let rows: Vec<Vec<String>> = laws.iter().map(|l| row(l.controller, &l.margins)).collect();
    out.push_str(&table(&header, &rows, &[0], "  "));
    out.push_str(
        "\nGM: the gain factors nearest 1 that destabilise the loop; PM: at the gain crossover where it is smallest; delay: the smallest delay that destabilises the loop (min over the crossovers of PM/ω); disk: α = 2/max|S − T| (Seiler, Packard & Gahinet 2020), the gains and phases that keep the loop stable together. The LQR guarantees [−6 dB, inf) and 60° (Safonov & Athans 1977); LQG guarantees nothing (Doyle 1978).\n",
    );
    if let Some(e) = estimator {
        out.push_str(&format!(
            "\nLQG: Kalman filter from the sensors {} (error poles {} to {} Hz; smallest sensor bandwidth {} Hz){}.\n",
            e.sensors_name(),
            fmt_sig(e.slowest_estimator_pole_hz, 3),
            fmt_sig(e.fastest_estimator_pole_hz, 3),
            fmt_sig(e.smallest_sensor_bandwidth_hz, 3),
            if e.recovery_intensity_n2_s > 0.0 {
                format!(
                    ", loop-transfer recovery q² = {} N²·s",
                    fmt_sig(e.recovery_intensity_n2_s, 3)
                )
            } else {
                String::new()
            }
        ));
        if e.fastest_estimator_pole_hz > e.smallest_sensor_bandwidth_hz {
            out.push_str("  The fastest estimator pole is beyond a sensor's bandwidth: the continuous-time filter assumes the sensors flat there.\n");
        }
    }
    out
}

impl EstimatorJson {
    fn sensors_name(&self) -> &'static str {
        self.sensors.name()
    }
}
