//! `suspension road`: a seeded ISO 8608 road profile (one track, or the left and right
//! tracks of an isotropic surface) as CSV, a summary (text or JSON), and a plot of its
//! spectrum against the ISO class (and, for two tracks, of their coherence against the
//! model).
//!
//! The series, its RMS, its Welch spectrum and the ISO spectra all come from the library
//! (`suspension::road`, `suspension::comfort::rms`); this module formats.

use suspension::comfort::rms;
use suspension::road::{
    left_right_coherence, synthesize, synthesize_two_tracks, welch_cross_psd, welch_psd,
    white_velocity_road, CrossPsd, IsoRoad, RoadClass, RoadSeries, SynthesisMethod,
    SynthesisSettings, TwoTrackSeries,
};

use crate::cli::{RoadArgs, RoadMethod};
use crate::error::CliError;
use crate::error::{budget_error, road_error};
use crate::files::check_outputs;
use crate::files::{is_stdout, write_csv_number, write_plot, AtomicFile};
use crate::flags::require_positive;
use crate::model::road::{road_json, CoherenceJson, RoadJson, TrackJson, TwoTracksJson};
use crate::output::{fmt_shortest, fmt_sig, json_text, SCHEMA_VERSION};
use crate::plots::{self, RoadPsdPlot, RoadTwoTrackPlot};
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
    check_outputs(args.plot.as_deref(), args.csv.as_deref(), args.json)?;
    let (road, class, from_class) = road_of(args)?;
    require_positive("--speed", args.speed, "m/s")?;
    require_positive("--duration", args.duration, "s")?;
    require_positive("--time-step", args.time_step, "s")?;
    let track_width = track_width_of(args)?;
    let settings = SynthesisSettings {
        speed_m_per_s: args.speed,
        duration_s: args.duration,
        time_step_s: args.time_step,
        seed: args.seed,
    };
    check_budget(args, &settings)?;
    if let Some(width) = track_width {
        return run_two_tracks(args, &road, class, from_class, &settings, width);
    }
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
            return Ok(csv_text(ONE_TRACK_HEADER, series.len(), |k| {
                one_track_row(&series, k)
            }));
        }
        write_csv_file(destination, ONE_TRACK_HEADER, series.len(), |k| {
            one_track_row(&series, k)
        })?;
        notes.push(format!(
            "CSV written to {destination} ({} rows).",
            series.len()
        ));
    }
    if let Some(svg) = plot_to_stdout {
        return Ok(svg);
    }
    if args.json {
        let tracks = vec![track_json("single", &series)?];
        return Ok(json_text(&road_json(&document(
            args, &road, class, &series, tracks, None,
        )?)?));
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

/// Bytes of CSV text per sample and track held for `--csv -` (four numbers and
/// separators for one track; six for two, counted as twice that).
const CSV_BYTES_PER_SAMPLE: f64 = 100.0;

/// Check the synthesis against its budget before it starts (the series is held in
/// memory: the summary, the PSD and the plot need all of it; `--csv FILE` is written row
/// by row from it, `--csv -` also holds the text).
fn check_budget(args: &RoadArgs, settings: &SynthesisSettings) -> Result<(), CliError> {
    let samples = settings.sample_count().map_err(|e| road_error(&e))? as f64;
    // Two tracks hold twice the series and work space (and a cross-spectrum).
    let tracks = f64::from(args.tracks);
    let mut estimate = Estimate::in_memory_series(
        format!(
            "the {} s road at a time step of {} s",
            fmt_shortest(args.duration),
            fmt_shortest(args.time_step)
        ),
        samples * tracks,
        VALUES_PER_SAMPLE,
    );
    if args.csv.as_deref().is_some_and(is_stdout) {
        estimate.add_bytes(samples * tracks * CSV_BYTES_PER_SAMPLE);
    }
    Budget::new(args.allow_large)
        .check(&estimate)
        .map_err(|e| budget_error(&e, "shorten --duration or lengthen --time-step"))
}

/// The one-track CSV header.
const ONE_TRACK_HEADER: &str = "time_s,distance_m,displacement_m,velocity_m_per_s\n";

/// The two-track CSV header.
const TWO_TRACK_HEADER: &str =
    "time_s,distance_m,left_m,right_m,left_velocity_m_per_s,right_velocity_m_per_s\n";

/// Row k of the one-track CSV: t, V t, z, ż.
fn one_track_row(series: &RoadSeries, k: usize) -> [f64; 4] {
    let t = series.time_s(k);
    [
        t,
        series.speed_m_per_s * t,
        series.displacement_m[k],
        series.velocity_m_per_s[k],
    ]
}

/// Row k of the two-track CSV: t, V t, z_left, z_right, ż_left, ż_right.
fn two_track_row(tracks: &TwoTrackSeries, k: usize) -> [f64; 6] {
    let t = tracks.left.time_s(k);
    [
        t,
        tracks.left.speed_m_per_s * t,
        tracks.left.displacement_m[k],
        tracks.right.displacement_m[k],
        tracks.left.velocity_m_per_s[k],
        tracks.right.velocity_m_per_s[k],
    ]
}

/// Write `rows` rows to `destination` row by row (a temporary file renamed when whole),
/// without building its text.
fn write_csv_file<const N: usize>(
    destination: &str,
    header: &str,
    rows: usize,
    row: impl Fn(usize) -> [f64; N],
) -> Result<(), CliError> {
    use std::io::Write;
    let failed = |e: std::io::Error| {
        CliError::input(format!("cannot write the CSV file '{destination}': {e}"))
            .with_hint("give a path in an existing, writable directory with room for the file; nothing was written")
    };
    let mut file = AtomicFile::create(std::path::Path::new(destination)).map_err(failed)?;
    let w = file.writer();
    w.write_all(header.as_bytes()).map_err(failed)?;
    for k in 0..rows {
        for (i, v) in row(k).into_iter().enumerate() {
            if i > 0 {
                w.write_all(b",").map_err(failed)?;
            }
            write_csv_number(w, Some(v)).map_err(failed)?;
        }
        w.write_all(b"\n").map_err(failed)?;
    }
    file.commit().map_err(failed)
}

/// The CSV text: `header`, then the rows in shortest round-trip notation.
fn csv_text<const N: usize>(header: &str, rows: usize, row: impl Fn(usize) -> [f64; N]) -> String {
    let mut out = String::with_capacity(rows * 16 * N);
    out.push_str(header);
    for k in 0..rows {
        for (i, v) in row(k).into_iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            out.push_str(&fmt_shortest(v));
        }
        out.push('\n');
    }
    out
}

