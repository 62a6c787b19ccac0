//! `fit --measured` reads CSV as spreadsheets and the toolkit write it: a byte-order
//! mark, `,` `;` or tab separators, quoted fields, decimal commas in `;`/tab files, and
//! the column names of `suspension simulate --csv`, so that a simulated step test feeds
//! `fit` directly (the round trip recovers the parameter it was simulated with).
//! Malformed files exit 2 naming the file, the line and the column.

use crate::support::{arg, assert_input_error, json, number, ok, run, temp_file};
use serde_json::Value;

const EXAMPLE_STEP: &str = "../../data/examples/rig_step_synthetic.csv";
const EXAMPLE_FREQ: &str = "../../data/examples/rig_frequency_response_synthetic.csv";
const CSP: &str = "hydraulic.flow_coefficient";

fn fit_json(file: &str, extra: &[&str]) -> Value {
    let mut args = vec!["fit", "--json", "--threads", "2", "--measured", file];
    args.extend_from_slice(&["--params", CSP]);
    args.extend_from_slice(extra);
    json(&ok(&args))
}

/// What a fit made of its data: the estimate, its standard error, the cost, and every
/// measured value with its abscissa (the file names aside, which differ).
fn outcome(v: &Value) -> (f64, f64, f64, Vec<(f64, f64)>) {
    let residuals = v["residuals"].as_array().expect("residuals");
    let at = |r: &Value| {
        r.get("t")
            .or_else(|| r.get("freq_hz"))
            .and_then(Value::as_f64)
            .unwrap_or(f64::NAN)
    };
    (
        number(v, &format!("/estimates/{CSP}")),
        number(v, &format!("/standard_errors/{CSP}")),
        number(v, "/cost"),
        residuals
            .iter()
            .map(|r| (at(r), number(r, "/measured")))
            .collect(),
    )
}

/// `text` split into comment lines (kept as they are) and rows of cells.
enum Line<'a> {
    Comment(&'a str),
    Cells(Vec<&'a str>),
}

fn lines(text: &str) -> Vec<Line<'_>> {
    text.lines()
        .map(|l| {
            if l.starts_with('#') {
                Line::Comment(l)
            } else {
                Line::Cells(l.split(',').collect())
            }
        })
        .collect()
}

/// A spreadsheet's rendering of a `,` file: a byte-order mark or not, the separator,
/// the decimal mark, quoted cells or not, the line end, and the header cells replaced.
struct Style {
    bom: bool,
    separator: &'static str,
    decimal_comma: bool,
    quoted: bool,
    line_end: &'static str,
    header: Option<&'static [&'static str]>,
}

fn render(text: &str, style: &Style) -> String {
    let mut out = String::new();
    if style.bom {
        out.push('\u{FEFF}');
    }
    let mut header_done = false;
    for line in lines(text) {
        match line {
            Line::Comment(c) => out.push_str(c),
            Line::Cells(cells) => {
                let cells: Vec<String> = match (header_done, style.header) {
                    (false, Some(names)) => names.iter().map(|s| s.to_string()).collect(),
                    _ => cells.iter().map(|s| s.to_string()).collect(),
                };
                let cells: Vec<String> = cells
                    .iter()
                    .map(|c| {
                        let c = if header_done && style.decimal_comma {
                            c.replace('.', ",")
                        } else {
                            c.clone()
                        };
                        if style.quoted {
                            format!("\"{c}\"")
                        } else {
                            c
                        }
                    })
                    .collect();
                header_done = true;
                out.push_str(&cells.join(style.separator));
            }
        }
        out.push_str(style.line_end);
    }
    out
}

