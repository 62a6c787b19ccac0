//! `suspension synthesize`: synthetic measured data (a frequency response or a step
//! test) from the hydraulic model with known parameters and seeded Gaussian noise, in the
//! CSV format that `fit --measured` reads, labelled as synthetic in its comment lines.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use suspension::analysis::actuator::desired_force;
use suspension::analysis::frequency::{FrequencyGrid, Spacing};
use suspension::analysis::identification::{
    synthetic_frequency_response, synthetic_step_test, MeasurementNoise,
};
use suspension::hydraulic::HydraulicModel;

use crate::analysis_io::{
    analysis_error, design_report, is_stdout, parse_controller, require_positive, threads,
    write_file,
};
use crate::cli::ConfigArgs;
use crate::config::{Config, KEYS};
use crate::config_cmd::load;
use crate::error::CliError;
use crate::output::fmt_shortest;

/// Long help of `synthesize`.
pub const SYNTHESIZE_LONG_ABOUT: &str = "\
Write synthetic measured data of the rig: the nonlinear hydraulic model with the effective
configuration (the \"true\" parameters) driven by a controller, plus seeded Gaussian noise,
in the CSV format that `fit --measured` reads. The comment lines at the top say that the
data are synthetic, how they were made, and every configuration value that differs from the
preset, so a fit can be checked against the truth.

  --kind freq   freq_hz, body_db, axle_db: the sinusoidal steady state at road amplitude
                road.amplitude (thesis eq 5.1) on --points frequencies, evenly spaced from
                --min-hz to --max-hz (default 15 points, 1–15 Hz), noise σ = --noise-db
  --kind step   t, x1, x2, force: the thesis's step test (the axle released from 10.6 mm,
                --axle-offset) sampled every --sample-interval for --duration, noise
                σ = --noise-m on x1, x2 (x1(0) exact) and --noise-n on the force";

/// Examples of `synthesize`.
pub const SYNTHESIZE_EXAMPLES: &str = "\
Examples:
  suspension synthesize --kind freq > freq.csv
  suspension synthesize --kind freq --set hydraulic.spool_gain=3e-4 \\
      --set hydraulic.flow_coefficient=1e-5 --noise-db 0.2 --seed 7 --csv saturating.csv
  suspension synthesize --kind step --duration 1.5 --csv step.csv";

/// Which data to synthesise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DataKind {
    /// A frequency response (freq_hz, body_db, axle_db).
    Freq,
    /// A step test (t, x1, x2, force).
    Step,
}

/// Arguments of `suspension synthesize`.
#[derive(Debug, Args)]
pub struct SynthesizeArgs {
    /// Configuration: the "true" parameters.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Frequency response or step test.
    #[arg(long, value_enum)]
    pub kind: DataKind,

    /// The controller the rig runs.
    #[arg(long, value_name = "NAME", default_value = "sub-optimal")]
    pub controller: String,

    /// Lowest frequency (Hz).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub min_hz: f64,

    /// Highest frequency (Hz).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 15.0,
        allow_hyphen_values = true
    )]
    pub max_hz: f64,

    /// Number of frequencies, evenly spaced.
    #[arg(long, value_name = "N", default_value_t = 15)]
    pub points: usize,

    /// σ of the noise on each dB value (dB).
    #[arg(
        long,
        value_name = "DB",
        default_value_t = 0.1,
        allow_hyphen_values = true
    )]
    pub noise_db: f64,

    /// Length of the step test (s).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1.5,
        allow_hyphen_values = true
    )]
    pub duration: f64,

    /// Sample interval of the step test (s).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.005,
        allow_hyphen_values = true
    )]
    pub sample_interval: f64,

    /// Release height of the axle in the step test (m).
    #[arg(long, value_name = "M", default_value_t = HydraulicModel::THESIS_STEP_AXLE_OFFSET_M,
          allow_hyphen_values = true)]
    pub axle_offset: f64,

    /// σ of the noise on each displacement sample (m).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 5e-5,
        allow_hyphen_values = true
    )]
    pub noise_m: f64,

    /// σ of the noise on each force sample (N).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 2.0,
        allow_hyphen_values = true
    )]
    pub noise_n: f64,

    /// Seed of the noise.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,

    /// Threads of the frequency sweep [default: all cores].
    #[arg(long, value_name = "N")]
    pub threads: Option<u32>,

    /// Write the CSV to FILE (`-` or no flag: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// The configuration values that differ from the preset, as `key = value unit` lines.
