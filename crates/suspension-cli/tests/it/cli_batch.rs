//! `suspension batch`: grids and seeded samples, shards that concatenate to the whole, a
//! failed run as a row, each row's outputs against the single command's JSON, and the
//! refused flags.

use crate::support::schema::{schema_of, validate};
use crate::support::{arg, assert_input_error, json, ok, run, temp_path};

/// The lines of a batch's output, parsed.
fn rows(text: &str) -> Vec<serde_json::Value> {
    text.lines().map(json).collect()
}

const GRID: &[&str] = &[
    "batch",
    "--vary",
    "vehicle.body_mass=70,72.3,75",
    "--vary",
    "vehicle.axle_mass=10:14:3",
    "--points",
    "2",
];

#[test]
fn a_grid_is_the_cartesian_product_last_key_fastest() {
    let out = ok(GRID);
    let rows = rows(&out);
    assert_eq!(rows.len(), 9);
    let body = [70.0, 72.3, 75.0];
    let axle = [10.0, 12.0, 14.0];
    let schema = schema_of("batch");
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row["schema_version"], 1);
        assert_eq!(row["index"], i as u64);
        assert_eq!(row["inputs"]["vehicle.body_mass"], body[i / 3]);
        assert_eq!(row["inputs"]["vehicle.axle_mass"], axle[i % 3]);
        assert!(row["error"].is_null(), "{row}");
        assert_eq!(row["outputs"]["controller"], "optimal");
        let mut errors = Vec::new();
        validate(&schema, &schema, row, "", &mut errors);
        assert!(errors.is_empty(), "row {i}: {errors:?}");
    }
}

/// The rows of `freq` equal `suspension freq --set KEY=V --json` at the same values (an
/// independent route: the existing command). The same library numbers are printed by
/// the same shortest round-trip formatter, so they are equal exactly.
#[test]
fn freq_rows_equal_the_freq_command() {
    let rows = rows(&ok(GRID));
    for i in [0usize, 5, 8] {
        let row = &rows[i];
        let body = row["inputs"]["vehicle.body_mass"].as_f64().unwrap();
        let axle = row["inputs"]["vehicle.axle_mass"].as_f64().unwrap();
        let single = json(&ok(&[
            "freq",
            "--set",
            &format!("vehicle.body_mass={body}"),
            "--set",
            &format!("vehicle.axle_mass={axle}"),
            "--points",
            "2",
            "--json",
        ]));
        let points = single["points"].as_array().unwrap();
        assert_eq!(points.len(), 2);
        for (j, p) in points.iter().enumerate() {
            assert_eq!(row["outputs"]["freq_hz"][j], p["freq_hz"]);
            for key in ["body_db", "axle_db", "travel_db", "tyre_db", "force_db"] {
                assert_eq!(row["outputs"][key][j], p[key], "row {i} {key} point {j}");
            }
        }
    }
}

/// The hydraulic rows equal `suspension freq --actuator hydraulic --json`: the same
/// deterministic integration, so the same numbers bit for bit.
#[test]
fn freq_hydraulic_rows_equal_the_hydraulic_freq_command() {
    let out = ok(&[
        "batch",
        "--vary",
        "hydraulic.spool_gain=1e-4,2e-4",
        "--job",
        "freq:hydraulic",
        "--points",
        "2",
        "--threads",
        "2",
    ]);
    let rows = rows(&out);
    assert_eq!(rows.len(), 2);
    let single = json(&ok(&[
        "freq",
        "--actuator",
        "hydraulic",
        "--set",
        "hydraulic.spool_gain=2e-4",
        "--points",
        "2",
        "--json",
    ]));
    let points = single["points"].as_array().unwrap();
    let row = &rows[1]["outputs"]["points"];
    assert_eq!(rows[1]["outputs"]["controller"], "sub-optimal");
    for (j, p) in points.iter().enumerate() {
        for key in [
            "freq_hz",
            "body_db",
            "axle_db",
            "spool_saturated_fraction",
            "peak_spool_m",
            "periods",
            "integrator",
        ] {
            assert_eq!(row[j][key], p[key], "{key} point {j}");
        }
    }
}

