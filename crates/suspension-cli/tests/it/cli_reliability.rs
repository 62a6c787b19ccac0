//! Reliability (issue 12): the hostile and careless inputs of the issue's table, replayed
//! with the behaviour each now has. Where each row is replayed (`env::` is
//! `cli_environment.rs`, `extremes::` is `cli_extremes.rs`):
//!
//! | row of the issue | test |
//! |---|---|
//! | a warning on a closed stderr panicked | `a_closed_stderr_does_not_stop_a_run_that_warns` |
//! | `fit --starts 18446744073709551615` | `fit_counts_are_bounded_before_any_work` |
//! | `riccati` with `r = 1e300`, `a = 1e200`; Kleinman start `[[1e100,1e100]]` | `numerics::riccati_extreme_scalings_are_solved_with_finite_diagnostics`, `numerics::riccati_beyond_double_range_and_huge_initial_gains_are_true_diagnoses` |
//! | `step --duration 5 --time-step 1e-6 --csv`; `simulate --duration 19999`; `road --method white --duration 9999` | `long_runs_are_refused_up_front_with_the_estimate`, `a_streamed_step_csv_equals_the_in_memory_one_and_its_figures` |
//! | `step --duration 49 --time-step 1e-6` under a memory limit | `a_step_over_the_memory_limit_exits_2_before_allocating` |
//! | `riccati` n = 2000; `size-valve --target-fraction 1e-300`; `freq` at 1e-4 Hz | `riccati_and_valve_sizing_are_bounded`, `long_runs_are_refused_up_front_with_the_estimate` (and the library's `a_run_stops_with_an_error_past_its_step_budget`) |
//! | `fit --bounds …=0:1e300`, `=-1:1` | `extremes::` |
//! | `compare --set baseline.passive_damping=0` and other extreme keys | `numerics::compare_with_zero_passive_damping_is_a_configuration_error`, `extremes::` |
//! | a 200 000-row `fit` file | `env::a_long_measured_file_with_a_repeated_time_is_rejected_at_once` |
//! | a full disk while writing `--csv`; the report's stray temporary | `env::a_full_disk_leaves_the_old_csv_whole_and_no_temporary`, `a_failed_write_leaves_the_old_file_and_no_temporary` |
//! | `freq --csv /nonexistent/x.csv --plot keep.svg` | `a_bad_output_path_is_refused_before_any_file_is_written` |
//! | stdout on `/dev/full` | `env::a_full_standard_output_is_an_input_error_as_a_full_csv_is` |
//! | `step --time-step 1e3` | `a_time_step_beyond_a_tenth_of_the_duration_is_refused_with_the_figures` |
//! | `--plot -` | `env::a_dash_sends_any_output_file_to_standard_output` |
//! | `fit --threads 0`, `report --threads 0` | `fit_counts_are_bounded_before_any_work` |
//! | 300-digit numbers; hints naming flags a command lacks | `env::long_numbers_in_messages_are_written_in_exponent_notation`; every hint of every test run, by `support::assert_hints_name_real_flags` |
//! | Ctrl-C; two `report --out same` at once | `env::an_interrupt_while_a_csv_is_streamed_leaves_no_file_and_no_temporary`, `env::two_reports_writing_the_same_page_at_once_leave_one_whole_page` |

use std::process::{Command, Stdio};

use crate::support::{assert_input_error, run, temp_path};

