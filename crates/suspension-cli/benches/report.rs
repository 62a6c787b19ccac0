//! The report benchmark: `suspension report` for the default preset, as a
//! process (the page includes nonlinear sweeps and the comparison on ISO roads), into a
//! temporary directory. Target: under 3 s on this machine.
//!
//! Run: `cargo bench -p suspension-cli --bench report`.

use std::process::Command;

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 5)]
fn default_report(bencher: divan::Bencher) {
    let out = std::env::temp_dir().join(format!("suspension-report-bench-{}", std::process::id()));
    bencher.bench_local(|| {
        let status = Command::new(env!("CARGO_BIN_EXE_suspension"))
            .args(["report", "--out"])
            .arg(&out)
            .output()
            .expect("the binary runs");
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
    });
    let _ = std::fs::remove_dir_all(&out);
}