/// The track width of `--tracks 2` (`None` for one track), after checking that the
/// flags fit together.
fn track_width_of(args: &RoadArgs) -> Result<Option<f64>, CliError> {
    match (args.tracks, args.track_width) {
        (1, None) => Ok(None),
        (1, Some(b)) => Err(CliError::input(format!(
            "--track-width {} m is given for one track: it is the distance between two tracks",
            fmt_shortest(b)
        ))
        .with_hint("add --tracks 2 for a left and a right track, or leave out --track-width")),
        (_, None) => Err(CliError::input(
            "--tracks 2 needs --track-width: the distance between the left and right wheel tracks (m)",
        )
        .with_hint("give e.g. --track-width 1.5 (a passenger car's track is 1.4–1.6 m)")),
        (_, Some(b)) => {
            require_positive("--track-width", b, "m")?;
            if matches!(args.method, RoadMethod::Filter | RoadMethod::White) {
                return Err(CliError::input(format!(
                    "--method {} cannot make two correlated tracks: it has no frequency lines to correlate",
                    args.method.name()
                ))
                .with_hint("give --method sines or --method ifft with --tracks 2"));
            }
            Ok(Some(b))
        }
    }
}

/// Spatial frequencies (cycles/m) at which the summary compares the estimated
/// coherence with the model.
const COHERENCE_POINTS: [f64; 7] = [0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0];

/// Half-width factor of the band over which the coherence is estimated: n/1.2 to 1.2 n.
const COHERENCE_BAND: f64 = 1.2;

/// Bands per octave of the plotted coherence.
const COHERENCE_BANDS_PER_OCTAVE: usize = 6;