/// Run `suspension ARGS` with standard error connected to a pipe whose reading end is
/// already closed, so every write to it fails with EPIPE (the binary ignores SIGPIPE, as
/// every Rust program does). Returns the exit code and standard output.
fn run_with_closed_stderr(args: &[&str]) -> (i32, String) {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let output = Command::new(env!("CARGO_BIN_EXE_suspension"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(writer)
        .output()
        .expect("the binary runs");
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
    )
}

#[test]
fn a_closed_stderr_does_not_stop_a_run_that_warns() {
    // The drive filter makes the loop unstable at rest, so simulate warns on stderr
    // before it runs; with stderr closed that warning used to panic (exit 101) and the
    // CSV was never written.
    let csv = temp_path("closed-stderr-run.csv");
    let _ = std::fs::remove_file(&csv);
    let (code, _) = run_with_closed_stderr(&[
        "simulate",
        "--set",
        "hydraulic.drive_filter_cutoff=30",
        "--duration",
        "0.5",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let text = std::fs::read_to_string(&csv).expect("the CSV is written");
    let rows = text.lines().count();
    assert!(rows > 100, "{rows} rows");
    // Whole: every row has the header's number of fields.
    let fields = text.lines().next().unwrap().split(',').count();
    assert!(text.lines().all(|l| l.split(',').count() == fields));
    // An error on a closed stderr is still an exit 2, not a panic.
    let (code, _) = run_with_closed_stderr(&["design", "--set", "vehicle.body_mass=-1"]);
    assert_eq!(code, 2);
}

/// Exit 2 from the argument parser: no panic, nothing on stdout, the needles in the message.
fn assert_refused(r: &crate::support::Run, needles: &[&str]) {
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert!(r.stderr.starts_with("error: "), "{}", r.stderr);
    for needle in needles {
        assert!(r.stderr.contains(needle), "{needle:?} not in {}", r.stderr);
    }
}

#[test]
fn fit_counts_are_bounded_before_any_work() {
    let data = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/examples/rig_step_synthetic.csv"
    );
    for starts in ["18446744073709551615", "100000000000", "10001", "0"] {
        let r = run(&[
            "fit",
            "--measured",
            data,
            "--params",
            "hydraulic.flow_coefficient",
            "--starts",
            starts,
        ]);
        // Refused by the argument parser (exit 2, its own message), naming the range.
        assert_refused(&r, &["--starts", "10000"]);
    }
    for command in [
        &["fit", "--measured", data, "--threads", "0"][..],
        &["report", "--threads", "0"],
        &[
            "sweep",
            "--vary",
            "hydraulic.spool_gain=1e-4",
            "--threads",
            "0",
        ],
    ] {
        assert_refused(&run(command), &["--threads", "4096"]);
    }
}

#[test]
fn a_failed_write_leaves_the_old_file_and_no_temporary() {
    // The output path is a directory: the write fails (exit 2) and nothing else changes.
    let dir = temp_path("csv-target-is-a-directory");
    std::fs::create_dir_all(dir.join("inside")).unwrap();
    let r = run(&["step", "--csv", dir.to_str().unwrap()]);
    assert_input_error(&r, &["cannot write"]);
    assert!(dir.join("inside").is_dir());
    let parent = dir.parent().unwrap();
    let stray: Vec<_> = std::fs::read_dir(parent)
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("csv-target-is-a-directory") && n.ends_with(".tmp"))
        .collect();
    assert!(stray.is_empty(), "{stray:?}");
}

#[test]
fn a_bad_output_path_is_refused_before_any_file_is_written() {
    // `freq --csv /nonexistent/x.csv --plot keep.svg` used to overwrite keep.svg and then
    // fail on the CSV. Every output is now checked first: keep.svg is untouched.
    let keep = temp_path("keep.svg");
    std::fs::write(&keep, "old").unwrap();
    let missing = temp_path("no-such-directory").join("x.csv");
    for command in ["freq", "step", "simulate", "road"] {
        let r = run(&[
            command,
            "--csv",
            missing.to_str().unwrap(),
            "--plot",
            keep.to_str().unwrap(),
        ]);
        assert_input_error(&r, &["cannot write the CSV file", "does not exist"]);
        assert_eq!(std::fs::read_to_string(&keep).unwrap(), "old", "{command}");
    }
    // The same for a plot path that is a directory, with a good CSV path: no CSV.
    let csv = temp_path("not-written.csv");
    let dir = temp_path("plot-is-a-directory");
    std::fs::create_dir_all(&dir).unwrap();
    let r = run(&[
        "step",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        dir.to_str().unwrap(),
    ]);
    assert_input_error(&r, &["cannot write the plot file", "is a directory"]);
    assert!(!csv.exists());
}

// ------------------------------------------------------------------------------------
// Bounded work and streamed time series (issue 12, scope item 2): one budget checked
// before a run starts, `--allow-large` to raise it, streamed CSV.
// ------------------------------------------------------------------------------------

/// A run over its budget: exit 2 before any work, the estimate and the limit with their
/// unit, a hint that names `--allow-large` when the large budget allows it, and no file.
fn assert_over_budget(args: &[&str], needles: &[&str], raisable: bool) {
    let r = run(args);
    assert_input_error(&r, &["more than the limit of"]);
    for needle in needles {
        assert!(r.stderr.contains(needle), "{needle:?} not in {}", r.stderr);
    }
    assert!(r.stderr.contains("nothing was computed"), "{}", r.stderr);
    assert_eq!(
        r.stderr.contains("--allow-large to raise the limit"),
        raisable,
        "{}",
        r.stderr
    );
}

#[test]
fn long_runs_are_refused_up_front_with_the_estimate() {
    // step --duration 5 --time-step 1e-6 --csv - held 1.3 GB: its text is over the
    // memory limit; to a file it is streamed (5e6 samples, within the budget).
    assert_over_budget(
        &[
            "step",
            "--duration",
            "5",
            "--time-step",
            "1e-6",
            "--csv",
            "-",
        ],
        &["bytes (estimated memory)", "--csv - is held in memory"],
        true,
    );
    // 5e8 streamed samples: over the default, within --allow-large.
    assert_over_budget(
        &["step", "--duration", "5000", "--time-step", "1e-5"],
        &["5e8 samples (samples streamed)", "limit of 2e8 samples"],
        true,
    );
    // Beyond even the large budget: said so, no --allow-large offered.
    assert_over_budget(
        &[
            "step",
            "--duration",
            "1e6",
            "--time-step",
            "1e-5",
            "--allow-large",
        ],
        &["1e11 samples", "beyond even the --allow-large limit"],
        false,
    );
    // simulate --duration 19999 held 5.4 GB and ran on: 2e7 samples of 18 values.
    assert_over_budget(
        &["simulate", "--duration", "19999"],
        &["the 19999 s run", "2.88e9 bytes"],
        true,
    );
    // road --method white --duration 9999 --time-step 1e-4 --csv: 1e8 samples in memory.
    let csv = temp_path("budget-road.csv");
    assert_over_budget(
        &[
            "road",
            "--method",
            "white",
            "--duration",
            "9999",
            "--time-step",
            "1e-4",
            "--csv",
            csv.to_str().unwrap(),
        ],
        &["the 9999 s road", "bytes (estimated memory)"],
        true,
    );
    assert!(!csv.exists());
    // The nonlinear frequency response at 1e-5 Hz: 1/(f h) RK4 steps per period.
    assert_over_budget(
        &[
            "freq",
            "--actuator",
            "hydraulic",
            "--from",
            "1e-5",
            "--to",
            "2e-5",
            "--points",
            "2",
        ],
        &["integration steps", "raise --from"],
        true,
    );
}

#[test]
fn a_step_over_the_memory_limit_exits_2_before_allocating() {
    // step --duration 49 --time-step 1e-6 --csv - used to abort (exit 134) under a 3 GB
    // address-space limit; the refusal comes before any allocation, so it holds under a
    // 1 GB limit too (prlimit, where the tool exists).
    let args = [
        "step",
        "--duration",
        "49",
        "--time-step",
        "1e-6",
        "--csv",
        "-",
    ];
    let limited = Command::new("prlimit")
        .arg("--as=1000000000")
        .arg(env!("CARGO_BIN_EXE_suspension"))
        .args(args)
        .stdin(Stdio::null())
        .output();
    if let Ok(out) = limited {
        let stderr = String::from_utf8_lossy(&out.stderr);
        if !stderr.contains("prlimit:") {
            assert_eq!(out.status.code(), Some(2), "{stderr}");
            assert!(stderr.contains("estimated memory"), "{stderr}");
        }
    }
    // 4.9e7 samples of about 300 bytes of text: 1.47e10 bytes.
    assert_over_budget(&args, &["1.47e10 bytes"], true);
}

#[test]
fn riccati_and_valve_sizing_are_bounded() {
    // A CARE of order n = 600: its 1200 × 1200 Hamiltonian is over the default 1000.
    let n = 600;
    let row = |i: usize, v: f64| {
        let cells: Vec<String> = (0..n)
            .map(|j| if i == j { v.to_string() } else { "0".into() })
            .collect();
        format!("[{}]", cells.join(","))
    };
    let a: Vec<String> = (0..n).map(|i| row(i, -1.0)).collect();
    let q: Vec<String> = (0..n).map(|i| row(i, 1.0)).collect();
    let b: Vec<String> = (0..n).map(|_| "[1]".to_string()).collect();
    let json = format!(
        "{{\"a\":[{}],\"b\":[{}],\"q\":[{}],\"r\":[[1]]}}",
        a.join(","),
        b.join(","),
        q.join(",")
    );
    let path = temp_path("budget-care.json");
    std::fs::write(&path, json).unwrap();
    assert_over_budget(
        &["riccati", "--input", path.to_str().unwrap()],
        &["n = 600", "1200 rows (matrix order)", "limit of 1000 rows"],
        true,
    );
    let _ = std::fs::remove_file(&path);
    // size-valve --target-fraction 1e-300 ran without end: the range is documented.
    for fraction in ["1e-300", "2", "0", "nan"] {
        let r = run(&["size-valve", "--target-fraction", fraction]);
        assert_input_error(&r, &["from 0.001 to 1"]);
    }
}

#[test]
fn a_time_step_beyond_a_tenth_of_the_duration_is_refused_with_the_figures() {
    // step --time-step 1e3 printed "1 samples", a peak of 0 and an overshoot of −100 %.
    let r = run(&["step", "--time-step", "1e3"]);
    assert_input_error(
        &r,
        &["--time-step 1000 s", "gives 0 step(s)", "at most 0.3 s"],
    );
    // At exactly a tenth it runs: 11 samples.
    let out = crate::support::ok(&["step", "--duration", "1", "--time-step", "0.1"]);
    assert!(out.contains("(11 samples"), "{out}");
}

#[test]
fn a_streamed_step_csv_equals_the_in_memory_one_and_its_figures() {
    // The file is streamed row by row; `--csv -` is built in memory: the same bytes. The
    // figures of the streamed run (its JSON) are those of the run without CSV.
    let path = temp_path("budget-step.csv");
    let args = [
        "step",
        "--controller",
        "optimal,semi-active-skyhook",
        "--duration",
        "0.5",
    ];
    let mut with_file = args.to_vec();
    with_file.extend(["--csv", path.to_str().unwrap()]);
    let note = crate::support::ok(&with_file);
    assert!(note.contains("(1002 rows)"), "{note}");
    let mut to_stdout = args.to_vec();
    to_stdout.extend(["--csv", "-"]);
    let text = crate::support::ok(&to_stdout);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
    let dir = path.parent().unwrap();
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().contains("budget-step.csv."))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let _ = std::fs::remove_file(&path);
}

