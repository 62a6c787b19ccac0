//! Batch studies: many runs of one job on a study whose keys vary, as a grid or as a
//! seeded random sample, each run a typed row (its index, its inputs, its outputs or its
//! error), in a deterministic order that can be cut into shards.
//!
//! - A [`Vary`] is one key and its values: a list `a,b,c`, a range `lo:hi:count`
//!   (`count` evenly spaced values from `lo` to `hi`, both included), or a distribution
//!   `normal(mean,sd)`, `uniform(lo,hi)`, `lognormal(mu_log,sigma_log)` (the value is
//!   `exp(mu_log + sigma_log·z)`, z standard normal: `mu_log` and `sigma_log` are the mean
//!   and standard deviation of the value's natural logarithm). Values are in the key's SI
//!   unit; only number keys vary (not choices such as `vehicle.model`).
//! - A [`Plan`] is a **grid** when every key is a list or a range: the Cartesian product,
//!   the last key varying fastest (nested loops in the order the keys are given), no
//!   count; or a **sample** when every key is a distribution: `n` runs, run `i` drawing its
//!   values, key by key in the order given, from a generator seeded by (`seed`, `i`) only.
//!   Lists and distributions together are refused ([`BatchError::Mixed`]), so a run's
//!   meaning is never guessed.
//! - A [`Shard`] `I/N` is the runs `⌊total·I/N⌋ .. ⌊total·(I+1)/N⌋`: the shards
//!   0..N−1 in order are the whole plan, each run exactly once, whatever N.
//! - [`run_one`] runs one indexed run of a [`Job`]: the study with the run's values set
//!   (validated as [`Study::with_values`] does), the design, then the job. A value the
//!   validation refuses (a normal draw of a mass below zero, say) or a run that fails is
//!   that row's [`BatchRunError`], never a lost row.
//!
//! A run's values and outputs depend only on (study, plan, job, index): not on the shard,
//! the thread or the thread count. [`run_range`] runs a range of indices in parallel in
//! the current pool ([`crate::analysis::parallel`]) and returns the rows in index order.

use crate::analysis::actuator::desired_force;
use crate::analysis::compare::{compare, ComparisonRow, ComparisonSettings, SimulationSettings};
use crate::analysis::frequency::{frequency_response, magnitude_db};
use crate::analysis::hydraulic_runs::{hydraulic_frequency_response, HydraulicPoint, RunSettings};
use crate::analysis::parallel::parallel_map;
use crate::analysis::periodic::PeriodicOptions;
use crate::analysis::time::{step_metrics, time_response, RoadInput, StepMetrics};
use crate::analysis::{linear_closed_loop, AnalysisError, Controller, Output};
use crate::config::ConfigError;
use crate::config::{find_key, Key};
use crate::lqr::{design, DesignError};
use crate::params::Study;
use crate::random::Rng;
use crate::road::IsoRoad;

/// The most runs a plan may hold (a grid's product or a sample's `n`): 2⁴⁰, so that
/// every index and count is exact in an `f64` and a `u64`.
pub const MAX_RUNS: u64 = 1 << 40;

/// How a varied key takes its values.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// The listed values, in order (key's unit).
    List(Vec<f64>),
    /// `count` evenly spaced values from `lo` to `hi`, both included (key's unit;
    /// `count` = 1 gives `lo`).
    Range {
        /// First value (key's unit).
        lo: f64,
        /// Last value (key's unit).
        hi: f64,
        /// Number of values, ≥ 1.
        count: usize,
    },
    /// Normal with mean `mean` and standard deviation `sd` (key's unit, `sd` ≥ 0).
    Normal {
        /// Mean (key's unit).
        mean: f64,
        /// Standard deviation (key's unit), ≥ 0.
        sd: f64,
    },
    /// Uniform on [`lo`, `hi`) (key's unit, `lo` < `hi`).
    Uniform {
        /// Lower end (key's unit).
        lo: f64,
        /// Upper end (key's unit), > `lo`.
        hi: f64,
    },
    /// `exp(mu_log + sigma_log·z)`, z standard normal: always > 0.
    LogNormal {
        /// Mean of the value's natural logarithm (ln of the key's unit).
        mu_log: f64,
        /// Standard deviation of the value's natural logarithm (1), ≥ 0.
        sigma_log: f64,
    },
}

