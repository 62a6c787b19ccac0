//! `suspension road`: a seeded ISO 8608 road profile as CSV, a summary, and a plot of its
//! spectrum against the ISO class.
//!
//! The series, its RMS, its Welch spectrum and the ISO spectra all come from the library
//! (`suspension::road`, `suspension::comfort::rms`); this module formats.

use suspension::comfort::rms;
use suspension::road::{
    synthesize, welch_psd, white_velocity_road, IsoRoad, RoadClass, RoadSeries, SynthesisMethod,
    SynthesisSettings,
};

use crate::cli::{RoadArgs, RoadMethod};
use crate::error::CliError;
use crate::error::{budget_error, road_error};
use crate::files::check_outputs;
use crate::files::{is_stdout, write_csv_number, write_plot, AtomicFile};
use crate::flags::require_positive;
use crate::output::{fmt_shortest, fmt_sig};
use crate::plots::{self, RoadPsdPlot};
use suspension::budget::{Budget, Estimate};

/// The road spectrum of the arguments and the class it belongs to.
fn road_of(args: &RoadArgs) -> Result<(IsoRoad, RoadClass, bool), CliError> {
    match (args.psd, &args.class) {
        (Some(psd), _) => {
            if !(psd.is_finite() && psd > 0.0) {
                return Err(CliError::input(format!(
                    "--psd {} m³ is not accepted: a finite number > 0 m³",
                    fmt_shortest(psd)
                ))
                .with_hint("Gd(n0) of class C is 256e-6 m³; or give --class A … H"));
            }
            let road = IsoRoad::new(psd, IsoRoad::DEFAULT_WAVINESS).map_err(|e| road_error(&e))?;
            let class = RoadClass::classify(psd).map_err(|e| road_error(&e))?;
            Ok((road, class, false))
        }
        (None, class) => {
            let class: RoadClass = class
                .as_deref()
                .unwrap_or("C")
                .parse()
                .map_err(|e| road_error(&e))?;
            Ok((IsoRoad::from_class(class), class, true))
        }
    }
}

/// The library's synthesis method of the argument (`None` for the white velocity).
fn method_of(method: RoadMethod) -> Option<SynthesisMethod> {
    match method {
        RoadMethod::Sines => Some(SynthesisMethod::sines()),
        RoadMethod::Filter => Some(SynthesisMethod::filter()),
        RoadMethod::Ifft => Some(SynthesisMethod::inverse_fft()),
        RoadMethod::White => None,
    }
}

/// What the method is, in words.
fn method_text(method: RoadMethod) -> String {
    let (n1, n2) = SynthesisMethod::DEFAULT_BAND;
    match method {
        RoadMethod::Sines => format!(
            "sum of {} sinusoids over {}–{} cycles/m",
            SynthesisMethod::DEFAULT_COMPONENTS,
            fmt_shortest(n1),
            fmt_shortest(n2)
        ),
        RoadMethod::Ifft => format!(
            "inverse FFT over {}–{} cycles/m",
            fmt_shortest(n1),
            fmt_shortest(n2)
        ),
        RoadMethod::Filter => format!(
            "first-order shaping filter, cut-off {} cycles/m",
            fmt_shortest(SynthesisMethod::DEFAULT_FILTER_CUTOFF)
        ),
        RoadMethod::White => "white road velocity (a random walk)".to_string(),
    }
}

/// Bands per octave of the plotted PSD.
const PSD_BANDS_PER_OCTAVE: usize = 12;