/// Shards 0..N−1 concatenated in order are the unsharded output byte for byte, for N
/// below, at and above the number of runs, and whatever the threads.
#[test]
fn shards_concatenate_to_the_whole() {
    let sample = [
        "batch",
        "--vary",
        "vehicle.body_mass=normal(72.3,5)",
        "--vary",
        "vehicle.spring_stiffness=uniform(4000,6000)",
        "--n",
        "7",
        "--seed",
        "3",
        "--points",
        "2",
    ];
    let whole = ok(&sample);
    assert_eq!(whole.lines().count(), 7);
    for n in [1u32, 2, 3, 7, 10] {
        let mut joined = String::new();
        for i in 0..n {
            let shard = format!("{i}/{n}");
            let threads = if i % 2 == 0 { "1" } else { "2" };
            let mut args = sample.to_vec();
            args.extend(["--shard", &shard, "--threads", threads]);
            joined.push_str(&ok(&args));
        }
        assert_eq!(joined, whole, "{n} shards");
    }
    // A file is the same bytes as standard output.
    let path = temp_path("batch-rows.jsonl");
    let mut args = sample.to_vec();
    args.extend(["--out", arg(&path)]);
    let r = run(&args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.is_empty());
    assert_eq!(std::fs::read_to_string(&path).unwrap(), whole);
    let _ = std::fs::remove_file(&path);
}

/// Another seed gives other values; the same seed the same.
#[test]
fn the_seed_decides_the_sample() {
    let with_seed = |s: &str| {
        ok(&[
            "batch",
            "--vary",
            "vehicle.body_mass=uniform(60,80)",
            "--n",
            "2",
            "--seed",
            s,
            "--points",
            "2",
        ])
    };
    assert_eq!(with_seed("5"), with_seed("5"));
    assert_ne!(with_seed("5"), with_seed("6"));
}

/// A value the study refuses is a row with its error; the other rows are computed and the
/// command exits 0.
#[test]
fn a_failed_run_is_a_row_with_its_error() {
    let out = ok(&[
        "batch",
        "--vary",
        "vehicle.body_mass=-1,72.3",
        "--points",
        "2",
    ]);
    let rows = rows(&out);
    assert_eq!(rows.len(), 2);
    assert!(rows[0]["outputs"].is_null());
    let error = rows[0]["error"].as_str().unwrap();
    assert!(
        error.contains("vehicle.body_mass") && error.contains("kg"),
        "{error}"
    );
    assert!(rows[1]["error"].is_null());
    assert!(rows[1]["outputs"]["body_db"].is_array());
}

#[test]
fn bad_flags_are_input_errors_naming_the_flag() {
    let base = |extra: &[&str]| {
        let mut a = vec!["batch", "--points", "2"];
        a.extend_from_slice(extra);
        run(&a)
    };
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--vary", "vehicle.body_mass=1,2", "--shard", "3/3"],
            &["--shard", "3/3"],
        ),
        (
            &["--vary", "vehicle.body_mass=1,2", "--shard", "x"],
            &["--shard", "x"],
        ),
        (
            &["--vary", "vehicle.body_mass=normal(1)", "--n", "2"],
            &["--vary", "normal(1)"],
        ),
        (
            &["--vary", "vehicle.body_mass=uniform(2,1)", "--n", "2"],
            &["--vary", "uniform(2,1)"],
        ),
        (
            &["--vary", "vehicle.bodymass=1,2"],
            &["--vary", "vehicle.bodymass"],
        ),
        (
            &["--vary", "vehicle.body_mass=1:2"],
            &["--vary", "lo:hi:count"],
        ),
        (&["--vary", "vehicle.body_mass=1,x"], &["--vary", "`x`"]),
        (&["--vary", "vehicle.model=1"], &["--vary", "choice"]),
        (&["--vary", "vehicle.body_mass=normal(72,1)"], &["--n"]),
        (&["--vary", "vehicle.body_mass=70,72", "--n", "2"], &["--n"]),
        (
            &[
                "--vary",
                "vehicle.body_mass=normal(72,1)",
                "--vary",
                "vehicle.axle_mass=1,2",
                "--n",
                "2",
            ],
            &["--vary", "distribution"],
        ),
        (
            &[
                "--vary",
                "vehicle.body_mass=1",
                "--vary",
                "vehicle.body_mass=2",
            ],
            &["twice"],
        ),
        (
            &["--vary", "vehicle.body_mass=1", "--job", "step:x"],
            &["--job"],
        ),
        (
            &[
                "--vary",
                "vehicle.body_mass=1",
                "--set",
                "vehicle.model=half",
            ],
            &["quarter"],
        ),
        (
            &["--vary", "vehicle.body_mass=normal(72,1)", "--n", "1000000"],
            &["runs"],
        ),
    ];
    for (args, needles) in cases {
        let r = base(args);
        assert_input_error(&r, needles);
    }
}

