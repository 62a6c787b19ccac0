//! The controller benchmark (thesis section 5.6, recommendation 2): every law on the same
//! ISO 8608 roads, ranked by comfort, road holding, travel, force and power, with its
//! stability margins, its robustness over the plant ranges and the signals it measures.
//!
//! # What each row holds
//!
//! - **Ride metrics on each road class** (ISO 8608 classes at one speed): the linear laws'
//!   exact values from one Lyapunov solve each ([`super::stochastic::stochastic_metrics`]);
//!   an RMS value of a linear loop scales with the square root of the road intensity q, so
//!   every class is the same solve rescaled (the scaling is exact: q enters only as a
//!   factor of the Lyapunov equation's right-hand side). The semi-active laws are simulated
//!   on each class's seeded white-velocity road ([`super::compare::compare`]).
//! - **Pareto**: on each class, a law is Pareto-optimal in (a_w, tyre-load ratio) when no
//!   other law has both a smaller or equal Wk-weighted acceleration and a smaller or equal
//!   RMS tyre load, one of them strictly smaller.
//! - **Margins** at the force input ([`super::margins::stability_margins`]); none for the
//!   semi-active laws (nonlinear).
//! - **Robustness** ([`super::robustness`]): the law designed on the nominal plant, on a
//!   seeded Monte Carlo sample of plants and on the 27-plant worst-case grid, on the
//!   reference class; linear laws only.
//! - **What the law measures** ([`law_profile`]): its signals, how many sensors they take,
//!   whether it needs the road ahead of or under the wheel, and how it is tuned.
//!
//! # Tuning
//!
//! Every law is tuned by the configuration, stated in its row: the LQR family by the
//! weights `weights.*` (the thesis's), the frequency-shaped law by `frequency_shaped.*`,
//! the baselines by `baseline.*`, the LQG law's filter by `sensors.*` and `estimation.*`.
//! The benchmark is therefore reproducible from the configuration file alone.

use super::closed_loop::Controller;
use super::compare::{
    compare, scale_metrics, ComparisonSettings, MetricsSource, SimulationSettings,
};
use super::margins::{loop_transfer, stability_margins, StabilityMargins};
use super::parallel::parallel_map;
use super::robustness::{
    evaluate_plants, grid_plants, monte_carlo_plants, summarise, RobustnessSettings,
    RobustnessSummary,
};
use super::stochastic::{stochastic_metrics, RideMetrics};
use super::{linear_closed_loop, AnalysisError};
use crate::estimation::Sensor;
use crate::lqr::DesignReport;
use crate::params::{ParameterError, Study};
use crate::road::{IsoRoad, RoadClass};

/// What a law measures and how it is tuned.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct LawProfile {
    /// The signals the law feeds back, in words with their symbols.
    pub signals: Vec<String>,
    /// The sensors they take: a velocity integrated from an accelerometer, or a relative
    /// velocity differentiated from the travel sensor (LVDT), counts that sensor once;
    /// the passive spring and damper are not sensors. The optimal law's road-relative
    /// heights take two height sensors (tyre deflection, body height over the road).
    pub sensor_count: usize,
    /// Whether the law needs the road's position under the wheel (x0), which no sensor
    /// on the car measures directly.
    pub needs_road: bool,
    /// How the law is tuned: the configuration keys that set it.
    pub tuning: String,
}

/// The full state with the road (the optimal, H∞ state-feedback and preview laws).
const FULL_STATE_SIGNALS: [&str; 4] = [
    "tyre deflection x1 − x0",
    "body height over the road x2 − x0",
    "axle velocity x3",
    "body velocity x4",
];

/// The sub-optimal law's signals (also the LQOF law's).
const SUB_OPTIMAL_SIGNALS: [&str; 4] = [
    "suspension travel x1 − x2",
    "relative velocity x3 − x4",
    "body velocity x4",
    "body acceleration x2''",
];