fn changed_values(config: &Config) -> Vec<String> {
    let base = Config::load(None, None, &[]).ok();
    KEYS.iter()
        .filter(|k| {
            base.as_ref()
                .is_none_or(|b| k.raw(b.study()).to_bits() != k.raw(config.study()).to_bits())
        })
        .map(|k| {
            format!(
                "{} = {} {}",
                k.key,
                k.display(k.raw(config.study())),
                k.unit
            )
            .trim_end()
            .to_string()
        })
        .collect()
}

/// Run `suspension synthesize` and return the text to print.
pub fn run(args: &SynthesizeArgs) -> Result<String, CliError> {
    let config = load(&args.config)?;
    let controller = parse_controller(&args.controller, "--controller", true)?;
    let report = design_report(&config)?;
    let study = config.study();
    let law = desired_force(controller, study, &report).map_err(|e| analysis_error(&config, &e))?;
    let error = |e| analysis_error(&config, &e);
    let noise = MeasurementNoise {
        db: args.noise_db,
        displacement_m: args.noise_m,
        force_n: args.noise_n,
        seed: args.seed,
    };
    let settings = suspension::analysis::hydraulic_runs::RunSettings::DEFAULT;
    let mut out = String::new();
    out.push_str(&format!(
        "# SYNTHETIC DATA, not a measurement: generated by suspension {} (`suspension synthesize`)\n",
        env!("CARGO_PKG_VERSION")
    ));
    out.push_str(&format!(
        "# from the nonlinear hydraulic model with the {} controller (configuration: {}),\n",
        controller.name(),
        config.describe_sources()
    ));
    match args.kind {
        DataKind::Freq => {
            require_positive("--min-hz", args.min_hz, "Hz")?;
            require_positive("--max-hz", args.max_hz, "Hz")?;
            let grid = FrequencyGrid::new(args.min_hz, args.max_hz, args.points, Spacing::Linear)
                .map_err(|e| {
                CliError::input(format!("the frequency grid is not accepted: {e}"))
                    .with_hint("give 0 < --min-hz < --max-hz and --points ≥ 2")
            })?;
            let data = synthetic_frequency_response(
                study,
                law,
                &grid.frequencies_hz(),
                &noise,
                &settings,
                threads(args.threads),
            )
            .map_err(error)?;
            out.push_str(&format!(
                "# road amplitude {} m; Gaussian noise σ = {} dB on every value, seed {}.\n",
                fmt_shortest(study.road.amplitude),
                fmt_shortest(args.noise_db),
                args.seed
            ));
            push_truth(&mut out, &config);
            out.push_str("freq_hz,body_db,axle_db\n");
            for p in &data.points {
                out.push_str(&format!(
                    "{},{},{}\n",
                    fmt_shortest(p.frequency_hz),
                    p.body_db.map_or(String::new(), |v| format!("{v:.4}")),
                    p.axle_db.map_or(String::new(), |v| format!("{v:.4}"))
                ));
            }
        }
        DataKind::Step => {
            require_positive("--duration", args.duration, "s")?;
            require_positive("--sample-interval", args.sample_interval, "s")?;
            let data = synthetic_step_test(
                study,
                law,
                args.axle_offset,
                args.duration,
                args.sample_interval,
                &noise,
                &settings,
            )
            .map_err(error)?;
            out.push_str(&format!(
                "# the thesis's step test, axle released from {} m; Gaussian noise σ = {} m on x1 and x2 (x1(0) exact), σ = {} N on the force, seed {}.\n",
                fmt_shortest(args.axle_offset),
                fmt_shortest(args.noise_m),
                fmt_shortest(args.noise_n),
                args.seed
            ));
            push_truth(&mut out, &config);
            out.push_str("t,x1,x2,force\n");
            let force = data.force_n.unwrap_or_default();
            for i in 0..data.time_s.len() {
                out.push_str(&format!(
                    "{},{:.7e},{:.7e},{:.3}\n",
                    fmt_shortest(data.time_s[i]),
                    data.axle_m[i],
                    data.body_m[i],
                    force.get(i).copied().unwrap_or(f64::NAN)
                ));
            }
        }
    }
    match &args.csv {
        Some(path) if !is_stdout(&path.to_string_lossy()) => {
            write_file(path, &out, "CSV")?;
            Ok(format!("Wrote the synthetic data to {}.\n", path.display()))
        }
        _ => Ok(out),
    }
}

fn push_truth(out: &mut String, config: &Config) {
    let changed = changed_values(config);
    if changed.is_empty() {
        out.push_str("# true parameters: the preset's values (`suspension config`).\n");
    } else {
        out.push_str("# true parameters: the preset's values except\n");
        for line in changed {
            out.push_str(&format!("#   {line}\n"));
        }
    }
}