/// `suspension road --tracks 2`: both tracks, their CSV, plot and summary.
fn run_two_tracks(
    args: &RoadArgs,
    road: &IsoRoad,
    class: RoadClass,
    from_class: bool,
    settings: &SynthesisSettings,
    track_width_m: f64,
) -> Result<String, CliError> {
    let Some(method) = method_of(args.method) else {
        return Err(CliError::internal(
            "the white road velocity has no two-track form",
        ));
    };
    let tracks = synthesize_two_tracks(road, &method, settings, track_width_m)
        .map_err(|e| road_error(&e))?;
    let length = segment_length(
        tracks.left.len(),
        args.time_step,
        SynthesisMethod::DEFAULT_BAND.0 * args.speed,
    );
    let cross = welch_cross_psd(
        &tracks.left.displacement_m,
        &tracks.right.displacement_m,
        args.time_step,
        length,
    )
    .map_err(|e| road_error(&e))?;

    let mut notes = Vec::new();
    let mut plot_to_stdout = None;
    if let Some(path) = &args.plot {
        let svg = two_track_svg(args, road, class, from_class, &tracks, &cross)?;
        plot_to_stdout = write_plot(path, svg, &mut notes)?;
    }
    if let Some(destination) = &args.csv {
        let rows = tracks.left.len();
        if is_stdout(destination) {
            return Ok(csv_text(TWO_TRACK_HEADER, rows, |k| {
                two_track_row(&tracks, k)
            }));
        }
        write_csv_file(destination, TWO_TRACK_HEADER, rows, |k| {
            two_track_row(&tracks, k)
        })?;
        notes.push(format!("CSV written to {destination} ({rows} rows)."));
    }
    if let Some(svg) = plot_to_stdout {
        return Ok(svg);
    }
    if args.json {
        let two = TwoTracksJson {
            track_width_m,
            welch_segments: cross.segments,
            welch_segment_length: cross.segment_length,
            coherence: coherence_points(args, road, track_width_m, &cross)?
                .into_iter()
                .map(|p| CoherenceJson {
                    spatial_frequency_cycles_per_m: p.n,
                    model: p.model,
                    estimated: p.estimate,
                    band_lower_cycles_per_m: p.band.0,
                    band_upper_cycles_per_m: p.band.1,
                })
                .collect(),
        };
        let rms = vec![
            track_json("left", &tracks.left)?,
            track_json("right", &tracks.right)?,
        ];
        return Ok(json_text(&road_json(&document(
            args,
            road,
            class,
            &tracks.left,
            rms,
            Some(two),
        )?)?));
    }
    let mut out = two_track_summary(args, road, class, from_class, &tracks, &cross)?;
    if args.csv.is_none() && args.plot.is_none() {
        out.push_str("Write both tracks with --csv FILE (or --csv - for standard output).\n");
    }
    for note in notes {
        out.push_str(&note);
        out.push('\n');
    }
    Ok(out)
}

/// The model coherence ρ(n) of the road (w of the road) at track width B.
fn model_coherence(road: &IsoRoad, n: f64, track_width_m: f64) -> Result<f64, CliError> {
    left_right_coherence(n, track_width_m, road.waviness).map_err(|e| road_error(&e))
}

/// The coherence at one of [`COHERENCE_POINTS`]: n (cycles/m), the band (cycles/m), the
/// model and the tracks' estimate over the band (1).
struct CoherencePoint {
    n: f64,
    band: (f64, f64),
    model: f64,
    estimate: f64,
}

/// The points of [`COHERENCE_POINTS`] whose band the profile resolves: at least two
/// Welch bins below the band, and the band inside the synthesised one and below the
/// Nyquist frequency.
fn coherence_points(
    args: &RoadArgs,
    road: &IsoRoad,
    track_width_m: f64,
    cross: &CrossPsd,
) -> Result<Vec<CoherencePoint>, CliError> {
    let speed = args.speed;
    let highest = (SynthesisMethod::DEFAULT_BAND.1 * speed).min(0.5 / args.time_step);
    let mut points = Vec::new();
    for n in COHERENCE_POINTS {
        let band = (n / COHERENCE_BAND, n * COHERENCE_BAND);
        let (lo, hi) = (band.0 * speed, band.1 * speed);
        if lo < 2.0 * cross.resolution_hz || hi > highest {
            continue;
        }
        let Some(estimate) = cross.band_real_coherence(lo, hi) else {
            continue;
        };
        points.push(CoherencePoint {
            n,
            band,
            model: model_coherence(road, n, track_width_m)?,
            estimate,
        });
    }
    Ok(points)
}

/// A track's RMS values for the JSON document.
fn track_json(track: &'static str, series: &RoadSeries) -> Result<TrackJson, CliError> {
    let internal = |e: suspension::comfort::ComfortError| CliError::internal(e.to_string());
    Ok(TrackJson {
        track,
        rms_displacement_m: rms(&series.displacement_m).map_err(internal)?,
        rms_velocity_m_per_s: rms(&series.velocity_m_per_s).map_err(internal)?,
    })
}