/// The signals, sensor count and tuning of `controller` in `study`.
pub fn law_profile(controller: Controller, study: &Study) -> LawProfile {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let (signals, sensor_count, needs_road, tuning) = match controller {
        Controller::Optimal => (
            s(&FULL_STATE_SIGNALS),
            4,
            true,
            "LQR on the weights weights.* (thesis eq 4.1–4.3)".to_string(),
        ),
        Controller::SubOptimal => (
            s(&SUB_OPTIMAL_SIGNALS),
            2,
            false,
            "the LQR gain without its road term (thesis eq 2.15), spring sub_optimal.spring_stiffness".to_string(),
        ),
        Controller::FiveSignal => (
            s(&[
                "suspension travel x1 − x2",
                "relative velocity x3 − x4",
                "axle velocity x3",
                "body acceleration x2''",
                "axle acceleration x1''",
            ]),
            3,
            false,
            "the LQR gain with the road eliminated through the axle acceleration (thesis eq 2.22)".to_string(),
        ),
        Controller::FrequencyShaped => (
            s(&[
                "axle acceleration x1''",
                "suspension travel x2 − x1 and its integral",
                "axle velocity x3",
                "relative velocity x4 − x3",
            ]),
            2,
            false,
            "frequency-shaped LQR with the PID filter frequency_shaped.* (thesis eq 2.26–2.43)"
                .to_string(),
        ),
        Controller::Passive => (
            Vec::new(),
            0,
            false,
            "the vehicle spring and baseline.passive_damping".to_string(),
        ),
        Controller::Skyhook => (
            s(&["body velocity x4"]),
            1,
            false,
            "baseline.sky_damping beside the passive damper".to_string(),
        ),
        Controller::Groundhook => (
            s(&["axle velocity x3"]),
            1,
            false,
            "baseline.ground_damping beside the passive damper".to_string(),
        ),
        Controller::Hybrid => (
            s(&["body velocity x4", "axle velocity x3"]),
            2,
            false,
            "baseline.hybrid_blend of baseline.sky_damping and baseline.ground_damping"
                .to_string(),
        ),
        Controller::SemiActiveSkyhook | Controller::SemiActiveClipped => (
            s(&["body velocity x4", "relative velocity x3 − x4"]),
            2,
            false,
            "baseline.sky_damping within baseline.semi_active_min_damping..max_damping"
                .to_string(),
        ),
        Controller::Lqof => (
            s(&SUB_OPTIMAL_SIGNALS),
            2,
            false,
            crate::lqr::LqofDesign::TUNING.to_string(),
        ),
        Controller::HinfState => (
            s(&FULL_STATE_SIGNALS),
            4,
            true,
            format!(
                "Riccati γ-iteration (bisection to 1e−3) on the weighted plant of hinf.* ({} weighting), run at hinf.gamma_factor · γ_opt",
                study.hinf.weighting.name()
            ),
        ),
        Controller::HinfOutput => {
            let sensors = study.sensors.set.sensors();
            (
                sensors.iter().map(|x| sensor_signal(*x).to_string()).collect(),
                sensors.len(),
                false,
                format!(
                    "DGKF two-Riccati γ-iteration (bisection to 1e−3) on the weighted plant of hinf.* ({} weighting) with the sensors' noise, central controller at hinf.gamma_factor · γ_opt",
                    study.hinf.weighting.name()
                ),
            )
        }
        Controller::Preview => (
            s(&FULL_STATE_SIGNALS)
                .into_iter()
                .chain(["the road preview.time ahead (look-ahead sensor)".to_string()])
                .collect(),
            5,
            true,
            format!(
                "the LQR of weights.* plus the optimal feed-forward of the road {} s ahead (Hać 1992), realised by an all-pass delay chain of step ≤ preview.step",
                study.preview.time_s
            ),
        ),
        Controller::Lqg => {
            let sensors = study.sensors.set.sensors();
            (
                sensors.iter().map(|x| sensor_signal(*x).to_string()).collect(),
                sensors.len(),
                false,
                "the LQR of weights.* on a steady-state Kalman filter of sensors.* and estimation.*"
                    .to_string(),
            )
        }
    };
    LawProfile {
        signals,
        sensor_count,
        needs_road,
        tuning,
    }
}

fn sensor_signal(s: Sensor) -> &'static str {
    match s {
        Sensor::Travel => "suspension travel x1 − x2 (LVDT)",
        Sensor::BodyAcceleration => "body acceleration x2'' (accelerometer)",
        Sensor::AxleAcceleration => "axle acceleration x1'' (accelerometer)",
    }
}