/// The example step test rendered as five spreadsheets save it: each is read into the
/// very same samples as the plain file (the decimal text is the same, so the same
/// doubles), so the fit is the same to the last bit. That compares every parsed value,
/// through the binary, against the `,` reader of the existing tests.
#[test]
fn spreadsheet_renderings_fit_exactly_as_the_plain_file() {
    let plain_text = std::fs::read_to_string(EXAMPLE_STEP).expect("example file");
    let plain = outcome(&fit_json(EXAMPLE_STEP, &[]));
    assert_eq!(
        plain.3.len(),
        3 * 301,
        "x1, x2 and the force of 301 samples"
    );
    let styles = [
        (
            "bom.csv",
            Style {
                bom: true,
                separator: ",",
                decimal_comma: false,
                quoted: false,
                line_end: "\r\n",
                header: None,
            },
        ),
        (
            "semicolon-comma.csv",
            Style {
                bom: true,
                separator: ";",
                decimal_comma: true,
                quoted: true,
                line_end: "\r\n",
                header: Some(&["T_S", "X1_M", "x2_m", "Force_N"]),
            },
        ),
        (
            "semicolon-point.csv",
            Style {
                bom: false,
                separator: ";",
                decimal_comma: false,
                quoted: false,
                line_end: "\n",
                header: None,
            },
        ),
        (
            "tab.csv",
            Style {
                bom: false,
                separator: "\t",
                decimal_comma: false,
                quoted: false,
                line_end: "\n",
                header: Some(&["time_s", "axle_m", "body_m", "force_n"]),
            },
        ),
        (
            "quoted.csv",
            Style {
                bom: false,
                separator: ",",
                decimal_comma: false,
                quoted: true,
                line_end: "\n",
                header: Some(&["t", "x1", "x2", "force"]),
            },
        ),
    ];
    for (name, style) in &styles {
        let text = render(&plain_text, style);
        let file = temp_file(name, &text);
        let got = outcome(&fit_json(arg(&file), &[]));
        assert_eq!(got, plain, "{name}");
    }
    // A frequency response as a tab file with decimal commas.
    let freq_text = std::fs::read_to_string(EXAMPLE_FREQ).expect("example file");
    let file = temp_file(
        "freq-tab.csv",
        &render(
            &freq_text,
            &Style {
                bom: true,
                separator: "\t",
                decimal_comma: true,
                quoted: false,
                line_end: "\r\n",
                header: Some(&["Freq_Hz", "Body_dB", "Axle_dB"]),
            },
        ),
    );
    assert_eq!(
        outcome(&fit_json(arg(&file), &[])),
        outcome(&fit_json(EXAMPLE_FREQ, &[]))
    );
}

/// `simulate --csv` with the flow coefficient Csp set to 4e−5 (the preset has 3e−5).
fn simulated_step(name: &str) -> (std::path::PathBuf, String) {
    let file = temp_file(name, "");
    ok(&[
        "simulate",
        "--input",
        "step:thesis",
        "--set",
        "hydraulic.flow_coefficient=4e-5",
        "--csv",
        arg(&file),
    ]);
    let text = std::fs::read_to_string(&file).expect("simulate wrote its CSV");
    (file, text)
}

/// The noise-free round trip: `simulate --csv` fed to `fit` as it is. The file holds the
/// model's own samples in shortest round-trip decimals (the same doubles back), and the
/// fit runs the same model with the same integrator at the file's own interval, so its
/// cost is 0 at the truth. The estimate is then limited only by the stop: a relative
/// step below 1e−8 (FitOptions::DEFAULT), after which Gauss–Newton on a zero-residual
/// problem has converged quadratically (2.8e−13 measured), so 1e−8 bounds it. The fit's
/// own standard error knows the data are exact: below 1e−9 of the value (measured
/// 3e−15).
#[test]
fn simulate_csv_feeds_fit_and_recovers_the_flow_coefficient() {
    let (file, text) = simulated_step("simulated-step.csv");
    assert!(
        text.starts_with("time_s,road_m,axle_m,body_m,"),
        "{}",
        &text[..80.min(text.len())]
    );
    let v = fit_json(arg(&file), &[]);
    assert_eq!(v["converged"], true);
    assert_eq!(
        v["warnings"].as_array().map(Vec::len),
        Some(0),
        "{}",
        v["warnings"]
    );
    // 3001 samples (3 s at 1 ms) of x1, x2 and the force.
    assert_eq!(v["residuals"].as_array().map(Vec::len), Some(3 * 3001));
    let estimate = number(&v, &format!("/estimates/{CSP}"));
    assert!(
        (estimate / 4e-5 - 1.0).abs() < 1e-8,
        "estimate {estimate:e} against the simulated 4e-5"
    );
    let se = number(&v, &format!("/standard_errors/{CSP}"));
    assert!(se < 1e-9 * 4e-5, "standard error {se:e} of exact data");
    // The text report names the file and the toolkit's columns' signals.
    let report = ok(&["fit", "--measured", arg(&file), "--params", CSP]);
    assert!(
        report.contains("simulated-step.csv") && report.contains("x2 (m)"),
        "{report}"
    );
}

