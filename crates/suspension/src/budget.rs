//! One budget for the work a run will do, estimated and checked before the run starts.
//!
//! A run's cost is estimated up front ([`Estimate`]): the samples it holds in memory, the
//! samples it streams (to a caller's sink, e.g. a CSV file), its integration steps, the
//! order of the largest dense matrix it factorises (O(n³) time, O(n²) memory), the number
//! of independent runs (starts × points) and its estimated peak memory in bytes. A
//! [`Budget`] holds the limit of each; [`Budget::check`] compares, and a quantity over its
//! limit is a [`BudgetError`] naming the estimate and the limit with their unit.
//!
//! Two budgets exist. [`Budget::DEFAULT`] keeps every run within about 1 GiB of data and a
//! few minutes of work on one core. [`Budget::LARGE`] (the CLI's `--allow-large`) raises
//! every limit, but it is itself a hard cap: it is never exceeded, so no input can make a
//! size computation overflow `usize`, an allocation request exceed what a 64-bit process
//! can address, or a run go on without end. The caps that guard single allocations in the
//! modules ([`crate::analysis::time::MAX_SAMPLES`],
//! [`crate::analysis::hydraulic_runs::MAX_RUN_SAMPLES`], [`crate::road::MAX_SAMPLES`],
//! [`crate::analysis::frequency::MAX_GRID_POINTS`], [`crate::ode::MAX_FIXED_STEPS`]) are
//! defined from these limits.
//!
//! Estimates are upper bounds where the cost is known in advance (fixed steps, samples,
//! matrix order). For adaptive and implicit integrators the number of steps depends on
//! the solution; their estimate is the larger of one step per output sample and the
//! duration over the step-size bound that applies (an explicit method's stability
//! limit), and the run itself is stopped at the step limit as well, so it stays bounded
//! even where the estimate is low.
//!
//! ```
//! use suspension::budget::{Budget, Estimate, Quantity};
//!
//! // 49 s at 1 µs held in memory: 49 million samples of 10 values, 3.9 GB.
//! let estimate = Estimate::in_memory_series("the step response", 49e6 + 1.0, 10);
//! let e = Budget::DEFAULT.check(&estimate).unwrap_err();
//! assert_eq!(e.quantity, Quantity::MemoryBytes);
//! assert!(e.estimate > 3.9e9 && e.limit == Budget::DEFAULT.memory_bytes as f64);
//! // Within the large budget, refused by the default one: `raisable` says so.
//! assert!(e.raisable);
//! assert!(Budget::LARGE.check(&estimate).is_ok());
//! ```

/// Bytes of one stored `f64` value.
pub const BYTES_PER_VALUE: f64 = 8.0;

/// One of the quantities a budget bounds, with its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Samples of a series held in memory (samples).
    SamplesInMemory,
    /// Samples of a series streamed to the caller, or of all its series together (samples).
    StreamedSamples,
    /// Integration or recurrence steps (steps).
    Steps,
    /// Order of a dense matrix factorised in O(n³) (rows).
    MatrixOrder,
    /// Independent runs: starts × points, points of a sweep (runs).
    Runs,
    /// Estimated peak memory of the data held (bytes).
    MemoryBytes,
}

impl Quantity {
    /// The unit the quantity is counted in.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::SamplesInMemory | Quantity::StreamedSamples => "samples",
            Quantity::Steps => "steps",
            Quantity::MatrixOrder => "rows",
            Quantity::Runs => "runs",
            Quantity::MemoryBytes => "bytes",
        }
    }

    /// What is counted, in words.
    pub fn description(self) -> &'static str {
        match self {
            Quantity::SamplesInMemory => "samples held in memory",
            Quantity::StreamedSamples => "samples streamed",
            Quantity::Steps => "integration steps",
            Quantity::MatrixOrder => "matrix order",
            Quantity::Runs => "independent runs",
            Quantity::MemoryBytes => "estimated memory",
        }
    }
}

/// The limits of a run's work (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    /// Largest number of samples of all series held in memory at once (samples).
    pub samples_in_memory: u64,
    /// Largest number of samples streamed by one command (samples).
    pub streamed_samples: u64,
    /// Largest number of integration or recurrence steps of one command (steps).
    pub steps: u64,
    /// Largest order of a dense matrix factorised in O(n³) (rows).
    pub matrix_order: u64,
    /// Largest number of independent runs of one command (runs).
    pub runs: u64,
    /// Largest estimated peak memory of the data a run holds (bytes).
    pub memory_bytes: u64,
}