#[test]
fn a_long_step_plot_is_drawn_from_a_bounded_number_of_points() {
    // 2e5 samples: the plot keeps each bucket's minimum and maximum, at most 8000 points
    // per series, and the peak (it is the largest value of its bucket).
    let svg = temp_path("budget-step.svg");
    crate::support::ok(&[
        "step",
        "--duration",
        "2",
        "--time-step",
        "1e-5",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let size = std::fs::metadata(&svg).unwrap().len();
    // Four panels × at most 8002 points of about 20 bytes, plus the frame.
    assert!(size < 4 * 8002 * 40 + 200_000, "{size} bytes");
    let _ = std::fs::remove_file(&svg);
}

// ---------------------------------------------------------------------------------------
// Numerics (issue 12, scope 3): results finite or the run fails, true diagnoses.
// ---------------------------------------------------------------------------------------

mod numerics {
    use crate::support::{assert_input_error, json, number, run_with_stdin};

    /// `riccati --json` on `doc` (standard input) with `extra` flags.
    fn riccati(doc: &str, extra: &[&str]) -> crate::support::Run {
        let mut args = vec!["riccati", "--input", "-", "--json"];
        args.extend_from_slice(extra);
        run_with_stdin(&args, doc)
    }

    #[test]
    fn riccati_extreme_scalings_are_solved_with_finite_diagnostics() {
        // Each row: the data, the closed-form X and K of the scalar CARE
        // x = r(a + √(a² + b²q/r))/b², k = x b / r.
        for (doc, x, k) in [
            (r#"{"a":1,"b":1,"q":1,"r":1e300}"#, 2e300, 2.0),
            (r#"{"a":1e200,"b":1,"q":1,"r":1}"#, 2e200, 2e200),
            (r#"{"a":-1e200,"b":1,"q":1,"r":1}"#, 5e-201, 5e-201),
            (r#"{"a":1,"b":1e200,"q":1,"r":1}"#, 1e-200, 1.0),
        ] {
            for method in ["direct", "kleinman"] {
                let r = riccati(doc, &["--method", method]);
                if method == "kleinman" && doc.contains(r#""a":1e200"#) {
                    // Kleinman's stopping quantity ‖K‖² ≈ 4e400 is beyond the double range:
                    // a clear refusal, not ∞ in the output.
                    assert_input_error(&r, &["beyond double precision", "‖K‖_F²"]);
                    continue;
                }
                assert_eq!(r.code, 0, "{doc} {method}: {}", r.stderr);
                let v = json(&r.stdout);
                // Closed form to a few rounding units (64ε: the solver's and the formula's).
                let got_x = number(&v, "/x/0/0");
                let got_k = number(&v, "/k/0/0");
                assert!(
                    ((got_x - x) / x).abs() < 64.0 * f64::EPSILON,
                    "{doc} {method}: x = {got_x:e}"
                );
                assert!(
                    ((got_k - k) / k).abs() < 64.0 * f64::EPSILON,
                    "{doc} {method}: k = {got_k:e}"
                );
                // Finite numbers, never null: a backward-stable solve leaves a few ε.
                assert!(
                    number(&v, "/relative_residual").is_finite(),
                    "{doc} {method}"
                );
                assert!(
                    number(&v, "/backward_error") < 16.0 * f64::EPSILON,
                    "{doc} {method}"
                );
            }
        }
    }

    #[test]
    fn riccati_beyond_double_range_and_huge_initial_gains_are_true_diagnoses() {
        // b = 1e−200 needs X ≈ 2e400: stabilisable (was "not stabilisable"), not representable.
        let r = riccati(r#"{"a":1,"b":1e-200,"q":1,"r":1}"#, &[]);
        let err = assert_input_error(
            &r,
            &[
                "beyond double precision",
                "‖X‖_F ≈ 1e400",
                "Q and R together",
            ],
        );
        assert!(!err.contains("not stabilisable"), "{err}");
        // K0 = [1e100, 1e100] stabilises the double integrator in exact arithmetic; its slow
        // pole is below rounding: "too large", not "does not stabilise".
        let gain = crate::support::temp_file("numerics-k0.json", r#"{"k": [[1e100, 1e100]]}"#);
        let r = riccati(
            r#"{"a":[[0,1],[0,0]],"b":[[0],[1]],"q":[[1,0],[0,1]],"r":[[1]]}"#,
            &[
                "--method",
                "kleinman",
                "--initial-gain",
                crate::support::arg(&gain),
            ],
        );
        let err = assert_input_error(&r, &["initial gain is too large"]);
        assert!(!err.contains("does not stabilise"), "{err}");
        assert!(
            r.stderr.contains("hint: ") && r.stderr.contains("--initial-gain"),
            "{}",
            r.stderr
        );
    }

    #[test]
    fn compare_with_zero_passive_damping_is_a_configuration_error() {
        // The undamped passive car has poles on the imaginary axis: its stationary RMS is
        // infinite. It was exit 1 "Lyapunov solve failed" with no hint.
        for v in ["0", "1e-300"] {
            let set = format!("baseline.passive_damping={v}");
            let r = crate::support::run(&["compare", "--set", &set]);
            assert_input_error(
                &r,
                &[
                    "on the imaginary axis",
                    "stationary RMS values are infinite",
                ],
            );
            assert!(
                r.stderr.contains("hint: ")
                    && r.stderr.contains(&format!(
                        "baseline.passive_damping = {v} N·s/m (--set {set})"
                    )),
                "{}",
                r.stderr
            );
        }
    }
}