/// Run `suspension road` and return the text to print.
pub fn run(args: &RoadArgs) -> Result<String, CliError> {
    check_outputs(args.plot.as_deref(), args.csv.as_deref(), false)?;
    let (road, class, from_class) = road_of(args)?;
    require_positive("--speed", args.speed, "m/s")?;
    require_positive("--duration", args.duration, "s")?;
    require_positive("--time-step", args.time_step, "s")?;
    let settings = SynthesisSettings {
        speed_m_per_s: args.speed,
        duration_s: args.duration,
        time_step_s: args.time_step,
        seed: args.seed,
    };
    check_budget(args, &settings)?;
    let series = match method_of(args.method) {
        Some(method) => synthesize(&road, &method, &settings),
        None => road
            .velocity_intensity(args.speed)
            .and_then(|q| white_velocity_road(q, &settings)),
    }
    .map_err(|e| road_error(&e))?;

    let mut notes = Vec::new();
    let mut plot_to_stdout = None;
    if let Some(path) = &args.plot {
        let svg = psd_svg(args, &road, class, from_class, &series)?;
        plot_to_stdout = write_plot(path, svg, &mut notes)?;
    }
    if let Some(destination) = &args.csv {
        if is_stdout(destination) {
            return Ok(csv_text(&series));
        }
        write_csv_file(destination, &series)?;
        notes.push(format!(
            "CSV written to {destination} ({} rows).",
            series.len()
        ));
    }
    if let Some(svg) = plot_to_stdout {
        return Ok(svg);
    }
    let mut out = summary_text(args, &road, class, from_class, &series)?;
    if args.csv.is_none() && args.plot.is_none() {
        out.push_str("Write the profile with --csv FILE (or --csv - for standard output).\n");
    }
    for note in notes {
        out.push_str(&note);
        out.push('\n');
    }
    Ok(out)
}

/// Values per sample a synthesis holds at its peak: the displacement and velocity of the
/// series, and the method's work space (complex spectra of the inverse FFT, the Welch
/// estimate of the summary and plot).
const VALUES_PER_SAMPLE: usize = 8;

/// Bytes of CSV text per sample held for `--csv -` (four numbers and separators).
const CSV_BYTES_PER_SAMPLE: f64 = 100.0;

/// Check the synthesis against its budget before it starts (the series is held in
/// memory: the summary, the PSD and the plot need all of it; `--csv FILE` is written row
/// by row from it, `--csv -` also holds the text).
fn check_budget(args: &RoadArgs, settings: &SynthesisSettings) -> Result<(), CliError> {
    let samples = settings.sample_count().map_err(|e| road_error(&e))? as f64;
    let mut estimate = Estimate::in_memory_series(
        format!(
            "the {} s road at a time step of {} s",
            fmt_shortest(args.duration),
            fmt_shortest(args.time_step)
        ),
        samples,
        VALUES_PER_SAMPLE,
    );
    if args.csv.as_deref().is_some_and(is_stdout) {
        estimate.add_bytes(samples * CSV_BYTES_PER_SAMPLE);
    }
    Budget::new(args.allow_large)
        .check(&estimate)
        .map_err(|e| budget_error(&e, "shorten --duration or lengthen --time-step"))
}

/// Write the profile to `destination` row by row (a temporary file renamed when whole),
/// without building its text.
fn write_csv_file(destination: &str, series: &RoadSeries) -> Result<(), CliError> {
    use std::io::Write;
    let failed = |e: std::io::Error| {
        CliError::input(format!("cannot write the CSV file '{destination}': {e}"))
            .with_hint("give a path in an existing, writable directory with room for the file; nothing was written")
    };
    let mut file = AtomicFile::create(std::path::Path::new(destination)).map_err(failed)?;
    let w = file.writer();
    w.write_all(b"time_s,distance_m,displacement_m,velocity_m_per_s\n")
        .map_err(failed)?;
    for k in 0..series.len() {
        let t = series.time_s(k);
        for (i, v) in [
            t,
            series.speed_m_per_s * t,
            series.displacement_m[k],
            series.velocity_m_per_s[k],
        ]
        .into_iter()
        .enumerate()
        {
            if i > 0 {
                w.write_all(b",").map_err(failed)?;
            }
            write_csv_number(w, Some(v)).map_err(failed)?;
        }
        w.write_all(b"\n").map_err(failed)?;
    }
    file.commit().map_err(failed)
}

