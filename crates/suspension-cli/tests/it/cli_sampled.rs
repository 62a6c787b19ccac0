//! `suspension sampled`: the table, the JSON document against its schema and against the
//! library, and exit status 2 on a bad rate or delay.

use crate::support::schema::assert_valid;
use crate::support::{assert_hints_name_real_flags, assert_input_error, json, number, ok, run};

#[test]
fn the_table_shows_both_laws_at_every_rate() {
    let out = ok(&["sampled", "--rates", "1000,20"]);
    assert!(
        out.contains("emulation") && out.contains("designed"),
        "{out}"
    );
    // The continuous gain at 20 Hz is unstable (max|z| = 3.27), the DARE design is not.
    assert!(out.contains("UNSTABLE") && out.contains("∞"), "{out}");
    // One rate and one delay: the designed gain and the poles in z and s.
    let one = ok(&["sampled", "--rates", "100", "--delays", "0.01"]);
    assert!(
        one.contains("Designed gain") && one.contains("and 1 on u[k−1]"),
        "{one}"
    );
    assert!(one.contains("s = ln(z)/h"), "{one}");
}

#[test]
fn json_matches_its_schema_and_the_library() {
    assert_valid("sampled", &["sampled", "--json"]);
    assert_valid(
        "sampled",
        &["sampled", "--rates", "500", "--delays", "0,0.002", "--json"],
    );
    let v = json(&ok(&["sampled", "--rates", "1000,50", "--json"]));
    let lib = suspension::lqr::sampled::sampled_study(
        &suspension::Study::THESIS_RIG,
        &[1000.0, 50.0],
        &[0.0],
    )
    .unwrap();
    // The document is the library's result, written as shortest round-trip decimals.
    for (i, c) in lib.cases.iter().enumerate() {
        let p = format!("/cases/{i}");
        assert_eq!(number(&v, &format!("{p}/sample_rate_hz")), c.sample_rate_hz);
        assert_eq!(
            number(&v, &format!("{p}/designed/performance_index")),
            c.designed.performance_index.unwrap()
        );
        assert_eq!(
            number(&v, &format!("{p}/emulation/spectral_radius")),
            c.emulation.spectral_radius
        );
    }
    assert_eq!(
        number(&v, "/continuous_performance_index"),
        lib.continuous_performance_index
    );
}

#[test]
fn bad_rates_and_delays_exit_2_with_one_line() {
    for (args, needle) in [
        (vec!["sampled", "--rates", "0"], "sample rate 0 Hz"),
        (vec!["sampled", "--rates=-100"], "sample rate -100 Hz"),
        (vec!["sampled", "--rates", "NaN"], "sample rate NaN Hz"),
        (vec!["sampled", "--rates", "inf"], "sample rate inf Hz"),
        (
            vec!["sampled", "--rates", "1000", "--delays", "0.002"],
            "computation delay 0.002 s",
        ),
        (
            vec!["sampled", "--delays=-0.001"],
            "computation delay -0.001 s",
        ),
        (
            vec!["sampled", "--rates", "1000,100", "--delays", "0.005"],
            "at 1000 Hz",
        ),
    ] {
        let r = run(&args);
        assert_input_error(&r, &[needle]);
        assert_hints_name_real_flags(&args, &r.stderr);
    }
    // Not a number at all: clap's own message, exit 2.
    assert_eq!(run(&["sampled", "--rates", "fast"]).code, 2);
}
