//! The `suspension` command line as a library: the module tree, [`run`] (one command to
//! its whole output or a [`CliError`]) and the input parsers that the fuzz targets
//! (`fuzz/` at the repository root) and tests call directly. `main.rs` only prints what
//! [`run`] returns and maps it to the exit code. This is the binary's inside, not a stable
//! API for other programs: use the `suspension` library crate for that.

mod cli;
mod commands;
mod config;
mod controllers;
mod error;
mod files;
mod flags;
mod measured;
mod model;
mod output;
mod plots;
mod ranking;
mod responses;
mod runs;
mod stderr;
mod tables;
mod vehicle;

pub use crate::cli::{Cli, Command};
pub use crate::error::{
    set_invoked_command, CliError, Kind as ErrorKind, EXIT_INPUT, EXIT_INTERNAL,
};
pub use crate::files::remove_temporaries;

/// The parsers of the command line's input documents, for the fuzz targets and tests:
/// each takes the text or bytes of a file (and the label its messages name it by) and
/// returns the parsed value or the same [`CliError`] the command would print.
pub mod parsers {
    pub use crate::commands::riccati::{parse_gain, parse_input, CareInput};
    pub use crate::measured::{parse_bytes as parse_measured, Measured};
}

/// Documents of the `--json` commands built from a [`suspension::Configuration`] directly,
/// without a command line (for the Python package, whose `Study` is a configuration):
/// the same code and values as the command's output.
pub mod documents {
    use crate::error::CliError;
    use suspension::lqr::{
        design_lqof, DesignError, DesignReport, LqofDesign, OutputFeedbackError,
    };

    /// The designs behind `design --json` of a quarter car, computed once: the library's
    /// [`suspension::design`] at once, the LQOF law that the document's `lqof` shows
    /// when that key is first asked for. The document is built from them only when asked
    /// for, whole ([`Design::document`]) or one key at a time ([`Design::section`]), so
    /// a caller that reads a few numbers pays neither for the others nor for a JSON text.
    pub struct Design {
        study: suspension::Study,
        report: DesignReport,
        lqof: std::sync::OnceLock<Result<LqofDesign, OutputFeedbackError>>,
        /// The checked configuration of [`Design::section`], from its first call.
        config: std::sync::OnceLock<Result<crate::config::Config, CliError>>,
    }

    impl Design {
        /// The top-level keys of the document, in the order `design --json` prints them.
        pub const KEYS: [&'static str; 9] = crate::model::design::DESIGN_KEYS;

        /// The designs of a validated quarter-car study, `None` for a half or full car
        /// (whose document only the command builds): [`suspension::design`], the work of
        /// `design --json` before the LQOF law and the document.
        pub fn compute(study: &suspension::Study) -> Option<Result<Self, DesignError>> {
            if suspension::vehicle::model::CarModel::new(&study.car).is_some() {
                return None;
            }
            Some(suspension::design(study).map(|report| Self {
                study: *study,
                report,
                lqof: std::sync::OnceLock::new(),
                config: std::sync::OnceLock::new(),
            }))
        }

        /// The library's designs.
        pub fn report(&self) -> &DesignReport {
            &self.report
        }

        fn lqof(&self) -> &Result<LqofDesign, OutputFeedbackError> {
            self.lqof
                .get_or_init(|| design_lqof(&self.study, &self.report))
        }

        /// The document of `design --json` for `configuration` (the configuration these
        /// designs were computed from: its sources and `--set` list are the document's
        /// `configuration`).
        ///
        /// # Errors
        /// The command's error for a configuration the CLI refuses, or an internal error
        /// when the document cannot be serialised.
        pub fn document(
            &self,
            configuration: suspension::Configuration,
        ) -> Result<serde_json::Value, CliError> {
            let config = crate::config::Config::from_configuration(configuration)?;
            crate::model::design::design_json_with(&config, &self.report, self.lqof())
        }

        /// The value under `key` (one of [`Design::KEYS`], else `None`) of
        /// [`Design::document`]'s document, built alone: equal to the whole document's.
        /// The LQOF law is computed (once) only for `lqof`. `configuration` is the one
        /// these designs were computed from, the same at every call: it is checked and
        /// kept at the first.
        ///
        /// # Errors
        /// As [`Design::document`].
        pub fn section(
            &self,
            configuration: &suspension::Configuration,
            key: &str,
        ) -> Option<Result<serde_json::Value, CliError>> {
            if !Self::KEYS.contains(&key) {
                return None;
            }
            let config = self
                .config
                .get_or_init(|| crate::config::Config::from_configuration(configuration.clone()));
            Some(match config {
                Ok(config) => {
                    crate::model::design::design_json_key(config, &self.report, key, || {
                        self.lqof()
                    })?
                }
                Err(e) => Err(e.clone()),
            })
        }
    }