/// The profile: `time_s`, `distance_m` (V t), `displacement_m`, `velocity_m_per_s`.
fn csv_text(series: &RoadSeries) -> String {
    let mut out = String::with_capacity(series.len() * 64);
    out.push_str("time_s,distance_m,displacement_m,velocity_m_per_s\n");
    for k in 0..series.len() {
        let t = series.time_s(k);
        out.push_str(&format!(
            "{},{},{},{}\n",
            fmt_shortest(t),
            fmt_shortest(series.speed_m_per_s * t),
            fmt_shortest(series.displacement_m[k]),
            fmt_shortest(series.velocity_m_per_s[k])
        ));
    }
    out
}

fn road_line(road: &IsoRoad, class: RoadClass, from_class: bool) -> String {
    let gd = fmt_shortest(road.displacement_psd_at_reference_m3);
    if from_class {
        format!(
            "ISO 8608 road class {class}: Gd(n0) = {gd} m³ at n0 = 0.1 cycles/m, waviness w = 2."
        )
    } else {
        format!(
            "ISO 8608 road with Gd(n0) = {gd} m³ at n0 = 0.1 cycles/m (within class {class}), waviness w = 2."
        )
    }
}

fn summary_text(
    args: &RoadArgs,
    road: &IsoRoad,
    class: RoadClass,
    from_class: bool,
    series: &RoadSeries,
) -> Result<String, CliError> {
    let internal = |e: suspension::comfort::ComfortError| CliError::internal(e.to_string());
    let z_rms = rms(&series.displacement_m).map_err(internal)?;
    let v_rms = rms(&series.velocity_m_per_s).map_err(internal)?;
    let mut out = road_line(road, class, from_class);
    out.push('\n');
    out.push_str(&format!(
        "Speed {} m/s; {} s sampled every {} s: {} samples; seed {}; method {} ({}).\n",
        fmt_shortest(args.speed),
        fmt_shortest(series.duration_s()),
        fmt_shortest(args.time_step),
        series.len(),
        args.seed,
        args.method.name(),
        method_text(args.method)
    ));
    out.push_str(&format!(
        "RMS displacement {} m, RMS velocity {} m/s",
        fmt_sig(z_rms, 4),
        fmt_sig(v_rms, 4)
    ));
    if matches!(args.method, RoadMethod::Sines | RoadMethod::Ifft) {
        let (n1, n2) = SynthesisMethod::DEFAULT_BAND;
        let variance = road.band_variance(n1, n2).map_err(|e| road_error(&e))?;
        out.push_str(&format!(
            " (the spectrum over {}–{} cycles/m has RMS {} m)",
            fmt_shortest(n1),
            fmt_shortest(n2),
            fmt_sig(variance.sqrt(), 4)
        ));
    }
    if args.method == RoadMethod::White {
        out.push_str(" (a random walk: its displacement RMS grows with the duration)");
    }
    out.push_str(".\n");
    Ok(out)
}

/// The Welch segment length for a series of `n` samples: a power of two resolving
/// `lowest_hz`, at most a quarter of the series (so at least seven half-overlapping
/// segments are averaged).
fn segment_length(n: usize, time_step_s: f64, lowest_hz: f64) -> usize {
    let wanted = (1.0 / (lowest_hz * time_step_s)).ceil();
    let wanted = if wanted.is_finite() && wanted < (1u64 << 40) as f64 {
        (wanted as usize).next_power_of_two()
    } else {
        usize::MAX
    };
    let most = (n / 4).max(2);
    let most = if most.is_power_of_two() {
        most
    } else {
        most.next_power_of_two() / 2
    };
    wanted.min(most).clamp(2, n.max(2))
}

