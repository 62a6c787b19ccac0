//! `suspension batch`: one job per run over a grid or a seeded sample of key values, one
//! JSON line per run (its error included), a shard of the runs at a time.
//!
//! Every number comes from `suspension::batch`; this module parses the flags, bounds the
//! work, and writes the lines in index order.

use std::io::Write;
use std::path::Path;

use suspension::batch::{run_range, BatchError, Job, Plan, Shard, Vary};
use suspension::budget::{Budget, Estimate};

use crate::cli::BatchArgs;
use crate::config::{load, Config};
use crate::controllers::{design_report, parse_controllers};
use crate::error::{analysis_error, budget_error, road_error, CliError};
use crate::files::{is_stdout, write_hint, AtomicFile};
use crate::flags::{reject_integrator_args, require_positive, run_settings, threads};
use crate::model::batch::BatchRowJson;
use crate::output::readable_numbers;
use crate::responses::grid_of;
use crate::stderr::progress_bar;
use suspension::analysis::time::check_step_sampling;
use suspension::road::{IsoRoad, RoadClass};

/// Runs computed between two writes: enough to keep every thread busy, few enough that
/// the rows held in memory stay small.
const CHUNK_RUNS: u64 = 256;

/// Bytes of one line per output value (a shortest round-trip float and its separator).
const BYTES_PER_VALUE: f64 = 25.0;

fn batch_error(e: &BatchError, flag: &str) -> CliError {
    let message = readable_numbers(&format!("{flag}: {e}"));
    let hint = match e {
        BatchError::Key(_) => "`suspension config --list` lists every key with its unit",
        BatchError::Mixed { .. } => {
            "give every --vary a list or range (a grid), or every --vary a distribution with --n (a sample)"
        }
        BatchError::SampleWithoutCount => "give --n N, the number of runs of the sample",
        BatchError::GridWithCount { .. } => {
            "leave --n out: a grid's runs are all the combinations of the lists and ranges"
        }
        BatchError::Shard { .. } => "give --shard I/N with 0 <= I < N, e.g. --shard 0/4",
        BatchError::ChoiceKey { .. } => {
            "vary number keys only; set a choice for the whole batch with --set KEY=NAME"
        }
        _ => "--vary KEY=a,b,c | KEY=lo:hi:count | KEY=normal(mean,sd) | KEY=uniform(lo,hi) | KEY=lognormal(mu_log,sigma_log); `suspension config --list` lists the keys",
    };
    CliError::input(message).with_hint(hint)
}

/// The speed of the compare job unless --speed is given (m/s), as `compare`'s default.
const DEFAULT_SPEED_M_PER_S: f64 = 20.0;

fn job_of(args: &BatchArgs, config: &Config) -> Result<Job, CliError> {
    reject_job_args(args)?;
    let grid = grid_of(config, args.from, args.to, args.points, args.log)?;
    let frequencies_hz = grid.frequencies_hz();
    match args.job.as_str() {
        "freq" => {
            reject_integrator_args(
                &args.integrator,
                "the ideal actuator's responses are exact (no integrator)",
            )?;
            let controller = one_controller(args.controller.as_deref().unwrap_or("optimal"), true)?;
            Ok(Job::Freq {
                controller,
                frequencies_hz,
            })
        }
        "freq:hydraulic" => {
            let controller =
                one_controller(args.controller.as_deref().unwrap_or("sub-optimal"), false)?;
            let mut settings = run_settings(&args.integrator)?;
            // Each frequency of each run is stopped at the share of the budget's steps that
            // one frequency of `freq --actuator hydraulic` gets, so a run that does not
            // settle is a row error instead of a stalled batch. The cap depends on the
            // grid only, never on the shard, so shards still concatenate exactly.
            let steps = Budget::new(args.allow_large).limit(suspension::budget::Quantity::Steps);
            settings.max_steps_per_run = Some(
                usize::try_from(steps / frequencies_hz.len().max(1) as u64).unwrap_or(usize::MAX),
            );
            Ok(Job::FreqHydraulic {
                controller,
                frequencies_hz,
                settings,
            })
        }
        "step" => {
            reject_integrator_args(
                &args.integrator,
                "the ideal actuator's step responses are exact (no integrator)",
            )?;
            let controller = one_controller(args.controller.as_deref().unwrap_or("optimal"), true)?;
            let amplitude_m = args.amplitude.unwrap_or(0.01);
            let duration_s = args.duration.unwrap_or(3.0);
            let time_step_s = args.time_step.unwrap_or(1e-3);
            require_positive("--amplitude", amplitude_m, "m")?;
            require_positive("--duration", duration_s, "s")?;
            require_positive("--time-step", time_step_s, "s")?;
            check_step_sampling(duration_s, time_step_s).map_err(|e| analysis_error(config, &e))?;
            Ok(Job::Step {
                controller,
                amplitude_m,
                duration_s,
                time_step_s,
            })
        }
        "compare" => {
            reject_integrator_args(
                &args.integrator,
                "the linear laws' ride metrics are exact (no integrator)",
            )?;
            let controllers = match args.controller.as_deref() {
                Some(text) => parse_controllers(text, "--controller", true)?,
                None => suspension::analysis::Controller::ALL
                    .into_iter()
                    .filter(|c| !c.is_nonlinear())
                    .collect(),
            };
            let class: RoadClass = args.road.as_deref().unwrap_or("C").parse().map_err(|e| {
                road_error(&e).with_hint("give an ISO 8608 class A to H, e.g. --road C")
            })?;
            let speed_m_per_s = args.speed.unwrap_or(DEFAULT_SPEED_M_PER_S);
            require_positive("--speed", speed_m_per_s, "m/s")?;
            Ok(Job::Compare {
                controllers,
                road: IsoRoad::from_class(class),
                speed_m_per_s,
            })
        }
        other => Err(CliError::input(format!(
            "--job `{other}` is not a batch job: freq, freq:hydraulic, step or compare"
        ))
        .with_hint("give --job freq, --job freq:hydraulic, --job step or --job compare")),
    }
}