impl Budget {
    /// The default budget: about 1 GiB of data, at most 2·10⁸ streamed samples or steps
    /// (a couple of minutes of exact discretisation with CSV output, 10 to 20 minutes of
    /// hydraulic RK4), matrices up to 1000 × 1000 (seconds), 10⁵ runs.
    pub const DEFAULT: Budget = Budget {
        samples_in_memory: 100_000_000,
        streamed_samples: 200_000_000,
        steps: 200_000_000,
        matrix_order: 1_000,
        runs: 100_000,
        memory_bytes: 1 << 30,
    };

    /// The large budget (`--allow-large`): 16 GiB of data, 10¹⁰ streamed samples or
    /// steps, matrices up to 5000 × 5000, 10⁷ runs. It is a hard cap: no option raises
    /// it, so every size computation stays far from `usize` overflow and every run
    /// ends.
    pub const LARGE: Budget = Budget {
        samples_in_memory: 2_000_000_000,
        streamed_samples: 10_000_000_000,
        steps: 10_000_000_000,
        matrix_order: 5_000,
        runs: 10_000_000,
        memory_bytes: 16 << 30,
    };

    /// [`Budget::LARGE`] when `allow_large`, else [`Budget::DEFAULT`].
    pub const fn new(allow_large: bool) -> Budget {
        if allow_large {
            Budget::LARGE
        } else {
            Budget::DEFAULT
        }
    }

    /// The limit of `quantity` (in its unit).
    pub fn limit(&self, quantity: Quantity) -> u64 {
        match quantity {
            Quantity::SamplesInMemory => self.samples_in_memory,
            Quantity::StreamedSamples => self.streamed_samples,
            Quantity::Steps => self.steps,
            Quantity::MatrixOrder => self.matrix_order,
            Quantity::Runs => self.runs,
            Quantity::MemoryBytes => self.memory_bytes,
        }
    }

    /// Ok when every quantity of `estimate` is within its limit; otherwise the first one
    /// over it (in the order of [`Estimate::quantities`]). A non-finite estimate is over.
    pub fn check(&self, estimate: &Estimate) -> Result<(), BudgetError> {
        for (quantity, value) in estimate.quantities() {
            let limit = self.limit(quantity) as f64;
            if !(value <= limit) {
                return Err(BudgetError {
                    what: estimate.what.clone(),
                    quantity,
                    estimate: value,
                    limit,
                    raisable: value <= Budget::LARGE.limit(quantity) as f64
                        && limit < Budget::LARGE.limit(quantity) as f64,
                });
            }
        }
        Ok(())
    }
}

impl Default for Budget {
    fn default() -> Self {
        Budget::DEFAULT
    }
}

/// The estimated cost of a run (all counts as `f64`, so that an estimate from any input
/// is computed without overflow; an unknown part is 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// What is estimated, e.g. "the step response" (for the message).
    pub what: String,
    /// Samples of all series held in memory at once (samples).
    pub samples_in_memory: f64,
    /// Samples streamed to the caller (samples).
    pub streamed_samples: f64,
    /// Integration or recurrence steps (steps).
    pub steps: f64,
    /// Order of the largest dense matrix factorised (rows).
    pub matrix_order: f64,
    /// Independent runs (runs).
    pub runs: f64,
    /// Estimated peak memory of the data held (bytes).
    pub memory_bytes: f64,
}

impl Estimate {
    /// An estimate of nothing (every count 0) for `what`.
    pub fn new(what: impl Into<String>) -> Estimate {
        Estimate {
            what: what.into(),
            samples_in_memory: 0.0,
            streamed_samples: 0.0,
            steps: 0.0,
            matrix_order: 0.0,
            runs: 0.0,
            memory_bytes: 0.0,
        }
    }

    /// A series of `samples` samples of `values_per_sample` `f64` values each, held in
    /// memory, computed in `samples − 1` steps.
    pub fn in_memory_series(
        what: impl Into<String>,
        samples: f64,
        values_per_sample: usize,
    ) -> Self {
        let mut e = Estimate::new(what);
        e.add_in_memory(samples, values_per_sample);
        e.steps = (samples - 1.0).max(0.0);
        e
    }

    /// A series of `samples` samples streamed to the caller (nothing held per sample),
    /// computed in `samples − 1` steps.
    pub fn streamed_series(what: impl Into<String>, samples: f64) -> Self {
        let mut e = Estimate::new(what);
        e.streamed_samples = samples;
        e.steps = (samples - 1.0).max(0.0);
        e
    }

    /// Add `samples` samples of `values_per_sample` values held in memory.
    pub fn add_in_memory(&mut self, samples: f64, values_per_sample: usize) {
        self.samples_in_memory += samples;
        self.memory_bytes += samples * values_per_sample as f64 * BYTES_PER_VALUE;
    }