    /// The error `design` prints for `e`, for the study of `configuration`.
    pub fn design_error(configuration: suspension::Configuration, e: &DesignError) -> CliError {
        match crate::config::Config::from_configuration(configuration) {
            Ok(config) => crate::error::design_error(&config, e),
            Err(refused) => refused,
        }
    }

    /// The document of `design --json` for a quarter-car configuration, `None` for a half
    /// or full car (whose document only the command builds).
    pub fn design(
        configuration: suspension::Configuration,
    ) -> Option<Result<serde_json::Value, CliError>> {
        let computed = Design::compute(&configuration.study)?;
        Some(match computed {
            Ok(d) => d.document(configuration),
            Err(e) => Err(design_error(configuration, &e)),
        })
    }
}

/// `suspension report` without a command line (for the Python package): the page of a
/// [`suspension::Configuration`] written to a directory, and what was written.
pub mod report {
    pub use crate::commands::report::{Finding, Written};
    use crate::error::CliError;

    /// Write the report of `configuration` to `out` (a directory, made if missing; `-`:
    /// the page returned as [`Written::html`]) on `threads` threads (`None`: every
    /// core); `single_file`: the data inside the page, no `out/data/`. The page is the
    /// one `suspension report` writes for the same configuration (its provenance section
    /// shows `command`). No progress is printed.
    ///
    /// # Errors
    /// The command's errors: a directory that cannot be written (naming the path), a
    /// configuration the CLI refuses, a section that failed.
    pub fn write(
        configuration: suspension::Configuration,
        out: &std::path::Path,
        threads: Option<u32>,
        single_file: bool,
        command: String,
    ) -> Result<Written, CliError> {
        let started = std::time::Instant::now();
        let config = crate::config::Config::from_configuration(configuration)?;
        crate::commands::report::write_report(
            &config,
            out,
            crate::flags::threads(threads),
            single_file,
            command,
            started,
            false,
        )
    }
}

/// Run the parsed command line and return the text to print on standard output.
pub fn run(cli: &Cli) -> Result<String, CliError> {
    match &cli.command {
        Command::Design(args) => commands::design::run(args),
        Command::Freq(args) => commands::freq::run(args),
        Command::Step(args) => commands::step::run(args),
        Command::Compare(args) => commands::compare::run(args),
        Command::Road(args) => commands::road::run(args),
        Command::Simulate(args) => commands::simulate::run(args),
        Command::Sweep(args) => commands::sweep::run(args),
        Command::Batch(args) => commands::batch::run(args),
        Command::ForceLoop(args) => commands::force_loop::run(args),
        Command::Margins(args) => commands::margins::run(args),
        Command::Benchmark(args) => commands::benchmark::run(args),
        Command::SizeValve(args) => commands::size_valve::run(args),
        Command::Fit(args) => commands::fit::run(args),
        Command::Report(args) => commands::report::run(args),
        Command::Synthesize(args) => commands::synthesize::run(args),
        Command::Riccati(args) => commands::riccati::run(args),
        Command::Sampled(args) => commands::sampled::run(args),
        Command::Preview(args) => commands::preview::run(args),
        Command::Config(args) => commands::config::run(args),
        Command::Schema(args) => commands::schema::run(args),
        Command::Completions(args) => commands::completions::run(args),
        Command::Man(args) => commands::man::run(args),
    }
}