impl Distribution {
    /// The discrete values of a list or range; `None` for a distribution.
    pub fn values(&self) -> Option<Vec<f64>> {
        match *self {
            Distribution::List(ref v) => Some(v.clone()),
            Distribution::Range { lo, hi, count } => Some(
                (0..count)
                    .map(|i| {
                        if count == 1 {
                            lo
                        } else if i + 1 == count {
                            hi
                        } else {
                            lo + (hi - lo) * (i as f64 / (count - 1) as f64)
                        }
                    })
                    .collect(),
            ),
            _ => None,
        }
    }

    /// One draw from `rng` (a distribution); `None` for a list or range.
    pub fn draw(&self, rng: &mut Rng) -> Option<f64> {
        match *self {
            Distribution::Normal { mean, sd } => Some(mean + sd * rng.standard_normal()),
            Distribution::Uniform { lo, hi } => Some(lo + (hi - lo) * rng.uniform()),
            Distribution::LogNormal { mu_log, sigma_log } => {
                Some((mu_log + sigma_log * rng.standard_normal()).exp())
            }
            Distribution::List(_) | Distribution::Range { .. } => None,
        }
    }

    /// Whether this is a list or a range (a grid axis).
    pub fn is_discrete(&self) -> bool {
        matches!(self, Distribution::List(_) | Distribution::Range { .. })
    }
}

/// Why a batch cannot be planned. Every variant names the text or key at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchError {
    /// Not `KEY=DIST`.
    #[error("`{text}` is not KEY=VALUES (a list a,b,c, a range lo:hi:count, normal(mean,sd), uniform(lo,hi) or lognormal(mu_log,sigma_log))")]
    Syntax {
        /// The text given.
        text: String,
    },
    /// The key is not known.
    #[error(transparent)]
    Key(#[from] ConfigError),
    /// The key is a choice, not a number.
    #[error("{key} is a choice ({choices}), not a number: only number keys vary in a batch")]
    ChoiceKey {
        /// The key.
        key: &'static str,
        /// Its choices.
        choices: String,
    },
    /// The same key varies twice.
    #[error("{key} is varied twice")]
    Repeated {
        /// The key.
        key: &'static str,
    },
    /// A distribution's text is wrong (name, argument count, a number, a bound).
    #[error("{key}: `{text}`: {reason}")]
    Values {
        /// The key.
        key: &'static str,
        /// The text of the values.
        text: String,
        /// What is wrong.
        reason: String,
    },
    /// Lists or ranges together with distributions.
    #[error("{discrete} is a list or range but {random} is a distribution: a batch is a grid (all lists or ranges) or a sample (all distributions)")]
    Mixed {
        /// A list or range key.
        discrete: &'static str,
        /// A distribution key.
        random: &'static str,
    },
    /// A sample without a count.
    #[error("a sample (a key with a distribution) needs a number of runs")]
    SampleWithoutCount,
    /// A grid with a count.
    #[error("a grid (every key a list or range) has {runs} runs, its product: it takes no number of runs")]
    GridWithCount {
        /// The grid's runs.
        runs: u64,
    },
    /// No key varies.
    #[error("no key varies")]
    NoKeys,
    /// Zero or too many runs.
    #[error("{runs} runs: a batch holds from 1 to {max} runs", max = MAX_RUNS)]
    Runs {
        /// The runs asked for (saturated).
        runs: u64,
    },
    /// A shard that is not `I/N` with 0 ≤ I < N.
    #[error("shard `{text}`: {reason}")]
    Shard {
        /// The text given.
        text: String,
        /// What is wrong.
        reason: String,
    },
}

/// One varied key and its values.
#[derive(Clone)]
pub struct Vary {
    /// The key.
    pub key: &'static Key,
    /// Its values.
    pub distribution: Distribution,
}