/// What the benchmark runs.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct BenchmarkSettings {
    /// The ISO 8608 classes (their geometric-mean Gd(n0), waviness 2), at least one.
    pub classes: Vec<RoadClass>,
    /// The vehicle speed (m/s).
    pub speed_m_per_s: f64,
    /// The semi-active laws' simulated records.
    pub simulation: SimulationSettings,
    /// The class the robustness study runs on.
    pub robustness_class: RoadClass,
    /// Monte Carlo plants (0: no Monte Carlo; the grid is always run).
    pub samples: usize,
    /// The Monte Carlo seed.
    pub seed: u64,
    /// Worker threads of the robustness study (1 runs inline; results do not depend on it).
    pub threads: usize,
}

impl BenchmarkSettings {
    /// Classes A–D at 20 m/s, 1000 Monte Carlo plants of seed 1, robustness on class C.
    pub fn standard(threads: usize) -> Self {
        Self {
            classes: vec![RoadClass::A, RoadClass::B, RoadClass::C, RoadClass::D],
            speed_m_per_s: 20.0,
            simulation: SimulationSettings::DEFAULT,
            robustness_class: RoadClass::C,
            samples: 1000,
            seed: 1,
            threads,
        }
    }
}

/// One law on one road class.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ClassResult {
    /// The class.
    pub class: RoadClass,
    /// Its ride metrics.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub metrics: RideMetrics,
    /// How they were computed.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub source: MetricsSource,
    /// Whether no other law is at least as good in both a_w and tyre load and better in
    /// one (module documentation).
    pub pareto_optimal: bool,
    /// The rank of a_w among the laws on this class (1 = most comfortable).
    pub comfort_rank: usize,
}

/// One law's row.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct BenchmarkRow {
    /// The law.
    pub controller: Controller,
    /// What it measures and how it is tuned.
    pub profile: LawProfile,
    /// Its ride metrics on each class, in the settings' order.
    pub classes: Vec<ClassResult>,
    /// Its stability margins at the force input; `None` for a nonlinear law.
    pub margins: Option<StabilityMargins>,
    /// Over the Monte Carlo plants; `None` for a nonlinear law or no samples.
    pub monte_carlo: Option<RobustnessSummary>,
    /// Over the 27-plant grid; `None` for a nonlinear law.
    pub worst_case: Option<RobustnessSummary>,
}

/// The whole benchmark.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct Benchmark {
    /// What was run.
    pub settings: BenchmarkSettings,
    /// The plant ranges of the robustness study.
    pub robustness: RobustnessSettings,
    /// One row per law, in the order asked.
    pub rows: Vec<BenchmarkRow>,
}

/// The most laws one benchmark takes.
pub const MAX_LAWS: usize = 64;

