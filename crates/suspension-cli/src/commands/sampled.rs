//! `suspension sampled`: the standard LQR as a sampled controller at several sample rates
//! and computation delays, emulation against the DARE design, as a table or one JSON
//! object.
//!
//! Everything shown is computed by `suspension::lqr::sampled::sampled_study`; this module
//! only formats.

use suspension::lqr::sampled::{sampled_study, SampledLaw, SampledStudy, SampledStudyError};

use crate::cli::SampledArgs;
use crate::config::load;
use crate::error::{design_error, CliError};
use crate::model::sampled::sampled_json;
use crate::output::{fmt_sig, json_text};

/// Run `suspension sampled` and return the text to print.
pub fn run(args: &SampledArgs) -> Result<String, CliError> {
    let config = load(&args.config)?;
    let study = sampled_study(config.study(), &args.rates, &args.delays).map_err(|e| match &e {
        SampledStudyError::Design(d) => design_error(&config, d),
        SampledStudyError::SampleRate { .. } => CliError::input(format!("--rates: {e}"))
            .with_hint("give sample rates in Hz, e.g. --rates 1000,500,200"),
        SampledStudyError::Delay { .. } => CliError::input(format!("--delays: {e}"))
            .with_hint("give delays in s no longer than the sample time of the highest rate, e.g. --delays 0,0.0005"),
        SampledStudyError::Cases { .. } => CliError::input(e.to_string())
            .with_hint("give fewer --rates or --delays"),
        _ => CliError::input(e.to_string()).with_hint(
            "a sample time this long leaves the sampled problem without a usable solution; try a higher --rates value",
        ),
    })?;
    Ok(if args.json {
        json_text(&sampled_json(&study)?)
    } else {
        text(&study)
    })
}

/// "stable" or "UNSTABLE".
fn verdict(law: &SampledLaw) -> &'static str {
    if law.stable {
        "stable"
    } else {
        "UNSTABLE"
    }
}

/// J and its increase, or "∞" for an unstable loop.
fn cost(law: &SampledLaw) -> (String, String) {
    match (law.performance_index, law.increase_percent) {
        (Some(j), Some(inc)) => (fmt_sig(j, 6), format!("{:+.4}", inc)),
        _ => ("∞".into(), "∞".into()),
    }
}

fn text(study: &SampledStudy) -> String {
    let mut out = String::new();
    out.push_str("Standard LQR as a sampled controller (ZOH, computation delay τ)\n");
    out.push_str(&format!(
        "  continuous LQR: J = {} (x̂(0) = [−1, −1, 0, 0]); gain K = [{}] (N/m, N/m, N·s/m, N·s/m)\n\n",
        fmt_sig(study.continuous_performance_index, 6),
        study
            .continuous_gain
            .iter()
            .map(|k| fmt_sig(*k, 6))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    let header = [
        "rate (Hz)",
        "h (s)",
        "τ (s)",
        "law",
        "max|z|",
        "stability",
        "J",
        "ΔJ (%)",
    ];
    let mut rows: Vec<[String; 8]> = vec![header.map(String::from)];
    for c in &study.cases {
        for (name, law) in [("emulation", &c.emulation), ("designed", &c.designed)] {
            let (j, inc) = cost(law);
            rows.push([
                fmt_sig(c.sample_rate_hz, 6),
                fmt_sig(c.sample_time_s, 6),
                fmt_sig(c.delay_s, 6),
                name.to_string(),
                format!("{:.6}", law.spectral_radius),
                verdict(law).to_string(),
                j,
                inc,
            ]);
        }
    }
    let mut widths = [0usize; 8];
    for row in &rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    for row in &rows {
        let mut line = String::from(" ");
        for (k, (w, cell)) in widths.iter().zip(row).enumerate() {
            let pad = " ".repeat(w - cell.chars().count());
            if k == 3 || k == 5 {
                line.push_str(&format!(" {cell}{pad}"));
            } else {
                line.push_str(&format!(" {pad}{cell}"));
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    if let [c] = study.cases.as_slice() {
        out.push_str(&format!(
            "\nDesigned gain (u[k] = K z[k]): [{}] (N/m, N/m, N·s/m, N·s/m{})\n",
            c.designed
                .gain
                .iter()
                .map(|k| fmt_sig(*k, 6))
                .collect::<Vec<_>>()
                .join(", "),
            if c.designed.gain.len() > 4 {
                ", and 1 on u[k−1]"
            } else {
                ""
            }
        ));
        out.push_str(&format!(
            "DARE: relative residual {:.1e}, backward error {:.1e}\n",
            c.dare.relative_residual, c.dare.backward_error
        ));
        for (name, law) in [("emulation", &c.emulation), ("designed", &c.designed)] {
            out.push_str(&format!(
                "\nClosed-loop poles, {name} (z; s = ln(z)/h in rad/s):\n"
            ));
            for p in &law.poles {
                let s = match (p.s_re_rad_per_s, p.s_im_rad_per_s) {
                    (Some(re), Some(im)) => format!(
                        "{} {} {}j",
                        fmt_sig(re, 6),
                        if im < 0.0 { '-' } else { '+' },
                        fmt_sig(im.abs(), 6)
                    ),
                    _ => "none (z = 0)".into(),
                };
                out.push_str(&format!(
                    "  z = {} {}j  |z| = {:.6}  s = {s}\n",
                    fmt_sig(p.z_re, 8),
                    if p.z_im < 0.0 {
                        format!("- {}", fmt_sig(-p.z_im, 8))
                    } else {
                        format!("+ {}", fmt_sig(p.z_im, 8))
                    },
                    p.modulus
                ));
            }
        }
    }
    out
}
