//! Load a TOML configuration, change a key, design the laws and run a hydraulic frequency
//! sweep: the sub-optimal law of the thesis through the rig's hydraulic actuator, as
//! configured and with a stiffer force loop, beside the same law through an ideal
//! actuator.
//!
//! Run: `cargo run --release -p suspension --example design_and_sweep [CONFIG.toml]`
//!
//! Without an argument the configuration is the embedded document below. A file given on
//! the command line overrides the `thesis-rig` preset key by key, as `suspension
//! --config FILE` does (the keys are listed by `suspension config --list`). The example then
//! raises `hydraulic.flow_coefficient` (Csp) fifty-fold with [`Study::set`]: the servo loop
//! gain Csp·Kf goes from the thesis's 3e−9 to 150e−9, and the lock-up resonance near
//! 3.4 Hz of the rig as simulated in the thesis (docs/model.md section 2.5) gives way to a force
//! loop that tracks the ideal law.
//!
//! The library reads no file; this program does, and passes the text.

use std::error::Error;
use std::process::ExitCode;

use suspension::analysis::frequency::magnitude_db;
use suspension::analysis::hydraulic_runs::HydraulicPoint;
use suspension::analysis::periodic::PeriodicOptions;
use suspension::config::DEFAULT_PRESET;
use suspension::{
    design, desired_force, frequency_response, hydraulic_frequency_response, linear_closed_loop,
    Configuration, Controller, Output, RunSettings, Study,
};

/// The configuration used when no file is given: the rig as the thesis simulates it
/// (these keys repeat the preset's values; every other key keeps the preset's).
const EMBEDDED: &str = r#"
# The thesis rig (Figure 4.1 b) on its 4.1 mm road sine.
[road]
# X0, amplitude of the road sine, m.
amplitude = 0.0041

[hydraulic]
# Csp, spool flow coefficient, m³/s per m of spool opening per √Pa.
flow_coefficient = 3.0e-5
# Kf, spool displacement per volt of force error, m/V.
spool_gain = 1.0e-4
"#;

/// The key this example changes, and its new value (m³/s per m per √Pa).
const CHANGED_KEY: &str = "hydraulic.flow_coefficient";
const CHANGED_VALUE: f64 = 1.5e-3;

/// The sweep's frequencies (Hz): around the lock-up resonance and up to 15 Hz.
const FREQUENCIES_HZ: [f64; 9] = [1.0, 2.0, 3.0, 3.4, 4.0, 5.0, 8.0, 12.0, 15.0];

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<(), Box<dyn Error>> {
    let path = std::env::args().nth(1);
    let (text, label) = match &path {
        Some(p) => (
            std::fs::read_to_string(p).map_err(|e| format!("cannot read '{p}': {e}"))?,
            p.clone(),
        ),
        None => (EMBEDDED.to_string(), "embedded example".to_string()),
    };
    let mut config = Configuration::preset(DEFAULT_PRESET)?;
    config.apply_file(&text, &label)?;
    config.validate()?;
    let loaded: Study = config.study;

    // Change one key: Study::set checks the key, the value and the whole study.
    let mut changed = loaded;
    changed.set(CHANGED_KEY, CHANGED_VALUE)?;

    let controller = Controller::SubOptimal;
    let settings = RunSettings::DEFAULT;
    let periodic = PeriodicOptions::DEFAULT;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let sweep = |study: &Study| -> Result<Vec<HydraulicPoint>, Box<dyn Error>> {
        let report = design(study)?;
        let law = desired_force(controller, study, &report)?;
        Ok(hydraulic_frequency_response(
            study,
            law,
            &FREQUENCIES_HZ,
            &settings,
            &periodic,
            threads,
            |_, _| {},
        )?)
    };
    let as_loaded = sweep(&loaded)?;
    let stiff = sweep(&changed)?;

    // The same law through an ideal actuator (exact linear response).
    let report = design(&loaded)?;
    let ideal_loop = linear_closed_loop(controller, &loaded, &report)?;
    let ideal = frequency_response(&ideal_loop, &FREQUENCIES_HZ, &[Output::BodyDisplacement])?;

    let csp = |s: &Study| s.actuator.flow_coefficient;
    println!(
        "Configuration: {}; changed {CHANGED_KEY} from {:e} to {:e} m³/s/m/√Pa.",
        config.describe_sources(),
        csp(&loaded),
        csp(&changed)
    );
    println!(
        "The {} law through the hydraulic actuator on a {:.2} mm road sine: body response \
         20 log10(x2 p-p / x0 p-p) in dB (thesis eq 5.1) and the largest spool opening.",
        controller.name(),
        loaded.road.amplitude * 1e3
    );
    println!();
    println!(
        "{:>7}  {:>10}  {:>22}  {:>22}",
        "f",
        "ideal",
        format!("Csp = {:e}", csp(&loaded)),
        format!("Csp = {:e}", csp(&changed))
    );
    println!(
        "{:>7}  {:>10}  {:>10}  {:>10}  {:>10}  {:>10}",
        "(Hz)", "body (dB)", "body (dB)", "spool (mm)", "body (dB)", "spool (mm)"
    );
    for (i, f) in FREQUENCIES_HZ.iter().enumerate() {
        let (a, b) = (&as_loaded[i], &stiff[i]);
        println!(
            "{f:>7.1}  {:>10.2}  {:>10.2}  {:>10.3}  {:>10.2}  {:>10.3}",
            magnitude_db(ideal.values[0][i]),
            a.body_db,
            a.peak_spool_m * 1e3,
            b.body_db,
            b.peak_spool_m * 1e3
        );
    }
    Ok(())
}