fn psd_svg(
    args: &RoadArgs,
    road: &IsoRoad,
    class: RoadClass,
    from_class: bool,
    series: &RoadSeries,
) -> Result<String, CliError> {
    let (n1, n2) = SynthesisMethod::DEFAULT_BAND;
    let speed = args.speed;
    let nyquist = 0.5 / args.time_step;
    let lo = n1 * speed;
    let hi = (n2 * speed).min(nyquist);
    let length = segment_length(series.len(), args.time_step, lo);
    let psd =
        welch_psd(&series.displacement_m, args.time_step, length).map_err(|e| road_error(&e))?;
    let lo = lo.max(psd.resolution_hz);
    if !(lo < hi) {
        return Err(CliError::input(format!(
            "the profile is too short to show its spectrum: the Welch resolution {} Hz is above the band's upper end {} Hz",
            fmt_sig(psd.resolution_hz, 3),
            fmt_sig(hi, 3)
        ))
        .with_hint("lengthen --duration"));
    }
    // Log-spaced frequencies for the ISO curves.
    let grid: Vec<f64> = (0..=200)
        .map(|i| lo * (hi / lo).powf(f64::from(i) / 200.0))
        .collect();
    let curve = |r: &IsoRoad| -> Result<Vec<(f64, f64)>, CliError> {
        grid.iter()
            .map(|&f| {
                r.temporal_psd(f, speed)
                    .map(|p| (f, p))
                    .map_err(|e| road_error(&e))
            })
            .collect()
    };
    let iso = curve(road)?;
    let (lower, upper) = class.limits();
    let mean = class.geometric_mean_psd();
    // ISO leaves class A open below and class H open above: draw those edges at half and
    // twice the class mean, like the other classes' limits.
    let lower_drawn = if lower > 0.0 { lower } else { mean / 2.0 };
    let upper_drawn = upper.unwrap_or(2.0 * mean);
    let edge = |gd: f64| IsoRoad::new(gd, IsoRoad::DEFAULT_WAVINESS).map_err(|e| road_error(&e));
    let lower_curve = curve(&edge(lower_drawn)?)?;
    let upper_curve = curve(&edge(upper_drawn)?)?;
    // From a decade under the band's lowest point to the decade over its highest, so that
    // the spectrum's leakage dips do not squash the chart.
    let decade = |v: f64, up: bool| {
        let e = v.log10();
        10f64.powf(if up { e.ceil() } else { e.floor() - 1.0 })
    };
    let range_psd = (
        decade(lower_curve.last().map_or(1e-12, |p| p.1), false),
        decade(upper_curve.first().map_or(1.0, |p| p.1), true),
    );
    let band = Some((
        lower_curve,
        upper_curve,
        format!(
            "ISO 8608 class {class}: Gd(n0) {} to {} m³{}",
            fmt_shortest(lower),
            upper.map_or("∞".to_string(), fmt_shortest),
            if lower > 0.0 && upper.is_some() {
                ""
            } else {
                " (open end drawn at ½ or 2× the mean)"
            }
        ),
    ));
    let title = format!(
        "Road displacement PSD at {} m/s: {}",
        fmt_shortest(speed),
        if from_class {
            format!("class {class}")
        } else {
            format!(
                "Gd(n0) = {} m³",
                fmt_shortest(road.displacement_psd_at_reference_m3)
            )
        }
    );
    // Averaged in 1/12-octave bands: a sum of log-spaced sines has lines further apart
    // than the Welch resolution at high frequency, which would plot as a comb.
    let smoothed = psd.band_averaged(PSD_BANDS_PER_OCTAVE);
    plots::road_psd_svg(&RoadPsdPlot {
        title,
        welch: (&smoothed.frequency_hz, &smoothed.one_sided_psd),
        welch_label: format!(
            "profile ({}, seed {}), Welch: {} segments of {} samples, 1/{} octave bands",
            args.method.name(),
            args.seed,
            psd.segments,
            psd.segment_length,
            PSD_BANDS_PER_OCTAVE
        ),
        iso: (
            iso,
            format!(
                "ISO spectrum Gd(f/V)/V, Gd(n0) = {} m³",
                fmt_shortest(road.displacement_psd_at_reference_m3)
            ),
        ),
        band,
        range_hz: (lo, hi),
        range_psd,
    })
}

#[cfg(test)]
mod tests {
    use super::segment_length;

    #[test]
    fn welch_segments() {
        // 60 s at 1 kHz, resolving 0.2 Hz: 8192 samples (0.12 Hz), 13 segments.
        assert_eq!(segment_length(60_001, 1e-3, 0.2), 8192);
        // A short series is limited to a quarter of its length.
        assert_eq!(segment_length(1001, 1e-3, 0.2), 128);
        assert_eq!(segment_length(3, 1e-3, 0.2), 2);
    }
}