/// `--road` and `--speed` belong to the compare job, `--amplitude`, `--duration` and
/// `--time-step` to the step job; given to another job they would be silently ignored, so
/// they are refused.
fn reject_job_args(args: &BatchArgs) -> Result<(), CliError> {
    let flags = [
        ("--road", args.road.is_some(), "compare"),
        ("--speed", args.speed.is_some(), "compare"),
        ("--amplitude", args.amplitude.is_some(), "step"),
        ("--duration", args.duration.is_some(), "step"),
        ("--time-step", args.time_step.is_some(), "step"),
    ];
    for (flag, given, job) in flags {
        if given && args.job != job {
            return Err(CliError::input(format!(
                "{flag} applies to --job {job} only, not to --job {}",
                args.job
            ))
            .with_hint(format!("leave {flag} out, or give --job {job}")));
        }
    }
    Ok(())
}

fn one_controller(
    text: &str,
    linear_only: bool,
) -> Result<suspension::analysis::Controller, CliError> {
    let list = parse_controllers(text, "--controller", linear_only)?;
    match list.as_slice() {
        [one] => Ok(*one),
        _ => Err(CliError::input(format!(
            "--controller `{text}`: a batch runs one controller"
        ))
        .with_hint("give --controller one name; run one batch per controller")),
    }
}

/// The work of `runs` runs of `job`, checked before any run.
fn check_budget(
    args: &BatchArgs,
    config: &Config,
    job: &Job,
    runs: u64,
    to_stdout: bool,
) -> Result<(), CliError> {
    let mut estimate = Estimate::new(format!("{runs} batch run(s) of {}", args.job));
    let (values_per_run, runs_per_run) = match job {
        Job::Freq { frequencies_hz, .. } => (
            frequencies_hz.len() * (suspension::analysis::Output::ALL.len() + 1),
            1.0,
        ),
        Job::FreqHydraulic {
            controller,
            frequencies_hz,
            settings,
        } => {
            let report = design_report(config)?;
            let error = |e| analysis_error(config, &e);
            let law =
                suspension::analysis::actuator::desired_force(*controller, config.study(), &report)
                    .map_err(error)?;
            let part = suspension::analysis::hydraulic_runs::estimate_frequency_response(
                config.study(),
                law,
                frequencies_hz,
                settings,
                &suspension::analysis::periodic::PeriodicOptions::DEFAULT,
            )
            .map_err(error)?;
            estimate.steps = part.steps * runs as f64;
            (frequencies_hz.len() * 7, frequencies_hz.len() as f64)
        }
        Job::Step {
            duration_s,
            time_step_s,
            ..
        } => {
            // Each run holds its samples of every output while it computes, one run per
            // thread at a time.
            let samples = (duration_s / time_step_s).ceil() + 1.0;
            let per_thread = samples * suspension::analysis::Output::ALL.len() as f64;
            estimate.samples_in_memory = per_thread * threads(args.threads) as f64;
            estimate.steps = samples * runs as f64;
            (suspension::analysis::Output::ALL.len() * 7, 1.0)
        }
        // One Lyapunov solve and a few quadratic forms per controller: exact, no samples.
        Job::Compare { controllers, .. } => (controllers.len() * 12, controllers.len() as f64),
    };
    estimate.runs = runs as f64 * runs_per_run;
    // Standard output is written at the end, so the whole text is held; a file is
    // written a chunk at a time.
    let held = if to_stdout {
        runs
    } else {
        runs.min(CHUNK_RUNS)
    };
    estimate.add_bytes(held as f64 * values_per_run as f64 * BYTES_PER_VALUE);
    Budget::new(args.allow_large)
        .check(&estimate)
        .map_err(|e| budget_error(&e, "give a smaller --n, fewer values, or --shard I/N"))
}

