//! What commands write to stderr besides their result: warnings and the progress bar
//! (only on a terminal). Writing never panics: a closed stderr is ignored.

use crate::config::Config;
use crate::output::fmt_sig;
use std::io::IsTerminal;
use suspension::analysis::actuator::desired_force;
use suspension::analysis::hydraulic_runs::rest_stability;
use suspension::analysis::Controller;
use suspension::hydraulic::RestStability;
use suspension::lqr::DesignReport;

/// A progress callback for the parallel runs: a bar on standard error when it is a
/// terminal (rewritten in place with a carriage return and cleared when done), nothing
/// when it is piped or redirected.
pub fn progress_bar(label: String) -> impl FnMut(usize, usize) + Send {
    let enabled = std::io::stderr().is_terminal();
    move |done: usize, total: usize| {
        if !enabled || total == 0 {
            return;
        }
        const WIDTH: usize = 30;
        let filled = (done * WIDTH / total).min(WIDTH);
        let line = format!(
            "{label} [{}{}] {done}/{total}",
            "#".repeat(filled),
            " ".repeat(WIDTH - filled)
        );
        if done >= total {
            write_stderr(&format!("\r{}\r", " ".repeat(line.chars().count())));
        } else {
            write_stderr(&format!("\r{line}"));
        }
    }
}

/// The one-line description of a closed loop with undamped oscillations at rest (and no
/// growing mode), or `None`.
pub fn undamped_at_rest(stability: &RestStability) -> Option<String> {
    if stability.growing_modes().next().is_some() {
        return None;
    }
    let frequencies: Vec<String> = stability
        .undamped_oscillations()
        .map(|m| format!("{} Hz", fmt_sig(m.damped_frequency_hz, 4)))
        .collect();
    if frequencies.is_empty() {
        return None;
    }
    Some(format!(
        "the closed loop has undamped oscillations at rest (linearised at null, |Re λ| ≤ {} /s): {}; after any disturbance they ring on (a response from rest never settles; `freq` starts on the linearised periodic solution, and stops early if the nonlinear remainder keeps ringing)",
        fmt_sig(stability.rounding_per_s, 2),
        frequencies.join(", ")
    ))
}

/// The one-line description of a closed loop that is unstable at rest (its
/// fastest-growing mode), or `None` if no mode grows.
pub fn unstable_at_rest(stability: &RestStability) -> Option<String> {
    let mode = stability.growing_modes().next()?;
    let what = if mode.damped_frequency_hz > 0.0 {
        format!("the {} Hz mode", fmt_sig(mode.damped_frequency_hz, 4))
    } else {
        "a real mode".to_string()
    };
    let doubling = mode.doubling_time_s().map_or(String::new(), |t| {
        format!(" (amplitude doubling every {} s)", fmt_sig(t, 3))
    });
    Some(format!(
        "the closed loop is unstable at rest (linearised at null): {what} grows at {} /s{doubling}",
        fmt_sig(mode.growth_rate_per_s, 3)
    ))
}

/// Warn on standard error when `controller` through the configured hydraulic actuator is
/// unstable at rest (`prefix` names the run, e.g. a sweep value). The check is a
/// linearisation and an 8–16 state eigenvalue problem (microseconds); a configuration it
/// cannot linearise is left to the run itself, which reports the error.
pub fn warn_if_unstable_at_rest(
    config: &Config,
    report: &DesignReport,
    controller: Controller,
    prefix: &str,
) {
    let Ok(law) = desired_force(controller, config.study(), report) else {
        return;
    };
    let Ok(rest) = rest_stability(config.study(), law) else {
        return;
    };
    if let Some(line) = undamped_at_rest(&rest) {
        warn(&format!("{prefix}{line}"));
    }
    if let Some(line) = unstable_at_rest(&rest) {
        warn(&format!(
            "{prefix}{line}, so the response includes that growth or the limit cycle the spool limit makes of it; `suspension force-loop` lists every mode, and piston leakage (hydraulic.leakage) damps the hydraulic mode"
        ));
    }
}

/// Print a warning line on standard error (`warning: ...`).
pub fn warn(message: &str) {
    write_stderr(&format!("warning: {message}\n"));
}

/// Write `text` to standard error, ignoring a failure: a closed or full stderr (`2>&1 |
/// true`) must not stop a run that can still write its results (`eprint!` would panic).
pub fn write_stderr(text: &str) {
    use std::io::Write;
    let mut stderr = std::io::stderr().lock();
    let _ = stderr.write_all(crate::output::readable_numbers(text).as_bytes());
    let _ = stderr.flush();
}