impl std::fmt::Debug for Vary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Vary")
            .field("key", &self.key.key)
            .field("distribution", &self.distribution)
            .finish()
    }
}

impl PartialEq for Vary {
    fn eq(&self, other: &Self) -> bool {
        self.key.key == other.key.key && self.distribution == other.distribution
    }
}

fn numbers(key: &'static str, text: &str, args: &str) -> Result<Vec<f64>, BatchError> {
    args.split(',')
        .map(|a| {
            let a = a.trim();
            a.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| BatchError::Values {
                    key,
                    text: text.to_string(),
                    reason: format!("`{a}` is not a finite number"),
                })
        })
        .collect()
}

impl Vary {
    /// Parse `KEY=DIST` (see the module doc for the forms).
    pub fn parse(text: &str) -> Result<Vary, BatchError> {
        let (name, dist) = text.split_once('=').ok_or_else(|| BatchError::Syntax {
            text: text.to_string(),
        })?;
        let name = name.trim();
        let dist = dist.trim();
        let (_, key) = find_key(name).ok_or_else(|| crate::config::unknown_key(name, ""))?;
        if key.choices().is_some() {
            return Err(BatchError::ChoiceKey {
                key: key.key,
                choices: key.choice_list(),
            });
        }
        let bad = |reason: String| BatchError::Values {
            key: key.key,
            text: dist.to_string(),
            reason,
        };
        if dist.is_empty() {
            return Err(bad("no values".into()));
        }
        let distribution = if let Some(open) = dist.find('(') {
            let name = dist[..open].trim();
            let inner = dist[open + 1..]
                .strip_suffix(')')
                .ok_or_else(|| bad("a distribution ends with `)`".into()))?;
            let args = numbers(key.key, dist, inner)?;
            if args.len() != 2 {
                return Err(bad(format!(
                    "{name}(..) takes 2 numbers, {} given",
                    args.len()
                )));
            }
            let (a, b) = (args[0], args[1]);
            match name {
                "normal" if b >= 0.0 => Distribution::Normal { mean: a, sd: b },
                "normal" => return Err(bad(format!("the standard deviation {b} is negative"))),
                "uniform" if a < b => Distribution::Uniform { lo: a, hi: b },
                "uniform" => return Err(bad(format!("the lower end {a} is not below {b}"))),
                "lognormal" if b >= 0.0 => Distribution::LogNormal {
                    mu_log: a,
                    sigma_log: b,
                },
                "lognormal" => return Err(bad(format!("sigma_log {b} is negative"))),
                other => {
                    return Err(bad(format!(
                        "unknown distribution `{other}` (normal, uniform, lognormal)"
                    )))
                }
            }
        } else if dist.contains(':') {
            let parts: Vec<&str> = dist.split(':').collect();
            if parts.len() != 3 {
                return Err(bad("a range is lo:hi:count".into()));
            }
            let ends = numbers(key.key, dist, &format!("{},{}", parts[0], parts[1]))?;
            let count: usize = parts[2]
                .trim()
                .parse()
                .ok()
                .filter(|&c| c >= 1)
                .ok_or_else(|| bad(format!("count `{}` is not a whole number ≥ 1", parts[2])))?;
            Distribution::Range {
                lo: ends[0],
                hi: ends[1],
                count,
            }
        } else {
            Distribution::List(numbers(key.key, dist, dist)?)
        };
        Ok(Vary { key, distribution })
    }
}

/// A grid or a sample.
#[derive(Debug, Clone, PartialEq)]
pub enum PlanKind {
    /// The Cartesian product of the keys' values, the last key fastest.
    Grid {
        /// Each key's values, in the keys' order.
        axes: Vec<Vec<f64>>,
    },
    /// `runs` seeded draws.
    Sample {
        /// The seed.
        seed: u64,
    },
}

/// The runs of a batch: the keys, grid or sample, and the total count.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The varied keys, in the order given.
    pub varies: Vec<Vary>,
    /// Grid or sample.
    pub kind: PlanKind,
    /// Number of runs.
    pub runs: u64,
}