/// Gaussian numbers from a seeded SplitMix64 (Box–Muller).
struct Gauss(u64);

impl Gauss {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// The same run measured: noise on x1 (not at t = 0, the release is set), x2 and the
/// force, saved by a spreadsheet (byte-order mark, quoted names, `;`, decimal commas,
/// CRLF) with every other column of `simulate --csv` kept. σ = 5e−5 m and 0.5 N weigh
/// alike under the default weights (1000/m × 5e−5 m = 0.1/N × 0.5 N = 0.05), so the
/// fit's one-variance statistics hold and its 99 % interval must cover the truth (a
/// seeded draw: the first seed tried). The interval is narrow (0.14 % of the value wide
/// here; asserted below 1 %), so covering the truth is a real check. And the noise was
/// read as written, decimal commas and all: the weighted residuals' standard deviation
/// is the 0.05 put in, within 5 % (its own relative spread is 1/√(2 × 9002) = 0.75 %).
#[test]
fn a_noisy_simulated_run_saved_by_a_spreadsheet_covers_the_truth() {
    let (_, text) = simulated_step("simulated-step-for-noise.csv");
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (axle, body, force) = (col("axle_m"), col("body_m"), col("force_n"));
    let mut gauss = Gauss(11);
    let mut out = String::from("\u{FEFF}");
    out.push_str(
        &header
            .iter()
            .map(|h| format!("\"{h}\""))
            .collect::<Vec<_>>()
            .join(";"),
    );
    out.push_str("\r\n");
    for (k, row) in rows.enumerate() {
        let mut cells: Vec<String> = row.split(',').map(str::to_string).collect();
        for (i, sigma) in [(axle, 5e-5), (body, 5e-5), (force, 0.5)] {
            if i == axle && k == 0 {
                continue;
            }
            let v: f64 = cells[i].parse().expect("simulate writes numbers");
            cells[i] = format!("{}", v + sigma * gauss.normal());
        }
        out.push_str(&cells.join(";").replace('.', ","));
        out.push_str("\r\n");
    }
    let file = temp_file("noisy-spreadsheet.csv", &out);
    let v = fit_json(arg(&file), &["--confidence", "0.99"]);
    assert_eq!(v["converged"], true);
    let interval = &v["confidence_intervals"][CSP];
    let (lo, hi) = (
        interval[0].as_f64().unwrap_or(f64::NAN),
        interval[1].as_f64().unwrap_or(f64::NAN),
    );
    assert!(
        lo <= 4e-5 && 4e-5 <= hi,
        "truth 4e-5 outside [{lo:e}, {hi:e}], estimate {}",
        v["estimates"][CSP]
    );
    assert!(hi - lo < 0.01 * 4e-5, "[{lo:e}, {hi:e}] is not narrow");
    let sd = number(&v, "/residual_standard_deviation");
    assert!((sd / 0.05 - 1.0).abs() < 0.05, "residual deviation {sd}");
}

#[test]
fn malformed_files_name_the_file_line_and_column() {
    let cases: [(&str, &str, Vec<&str>); 9] = [
        (
            "ragged-semicolon.csv",
            "\u{FEFF}t;x1;x2\r\n# release\r\n0;0,01;0\r\n\r\n0,001;0,01\r\n",
            vec!["ragged-semicolon.csv:5: 2 cells where the header has 3 columns"],
        ),
        (
            "tab-text.csv",
            "t\tx1\tx2\n0\t0.01\t0\n0.001\tn/a\t0\n",
            vec!["tab-text.csv:3: column 2 (x1): 'n/a' is not a finite number"],
        ),
        (
            "quoted-inf.csv",
            "\"freq_hz\",\"body_db\"\n\"1\",\"0.5\"\n\"2\",\"inf\"\n",
            vec!["quoted-inf.csv:3: column 2 (body_db): 'inf' is not a finite number"],
        ),
        (
            "mixed-marks.csv",
            "t;x1;x2\n0;0,01;0\n0.001;0.01;0\n",
            vec![
                "mixed-marks.csv:3: column 1 (t): '0.001' has a decimal point",
                "line 2 has a decimal comma",
            ],
        ),
        (
            "unknown.csv",
            "time_s,axle_m,body_mm\n0,0.01,0\n",
            vec![
                "unknown.csv:1: column 3 (body_mm): unknown column",
                "x2 (or x2_m, body, body_m)",
                "the header has time_s, axle_m, body_mm",
            ],
        ),
        (
            "missing.csv",
            "time_s;axle_m\n0;0,01\n",
            vec![
                "missing.csv:1",
                "column x2 is missing",
                "the header has time_s, axle_m",
            ],
        ),
        (
            "twice.csv",
            "t,x2,body_m,x1\n0,0,0,0\n",
            vec!["twice.csv:1: column 3 (body_m): this column is given twice (as x2 in column 2)"],
        ),
        (
            "not-flat.csv",
            "time_s,road_m,axle_m,body_m\n0,0,0.01,0\n0.001,0.05,0.01,0\n",
            vec!["not-flat.csv:3: column 2 (road_m): the road is at 0.05 m"],
        ),
        (
            "unsorted.csv",
            "t;x1;x2\n0;0;0\n0,002;0;0\n0,001;0;0\n",
            vec![
                "unsorted.csv:4: column 1 (t): 0.001 s is not after the previous sample's 0.002 s",
            ],
        ),
    ];
    for (name, text, needles) in cases {
        let file = temp_file(name, text);
        assert_input_error(
            &run(&["fit", "--measured", arg(&file), "--params", CSP]),
            &needles,
        );
    }
    // Bytes a reader of text cannot take.
    for (name, bytes, needle) in [
        (
            "latin1.csv",
            &b"t,x1,x2\n0,0,0\n0.1,\xB5m,0\n"[..],
            "latin1.csv:3: the file is not UTF-8 text",
        ),
        (
            "utf16.csv",
            &b"\xFF\xFEt\x00,\x00"[..],
            "utf16.csv: the file is UTF-16 text",
        ),
    ] {
        let file = temp_file(name, "");
        std::fs::write(&file, bytes).expect("write the test file");
        assert_input_error(
            &run(&["fit", "--measured", arg(&file), "--params", CSP]),
            &[needle],
        );
    }
    // A simulated run other than the step test: its road is not flat.
    let file = temp_file("simulated-sine.csv", "");
    ok(&["simulate", "--input", "sine:2", "--csv", arg(&file)]);
    let e = assert_input_error(
        &run(&["fit", "--measured", arg(&file), "--params", CSP]),
        &["simulated-sine.csv:3: column 2 (road_m): the road is at "],
    );
    assert!(e.contains("flat road"), "{e}");
}

/// 200 000 rows whose last repeats a frequency, or goes back in time: refused naming the
/// last line. The duplicate check hashes the frequencies (linear), where the old scan
/// compared every pair (2e10 comparisons here, minutes).
#[test]
fn a_long_file_with_a_repeat_at_its_end_is_refused() {
    let n = 200_000;
    let mut freq = String::from("freq_hz;body_db\n");
    let mut step = String::from("t\tx1\tx2\n");
    for i in 0..n {
        freq.push_str(&format!("{};0,5\n", 1.0 + i as f64 * 1e-3).replace('.', ","));
        step.push_str(&format!("{}\t0.01\t0\n", i as f64 * 1e-3));
    }
    freq.push_str("1,25;0,5\n");
    step.push_str("0.5\t0.01\t0\n");
    let file = temp_file("long-freq.csv", &freq);
    assert_input_error(
        &run(&["fit", "--measured", arg(&file), "--params", CSP]),
        &[&format!(
            "long-freq.csv:{}: column 1 (freq_hz): 1.25 Hz is given twice (first on line 252)",
            n + 2
        )],
    );
    let file = temp_file("long-step.csv", &step);
    assert_input_error(
        &run(&["fit", "--measured", arg(&file), "--params", CSP]),
        &[&format!(
            "long-step.csv:{}: column 1 (t): 0.5 s is not after",
            n + 2
        )],
    );
}