/// The JSON document of a run (`series`: the one track, or the left one).
fn document(
    args: &RoadArgs,
    road: &IsoRoad,
    class: RoadClass,
    series: &RoadSeries,
    tracks: Vec<TrackJson>,
    two_tracks: Option<TwoTracksJson>,
) -> Result<RoadJson, CliError> {
    let band_rms_m = if matches!(args.method, RoadMethod::Sines | RoadMethod::Ifft) {
        let (n1, n2) = SynthesisMethod::DEFAULT_BAND;
        Some(
            road.band_variance(n1, n2)
                .map_err(|e| road_error(&e))?
                .sqrt(),
        )
    } else {
        None
    };
    Ok(RoadJson {
        schema_version: SCHEMA_VERSION,
        road: *road,
        class: class.to_string(),
        speed_m_per_s: args.speed,
        time_step_s: args.time_step,
        duration_s: series.duration_s(),
        samples: series.len(),
        seed: args.seed,
        method: args.method.name(),
        band_rms_m,
        tracks,
        two_tracks,
    })
}

fn two_track_summary(
    args: &RoadArgs,
    road: &IsoRoad,
    class: RoadClass,
    from_class: bool,
    tracks: &TwoTrackSeries,
    cross: &CrossPsd,
) -> Result<String, CliError> {
    let internal = |e: suspension::comfort::ComfortError| CliError::internal(e.to_string());
    let b = tracks.track_width_m;
    let mut out = road_line(road, class, from_class);
    out.push('\n');
    out.push_str(&format!(
        "Speed {} m/s; {} s sampled every {} s: {} samples per track; seed {}; method {} ({}).\n",
        fmt_shortest(args.speed),
        fmt_shortest(tracks.left.duration_s()),
        fmt_shortest(args.time_step),
        tracks.left.len(),
        args.seed,
        args.method.name(),
        method_text(args.method)
    ));
    let (n1, n2) = SynthesisMethod::DEFAULT_BAND;
    let variance = road.band_variance(n1, n2).map_err(|e| road_error(&e))?;
    out.push_str(&format!(
        "Two tracks {} m apart on an isotropic surface: RMS displacement left {} m, right {} m; \
         RMS velocity left {} m/s, right {} m/s (the spectrum over {}–{} cycles/m has RMS {} m).\n",
        fmt_shortest(b),
        fmt_sig(rms(&tracks.left.displacement_m).map_err(internal)?, 4),
        fmt_sig(rms(&tracks.right.displacement_m).map_err(internal)?, 4),
        fmt_sig(rms(&tracks.left.velocity_m_per_s).map_err(internal)?, 4),
        fmt_sig(rms(&tracks.right.velocity_m_per_s).map_err(internal)?, 4),
        fmt_shortest(n1),
        fmt_shortest(n2),
        fmt_sig(variance.sqrt(), 4)
    ));
    out.push_str(&format!(
        "Left–right coherence: model ρ(n) = 2^(1−ν)/Γ(ν) · x^ν K_ν(x), x = 2π n B, ν = w/2 = {} \
         (x K₁(x) for w = 2), against the tracks' Welch estimate over n/{} to {} n \
         ({} segments of {} samples):\n",
        fmt_shortest(road.waviness / 2.0),
        fmt_shortest(COHERENCE_BAND),
        fmt_shortest(COHERENCE_BAND),
        cross.segments,
        cross.segment_length
    ));
    let rows: Vec<Vec<String>> = coherence_points(args, road, b, cross)?
        .into_iter()
        .map(|p| {
            vec![
                fmt_shortest(p.n),
                fmt_sig(std::f64::consts::TAU * p.n * b, 4),
                fmt_sig(p.model, 3),
                fmt_sig(p.estimate, 3),
            ]
        })
        .collect();
    if rows.is_empty() {
        out.push_str(
            "  (the profile is too short to estimate it at 0.02–1 cycles/m: lengthen --duration)\n",
        );
    } else {
        let header = ["n (cycles/m)", "x = 2πnB", "model ρ", "estimated"]
            .map(String::from)
            .to_vec();
        out.push_str(&crate::tables::table(&[header], &rows, &[], "  "));
        out.push_str(
            "  (a random profile's estimate scatters about the model, by roughly (1 − ρ²)/√(2 × averaged bins); a longer --duration narrows it)\n",
        );
    }
    Ok(out)
}