    /// Add `bytes` of other data held in memory (e.g. text built from the samples).
    pub fn add_bytes(&mut self, bytes: f64) {
        self.memory_bytes += bytes;
    }

    /// A dense `n × n` problem: its order, and `matrices` matrices of `n²` values.
    pub fn dense(what: impl Into<String>, n: f64, matrices: f64) -> Self {
        let mut e = Estimate::new(what);
        e.matrix_order = n;
        e.memory_bytes = matrices * n * n * BYTES_PER_VALUE;
        e
    }

    /// The sum of two estimates of parts of one command (counts add; the matrix order is
    /// the larger), named after `self`.
    pub fn and(mut self, other: &Estimate) -> Self {
        self.samples_in_memory += other.samples_in_memory;
        self.streamed_samples += other.streamed_samples;
        self.steps += other.steps;
        self.matrix_order = self.matrix_order.max(other.matrix_order);
        self.runs += other.runs;
        self.memory_bytes += other.memory_bytes;
        self
    }

    /// Every quantity with its estimate, in the order [`Budget::check`] tests them.
    pub fn quantities(&self) -> [(Quantity, f64); 6] {
        [
            (Quantity::MemoryBytes, self.memory_bytes),
            (Quantity::SamplesInMemory, self.samples_in_memory),
            (Quantity::StreamedSamples, self.streamed_samples),
            (Quantity::Steps, self.steps),
            (Quantity::MatrixOrder, self.matrix_order),
            (Quantity::Runs, self.runs),
        ]
    }
}

/// A run over its budget, refused before it starts.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{what} needs about {} {} ({}), more than the limit of {} {}",
    short(*estimate),
    quantity.unit(),
    quantity.description(),
    short(*limit),
    quantity.unit()
)]
pub struct BudgetError {
    /// What was estimated.
    pub what: String,
    /// The quantity over its limit.
    pub quantity: Quantity,
    /// Its estimate (unit: [`Quantity::unit`]).
    pub estimate: f64,
    /// Its limit (unit: [`Quantity::unit`]).
    pub limit: f64,
    /// True when [`Budget::LARGE`] would allow it (the CLI's `--allow-large`).
    pub raisable: bool,
}

/// A count for a message: exact below 10⁶, else three significant digits (`4.9e7`).
fn short(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v.abs() < 1e6 {
        return format!("{}", v.round());
    }
    let s = format!("{v:.2e}");
    // 4.90e7 → 4.9e7, 1.00e9 → 1e9.
    match s.split_once('e') {
        Some((m, e)) => {
            let m = m.trim_end_matches('0').trim_end_matches('.');
            format!("{m}e{e}")
        }
        None => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_ordered_and_large_is_a_hard_cap() {
        for (q, _) in Estimate::new("x").quantities() {
            assert!(Budget::DEFAULT.limit(q) <= Budget::LARGE.limit(q), "{q:?}");
        }
        // The hard caps keep every size far from usize overflow on 64-bit targets: the
        // largest in-memory series of 17 values per sample is well inside isize::MAX bytes.
        let bytes = Budget::LARGE.samples_in_memory as f64 * 17.0 * BYTES_PER_VALUE;
        assert!(bytes < isize::MAX as f64);
    }

    #[test]
    fn over_the_limit_names_estimate_limit_and_unit() {
        let e = Estimate::streamed_series("the step response", 3e10);
        let err = Budget::LARGE.check(&e).unwrap_err();
        assert_eq!(err.quantity, Quantity::StreamedSamples);
        assert!(!err.raisable);
        let text = err.to_string();
        assert!(text.contains("3e10 samples"), "{text}");
        assert!(text.contains("limit of 1e10 samples"), "{text}");
        // A NaN estimate is never within a limit.
        let mut nan = Estimate::new("x");
        nan.steps = f64::NAN;
        assert!(Budget::LARGE.check(&nan).is_err());
        assert_eq!(short(1234.0), "1234");
        assert_eq!(short(4.9e7), "4.9e7");
        assert_eq!(short(3.92e9), "3.92e9");
    }

    #[test]
    fn estimates_add() {
        let a = Estimate::in_memory_series("a", 1001.0, 10);
        let b = Estimate::dense("b", 50.0, 4.0);
        let c = a.clone().and(&b);
        assert_eq!(c.steps, 1000.0);
        assert_eq!(c.matrix_order, 50.0);
        assert_eq!(c.memory_bytes, 1001.0 * 80.0 + 4.0 * 2500.0 * 8.0);
        assert_eq!(c.what, "a");
    }
}
