//! `suspension road`: the CSV (row count, columns, reproducibility), every method, the
//! white-velocity statistics, the summary, the plot, and the input errors.

use crate::support::{arg, assert_input_error, assert_well_formed_svg, csv, ok, run, temp_path};

fn column(text: &str, name: &str) -> Vec<f64> {
    let (header, rows) = csv(text);
    let i = header.iter().position(|h| h == name).expect(name);
    rows.iter().map(|r| r[i].parse().unwrap()).collect()
}

#[test]
fn csv_has_one_row_per_sample_and_is_reproducible() {
    let args = [
        "road",
        "--class",
        "C",
        "--speed",
        "20",
        "--duration",
        "2",
        "--seed",
        "3",
        "--csv",
        "-",
    ];
    let text = ok(&args);
    let (header, rows) = csv(&text);
    assert_eq!(
        header,
        ["time_s", "distance_m", "displacement_m", "velocity_m_per_s"]
    );
    assert_eq!(rows.len(), 2001, "duration / time step + 1");
    assert_eq!(ok(&args), text, "the same seed gives the same road");
    let mut other = args;
    other[8] = "4";
    assert_ne!(ok(&other), text, "another seed gives another road");
    // distance = V t.
    let t = column(&text, "time_s");
    let x = column(&text, "distance_m");
    assert_eq!(t[2000], 2.0);
    for (t, x) in t.iter().zip(&x).step_by(111) {
        assert!((x - 20.0 * t).abs() < 1e-12);
    }
    // --psd with the class mean is the same road as the class.
    let mut psd = vec!["road", "--psd", "256e-6"];
    psd.extend_from_slice(&args[3..]);
    assert_eq!(ok(&psd), text);
}

#[test]
fn every_method_and_time_step() {
    for method in ["sines", "filter", "ifft", "white"] {
        let text = ok(&[
            "road",
            "--duration",
            "1",
            "--time-step",
            "0.002",
            "--method",
            method,
            "--csv",
            "-",
        ]);
        let z = column(&text, "displacement_m");
        assert_eq!(z.len(), 501, "{method}");
        assert!(z.iter().all(|v| v.is_finite()), "{method}");
        assert!(z.iter().any(|v| *v != 0.0), "{method}");
    }
}

#[test]
fn white_velocity_has_the_intensity_of_the_class() {
    // Independent check: each step's velocity is N(0, q/Δt), q = 2π² n0² Gd(n0) V.
    let text = ok(&[
        "road",
        "--class",
        "D",
        "--speed",
        "15",
        "--duration",
        "20",
        "--method",
        "white",
        "--csv",
        "-",
    ]);
    let v = column(&text, "velocity_m_per_s");
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let variance = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    let q = 2.0 * std::f64::consts::PI.powi(2) * 0.01 * 1024e-6 * 15.0;
    let expected = q / 1e-3;
    assert!(
        (variance / expected - 1.0).abs() < 0.03,
        "variance {variance} vs {expected}"
    );
    // And the displacement is its integral: z[k+1] = z[k] + Δt v[k].
    let z = column(&text, "displacement_m");
    for k in (0..z.len() - 1).step_by(997) {
        assert!((z[k + 1] - (z[k] + 1e-3 * v[k])).abs() < 1e-12);
    }
}

#[test]
fn summary_and_plot() {
    let path = temp_path("road.csv");
    let plot = temp_path("road.svg");
    let out = ok(&[
        "road",
        "--class",
        "c",
        "--duration",
        "30",
        "--csv",
        arg(&path),
        "--plot",
        arg(&plot),
    ]);
    for needle in [
        "class C",
        "2.56e-4 m³",
        "30001 samples",
        "RMS displacement",
        "CSV written to",
        "Plot written to",
    ] {
        assert!(out.contains(needle), "{needle:?} not in:\n{out}");
    }
    assert_eq!(
        std::fs::read_to_string(&path).unwrap().lines().count(),
        30_002
    );
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert_well_formed_svg(&svg);
    for needle in [
        "frequency (Hz)",
        "displacement PSD (m²/Hz)",
        "ISO 8608 class C",
        "Welch",
        "ISO spectrum",
    ] {
        assert!(svg.contains(needle), "{needle:?} not in the plot");
    }
    // Without an output the summary says how to get one.
    let out = ok(&["road", "--duration", "1"]);
    assert!(out.contains("--csv FILE"), "{out}");
    let help = ok(&["road", "--help"]);
    assert!(
        help.contains("Examples:") && help.contains("--method <METHOD>"),
        "{help}"
    );
}

// ------------------------------------------------------------------------ error paths

#[test]
fn bad_values_are_input_errors() {
    assert_input_error(&run(&["road", "--speed", "-5"]), &["--speed -5 m/s"]);
    assert_input_error(&run(&["road", "--speed=-5"]), &["--speed -5 m/s"]);
    assert_input_error(&run(&["road", "--class", "X"]), &["road class \"X\""]);
    assert_input_error(&run(&["road", "--class", "CC"]), &["road class \"CC\""]);
    assert_input_error(&run(&["road", "--psd", "-1e-4"]), &["--psd -1e-4 m³"]);
    assert_input_error(&run(&["road", "--duration", "0"]), &["--duration 0 s"]);
    assert_input_error(&run(&["road", "--time-step", "0"]), &["--time-step 0 s"]);
    assert_input_error(
        &run(&["road", "--duration", "0.0001"]),
        &["shorter than the time step"],
    );
    let r = run(&["road", "--speed", "100"]);
    assert_input_error(&r, &["Nyquist"]);
    assert!(r.stderr.contains("--time-step 5e-4"), "{}", r.stderr);
    assert_input_error(
        &run(&["road", "--duration", "1", "--csv", "/nonexistent-dir/r.csv"]),
        &["cannot write the CSV file"],
    );
    // --class and --psd exclude each other (a usage error, exit 2).
    assert_eq!(run(&["road", "--class", "C", "--psd", "1e-4"]).code, 2);
}