fn write_error(path: &Path, e: &std::io::Error) -> CliError {
    CliError::input(format!("cannot write {}: {e}", path.display())).with_hint(write_hint(e))
}

/// Run `suspension batch` and return the text to print (the lines, unless --out FILE).
pub fn run(args: &BatchArgs) -> Result<String, CliError> {
    let config = load(&args.config)?;
    if crate::vehicle::car_model(&config).is_some() {
        return Err(CliError::input(
            "batch runs the quarter car only, but vehicle.model is not \"quarter\"",
        )
        .with_hint("give --set vehicle.model=quarter, or --preset thesis-rig"));
    }
    let varies = args
        .vary
        .iter()
        .map(|v| Vary::parse(v).map_err(|e| batch_error(&e, "--vary")))
        .collect::<Result<Vec<_>, _>>()?;
    let plan = Plan::new(varies, args.n, args.seed).map_err(|e| {
        let flag = match e {
            BatchError::SampleWithoutCount | BatchError::GridWithCount { .. } => "--n",
            BatchError::Runs { .. } if args.n.is_some() => "--n",
            _ => "--vary",
        };
        batch_error(&e, flag)
    })?;
    let shard = match &args.shard {
        Some(text) => Shard::parse(text).map_err(|e| batch_error(&e, "--shard"))?,
        None => Shard::WHOLE,
    };
    let job = job_of(args, &config)?;
    let range = shard.range(plan.runs);
    let to_stdout = args
        .out
        .as_deref()
        .is_none_or(|p| is_stdout(&p.to_string_lossy()));
    check_budget(args, &config, &job, range.end - range.start, to_stdout)?;

    let mut file = match args.out.as_deref() {
        Some(path) if !to_stdout => {
            Some(AtomicFile::create(path).map_err(|e| write_error(path, &e))?)
        }
        _ => None,
    };
    let mut text = String::new();
    let threads = threads(args.threads);
    let study = *config.study();
    let total = (range.end - range.start) as usize;
    let mut bar = progress_bar("batch".into());
    let written = suspension::analysis::parallel::with_pool(threads, || {
        let mut done = 0usize;
        let mut start = range.start;
        while start < range.end {
            let end = (start + CHUNK_RUNS).min(range.end);
            let rows = run_range(&study, &plan, &job, start..end, threads, |_, _| {});
            for row in &rows {
                let line = serde_json::to_string(&BatchRowJson::new(&plan, row))
                    .map_err(|e| CliError::internal(format!("cannot serialise a row: {e}")))?;
                match file.as_mut() {
                    Some(f) => {
                        let w = f.writer();
                        w.write_all(line.as_bytes())
                            .and_then(|()| w.write_all(b"\n"))
                            .map_err(|e| {
                                write_error(args.out.as_deref().unwrap_or(Path::new("-")), &e)
                            })?;
                    }
                    None => {
                        text.push_str(&line);
                        text.push('\n');
                    }
                }
            }
            done += rows.len();
            bar(done, total);
            start = end;
        }
        Ok::<usize, CliError>(done)
    })?;
    if let (Some(f), Some(path)) = (file, args.out.as_deref()) {
        f.commit().map_err(|e| write_error(path, &e))?;
        crate::stderr::write_stderr(&format!("{written} row(s) written to {}\n", path.display()));
    }
    Ok(text)
}