/// The SplitMix64 output function (a bijection of 64 bits).
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Plan {
    /// The plan of `varies`: a grid (all lists or ranges, `runs` = `None`) or a sample
    /// of `runs` draws seeded by `seed` (all distributions).
    pub fn new(varies: Vec<Vary>, runs: Option<u64>, seed: u64) -> Result<Plan, BatchError> {
        if varies.is_empty() {
            return Err(BatchError::NoKeys);
        }
        for (i, v) in varies.iter().enumerate() {
            if varies[..i].iter().any(|w| w.key.key == v.key.key) {
                return Err(BatchError::Repeated { key: v.key.key });
            }
        }
        let discrete = varies.iter().find(|v| v.distribution.is_discrete());
        let random = varies.iter().find(|v| !v.distribution.is_discrete());
        match (discrete, random) {
            (Some(d), Some(r)) => Err(BatchError::Mixed {
                discrete: d.key.key,
                random: r.key.key,
            }),
            (Some(_), None) => {
                let axes: Vec<Vec<f64>> = varies
                    .iter()
                    .map(|v| v.distribution.values().unwrap_or_default())
                    .collect();
                let total = axes
                    .iter()
                    .try_fold(1u64, |acc, a| acc.checked_mul(a.len() as u64))
                    .unwrap_or(u64::MAX);
                if let Some(_n) = runs {
                    return Err(BatchError::GridWithCount { runs: total });
                }
                if total == 0 || total > MAX_RUNS {
                    return Err(BatchError::Runs { runs: total });
                }
                Ok(Plan {
                    varies,
                    kind: PlanKind::Grid { axes },
                    runs: total,
                })
            }
            (None, _) => {
                let n = runs.ok_or(BatchError::SampleWithoutCount)?;
                if n == 0 || n > MAX_RUNS {
                    return Err(BatchError::Runs { runs: n });
                }
                Ok(Plan {
                    varies,
                    kind: PlanKind::Sample { seed },
                    runs: n,
                })
            }
        }
    }

    /// The values of run `index` (< `runs`), one per key in the keys' order (key's unit).
    pub fn inputs(&self, index: u64) -> Vec<f64> {
        match &self.kind {
            PlanKind::Grid { axes } => {
                let mut rest = index;
                let mut values = vec![0.0; axes.len()];
                for (slot, axis) in values.iter_mut().zip(axes).rev() {
                    let len = axis.len() as u64;
                    *slot = axis[(rest % len) as usize];
                    rest /= len;
                }
                values
            }
            PlanKind::Sample { seed } => {
                // The run's generator depends on (seed, index) only: the seed is mixed,
                // the index added, and mixed again, so neighbouring runs and seeds get
                // unrelated streams.
                let mut rng = Rng::new(mix64(mix64(*seed).wrapping_add(index)));
                self.varies
                    .iter()
                    .map(|v| v.distribution.draw(&mut rng).unwrap_or(f64::NAN))
                    .collect()
            }
        }
    }
}

/// A slice `index` of `count` of a plan's runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which slice, 0 ≤ `index` < `count`.
    pub index: u64,
    /// Number of slices, ≥ 1.
    pub count: u64,
}

impl Shard {
    /// The whole plan.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parse `I/N` (0 ≤ I < N).
    pub fn parse(text: &str) -> Result<Shard, BatchError> {
        let bad = |reason: &str| BatchError::Shard {
            text: text.to_string(),
            reason: reason.to_string(),
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| bad("not I/N (slice I of 0..N-1)"))?;
        let i: u64 = i
            .trim()
            .parse()
            .map_err(|_| bad("I is not a whole number ≥ 0"))?;
        let n: u64 = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number ≥ 1"))?;
        if n == 0 {
            return Err(bad("N must be ≥ 1"));
        }
        if i >= n {
            return Err(bad("I must be below N (slices 0..N-1)"));
        }
        Ok(Shard { index: i, count: n })
    }

