//! Ride comfort of every controller on an ISO 8608 road, with the ISO 2631-1 weighted
//! body acceleration and comfort reaction, through [`compare`].
//!
//! Run: `cargo run --release -p suspension --example road_comfort [CLASS] [SPEED_M_PER_S]`
//!
//! CLASS is an ISO 8608 road class A–H (default C, an average road), SPEED the vehicle
//! speed in m/s (default 20). The linear laws get exact values (one Lyapunov solve on the
//! road's white velocity); the semi-active skyhook damper is simulated on a seeded road of
//! the same roughness for 200 s, and its row says so.

use std::error::Error;
use std::process::ExitCode;

use suspension::analysis::compare::{
    compare, ComparisonSettings, MetricsSource, SimulationSettings,
};
use suspension::road::{IsoRoad, RoadClass};
use suspension::{design, Controller, Study};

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
    let mut args = std::env::args().skip(1);
    let class: RoadClass = match args.next() {
        Some(text) => text.parse()?,
        None => RoadClass::C,
    };
    let speed_m_per_s: f64 = match args.next() {
        Some(text) => text
            .parse()
            .map_err(|_| format!("speed '{text}' is not a number (m/s)"))?,
        None => 20.0,
    };

    let study = Study::THESIS_RIG;
    let report = design(&study)?;
    let road = IsoRoad::from_class(class);
    let settings = ComparisonSettings {
        road,
        speed_m_per_s,
        simulation: SimulationSettings::DEFAULT,
        simulate_linear: false,
    };
    let controllers = [
        Controller::Passive,
        Controller::Optimal,
        Controller::SubOptimal,
        Controller::FiveSignal,
        Controller::FrequencyShaped,
        Controller::Skyhook,
        Controller::SemiActiveSkyhook,
    ];
    let rows = compare(&study, &report, &controllers, &settings)?;

    println!(
        "ISO 8608 class {} road (Gd(n0) = {:e} m³ at n0 = 0.1 cycles/m), {speed_m_per_s} m/s; \
         white road velocity of intensity q = {:.4e} m²/s.",
        class.letter(),
        class.geometric_mean_psd(),
        road.velocity_intensity(speed_m_per_s)?
    );
    println!(
        "RMS values; a_w is the ISO 2631-1 Wk-weighted body acceleration, force the \
         actuator's beyond the passive spring and damper."
    );
    println!();
    println!(
        "{:<20} {:>9} {:>9} {:>9} {:>9} {:>9}  {:<12} comfort (ISO 2631-1 Annex C)",
        "controller", "a_w", "x2''", "travel", "tyre load", "force", "source"
    );
    println!(
        "{:<20} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "", "(m/s²)", "(m/s²)", "(mm)", "(1)", "(N)"
    );
    for row in &rows {
        let m = &row.metrics;
        let source = match row.source {
            MetricsSource::Exact => "exact".to_string(),
            MetricsSource::Simulated { duration_s, seed } => {
                format!("sim {duration_s} s #{seed}")
            }
        };
        println!(
            "{:<20} {:>9.3} {:>9.3} {:>9.2} {:>9.3} {:>9.1}  {:<12} {}",
            row.controller.name(),
            m.weighted_acceleration_rms,
            m.body_acceleration_rms,
            m.suspension_travel_rms * 1e3,
            m.tyre_load_ratio_rms,
            m.force_rms,
            source,
            m.comfort
        );
    }
    Ok(())
}