/// Run the benchmark of `controllers` (module documentation).
pub fn benchmark(
    study: &Study,
    report: &DesignReport,
    controllers: &[Controller],
    settings: &BenchmarkSettings,
) -> Result<Benchmark, AnalysisError> {
    if settings.classes.is_empty() {
        return Err(AnalysisError::Grid(
            "the benchmark needs at least one road class".into(),
        ));
    }
    if controllers.is_empty() || controllers.len() > MAX_LAWS {
        return Err(ParameterError::new(
            "benchmark controllers",
            controllers.len() as f64,
            "",
            "between 1 and 64 laws",
        )
        .into());
    }
    let robustness = study.robustness;
    let mc_plants = if settings.samples > 0 {
        Some(monte_carlo_plants(
            &robustness,
            settings.samples,
            settings.seed,
        )?)
    } else {
        robustness.validate("robustness")?;
        None
    };
    let grid = grid_plants(&robustness)?;
    let q_of = |c: RoadClass| IsoRoad::from_class(c).velocity_intensity(settings.speed_m_per_s);
    let q_ref = q_of(settings.robustness_class)?;
    let intensities: Vec<f64> = settings
        .classes
        .iter()
        .map(|&c| q_of(c))
        .collect::<Result<_, _>>()?;

    // Each law's metrics on each class, its margins and its robustness. A linear law's
    // class metrics are one exact solve at unit intensity, scaled by √q (module
    // documentation).
    let per_law = parallel_map(
        controllers,
        settings.threads,
        |_, &c| -> Result<_, AnalysisError> {
            if c.is_nonlinear() {
                let mut out = Vec::with_capacity(settings.classes.len());
                for &class in &settings.classes {
                    let rows = compare(
                        study,
                        report,
                        &[c],
                        &ComparisonSettings {
                            road: IsoRoad::from_class(class),
                            speed_m_per_s: settings.speed_m_per_s,
                            simulation: settings.simulation,
                            simulate_linear: false,
                        },
                    )?;
                    let row = rows.into_iter().next().ok_or_else(|| {
                        AnalysisError::Grid("the comparison returned no row".into())
                    })?;
                    out.push((row.metrics, row.source));
                }
                return Ok((out, None, None, None));
            }
            let l = linear_closed_loop(c, study, report)?;
            let unit = stochastic_metrics(&l, 1.0)?;
            let out = intensities
                .iter()
                .map(|&q| (scale_metrics(&unit, q), MetricsSource::Exact))
                .collect();
            let margins = stability_margins(&loop_transfer(c, study, report)?)?;
            let mc = match &mc_plants {
                Some(p) => Some(summarise(
                    p,
                    &evaluate_plants(c, study, report, p, q_ref, 1)?,
                )),
                None => None,
            };
            let wc = summarise(&grid, &evaluate_plants(c, study, report, &grid, q_ref, 1)?);
            Ok((out, Some(margins), mc, Some(wc)))
        },
        |_, _| {},
    );
    let per_law: Vec<_> = per_law.into_iter().collect::<Result<_, _>>()?;

    let mut rows: Vec<BenchmarkRow> = controllers
        .iter()
        .zip(per_law)
        .map(|(&c, (classes, margins, mc, wc))| BenchmarkRow {
            controller: c,
            profile: law_profile(c, study),
            classes: settings
                .classes
                .iter()
                .zip(classes)
                .map(|(&class, (metrics, source))| ClassResult {
                    class,
                    metrics,
                    source,
                    pareto_optimal: false,
                    comfort_rank: 0,
                })
                .collect(),
            margins,
            monte_carlo: mc,
            worst_case: wc,
        })
        .collect();
    for j in 0..settings.classes.len() {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| {
                let m = &r.classes[j].metrics;
                (m.weighted_acceleration_rms, m.tyre_load_ratio_rms)
            })
            .collect();
        let pareto = pareto_front(&points);
        let ranks = ranks(&points.iter().map(|p| p.0).collect::<Vec<_>>());
        for (i, r) in rows.iter_mut().enumerate() {
            r.classes[j].pareto_optimal = pareto[i];
            r.classes[j].comfort_rank = ranks[i];
        }
    }
    Ok(Benchmark {
        settings: settings.clone(),
        robustness,
        rows,
    })
}

/// Two metrics closer than this relative difference are a tie. The exact metrics come
/// from Lyapunov solves accurate to about 1e−12 relative (their residual), so laws that
/// agree to 1e−9 are the same law to the accuracy of the computation (the five-signal law
/// *is* the optimal law, realised without the road); rounding must not rank one above
/// the other.
pub const TIE_TOLERANCE: f64 = 1e-9;

fn less(a: f64, b: f64) -> bool {
    a < b - TIE_TOLERANCE * a.abs().max(b.abs())
}

/// Which points are Pareto-optimal when both coordinates are to be minimised: a point is
/// dominated when another is no worse in both and better in one (beyond
/// [`TIE_TOLERANCE`]).
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<bool> {
    points
        .iter()
        .map(|&(x, y)| {
            !points
                .iter()
                .any(|&(u, v)| !less(x, u) && !less(y, v) && (less(u, x) || less(v, y)))
        })
        .collect()
}

/// The 1-based rank of each value, smallest first; ties (within [`TIE_TOLERANCE`]) share
/// the better rank.
fn ranks(values: &[f64]) -> Vec<usize> {
    values
        .iter()
        .map(|&v| 1 + values.iter().filter(|&&u| less(u, v)).count())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pareto_front_of_a_small_set() {
        // (1, 3) and (3, 1) trade off; (2, 2) is on the front too; (3, 3) is dominated
        // by (2, 2); a copy of a front point to rounding is on the front with it.
        let p = [
            (1.0, 3.0),
            (3.0, 1.0),
            (2.0, 2.0),
            (3.0, 3.0),
            (1.0 + 1e-14, 3.0),
        ];
        assert_eq!(pareto_front(&p), vec![true, true, true, false, true]);
        assert_eq!(ranks(&[2.0, 1.0, 2.0 + 1e-13, 3.0]), vec![2, 1, 2, 4]);
    }
}