fn two_track_svg(
    args: &RoadArgs,
    road: &IsoRoad,
    class: RoadClass,
    from_class: bool,
    tracks: &TwoTrackSeries,
    cross: &CrossPsd,
) -> Result<crate::plots::Plot, CliError> {
    let (n1, n2) = SynthesisMethod::DEFAULT_BAND;
    let speed = args.speed;
    let lo = (n1 * speed).max(cross.resolution_hz);
    let hi = (n2 * speed).min(0.5 / args.time_step);
    if !(lo < hi) {
        return Err(CliError::input(format!(
            "the profile is too short to show its spectrum: the Welch resolution {} Hz is above the band's upper end {} Hz",
            fmt_sig(cross.resolution_hz, 3),
            fmt_sig(hi, 3)
        ))
        .with_hint("lengthen --duration"));
    }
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
    let lower_drawn = if lower > 0.0 { lower } else { mean / 2.0 };
    let upper_drawn = upper.unwrap_or(2.0 * mean);
    let edge = |gd: f64| IsoRoad::new(gd, IsoRoad::DEFAULT_WAVINESS).map_err(|e| road_error(&e));
    let lower_curve = curve(&edge(lower_drawn)?)?;
    let upper_curve = curve(&edge(upper_drawn)?)?;
    let decade = |v: f64, up: bool| {
        let e = v.log10();
        10f64.powf(if up { e.ceil() } else { e.floor() - 1.0 })
    };
    let range_psd = (
        decade(lower_curve.last().map_or(1e-12, |p| p.1), false),
        decade(upper_curve.first().map_or(1.0, |p| p.1), true),
    );
    let smoothed = |psd: &[f64]| -> Vec<(f64, f64)> {
        let one = suspension::road::Psd {
            frequency_hz: cross.frequency_hz.clone(),
            one_sided_psd: psd.to_vec(),
            segments: cross.segments,
            segment_length: cross.segment_length,
            resolution_hz: cross.resolution_hz,
        }
        .band_averaged(PSD_BANDS_PER_OCTAVE);
        one.frequency_hz
            .into_iter()
            .zip(one.one_sided_psd)
            .collect()
    };
    let (fc, rho) = cross.band_averaged_real_coherence(COHERENCE_BANDS_PER_OCTAVE);
    let b = tracks.track_width_m;
    let model: Vec<(f64, f64)> = grid
        .iter()
        .map(|&f| model_coherence(road, f / speed, b).map(|r| (f, r)))
        .collect::<Result<_, _>>()?;
    let name = if from_class {
        format!("class {class}")
    } else {
        format!(
            "Gd(n0) = {} m³",
            fmt_shortest(road.displacement_psd_at_reference_m3)
        )
    };
    let welch = format!(
        "({}, seed {}), Welch: {} segments of {} samples, 1/{} octave bands",
        args.method.name(),
        args.seed,
        cross.segments,
        cross.segment_length,
        PSD_BANDS_PER_OCTAVE
    );
    plots::road_two_track_svg(&RoadTwoTrackPlot {
        title: format!(
            "Two road tracks {} m apart at {} m/s: {name}",
            fmt_shortest(b),
            fmt_shortest(speed)
        ),
        tracks: [
            (smoothed(&cross.psd_x), format!("left track {welch}")),
            (smoothed(&cross.psd_y), "right track".to_string()),
        ],
        iso: (
            iso,
            format!(
                "ISO spectrum Gd(f/V)/V, Gd(n0) = {} m³",
                fmt_shortest(road.displacement_psd_at_reference_m3)
            ),
        ),
        band: (
            lower_curve,
            upper_curve,
            format!(
                "ISO 8608 class {class}: Gd(n0) {} to {} m³",
                fmt_shortest(lower),
                upper.map_or("∞".to_string(), fmt_shortest)
            ),
        ),
        coherence: (
            fc.into_iter().zip(rho).collect(),
            format!("estimated (real part, 1/{COHERENCE_BANDS_PER_OCTAVE} octave bands)"),
        ),
        model: (
            model,
            format!(
                "isotropic model ρ(f/V), B = {} m, w = {}",
                fmt_shortest(b),
                fmt_shortest(road.waviness)
            ),
        ),
        range_hz: (lo, hi),
        range_psd,
    })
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
) -> Result<crate::plots::Plot, CliError> {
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