    /// The run indices of this slice of `runs`: ⌊runs·I/N⌋ .. ⌊runs·(I+1)/N⌋.
    pub fn range(&self, runs: u64) -> std::ops::Range<u64> {
        let at = |i: u64| ((runs as u128 * i as u128) / self.count as u128) as u64;
        at(self.index)..at(self.index + 1)
    }
}

/// What each run computes.
#[derive(Debug, Clone, PartialEq)]
pub enum Job {
    /// The ideal actuator's exact responses of `controller`: every output in
    /// [`Output::ALL`] in dB at `frequencies_hz`.
    Freq {
        /// The controller.
        controller: Controller,
        /// Frequencies (Hz).
        frequencies_hz: Vec<f64>,
    },
    /// The nonlinear response through the rig's hydraulic actuator on the study's sine
    /// road, one sinusoidal steady state per frequency.
    FreqHydraulic {
        /// The controller (not semi-active).
        controller: Controller,
        /// Frequencies (Hz).
        frequencies_hz: Vec<f64>,
        /// The integrator settings.
        settings: RunSettings,
    },
    /// The exact step response of a linear `controller` to a road step of `amplitude_m`
    /// (m), sampled every `time_step_s` (s) for `duration_s` (s): the characteristics of
    /// every output in [`Output::ALL`].
    Step {
        /// The controller (linear).
        controller: Controller,
        /// Step height (m).
        amplitude_m: f64,
        /// Length of the response (s).
        duration_s: f64,
        /// Sample interval (s).
        time_step_s: f64,
    },
    /// The exact ride metrics (Lyapunov route, [`compare`]) of each linear controller on
    /// an ISO 8608 road at a speed: the rows of `compare` for the linear laws.
    Compare {
        /// The controllers (linear: the semi-active laws need a simulated record, which
        /// a batch does not draw).
        controllers: Vec<Controller>,
        /// The road roughness.
        road: IsoRoad,
        /// Vehicle speed (m/s).
        speed_m_per_s: f64,
    },
}

/// The outputs of one run.
#[derive(Debug, Clone, PartialEq)]
pub enum RunOutputs {
    /// [`Job::Freq`]: the magnitudes (dB) of each output at each frequency.
    Freq {
        /// The controller.
        controller: Controller,
        /// Frequencies (Hz).
        frequency_hz: Vec<f64>,
        /// Each output and its magnitudes (dB, 20 log10 |Y/X0| in the output's
        /// per-road unit), one per frequency.
        magnitudes_db: Vec<(Output, Vec<f64>)>,
    },
    /// [`Job::FreqHydraulic`]: one point per frequency.
    FreqHydraulic {
        /// The controller.
        controller: Controller,
        /// The points.
        points: Vec<HydraulicPoint>,
    },
    /// [`Job::Step`]: the characteristics of each output.
    Step {
        /// The controller.
        controller: Controller,
        /// One per output of [`Output::ALL`].
        metrics: Vec<StepMetrics>,
    },
    /// [`Job::Compare`]: one row per controller, in the job's order.
    Compare {
        /// The rows (every one [`crate::analysis::compare::MetricsSource::Exact`]).
        rows: Vec<ComparisonRow>,
    },
}

/// Why one run failed: a value the study refuses, a design or an analysis that fails.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchRunError {
    /// The run's values make a study the validation refuses.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The design failed.
    #[error(transparent)]
    Design(#[from] DesignError),
    /// The job failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

/// One run: its index, its values (one per varied key, key's unit), and its outputs or
/// its error.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchRow {
    /// The run's index in the plan.
    pub index: u64,
    /// The varied keys' values, in the keys' order (key's unit).
    pub inputs: Vec<f64>,
    /// The outputs, or why the run failed.
    pub result: Result<RunOutputs, BatchRunError>,
}

