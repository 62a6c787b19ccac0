//! The integration tests of the `suspension` binary, as one test binary: each `cli_*`
//! module runs the real executable (`CARGO_BIN_EXE_suspension`) for one command or
//! concern; `parsers_properties` calls the input parsers in process (the crate's library
//! target) with drawn documents; `support` runs the binary, checks error reports and
//! makes temporary files. Run one
//! module with a filter, e.g. `cargo test --release -p suspension-cli --test it cli_freq`.

mod support;

mod cli_batch;
mod cli_benchmark;
mod cli_compare;
mod cli_completions;
mod cli_config;
mod cli_design;
mod cli_environment;
mod cli_extremes;
mod cli_fit;
mod cli_force_loop;
mod cli_freq;
mod cli_golden;
mod cli_lqof;
mod cli_margins;
mod cli_measured;
mod cli_plots;
mod cli_preview;
mod cli_reliability;
mod cli_report;
mod cli_riccati;
mod cli_road;
mod cli_road_tracks;
mod cli_sampled;
mod cli_schema;
mod cli_simulate;
mod cli_simulate_vehicle;
mod cli_size_valve;
mod cli_step;
mod cli_sweep;
mod cli_vehicle;
mod documents;
mod parsers_properties;
