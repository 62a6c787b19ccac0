//! Reliability (issue 12, the rows fixed so far): a closed standard error does not stop a
//! run, out-of-range counts are refused before any work, and output files are written
//! whole or not at all.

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