fn compute(study: &Study, job: &Job) -> Result<RunOutputs, BatchRunError> {
    let report = design(study)?;
    match job {
        Job::Freq {
            controller,
            frequencies_hz,
        } => {
            let closed_loop = linear_closed_loop(*controller, study, &report)?;
            let r = frequency_response(&closed_loop, frequencies_hz, &Output::ALL)?;
            let magnitudes_db = r
                .outputs
                .iter()
                .zip(&r.values)
                .map(|(&o, v)| (o, v.iter().map(|h| magnitude_db(*h)).collect()))
                .collect();
            Ok(RunOutputs::Freq {
                controller: *controller,
                frequency_hz: r.frequency_hz,
                magnitudes_db,
            })
        }
        Job::FreqHydraulic {
            controller,
            frequencies_hz,
            settings,
        } => {
            let law = desired_force(*controller, study, &report)?;
            let points = hydraulic_frequency_response(
                study,
                law,
                frequencies_hz,
                settings,
                &PeriodicOptions::DEFAULT,
                1,
                |_, _| {},
            )?;
            Ok(RunOutputs::FreqHydraulic {
                controller: *controller,
                points,
            })
        }
        Job::Step {
            controller,
            amplitude_m,
            duration_s,
            time_step_s,
        } => {
            let closed_loop = linear_closed_loop(*controller, study, &report)?;
            let road = RoadInput::Step {
                amplitude_m: *amplitude_m,
            };
            let response = time_response(
                &closed_loop,
                &road,
                *time_step_s,
                *duration_s,
                None,
                &Output::ALL,
            )?;
            Ok(RunOutputs::Step {
                controller: *controller,
                metrics: step_metrics(&response, *amplitude_m),
            })
        }
        Job::Compare {
            controllers,
            road,
            speed_m_per_s,
        } => {
            if let Some(c) = controllers.iter().find(|c| c.is_nonlinear()) {
                // A sample of a semi-active law would need a simulated road record per
                // run: refused, as `freq` refuses it.
                return Err(AnalysisError::Nonlinear {
                    controller: c.name(),
                }
                .into());
            }
            let settings = ComparisonSettings {
                road: *road,
                speed_m_per_s: *speed_m_per_s,
                simulation: SimulationSettings::DEFAULT,
                simulate_linear: false,
            };
            let rows = compare(study, &report, controllers, &settings)?;
            Ok(RunOutputs::Compare { rows })
        }
    }
}

/// Run `index` of `plan`: `study` with the run's values set, designed, and `job` run.
///
/// ```
/// use suspension::analysis::Controller;
/// use suspension::batch::{run_one, Job, Plan, Shard, Vary};
/// use suspension::params::Study;
///
/// let vary = Vary::parse("vehicle.body_mass=normal(72.3,5)").unwrap();
/// let plan = Plan::new(vec![vary], Some(10), 1).unwrap();
/// let job = Job::Freq { controller: Controller::Optimal, frequencies_hz: vec![2.0, 8.0] };
/// // Run 7 is the same whether it is run alone or as part of shard 2 of 3 (runs 6..10).
/// assert!(Shard::parse("2/3").unwrap().range(plan.runs).contains(&7));
/// let row = run_one(&Study::THESIS_RIG, &plan, &job, 7);
/// assert_eq!(row.inputs, plan.inputs(7));
/// assert!(row.result.is_ok());
/// ```
pub fn run_one(study: &Study, plan: &Plan, job: &Job, index: u64) -> BatchRow {
    let inputs = plan.inputs(index);
    let keys: Vec<&'static Key> = plan.varies.iter().map(|v| v.key).collect();
    let result = study
        .with_values(&keys, &inputs)
        .map_err(BatchRunError::from)
        .and_then(|s| compute(&s, job));
    BatchRow {
        index,
        inputs,
        result,
    }
}

/// Runs `range` of `plan`, in parallel on up to `threads` threads of the current pool,
/// rows in index order; `progress(done, total)` after each run.
pub fn run_range<P>(
    study: &Study,
    plan: &Plan,
    job: &Job,
    range: std::ops::Range<u64>,
    threads: usize,
    progress: P,
) -> Vec<BatchRow>
where
    P: FnMut(usize, usize) + Send,
{
    let indices: Vec<u64> = range.collect();
    parallel_map(
        &indices,
        threads,
        |_, &i| run_one(study, plan, job, i),
        progress,
    )
}