/// A hydraulic run that its integrator refuses (a fixed RK4 step beyond the run's own
/// linearised stability limit: 1.5 ms against 0.14 ms at spool gain 1e−3, while the base
/// study's limit is 1.7 ms) is a row with that error; the command exits 0.
#[test]
fn a_failed_hydraulic_run_is_a_row_with_its_error() {
    let out = ok(&[
        "batch",
        "--vary",
        "hydraulic.spool_gain=1e-4,1e-3",
        "--job",
        "freq:hydraulic",
        "--points",
        "2",
        "--integrator",
        "rk4",
        "--step",
        "1.5e-3",
    ]);
    let rows = rows(&out);
    assert_eq!(rows.len(), 2);
    assert!(rows[0]["error"].is_null(), "{}", rows[0]);
    assert!(rows[1]["outputs"].is_null());
    let error = rows[1]["error"].as_str().unwrap();
    assert!(error.contains("stability limit"), "{error}");
}

/// The rows of `step` equal `suspension step --set KEY=V --json`'s metrics: the batch
/// stores the response and the command streams it, and the library's two routes give
/// the same figures bit for bit (its `time_response_into` doc test), so the printed
/// numbers are equal exactly.
#[test]
fn step_rows_equal_the_step_command() {
    let rows = rows(&ok(&[
        "batch",
        "--vary",
        "vehicle.body_mass=70,75",
        "--job",
        "step",
        "--duration",
        "2",
    ]));
    assert_eq!(rows.len(), 2);
    let single = json(&ok(&[
        "step",
        "--set",
        "vehicle.body_mass=75",
        "--duration",
        "2",
        "--json",
    ]));
    let metrics = single["metrics"].as_array().unwrap();
    let row = rows[1]["outputs"]["metrics"].as_array().unwrap();
    assert_eq!(row.len(), metrics.len());
    for (got, want) in row.iter().zip(metrics) {
        for key in [
            "output",
            "final_value",
            "peak_value",
            "peak_time_s",
            "overshoot_percent",
            "rise_time_s",
            "settling_time_s",
            "unit",
        ] {
            assert_eq!(got[key], want[key], "{} {key}", want["output"]);
        }
    }
    let r = run(&[
        "batch",
        "--vary",
        "vehicle.body_mass=70",
        "--job",
        "step",
        "--time-step",
        "0",
    ]);
    assert_input_error(&r, &["--time-step"]);
}

/// The rows of `compare` equal the exact rows of `suspension compare --set KEY=V --json`:
/// both are the library's Lyapunov route on the same study, so the printed numbers are
/// equal exactly; a semi-active law and the road flags on another job are refused.
#[test]
fn compare_rows_equal_the_compare_command() {
    let rows = rows(&ok(&[
        "batch",
        "--vary",
        "vehicle.body_mass=70,80",
        "--job",
        "compare",
        "--controller",
        "optimal,passive,skyhook",
        "--road",
        "D",
        "--speed",
        "15",
    ]));
    assert_eq!(rows.len(), 2);
    let single = json(&ok(&[
        "compare",
        "--set",
        "vehicle.body_mass=80",
        "--controllers",
        "optimal,passive,skyhook",
        "--road",
        "D",
        "--speed",
        "15",
        "--json",
    ]));
    let want = single["rows"].as_array().unwrap();
    let got = rows[1]["outputs"]["rows"].as_array().unwrap();
    assert_eq!(got.len(), 3);
    for (got, want) in got.iter().zip(want) {
        assert_eq!(want["method"], "exact");
        for key in [
            "controller",
            "body_acceleration_rms",
            "weighted_acceleration_rms",
            "comfort",
            "suspension_travel_rms",
            "tyre_deflection_rms",
            "tyre_load_ratio_rms",
            "force_rms",
            "power_mean",
            "power_abs_mean",
        ] {
            assert_eq!(got[key], want[key], "{} {key}", want["controller"]);
        }
    }
    // Every linear law by default, none of the semi-active ones.
    let all = rows_of_default_compare();
    assert_eq!(all, 8, "the linear laws");
    let r = run(&[
        "batch",
        "--vary",
        "vehicle.body_mass=70",
        "--job",
        "compare",
        "--controller",
        "semi-active-skyhook",
    ]);
    assert_input_error(&r, &["semi-active-skyhook", "nonlinear"]);
    for flag in ["--speed", "--duration"] {
        let r = run(&["batch", "--vary", "vehicle.body_mass=70", flag, "10"]);
        assert_input_error(&r, &[flag, "applies to --job"]);
    }
    let r = run(&[
        "batch",
        "--vary",
        "vehicle.body_mass=70",
        "--job",
        "compare",
        "--road",
        "Z",
    ]);
    assert_input_error(&r, &["road class", "\"Z\""]);
}

fn rows_of_default_compare() -> usize {
    let rows = rows(&ok(&[
        "batch",
        "--vary",
        "vehicle.body_mass=70",
        "--job",
        "compare",
    ]));
    rows[0]["outputs"]["rows"].as_array().unwrap().len()
}
