//! Command-line arguments and their help texts.

use suspension::hydraulic::HydraulicModel;

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use suspension::analysis::compare::SimulationSettings;
use suspension::analysis::hydraulic_runs::RunSettings;
use suspension::riccati::CareOptions;

/// The library's simulation defaults of `compare`.
const SIMULATION: SimulationSettings = SimulationSettings::DEFAULT;

/// The library's defaults of the hydraulic runs.
const RUN: RunSettings = RunSettings::DEFAULT;

const ABOUT: &str = "Active vehicle suspension with hydraulic control: LQR designs of the \
quarter car, their frequency and step responses, ride comparisons on ISO 8608 roads, and a \
Riccati (CARE) solver";

const LONG_ABOUT: &str = "\
Active vehicle suspension with hydraulic control: the LQR designs of the quarter car of the
thesis \"A model analysis of an active vehicle suspension system using hydraulic control\",
their analysis beside passive, skyhook, groundhook, hybrid and semi-active baselines, and a
continuous-time algebraic Riccati equation (CARE) solver with accuracy diagnostics.

  report       the whole analysis in one self-contained HTML page (start here)
  design       the LQR designs (gains, poles, performance index) beside the thesis's values
  freq         frequency responses 20 log10 |Y/X0| (dB) to the road, with the invariant
               points; --actuator hydraulic through the nonlinear actuator model
  step         responses to a road step: time series and step characteristics
  compare      RMS ride metrics of every controller on an ISO 8608 random road
  road         a seeded ISO 8608 road profile as a time series, and its spectrum
  riccati      solve any CARE given as JSON
  sampled      the LQR run at sample rates with a computation delay: emulation against
               the discrete (DARE) design, poles, stability and cost
  preview      the LQ preview law (road known T_p ahead): cost and ride metrics against
               the preview time, and where the benefit saturates
  simulate     one run of a controller through the hydraulic actuator (or an ideal one):
               the thesis's step test, a road step, a sine or an ISO road
  sweep        repeat a hydraulic run for several values of any configuration key
  batch        one job (freq, freq:hydraulic, step, compare) per run over a grid or a
               seeded sample of key values, one JSON line per run, sharded with --shard
  margins      gain, phase and disk margins of every linear law at the force input,
               the LQG law (Kalman filter from the sensors) among them
  benchmark    every controller ranked on the same roads: comfort, road holding, margins,
               robustness over payload and stiffness, sensors; a Pareto plot
  force-loop   the linearised force loop: flow gain, equivalent damping, lock-up
  size-valve   the servo valve the actuator needs (no lock-up, bandwidth, flow), checked
               by simulation on the 1–15 Hz sweep
  fit          estimate parameters from a measured frequency response or step test, with
               standard errors and identifiability warnings
  synthesize   synthetic measured data from the hydraulic model, in the format fit reads
  config       the effective configuration, or the list of keys with their units
  schema       the JSON Schema of a command's --json document
  completions  a completion script for bash, zsh, fish, elvish or powershell
  man          the manual page (roff), or one page per command with --out DIR

Every quantity is SI: masses in kg, stiffnesses in N/m, forces in N, poles in rad/s,
frequencies in Hz, speeds in m/s.

Configuration (report, design, freq, step, compare, simulate, sweep, batch, margins,
benchmark, preview, force-loop, size-valve, fit, synthesize, sampled, config): the preset
`thesis-rig` (the thesis's quarter car) sets every key, or `--preset passenger-car` (a full car); a TOML file
given with --config overrides it key by key; each --set KEY=VALUE overrides both, in order.
The key vehicle.model (quarter, half, full) chooses the vehicle: report, design, freq,
step, compare, simulate, size-valve and config work on the half and full car too; sweep,
margins, force-loop, fit, synthesize and sampled take the quarter car of the vehicle.*
keys (for passenger-car, its front-left corner); batch runs the quarter car only.
`suspension config --list` lists every key with its unit.

Exit status: 0 success, 2 bad input (unknown key, command-line value out of range, unknown
controller or road class, unreadable or malformed file, unwritable output file, a Riccati
equation without a stabilising solution, an RK4 step beyond the stability limit without
--force, a hydraulic run that leaves the model's range), 3 a fit that did not converge
(fit only: its result is still printed, with a warning), 1 internal failure, 130
interrupted (the partly written output files are removed).";

const MAIN_EXAMPLES: &str = "\
Examples:
  suspension design                          the thesis rig's designs, as a table
  suspension design --set weights.r=1e-7     a softer control weight
  suspension design --json > design.json     every number, for other programs
  suspension freq --controller optimal,passive --plot bode.svg
                                             magnitude plots, invariant points marked
  suspension step --controller optimal --csv step.csv
                                             the response to a 10 mm road step
  suspension compare --road C --speed 20     ride metrics of every controller
  suspension road --class C --speed 20 --duration 60 --csv road.csv
                                             a random ISO 8608 class C road
  suspension simulate --input step:thesis --plot step.svg
                                             the thesis's step test through the actuator
  suspension freq --actuator hydraulic --plot hyd.svg
                                             the nonlinear frequency response (lock-up)
  suspension sweep --vary hydraulic.flow_coefficient=3e-5,1.5e-4,1.5e-3
                                             the servo-gain study of thesis Fig 5.12/5.13
  suspension force-loop                      why the rig locks up, and the gain that cures it
  suspension size-valve                      the valve that cures it, checked by simulation
  suspension riccati --input care.json       solve Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0
  suspension sampled --rates 1000,200,50 --delays 0,0.001
                                             the LQR sampled: stability and cost
  suspension config --list                   every configuration key with its unit
  suspension design --preset passenger-car   the full car's centralised LQR and every law
  suspension freq --preset passenger-car --input anti-phase --speed 20
                                             roll and warp responses of the full car";

/// The command line.
#[derive(Debug, Parser)]
#[command(
    name = "suspension",
    version,
    about = ABOUT,
    long_about = LONG_ABOUT,
    after_help = MAIN_EXAMPLES,
    propagate_version = true,
    arg_required_else_help = true
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The whole analysis of the configured suspension in one self-contained HTML page:
    /// the thesis reproduced and corrected (start here).
    #[command(long_about = REPORT_LONG_ABOUT, after_help = REPORT_EXAMPLES)]
    Report(ReportArgs),

    /// Compute the LQR designs of the quarter car (standard, sub-optimal, five-signal,
    /// frequency-shaped) beside the thesis's printed values.
    #[command(long_about = DESIGN_LONG_ABOUT, after_help = DESIGN_EXAMPLES)]
    Design(DesignArgs),

    /// Frequency responses of the closed loops to the road displacement (dB, degrees),
    /// with the invariant points.
    #[command(long_about = FREQ_LONG_ABOUT, after_help = FREQ_EXAMPLES)]
    Freq(FreqArgs),

    /// Responses to a road step: step characteristics, time series, plots.
    #[command(long_about = STEP_LONG_ABOUT, after_help = STEP_EXAMPLES)]
    Step(StepArgs),

    /// RMS ride metrics of several controllers on one ISO 8608 random road.
    #[command(long_about = COMPARE_LONG_ABOUT, after_help = COMPARE_EXAMPLES)]
    Compare(CompareArgs),

    /// A seeded ISO 8608 random road profile as a time series, and its spectrum.
    #[command(long_about = ROAD_LONG_ABOUT, after_help = ROAD_EXAMPLES)]
    Road(RoadArgs),

    /// Solve a continuous-time algebraic Riccati equation given as JSON.
    #[command(long_about = RICCATI_LONG_ABOUT, after_help = RICCATI_EXAMPLES)]
    Riccati(RiccatiArgs),

    /// The standard LQR as a sampled controller: stability and performance against the
    /// sample rate and the computation delay (emulation and the DARE design).
    #[command(long_about = SAMPLED_LONG_ABOUT, after_help = SAMPLED_EXAMPLES)]
    Sampled(SampledArgs),

    /// The optimal LQ preview law: its cost and ride metrics against the preview time
    /// (the road known T_p ahead of the wheel), and where the benefit saturates.
    #[command(long_about = PREVIEW_LONG_ABOUT, after_help = PREVIEW_EXAMPLES)]
    Preview(PreviewArgs),

    /// One run of a controller through the hydraulic actuator model (or an ideal
    /// actuator): time series, peaks, the integrator used.
    #[command(long_about = SIMULATE_LONG_ABOUT, after_help = SIMULATE_EXAMPLES)]
    Simulate(SimulateArgs),

    /// Repeat a hydraulic frequency response or step run for several values of one
    /// configuration key.
    #[command(long_about = SWEEP_LONG_ABOUT, after_help = SWEEP_EXAMPLES)]
    Sweep(SweepArgs),

    /// A batch study: one job per run over a grid of key values or a seeded random
    /// sample, one JSON line per run, in shards that concatenate to the whole.
    #[command(long_about = BATCH_LONG_ABOUT, after_help = BATCH_EXAMPLES)]
    Batch(BatchArgs),

    /// Stability margins of every linear law at the force input: gain margins, phase
    /// margin, disk margin, with their frequencies; the LQG law with its Kalman filter.
    #[command(long_about = MARGINS_LONG_ABOUT, after_help = MARGINS_EXAMPLES)]
    Margins(MarginsArgs),

    /// Rank every controller on the same ISO 8608 roads: comfort, road holding, travel,
    /// force and power, stability margins, robustness over the payload and stiffness
    /// ranges, and the sensors each law needs; a Pareto plot of comfort against road
    /// holding.
    #[command(long_about = BENCHMARK_LONG_ABOUT, after_help = BENCHMARK_EXAMPLES)]
    Benchmark(BenchmarkArgs),

    /// The linearised force loop of the hydraulic actuator: flow gain, equivalent series
    /// damping against the body's critical damping, and the gain that avoids lock-up.
    #[command(name = "force-loop", long_about = FORCE_LOOP_LONG_ABOUT, after_help = FORCE_LOOP_EXAMPLES)]
    ForceLoop(ForceLoopArgs),

    /// Size the servo valve from the force-loop analysis: the flow gain that avoids
    /// lock-up and tracks the desired force, against the configured valve, with a
    /// simulated check on the 1–15 Hz sweep.
    #[command(name = "size-valve", long_about = SIZE_VALVE_LONG_ABOUT, after_help = SIZE_VALVE_EXAMPLES)]
    SizeValve(SizeValveArgs),

    /// Estimate configuration parameters (servo-valve gains, spool limit, leakage,
    /// masses, …) from a measured frequency response or step test, with standard errors,
    /// correlations and identifiability warnings.
    #[command(long_about = FIT_LONG_ABOUT, after_help = FIT_EXAMPLES)]
    Fit(FitArgs),

    /// Synthetic measured data (frequency response or step test) from the hydraulic
    /// model with known parameters and seeded noise, in the format `fit` reads.
    #[command(long_about = SYNTHESIZE_LONG_ABOUT, after_help = SYNTHESIZE_EXAMPLES)]
    Synthesize(SynthesizeArgs),

    /// Print the effective configuration as TOML, or list the keys with their units.
    #[command(long_about = CONFIG_LONG_ABOUT, after_help = CONFIG_EXAMPLES)]
    Config(ConfigCmdArgs),

    /// Print the JSON Schema of a command's --json document
    #[command(long_about = SCHEMA_LONG_ABOUT, after_help = SCHEMA_EXAMPLES)]
    Schema(SchemaArgs),

    /// Print a shell completion script (bash, zsh, fish, elvish, powershell) on standard
    /// output.
    #[command(long_about = COMPLETIONS_LONG_ABOUT, after_help = COMPLETIONS_EXAMPLES)]
    Completions(CompletionsArgs),

    /// Print the manual page (roff) on standard output, or write one page per command.
    #[command(long_about = MAN_LONG_ABOUT, after_help = MAN_EXAMPLES)]
    Man(ManArgs),
}

/// The scale of a plot's frequency axis (`--axis`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum AxisArg {
    /// Logarithmic when the grid is logarithmic (--log) or spans more than a decade
    /// (--to over --from above 10), else linear.
    #[default]
    Auto,
    /// Linear.
    Lin,
    /// Logarithmic: decades labelled, minor ticks at 2..9 (2 and 5 labelled on short
    /// ranges), as MATLAB's bode.
    Log,
}

impl AxisArg {
    /// Whether a plot of `grid` gets a logarithmic frequency axis.
    pub fn is_log(self, grid: &suspension::analysis::frequency::FrequencyGrid) -> bool {
        match self {
            Self::Lin => false,
            Self::Log => true,
            Self::Auto => {
                grid.spacing == suspension::analysis::frequency::Spacing::Logarithmic
                    || grid.to_hz > 10.0 * grid.from_hz
            }
        }
    }
}

/// Which actuator produces the controller's force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ActuatorArg {
    /// The force is exactly the law's (the linear closed loop, computed exactly).
    Ideal,
    /// The rig's electro-hydraulic actuator (the nonlinear model, integrated).
    Hydraulic,
}

impl ActuatorArg {
    /// The name used on the command line and in the output.
    pub fn name(self) -> &'static str {
        match self {
            ActuatorArg::Ideal => "ideal",
            ActuatorArg::Hydraulic => "hydraulic",
        }
    }
}

/// The integrator of the hydraulic model.
/// Which vehicle a command analyses (overrides the key `vehicle.model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VehicleArg {
    /// The thesis's quarter car (keys `vehicle.*`).
    Quarter,
    /// The pitch-plane half car.
    Half,
    /// The full car.
    Full,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Chosen from the model linearised at the start: stiff when the RK4 stability limit
    /// is below 0.2 ms, otherwise RK4 at 0.7 of the limit (adaptive when there is no limit).
    Auto,
    /// Classical fixed-step RK4 (as the thesis), step --step.
    Rk4,
    /// Dormand–Prince 5(4) with error control.
    Adaptive,
    /// RODAS4 (Rosenbrock) with the model's analytic Jacobian, for stiff runs.
    Stiff,
}

impl IntegratorArg {
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorArg::Auto => "auto",
            IntegratorArg::Rk4 => "rk4",
            IntegratorArg::Adaptive => "adaptive",
            IntegratorArg::Stiff => "stiff",
        }
    }
}

/// How the hydraulic model is integrated (simulate, freq --actuator hydraulic, sweep).
#[derive(Debug, Args, Clone)]
pub struct IntegratorArgs {
    /// Integrator of the hydraulic model [default: auto]: auto chooses from the model
    /// linearised at the start (stiff RODAS4 when the RK4 stability limit is below 0.2 ms,
    /// otherwise RK4 at 0.7 of the limit; adaptive Dormand–Prince when there is no limit).
    #[arg(long, value_enum, value_name = "KIND")]
    pub integrator: Option<IntegratorArg>,

    /// RK4 integration step (s, > 0); implies --integrator rk4. Without it RK4 takes half
    /// the linearised stability limit. A step beyond the limit is refused unless --force.
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub step: Option<f64>,

    /// Run an RK4 step beyond the linearised stability limit, with a warning, instead of
    /// refusing it (the spool clamp keeps such a run finite, but it is wrong).
    #[arg(long)]
    pub force: bool,

    /// Relative tolerance of the adaptive and stiff integrators, in (0, 1).
    #[arg(long, value_name = "REL", default_value_t = RUN.relative_tolerance,
          allow_hyphen_values = true)]
    pub tolerance: f64,
}

/// Where the configuration comes from: preset, file, overrides.
#[derive(Debug, Args, Clone)]
pub struct ConfigArgs {
    /// Base preset; it sets every key. Presets: thesis-rig (the thesis's quarter-car rig),
    /// passenger-car (a full car: vehicle.model = "full"; `suspension config --presets`).
    #[arg(long, value_name = "NAME", default_value = "thesis-rig")]
    pub preset: String,

    /// TOML file with sections [vehicle], [body], [geometry], [front], [rear], [weights],
    /// [sub_optimal], [frequency_shaped], [hydraulic], [baseline]; it overrides the preset
    /// key by key (keys it omits keep the preset's values).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,

    /// Override one key after the file, e.g. --set vehicle.axle_mass=12.5 or
    /// --set vehicle.model=half (SI units; repeatable; `suspension config --list` lists the
    /// keys).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

const DESIGN_LONG_ABOUT: &str = "\
Compute the LQR designs of the quarter car of the thesis (chapters 2 and 4.1) for the
effective configuration, and print them beside the values the thesis prints, with the
errata where the printed values are wrong.

  standard LQR       J = ∫ ( r u² + q1 (x1 − x0)² + q2 (x1 − x2)² ) dt, gain K (u = +K x̂,
                     x̂ = [x1 − x0, x2 − x0, x3, x4]; N/m, N/m, N·s/m, N·s/m), closed-loop
                     poles (rad/s), step performance index J = x̂(0)ᵀ P x̂(0) for
                     x̂(0) = [−1, −1, 0, 0] (no ½ factor)
  sub-optimal law    u = ks (x1 − x2) + kd (x3 − x4) + kv x4 + ka x2'' (no road signal):
                     ka (kg), kd, kv (N·s/m), its index and the increase over the optimum
  five-signal law    adds kb x1'': optimal without measuring the road
  frequency-shaped   PID filter (kd s² + kp s + ki)/s on x2 − x1: gain K (5 states),
                     physical-signal coefficients C, poles, index

Half and full car (vehicle.model = half or full, e.g. --preset passenger-car): the
centralised LQR of the whole vehicle (the same cost summed over the corners, one CARE),
its gain matrix with named rows (u_fl, ..) and columns (states), its form on the measured
deflections and velocities, and every law of the whole vehicle (centralised,
decentralised, sub-optimal, skyhook, modal-skyhook, passive): the signals it measures, its
slowest and fastest closed-loop mode (natural frequency in Hz, damping ratio), its
performance index J for a 1 m road step under every wheel and the increase over the
centralised LQR. --json: {\"model\", \"corners\", \"laws\": [{\"controller\", \"signals\",
\"closed_loop_poles\": [[re, im], ..], \"performance_index\", \"increase_percent\", \"note\"}],
\"centralised\": {\"states\", \"inputs\", \"state_gain\", \"measured\", \"measured_gain\",
\"riccati_relative_residual\", \"warp_sensitivity\"}}.

The configuration is validated before anything is computed; a value out of range stops
with exit status 2 and a message naming the key, the value and its unit.";

const DESIGN_EXAMPLES: &str = "\
Examples:
  suspension design
  suspension design --config my-car.toml --set weights.q1=20
  suspension design --json | jq .lqr.k
  suspension design --preset passenger-car
  suspension design --preset passenger-car --set vehicle.model=half --json";

/// Arguments of `suspension design`.
#[derive(Debug, Args)]
pub struct DesignArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Write one JSON object (SI units; floats as shortest round-trip decimals).
    #[arg(long)]
    pub json: bool,
}

const SAMPLED_LONG_ABOUT: &str = "\
Run the standard LQR of the quarter car as a discrete-time controller: the state is
sampled every h = 1/f_s seconds, the input is applied after a computation delay τ
(0 ≤ τ ≤ h) and held (zero-order hold). For every sample rate and delay, two laws on the
exact discrete equivalent of the plant and of the continuous cost:

  emulation   the continuous gain K applied at the samples (u[k] = K x̂[k])
  designed    the sampled LQR: the discrete Riccati equation (DARE) of the sampled plant
              with the sampled cost (Van Loan 1978), the law that minimises the continuous
              cost among ZOH inputs; with a delay its state is [x̂; u[k−1]] and its gain
              has a fifth entry on the previous input

Each row gives the spectral radius max|z| of the closed loop (< 1 stable) and the step
performance index J, the continuous cost ∫ ( r u² + q1 (x1 − x0)² + q2 (x1 − x2)² ) dt of
the sampled loop after a unit road step (exact, from a Stein equation; no ½ factor), with
its increase over the continuous LQR's J (%). With one rate and one delay the designed
gain and both laws' closed-loop poles follow, in z and as s = ln(z)/h (rad/s).

--json: {\"continuous_gain\", \"continuous_performance_index\", \"cases\": [{\"sample_rate_hz\",
\"sample_time_s\", \"delay_s\", \"emulation\", \"designed\": {\"gain\", \"poles\": [{\"z_re\",
\"z_im\", \"modulus\", \"s_re_rad_per_s\", \"s_im_rad_per_s\"}], \"spectral_radius\",
\"stable\", \"performance_index\", \"increase_percent\"}, \"dare\"}]}.

A rate that is not a finite number > 0 Hz, or a delay outside 0 s to 1/rate, stops with exit
status 2.";

const SAMPLED_EXAMPLES: &str = "\
Examples:
  suspension sampled
  suspension sampled --rates 1000 --delays 0.0005
  suspension sampled --rates 1000,500,200,100,50,20 --delays 0,0.001 --json";

/// Arguments of `suspension sampled`.
#[derive(Debug, Args)]
pub struct SampledArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Sample rates f_s (Hz), comma-separated.
    #[arg(long, value_name = "HZ,..", value_delimiter = ',',
          default_values_t = vec![1000.0, 500.0, 200.0, 100.0, 50.0, 20.0])]
    pub rates: Vec<f64>,

    /// Computation delays τ (s), comma-separated; each must be from 0 s to 1/rate for
    /// every rate.
    #[arg(long, value_name = "S,..", value_delimiter = ',', default_values_t = vec![0.0])]
    pub delays: Vec<f64>,

    /// Write one JSON object (SI units; floats as shortest round-trip decimals).
    #[arg(long)]
    pub json: bool,
}

const PREVIEW_LONG_ABOUT: &str = "\
The optimal LQ preview law of the quarter car (Tomizuka 1976; Hać 1992): a look-ahead
sensor sees the road velocity T_p seconds before the wheel, and the law

    u = K x − ∫_0^T_p k_p(τ) w(t + τ) dτ,    k_p(τ) = r⁻¹ Bᵀ e^{A_cᵀ τ} P G

adds to the standard LQR's feedback (same weights, same gain K) a feed-forward of the road
ahead, whose gain decays at the closed loop's slowest rate. On the design road
(estimation.road_psd at estimation.speed: a white road velocity of intensity q), for each
preview time of --times:

  J          the mean LQ cost E[q1 (x1 − x0)² + q2 (x1 − x2)² + r u²], exact
             (J(T_p) = q [Gᵀ P G − r⁻¹ Gᵀ P W(T_p) P G]; J(0) is the standard LQR's)
  realised   J of the loop the analyses use: the window realised by an all-pass Padé
             delay chain with step ≤ preview.step (it tends to J at second order)
  reduction  100 (J(0) − J) / J(0), and the part of the attainable J(0) − J(∞) reached
  ride       RMS body acceleration, Wk-weighted a_w, suspension travel, tyre deflection
             and actuator force of the realised loop (Lyapunov solves)

then J(∞), the preview time at which 95 % of J(0) − J(∞) is reached, and the slowest
closed-loop time constant 1/α that sets it. `--controller preview` in freq, step, compare
and margins uses T_p = preview.time.

--json: {\"road_psd_m3\", \"speed_m_per_s\", \"road_velocity_intensity_m2_per_s\",
\"cost_without_preview\", \"asymptotic_cost\", \"saturation_time_s\",
\"slowest_time_constant_s\", \"saturation_estimate_s\", \"points\": [{\"preview_time_s\",
\"chain_sections\", \"cost\", \"realised_cost\", \"cost_reduction_percent\",
\"benefit_fraction\", \"metrics\"}]}.

A preview time outside 0 s to 2 s, more than 64 times, or a time that would need more than
250 chain sections at preview.step stops with exit status 2.";

const PREVIEW_EXAMPLES: &str = "\
Examples:
  suspension preview
  suspension preview --times 0,0.05,0.1,0.2,0.5 --set preview.step=0.01
  suspension preview --json";

/// Arguments of `suspension preview`.
#[derive(Debug, Args)]
pub struct PreviewArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Preview times T_p (s), comma-separated, each from 0 to 2 s.
    #[arg(long, value_name = "S,..", value_delimiter = ',',
          default_values_t = vec![0.0, 0.01, 0.02, 0.05, 0.1, 0.2])]
    pub times: Vec<f64>,

    /// Write one JSON object (SI units; floats as shortest round-trip decimals).
    #[arg(long)]
    pub json: bool,
}

const RICCATI_LONG_ABOUT: &str = "\
Solve the continuous-time algebraic Riccati equation

    Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0

for the symmetric stabilising solution X (every eigenvalue of A − B K in the open left
half plane), with the gain K = R⁻¹ Bᵀ X of the optimal control u = −K x.

Input: a JSON object {\"a\": [[..]], \"b\": [[..]], \"q\": [[..]], \"r\": [[..]]} of row-major
nested arrays (a bare number is a 1×1 matrix): A n×n, B n×m, Q n×n symmetric, R m×m
symmetric positive definite. Output: X, K, the relative residual
‖Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q‖_F / ‖X‖_F, the symmetry error ‖X − Xᵀ‖_F / ‖X‖_F before
symmetrising, the closed-loop poles eig(A − B K) (rad/s), the iteration counts, and the
solver's wall time (the median over --repeat solves, s).

Methods: `direct` (balanced, scaled matrix-sign function with Newton refinement) and
`kleinman` (Kleinman's iteration as in thesis Appendix 3, from a stabilising gain; every
iterate's ‖K‖² and closed-loop poles are reported).

An equation without a stabilising solution, or data the solver cannot use, stops with exit
status 2 and one line saying why.";

const RICCATI_EXAMPLES: &str = "\
Examples:
  echo '{\"a\": 1, \"b\": 1, \"q\": 1, \"r\": 1}' | suspension riccati --input -
        (X = 1 + √2)
  suspension riccati --input care.json --json
  suspension riccati --input care.json --method kleinman --initial-gain k0.json
  suspension riccati --input care.json --method kleinman --absolute-tolerance 1e-3
        (the thesis's stopping test)
  suspension riccati --input care.json --repeat 101 --json | jq .solve_seconds";

/// Which algorithm solves the equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Balanced, scaled matrix-sign-function method with Newton refinement.
    Direct,
    /// Kleinman's iteration (thesis Appendix 3) from a stabilising gain.
    Kleinman,
}

impl Method {
    /// The name used on the command line and in the JSON output.
    pub fn name(self) -> &'static str {
        match self {
            Method::Direct => "direct",
            Method::Kleinman => "kleinman",
        }
    }
}

/// Arguments of `suspension riccati`.
#[derive(Debug, Args)]
pub struct RiccatiArgs {
    /// JSON file with the matrices, `-` for standard input:
    /// {"a": [[..]], "b": [[..]], "q": [[..]], "r": [[..]]}, row-major.
    #[arg(long, value_name = "FILE")]
    pub input: String,

    /// Algorithm.
    #[arg(long, value_enum, default_value_t = Method::Direct)]
    pub method: Method,

    /// Kleinman only: JSON file {"k": [[..]]} with a stabilising initial gain K0 (m × n,
    /// u = −K0 x); `-` for standard input. Without it the toolkit finds one.
    #[arg(long, value_name = "FILE")]
    pub initial_gain: Option<String>,

    /// Solve N times and report the median wall time of the solver (solve_seconds, s).
    #[arg(long, value_name = "N", default_value_t = 1,
          value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub repeat: u32,

    /// Write one JSON object instead of the readable report.
    #[arg(long)]
    pub json: bool,

    /// Direct only: skip the symplectic balancing and norm scaling of the Hamiltonian.
    #[arg(long)]
    pub no_balance: bool,

    /// Direct only: at most N Newton refinement steps after the sign iteration (0: none).
    #[arg(long, value_name = "N", default_value_t = CareOptions::default().max_refinement_steps)]
    pub max_refinement_steps: usize,

    /// Kleinman only: stop when the change of ‖K‖_F² between iterates is at most TOL
    /// times ‖K‖_F² (relative; default 1e-10).
    #[arg(long, value_name = "TOL", conflicts_with = "absolute_tolerance")]
    pub tolerance: Option<f64>,

    /// Kleinman only: stop when the change of ‖K‖_F² is at most TOL in the squared units
    /// of the gain, as the thesis's program does (it used 1e-3).
    #[arg(long, value_name = "TOL")]
    pub absolute_tolerance: Option<f64>,

    /// Kleinman only: at most N iterations.
    #[arg(long, value_name = "N", default_value_t = CareOptions::default().kleinman_max_iterations)]
    pub max_iterations: usize,

    /// Raise the work limits (samples held in memory, streamed samples, integration
    /// steps, matrix order, estimated memory) from the default budget to the large one;
    /// the large budget's limits still apply.
    #[arg(long)]
    pub allow_large: bool,
}

const CONFIG_LONG_ABOUT: &str = "\
Print the effective configuration (preset, then --config file, then --set overrides) as a
complete TOML file, every key commented with its unit, or list the keys.

A configuration file may set any subset of the keys; the others keep the preset's values.
Write one to start from with `suspension config > my.toml`.

The key vehicle.model chooses the vehicle: quarter (the thesis's quarter car, keys
vehicle.*), half or full (keys body.*, geometry.*, front.*, rear.*). A key of the other
vehicle is written commented out, and refused when given. --presets lists the presets
(thesis-rig: the quarter car; passenger-car: a full car); --list shows where each value of
the preset comes from.";

const CONFIG_EXAMPLES: &str = "\
Examples:
  suspension config > my.toml
  suspension config --config my.toml --set weights.r=1e-7
  suspension config --list
  suspension config --markdown           the key table of the user guide
  suspension config --presets            the presets and the vehicle each describes
  suspension config --preset passenger-car --list
  suspension config --list --json | jq '.keys[] | select(.section == \"hydraulic\")'";

/// Arguments of `suspension config`.
#[derive(Debug, Args)]
pub struct ConfigCmdArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// List every key with its unit, effective value, meaning and the preset's source.
    #[arg(long, conflicts_with = "markdown")]
    pub list: bool,

    /// List the presets and the vehicle each describes.
    #[arg(long, conflicts_with_all = ["markdown", "list", "json"])]
    pub presets: bool,

    /// Print the key table (unit, thesis-rig value, meaning, thesis source) as Markdown.
    #[arg(long)]
    pub markdown: bool,

    /// Print every key as JSON: name, unit, effective and preset value, where the value
    /// came from, meaning, thesis source and, for a choice, its names.
    #[arg(long, conflicts_with = "markdown")]
    pub json: bool,
}

// ------------------------------------------------------------------------------ freq

const FREQ_LONG_ABOUT: &str = "\
Frequency responses of the closed loops to the road displacement X0, for every output:
magnitude 20 log10 |Y/X0| (dB; thesis eq 5.1 for a linear system: peak-to-peak output over
peak-to-peak road) and phase arg(Y/X0) (degrees, in (−180, 180]). The responses are exact:
one complex solve of (jωI − A) Z = jω g X0 per frequency.

Outputs (column stems): body (x2, dB re 1 m/m), axle (x1, m/m), body_acceleration (x2'',
(m/s²)/m), travel (x1 − x2, m/m), tyre (x1 − x0, m/m), tyre_load_ratio (dynamic tyre load
over the static wheel load, 1/m), force (actuator force beyond the passive spring and
damper, N/m), relative_velocity (x4 − x3, (m/s)/m).

Invariant points: with any force acting only between the masses, M1 x1'' + M2 x2'' =
λ (x0 − x1), so every controller has |X2/X0| = M1/M2 and |X2''/X0| = λ/M2 at the wheel-hop
frequency sqrt(λ/M1), and |X1 − X2|/|X0| = (M1 + M2)/M2 at sqrt(λ/(M1 + M2)) (thesis
section 2.3.9). For the thesis rig: 8.188 Hz, −15.67 dB for the body. Each is printed with
the predicted and the computed value.

Controllers (linear only; the semi-active laws have no transfer function, use `step` or
`compare`): optimal, sub-optimal, five-signal, frequency-shaped, passive, skyhook,
groundhook, hybrid. Several, comma separated, are overlaid in the plot. Default: optimal
(ideal actuator), sub-optimal (hydraulic actuator, the law of the thesis's rig).

--actuator hydraulic: the same controllers through the rig's electro-hydraulic actuator
(thesis chapter 4.2, the nonlinear model). At each frequency the model runs on the road
x0 = X0 sin(2π f t) (X0 = road.amplitude, the thesis's 4.1 mm) to its periodic steady
state: with RK4 or RODAS4, Newton's method on the period map (shooting, the monodromy
matrix from the variational equations) finds the orbit in a few periods and its Floquet
multipliers say it attracts; otherwise, or where shooting gives up, the run integrates until the
cycle-to-cycle change of the peak-to-peak values, plus the change still to come, is below
1e-4 dB. The magnitudes are 20 log10 of the peak-to-peak body and axle
displacement over the road's (thesis eq 5.1). The frequencies run in parallel (--threads);
a progress bar goes to standard error when it is a terminal. Each row also has the
fraction of the last period with the spool command clamped (spool_saturated_fraction,
0–1), the peak spool position (m), the periods integrated, the integrator, the largest
Floquet multiplier's modulus (floquet_modulus, null without shooting), and the
ideal actuator's exact body and axle dB for comparison (ideal_body_db, ideal_axle_db).
The invariant points are those of the ideal (linear) responses. --plot overlays the
hydraulic and the ideal body and axle magnitudes, with the spool saturation below.
--json prints {\"controller\", \"actuator\": \"hydraulic\", \"road_amplitude_m\", \"points\":
[{\"freq_hz\", \"body_db\", \"axle_db\", \"spool_saturated_fraction\", \"peak_spool_m\",
\"periods\", \"integrator\", \"floquet_modulus\", \"ideal_body_db\", \"ideal_axle_db\"}],
\"ideal_invariant_points\"};
--csv has those columns.

Output: a table of the magnitudes over the whole grid, then the invariant points; --json
prints {\"controller\", \"points\": [{\"freq_hz\", \"body_db\", \"body_phase_deg\", ..}],
\"invariant_points\": [..]} for one controller and {\"responses\": [that, ..]} for several;
--csv writes one row per frequency (freq_hz, then <output>_db and <output>_phase_deg for
every output; with several controllers a leading `controller` column). --plot writes an
SVG of the body, axle, travel and tyre magnitudes with the invariant points marked and the
thesis's 1–15 Hz range shaded; with --phase each magnitude panel has its phase below it
(degrees, unwrapped along the grid: continuous where the grid resolves it, starting in
(−180, 180]), as in a Bode plot. The plot's frequency axis is logarithmic when the grid
is (--log) or spans more than a decade (--to/--from > 10, so also the default 1–15 Hz),
else linear; --axis lin|log chooses.

Half and full car (vehicle.model = half or full, e.g. --preset passenger-car): the exact
responses of every law of the whole vehicle (--controller, default all) to the road input
--input (in-phase, anti-phase, or one wheel) at --speed (the rear wheels' road delayed by
L/V; without it a rig), per metre of road at the front wheels, for the outputs --output.
--json prints {\"model\", \"input\", \"speed_m_per_s\", \"outputs\": [{\"key\", \"unit\",
\"per_road_unit\", \"description\"}], \"responses\": [{\"controller\", \"points\": [{\"freq_hz\",
\"<output>_db\", \"<output>_phase_deg\", ..}]}]}; --csv writes freq_hz, then <output>_db and
<output>_phase_deg, with a leading `controller` column for several laws; --plot one panel
per output (with --phase, its phase panel below each). --actuator hydraulic and the quarter car's controllers apply to the quarter
car only.";

const FREQ_EXAMPLES: &str = "\
Examples:
  suspension freq                                   optimal LQR, 1–15 Hz, 281 points
  suspension freq --controller optimal,passive,skyhook --plot bode.svg
  suspension freq --from 0.1 --to 100 --points 400 --log --phase --plot bode.svg
  suspension freq --from 0.1 --to 100 --points 400 --log --csv bode.csv
  suspension freq --json | jq '.invariant_points[0]'
  suspension freq --controller passive --set baseline.passive_damping=1500
  suspension freq --actuator hydraulic --points 15 --plot hydraulic.svg
                                                    the rig's lock-up near 3.3 Hz (Fig 5.2)
  suspension freq --actuator hydraulic --set hydraulic.flow_coefficient=1.5e-3 --json
  suspension freq --preset passenger-car --input anti-phase --output roll,travel_fl
  suspension freq --preset passenger-car --speed 20 --controller centralised,passive --plot car.svg";

/// Arguments of `suspension freq`.
#[derive(Debug, Args)]
pub struct FreqArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Controller(s), comma separated: optimal, sub-optimal, five-signal,
    /// frequency-shaped, passive, skyhook, groundhook, hybrid [default: optimal, or
    /// sub-optimal with --actuator hydraulic]. Half and full car: centralised,
    /// decentralised, sub-optimal, skyhook, modal-skyhook, passive, or all [default: all].
    #[arg(long, value_name = "NAME[,NAME..]")]
    pub controller: Option<String>,

    /// Half and full car only: the road input: in-phase (every wheel the same road),
    /// anti-phase (the right wheels the negative of the left ones; full car), or one
    /// wheel alone: fl, fr, rl, rr (half car: f, r) [default: in-phase].
    #[arg(long, value_name = "NAME")]
    pub input: Option<String>,

    /// Half and full car only: the driving speed (m/s, > 0); the rear wheels meet the
    /// front wheels' road L/V later. Without it the wheels move together (a rig).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    pub speed: Option<f64>,

    /// Half and full car only: the outputs, comma separated (heave, pitch, roll,
    /// heave_acceleration, pitch_acceleration, roll_acceleration, seat_acceleration, and
    /// per corner travel_fl, tyre_fl, tyre_load_ratio_fl, force_fl, extension_rate_fl, ..)
    /// [default: heave, pitch, roll, seat_acceleration, travel_fl, tyre_fl].
    #[arg(long, value_name = "KEY[,KEY..]")]
    pub output: Option<String>,

    /// The actuator: ideal (the exact linear responses) or hydraulic (the rig's nonlinear
    /// actuator model, simulated to the sinusoidal steady state).
    #[arg(long, value_enum, default_value_t = ActuatorArg::Ideal)]
    pub actuator: ActuatorArg,

    /// Hydraulic only: threads over the frequencies [default: the available parallelism].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub threads: Option<u32>,

    /// Hydraulic only: the integrator.
    #[command(flatten)]
    pub integrator: IntegratorArgs,

    /// First frequency of the grid (Hz, > 0).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub from: f64,

    /// Last frequency of the grid (Hz, > --from).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 15.0,
        allow_hyphen_values = true
    )]
    pub to: f64,

    /// Number of grid points, from 2 (the default 281 gives 0.05 Hz steps over 1–15 Hz).
    #[arg(long, value_name = "N", default_value_t = 281)]
    pub points: usize,

    /// Space the grid logarithmically (equal frequency ratios) instead of linearly.
    #[arg(long)]
    pub log: bool,

    /// The plot's frequency axis: auto (logarithmic when the grid is logarithmic or spans
    /// more than a decade, --to/--from > 10, else linear), lin or log. --log spaces the
    /// grid; a log axis over a linear grid samples the lowest decade sparsely.
    #[arg(long, value_enum, value_name = "SCALE", default_value_t = AxisArg::Auto)]
    pub axis: AxisArg,

    /// Write one JSON object instead of the table (SI units; shortest round-trip floats).
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,

    /// Write the responses as CSV to FILE (`-`: standard output), one row per frequency.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<String>,

    /// Write an SVG plot of the magnitudes (dB) against frequency (Hz) to FILE (`-`: standard
    /// output); FILE.png writes a PNG at twice the SVG's size, for slides.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,

    /// With --plot: a phase panel (degrees, unwrapped along the grid) under each
    /// magnitude panel, as in a Bode plot. Ideal actuator only (the hydraulic response is
    /// a peak-to-peak ratio, without phase).
    #[arg(long)]
    pub phase: bool,

    /// Raise the work limits (samples held in memory, streamed samples, integration
    /// steps, matrix order, estimated memory) from the default budget to the large one;
    /// the large budget's limits still apply.
    #[arg(long)]
    pub allow_large: bool,
}

// ------------------------------------------------------------------------------ step

const STEP_LONG_ABOUT: &str = "\
Responses of the closed loops to a road step of height --amplitude at t = 0, from rest:
every output sampled every --time-step for --duration, and the step characteristics of
each output: final value, peak value (largest magnitude) and its time, overshoot
100 (peak − final)/final (%), 10–90 % rise time, and the 2 % settling time (the last time
the output is outside ±2 % of the final value, or of the peak when the final value is 0).
Overshoot and rise time exist only for the outputs with a non-zero final value (body and
axle displacement, which end at the step height).

The linear laws are computed exactly (discretisation by the matrix exponential, so the
samples have no integration error). The semi-active laws (semi-active-skyhook: on–off;
semi-active-clipped) are simulated by classical RK4 with two steps per sample, the road
held at the step height; their `force` is the controllable damper's force.

Outputs (CSV columns): time_s, road_m, body_m (x2), axle_m (x1),
body_acceleration_m_per_s2 (x2''), travel_m (x1 − x2), tyre_m (x1 − x0), tyre_load_ratio
(dimensionless), force_n (actuator force beyond the passive spring and damper),
relative_velocity_m_per_s (x4 − x3); with several controllers a leading `controller`
column. --json prints the step characteristics ({\"controller\", \"amplitude_m\",
\"metrics\": [..]}, or {\"responses\": [..]} for several controllers). --plot writes an SVG
of the body and axle displacement, the suspension travel and the actuator force against
time (s).

Controllers: optimal, sub-optimal, five-signal, frequency-shaped, passive, skyhook,
groundhook, hybrid, semi-active-skyhook, semi-active-clipped; several, comma separated,
are overlaid in the plot.

Half and full car (vehicle.model = half or full, e.g. --preset passenger-car): the road
steps up by --amplitude under the front wheels at t = 0 and under the rear ones L/V later
(--speed; without it every wheel at once), or with the pattern of --input (in-phase,
anti-phase, one wheel); exact responses of every law (--controller, default all) for the
outputs --output. The text gives each output's final value, its peak and the peak's time,
and the 2 % settling time; --json prints {\"model\", \"input\", \"speed_m_per_s\",
\"amplitude_m\", \"responses\": [{\"controller\", \"metrics\": [{\"output\", \"unit\",
\"final_value\", \"peak_value\", \"peak_time_s\", \"settling_time_s\"}]}]}; --csv streams
time_s and the outputs with their units (a leading `controller` column for several laws).";

const STEP_EXAMPLES: &str = "\
Examples:
  suspension step                                  optimal LQR, 10 mm step, 3 s
  suspension step --controller optimal,passive,semi-active-skyhook --plot step.svg
  suspension step --amplitude 0.05 --duration 5 --csv step.csv
  suspension step --json | jq '.metrics[] | select(.output == \"body\")'
  suspension step --preset passenger-car --speed 10 --controller centralised,passive
  suspension step --preset passenger-car --input fl --output heave,roll,travel_fl --csv fl.csv";

/// Arguments of `suspension step`.
#[derive(Debug, Args)]
pub struct StepArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Controller(s), comma separated: optimal, sub-optimal, five-signal,
    /// frequency-shaped, passive, skyhook, groundhook, hybrid, semi-active-skyhook,
    /// semi-active-clipped [default: optimal]. Half and full car: centralised,
    /// decentralised, sub-optimal, skyhook, modal-skyhook, passive, or all [default: all].
    #[arg(long, value_name = "NAME[,NAME..]")]
    pub controller: Option<String>,

    /// Half and full car only: the road input: in-phase (every wheel the same road),
    /// anti-phase (the right wheels the negative of the left ones; full car), or one
    /// wheel alone: fl, fr, rl, rr (half car: f, r) [default: in-phase].
    #[arg(long, value_name = "NAME")]
    pub input: Option<String>,

    /// Half and full car only: the driving speed (m/s, > 0); the rear wheels meet the
    /// front wheels' road L/V later. Without it the wheels move together (a rig).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    pub speed: Option<f64>,

    /// Half and full car only: the outputs, comma separated (heave, pitch, roll,
    /// heave_acceleration, pitch_acceleration, roll_acceleration, seat_acceleration, and
    /// per corner travel_fl, tyre_fl, tyre_load_ratio_fl, force_fl, extension_rate_fl, ..)
    /// [default: heave, pitch, roll, seat_acceleration, travel_fl, tyre_fl].
    #[arg(long, value_name = "KEY[,KEY..]")]
    pub output: Option<String>,

    /// Height of the road step (m, finite, non-zero; negative steps down).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.01,
        allow_hyphen_values = true
    )]
    pub amplitude: f64,

    /// Length of the response (s, > 0).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 3.0,
        allow_hyphen_values = true
    )]
    pub duration: f64,

    /// Sample interval (s, > 0).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1e-3,
        allow_hyphen_values = true
    )]
    pub time_step: f64,

    /// Write the step characteristics as one JSON object instead of the table.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,

    /// Write the time series as CSV to FILE (`-`: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<String>,

    /// Write an SVG plot of the responses against time (s) to FILE (`-`: standard output);
    /// FILE.png writes a PNG at twice the SVG's size, for slides.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,

    /// Raise the work limits (samples held in memory, streamed samples, integration
    /// steps, matrix order, estimated memory) from the default budget to the large one;
    /// the large budget's limits still apply.
    #[arg(long)]
    pub allow_large: bool,
}

// --------------------------------------------------------------------------- compare

const COMPARE_LONG_ABOUT: &str = "\
Ride metrics of each controller on one ISO 8608 random road at one speed: RMS body
acceleration x2'' (m/s²), RMS ISO 2631-1 Wk-weighted body acceleration a_w (m/s²) and its
comfort reaction (ISO 2631-1 Annex C), RMS suspension travel x1 − x2 (m), RMS dynamic tyre
deflection x1 − x0 (m), RMS dynamic tyre load over the static wheel load
(dimensionless), RMS actuator force (N), mean actuator power E[F (x4 − x3)] (W; negative
when it dissipates), mean absolute power E|F (x4 − x3)| (W), and the vibration dose value
(m/s^1.75) of a simulated record.

The road of class C (A–H) has the displacement PSD Gd(n) = Gd(n0) (n/n0)⁻² with the class's
geometric mean Gd(n0) at n0 = 0.1 cycles/m; at the speed V its velocity is white with
two-sided intensity q = 2π² n0² Gd(n0) V (m²/s). Instead of a class, --psd gives Gd(n0)
(m³) and --theta the thesis's θ of S(Ω) = θ Ω⁻² (θ = n0² Gd(n0), m).

Method per row: `exact` for the linear laws (one Lyapunov equation for the stationary
covariance; no simulation, no randomness); `simulated` for the semi-active laws (and for
every law with --simulate-linear), on a seeded white-velocity road of the same q of
--duration seconds after a --warm-up, sampled every --time-step.

Controllers: optimal, sub-optimal, five-signal, frequency-shaped, passive, skyhook,
groundhook, hybrid, semi-active-skyhook, semi-active-clipped, or `all` (the default).";

const COMPARE_EXAMPLES: &str = "\
Examples:
  suspension compare                                  every controller, class C, 20 m/s
  suspension compare --road D --speed 25 --controllers optimal,passive,semi-active-skyhook
  suspension compare --json | jq '.rows[] | {controller, body_acceleration_rms}'
  suspension compare --simulate-linear --duration 600 --seed 7 --csv compare.csv";

/// Arguments of `suspension compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// ISO 8608 road class, A (very good) to H (very poor); its Gd(n0) is the class's
    /// geometric mean. Default C unless --psd or --theta is given.
    #[arg(long, value_name = "CLASS", conflicts_with_all = ["psd", "theta"])]
    pub road: Option<String>,

    /// Gd(n0), the displacement PSD at n0 = 0.1 cycles/m (m³, > 0), instead of a class.
    #[arg(
        long,
        value_name = "M3",
        allow_hyphen_values = true,
        conflicts_with = "theta"
    )]
    pub psd: Option<f64>,

    /// The thesis's road roughness θ of S(Ω) = θ Ω⁻² (one-sided, Ω in cycles/m; m,
    /// > 0): θ = n0² Gd(n0) (thesis section 2.2), instead of a class.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub theta: Option<f64>,

    /// Vehicle speed (m/s, > 0).
    #[arg(
        long,
        value_name = "M/S",
        default_value_t = 20.0,
        allow_hyphen_values = true
    )]
    pub speed: f64,

    /// The full car only: B, the distance between the left and right wheel tracks of the
    /// two-track road (m, > 0); default the mean of geometry.front_track and
    /// geometry.rear_track.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub track_width: Option<f64>,

    /// Controllers, comma separated, or `all`.
    #[arg(long, value_name = "NAME[,NAME..]", default_value = "all")]
    pub controllers: String,

    /// Length of a simulated record after the warm-up (s, > --warm-up).
    #[arg(long, value_name = "S", default_value_t = SIMULATION.duration_s,
          allow_hyphen_values = true)]
    pub duration: f64,

    /// Start transient of a simulation left out of the averages (s, ≥ 0).
    #[arg(long, value_name = "S", default_value_t = SIMULATION.warm_up_s,
          allow_hyphen_values = true)]
    pub warm_up: f64,

    /// Sample interval of a simulation (s, > 0).
    #[arg(long, value_name = "S", default_value_t = SIMULATION.time_step_s,
          allow_hyphen_values = true)]
    pub time_step: f64,

    /// Seed of the simulated road (the same seed gives the same road).
    #[arg(long, value_name = "N", default_value_t = SIMULATION.seed)]
    pub seed: u64,

    /// Simulate the linear laws too (gives their vibration dose value, and checks the
    /// exact values).
    #[arg(long)]
    pub simulate_linear: bool,

    /// Write one JSON object instead of the table.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,

    /// Write the rows as CSV to FILE (`-`: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<String>,

    /// Raise the work limits (the simulated record held in memory) from the default
    /// budget to the large one; the large budget's limits still apply.
    #[arg(long)]
    pub allow_large: bool,
}

// ------------------------------------------------------------------------------ road

const ROAD_LONG_ABOUT: &str = "\
A seeded random road profile of an ISO 8608 spectrum, as the wheel sees it at a constant
speed V: the one-sided displacement PSD Gd(n) = Gd(n0) (n/n0)⁻² (m³, n in cycles/m,
n0 = 0.1 cycles/m) with the class's geometric mean Gd(n0) (A 16e-6 m³, B 64e-6, C 256e-6,
… H 262144e-6) or the --psd given, sampled at t_k = k Δt for k = 0 … duration/Δt.

Methods:
  sines   sum of 2000 sinusoids over 0.01–10 cycles/m, logarithmically spaced, random
          phases (ISO 8608 annex); needs 10 V ≤ 1/(2 Δt)
  ifft    the same spectrum by one inverse FFT
  filter  the exact discrete first-order shaping filter (cut-off 0.01 cycles/m)
  white   the white road velocity of intensity q = 2π² n0² Gd(n0) V (a random walk), the
          input of `compare`

The same seed gives the same road. --csv writes time_s, distance_m (V t),
displacement_m, velocity_m_per_s; a summary (samples, RMS) goes to standard output unless
the CSV does (--json: the summary as JSON, `suspension schema road`). --plot writes the Welch PSD of the displacement (m²/Hz against Hz, log–log)
beside the ISO spectrum G(f) = Gd(f/V)/V and the band between the class limits.

Two tracks (--tracks 2 --track-width B): the left and right wheel tracks, B metres apart,
of one isotropic road surface (its roughness the same in every direction; Dodds & Robson
1973). Each track has the ISO spectrum, and their coherence is
  ρ(n) = 2^(1−ν)/Γ(ν) · x^ν K_ν(x),  x = 2π n B,  ν = w/2   (w = 2: ρ = x K₁(x)),
K_ν the modified Bessel function of the second kind: the tracks move together at long
wavelengths (ρ → 1 as n B → 0) and independently at short ones (w = 2: ρ = 0.77 at
n B = 0.1, 0.31 at n B = 0.3, 0.06 at n B = 0.6). Per frequency line the left track is the one-track road of the same
seed, and the right one ρ times it plus √(1 − ρ²) times a line of new phase. The CSV has
time_s, distance_m, left_m, right_m, left_velocity_m_per_s, right_velocity_m_per_s; the
summary compares the tracks' estimated coherence with ρ(n); the plot shows both PSDs and
the coherence.";

const ROAD_EXAMPLES: &str = "\
Examples:
  suspension road --class C --speed 20 --duration 60 --csv road.csv
  suspension road --class D --seed 7 --method filter --csv - | head
  suspension road --psd 1e-4 --speed 30 --plot road-psd.svg
  suspension road --class C --tracks 2 --track-width 1.5 --csv tracks.csv --plot tracks.svg";

/// How `suspension road` synthesises the profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RoadMethod {
    /// Sum of sinusoids with random phases.
    Sines,
    /// Exact first-order shaping filter.
    Filter,
    /// Inverse FFT of the spectrum.
    Ifft,
    /// White road velocity (a random walk in displacement).
    White,
}

impl RoadMethod {
    /// The name used on the command line and in the output.
    pub fn name(self) -> &'static str {
        match self {
            RoadMethod::Sines => "sines",
            RoadMethod::Filter => "filter",
            RoadMethod::Ifft => "ifft",
            RoadMethod::White => "white",
        }
    }
}

/// Arguments of `suspension road`.
#[derive(Debug, Args)]
pub struct RoadArgs {
    /// ISO 8608 road class, A (very good) to H (very poor); its Gd(n0) is the class's
    /// geometric mean. Default C unless --psd is given.
    #[arg(long, value_name = "CLASS", conflicts_with = "psd")]
    pub class: Option<String>,

    /// Gd(n0), the displacement PSD at n0 = 0.1 cycles/m (m³, > 0), instead of a class.
    #[arg(long, value_name = "M3", allow_hyphen_values = true)]
    pub psd: Option<f64>,

    /// Vehicle speed (m/s, > 0).
    #[arg(
        long,
        value_name = "M/S",
        default_value_t = 20.0,
        allow_hyphen_values = true
    )]
    pub speed: f64,

    /// Length of the profile (s, ≥ --time-step).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 60.0,
        allow_hyphen_values = true
    )]
    pub duration: f64,

    /// Sample interval (s, > 0).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1e-3,
        allow_hyphen_values = true
    )]
    pub time_step: f64,

    /// Seed of the random numbers.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,

    /// Synthesis method.
    #[arg(long, value_enum, default_value_t = RoadMethod::Sines)]
    pub method: RoadMethod,

    /// Write the profile as CSV to FILE (`-`: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<String>,

    /// Write an SVG plot of the profile's PSD against the ISO class to FILE (`-`: standard
    /// output); FILE.png writes a PNG at twice the SVG's size, for slides.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,

    /// Print the summary as JSON (the road, the sampling, each track's RMS values and,
    /// for two tracks, the coherence table); the profile itself goes to --csv FILE.
    #[arg(long)]
    pub json: bool,

    /// Number of wheel tracks: 1, or 2 for a left and a right track of one isotropic
    /// surface (needs --track-width; methods sines and ifft).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=2))]
    pub tracks: u8,

    /// Distance between the left and right wheel tracks (m, > 0), with --tracks 2.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub track_width: Option<f64>,

    /// Raise the work limits (samples held in memory, streamed samples, integration
    /// steps, matrix order, estimated memory) from the default budget to the large one;
    /// the large budget's limits still apply.
    #[arg(long)]
    pub allow_large: bool,
}

// -------------------------------------------------------------------------- simulate

const SIMULATE_LONG_ABOUT: &str = "\
One run of a controller through the rig's electro-hydraulic actuator (thesis chapter 4.2:
the nonlinear 8-state model with the options of the [hydraulic] keys), or through an ideal
actuator that delivers the law's force exactly (--actuator ideal: the linear closed loop,
computed exactly by the matrix exponential).

Inputs (--input):
  step:thesis       the thesis's step test (sections 4.2.2, 5.2): the axle held 10.6 mm up
                    and released at t = 0 on a flat road, the body at rest, the chamber
                    pressures balancing the body spring. --balanced also pre-loads the
                    position filter so that the valve error is zero at t = 0 (hydraulic).
  step:M            a road step of M metres at t = 0, from rest (e.g. step:0.01)
  sine:HZ           the road x0 = X0 sin(2π HZ t), X0 = road.amplitude (4.1 mm), from the
                    thesis's start (zero state, both chambers at initial_chamber_pressure)
  road:CLASS:SPEED  a seeded ISO 8608 road of class A–H at SPEED m/s (sum of sinusoids,
                    the `road` command's default; --seed), sampled every --output-step
  startup:V         the frequency-shaped law's start-up problem (thesis section 5.2;
                    hydraulic, frequency-shaped only): the rig at rest, the valve
                    connected at t = 0 to an integrator whose output Klc·K5·∫(x2 − x1) dt
                    has drifted to V volts while the valve was disconnected (a 1 mm zero
                    error integrated for 20 s gives 25 V; the rig's full spool is
                    Xmax/Kf = 10 V). Remedies: --set hydraulic.integrator_soft_start=T
                    (the integral gain ramps up over T s, the thesis's own proposal) and
                    --set hydraulic.integrator_anti_windup=Tt (back-calculation while the
                    spool command is clamped). The summary's 'peak spool command' is the
                    drive asked of the valve, before the clamp.

Defaults: --duration 3 s for a step, 5 s for a start-up, 5 periods for a sine, 10 s for a road; samples every
--output-step (1 ms). The integrator (--integrator) is chosen from the model linearised at
the start unless given: stiff (RODAS4 with the analytic Jacobian) when the RK4 stability
limit is below 0.2 ms (high servo gain), otherwise fixed-step RK4 at 0.7 of the limit
(adaptive Dormand–Prince 5(4) when the linearisation has no limit). --step S is the fixed
RK4 step (it implies --integrator rk4); a step beyond the limit stops with exit status 2
naming the limit, unless --force (then a warning). --tolerance is the relative tolerance
of the adaptive and stiff integrators.
The plan (integrator, reason, stability limit, fastest eigenvalue, stiffness ratio) is
printed, and is in the JSON.

Output: a summary (peak body and axle displacement, peak force, peak spool position, time
the spool command is clamped, the body's 2 % settling time, the pressure range). --csv
writes one row per sample: time_s, road_m, axle_m, body_m, axle_velocity_m_per_s,
body_velocity_m_per_s, force_n, and for the hydraulic actuator desired_force_n,
pressure_y_pa, pressure_z_pa, spool_m, flow_y_m3_per_s, flow_z_m3_per_s, hydraulic_power_w;
then body_acceleration_m_per_s2, travel_m (x1 − x2), tyre_m (x1 − x0). force_n is the
actuator's force between the masses (beyond the body springs). --json prints
{\"actuator\", \"controller\", \"input\", \"duration_s\", \"output_step_s\", \"samples\",
\"integrator\": {..}, \"summary\": {..}, \"series\": {\"time_s\": [..], \"road_m\": [..], ..}}.
--plot writes an SVG of the body and axle displacement and the force (and for the
hydraulic actuator the spool position and the chamber pressures) against time.

Controllers: optimal, sub-optimal (default, the thesis's rig law), five-signal,
frequency-shaped, passive, skyhook, groundhook, hybrid. The semi-active laws command a
damper, not this actuator.";

const SIMULATE_EXAMPLES: &str = "\
Examples:
  suspension simulate                                the thesis's step test, 3 s
  suspension simulate --input step:thesis --balanced --plot step.svg
  suspension simulate --actuator ideal --csv ideal.csv
  suspension simulate --input sine:3.3 --duration 4 --json | jq .summary
  suspension simulate --input road:C:20 --seed 7 --duration 10 --csv road-run.csv
  suspension simulate --set hydraulic.flow_coefficient=1.5e-3 --integrator stiff
  suspension simulate --integrator rk4 --step 2e-5";

/// Arguments of `suspension simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// The actuator: hydraulic (the rig's nonlinear model) or ideal (exact linear loop).
    #[arg(long, value_enum, default_value_t = ActuatorArg::Hydraulic)]
    pub actuator: ActuatorArg,

    /// The vehicle (overrides vehicle.model; default: the configuration's). Half and
    /// full: the hydraulic actuator at every corner.
    #[arg(long, value_enum)]
    pub vehicle: Option<VehicleArg>,

    /// Controller: optimal, sub-optimal, five-signal, frequency-shaped, passive,
    /// skyhook, groundhook, hybrid; half and full car: centralised, decentralised,
    /// sub-optimal, skyhook, modal-skyhook, passive.
    #[arg(long, value_name = "NAME", default_value = "sub-optimal")]
    pub controller: String,

    /// What drives the run: step:thesis, step:M (m), sine:HZ, road:CLASS:SPEED (m/s);
    /// half and full car: step:M[:SPEED] (rear wheels L/V later), bump:H:LENGTH:SPEED
    /// (1 − cos), road:CLASS:SPEED (one ISO 8608 track on both sides).
    #[arg(long, value_name = "FORM", default_value = "step:thesis")]
    pub input: String,

    /// Half and full car: the road from a CSV file with columns time_s, left_m,
    /// right_m (uniform time step = --output-step), driven at --speed.
    #[arg(long, value_name = "FILE")]
    pub road_csv: Option<PathBuf>,

    /// Half and full car with --road-csv: the speed that delays the rear wheels by
    /// L/V (m/s, > 0).
    #[arg(
        long,
        value_name = "M_PER_S",
        default_value_t = 20.0,
        allow_hyphen_values = true
    )]
    pub speed: f64,

    /// With step:thesis and the hydraulic actuator: pre-load the position filter so
    /// that the valve error is zero at t = 0.
    #[arg(long)]
    pub balanced: bool,

    /// Length of the run (s, > 0) [default: 3 for a step, 5 periods for a sine, 10 for
    /// a road].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub duration: Option<f64>,

    /// Sample interval of the output (and of a road:CLASS:SPEED profile) (s, > 0).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1e-3,
        allow_hyphen_values = true
    )]
    pub output_step: f64,

    /// Seed of the road:CLASS:SPEED profile (the same seed gives the same road).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,

    /// The integrator.
    #[command(flatten)]
    pub integrator: IntegratorArgs,

    /// Write one JSON object (the plan, the summary and every series).
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,

    /// Write the time series as CSV to FILE (`-`: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<String>,

    /// Write an SVG plot of the run against time (s) to FILE (`-`: standard output);
    /// FILE.png writes a PNG at twice the SVG's size, for slides.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,

    /// Raise the work limits (samples held in memory, streamed samples, integration
    /// steps, matrix order, estimated memory) from the default budget to the large one;
    /// the large budget's limits still apply.
    #[arg(long)]
    pub allow_large: bool,
}

// ----------------------------------------------------------------------------- sweep

const SWEEP_LONG_ABOUT: &str = "\
Repeat a run of the hydraulic actuator model for several values of one configuration key
(any key of `suspension config --list`: a number, or a choice by name), everything else as
configured: the servo-gain study of thesis Figures 5.12/5.13 (--vary
hydraulic.flow_coefficient=...) or any other parameter. Each value is validated with the
rest of the configuration; a value that is not accepted stops the sweep with exit status
2 naming it.

Runs:
  --freq (default)  the nonlinear frequency response over --from/--to/--points/--log
                    (default 1–15 Hz, 15 points), as `freq --actuator hydraulic`; the
                    frequencies run in parallel (--threads)
  --input FORM      a time run as `simulate --input FORM` (step:thesis, step:M, sine:HZ,
                    road:CLASS:SPEED) and its summary

Output: a table (frequency rows × one column of body dB and one of axle dB per value, or
one row of step characteristics per value); --json prints an array with one object per
value ({\"key\", \"value\", \"controller\", \"points\": [..]} like `freq --actuator hydraulic`,
or {\"key\", \"value\", \"controller\", \"integrator\", \"summary\"} for a time run). --plot
overlays the values: body and axle dB against frequency (with the ideal actuator of the
configuration as given, dashed), or body and axle displacement, force and spool position
against time. The frequency axis is logarithmic when the grid is (--log) or spans more
than a decade (--to/--from > 10), else linear; --axis lin|log chooses. A panel with
nothing to show (a spool that never saturates) is left out, and the notes say so.";

const SWEEP_EXAMPLES: &str = "\
Examples:
  suspension sweep --vary hydraulic.flow_coefficient=3e-5,6e-5,1.5e-4,1.5e-3 --plot fig512.svg
  suspension sweep --vary hydraulic.spool_gain=1e-4,5e-4 --from 1 --to 10 --points 10 --json
  suspension sweep --vary hydraulic.flow_coefficient=3e-5,1.5e-3 --input step:thesis
  suspension sweep --vary hydraulic.supply=constant,accumulator --input sine:3 --duration 3";

/// Arguments of `suspension sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Configuration (the base that each value of --vary changes).
    #[command(flatten)]
    pub config: ConfigArgs,

    /// The key and its values: KEY=V1,V2,.. (numbers in the key's unit, or choice names).
    #[arg(long, value_name = "KEY=V1,V2,..")]
    pub vary: String,

    /// Controller: optimal, sub-optimal, five-signal, frequency-shaped, passive,
    /// skyhook, groundhook, hybrid.
    #[arg(long, value_name = "NAME", default_value = "sub-optimal")]
    pub controller: String,

    /// Run a frequency response for each value (the default).
    #[arg(long, conflicts_with = "input")]
    pub freq: bool,

    /// Run a time run for each value instead: step:thesis, step:M, sine:HZ,
    /// road:CLASS:SPEED.
    #[arg(long, value_name = "FORM")]
    pub input: Option<String>,

    /// First frequency of the grid (Hz, > 0).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub from: f64,

    /// Last frequency of the grid (Hz, > --from).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 15.0,
        allow_hyphen_values = true
    )]
    pub to: f64,

    /// Number of grid points, from 2.
    #[arg(long, value_name = "N", default_value_t = 15)]
    pub points: usize,

    /// Space the grid logarithmically.
    #[arg(long)]
    pub log: bool,

    /// The plot's frequency axis: auto (logarithmic when the grid is logarithmic or spans
    /// more than a decade, --to/--from > 10, else linear), lin or log. --log spaces the
    /// grid; a log axis over a linear grid samples the lowest decade sparsely.
    #[arg(long, value_enum, value_name = "SCALE", default_value_t = AxisArg::Auto)]
    pub axis: AxisArg,

    /// Time runs: pre-balanced thesis step (see `simulate --help`).
    #[arg(long)]
    pub balanced: bool,

    /// Time runs: length (s, > 0) [default: as `simulate`].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub duration: Option<f64>,

    /// Time runs: sample interval (s, > 0).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1e-3,
        allow_hyphen_values = true
    )]
    pub output_step: f64,

    /// Time runs: seed of a road:CLASS:SPEED profile.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,

    /// Frequency responses: threads over the frequencies [default: the available
    /// parallelism].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub threads: Option<u32>,

    /// The integrator.
    #[command(flatten)]
    pub integrator: IntegratorArgs,

    /// Raise the work limits (integration steps, estimated memory) of the whole sweep from
    /// the default budget to the large one; the large budget's limits still apply.
    #[arg(long)]
    pub allow_large: bool,

    /// Write one JSON array (one object per value) instead of the table.
    #[arg(long)]
    pub json: bool,

    /// Write an SVG plot overlaying the values to FILE (`-`: standard output); FILE.png
    /// writes a PNG at twice the SVG's size, for slides.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
}

// ----------------------------------------------------------------------------- batch

const BATCH_LONG_ABOUT: &str = "\
Run one job for many values of one or more configuration keys and write one JSON line per
run: {\"schema_version\", \"index\", \"inputs\": {KEY: value, ..}, \"outputs\": {..} or null,
\"error\": null or the message}. A run whose values the study refuses (a mass below zero,
say) or whose job fails is a line with its error: no run is lost, and the command still
exits 0.

--vary KEY=VALUES (repeatable; number keys only, in the key's SI unit):
  a,b,c                     a list of values
  lo:hi:count               count evenly spaced values from lo to hi, both included
  normal(mean,sd)           normal, sd >= 0
  uniform(lo,hi)            uniform on [lo, hi), lo < hi
  lognormal(mu_log,sigma_log)  exp(mu_log + sigma_log z), z standard normal: mu_log and
                            sigma_log are the mean and standard deviation of ln(value)

The rule: when every key is a list or a range the runs are their grid (the Cartesian
product, the last --vary varying fastest) and --n is refused; when every key is a
distribution the runs are a seeded sample of --n runs, run i drawing its values (key by key,
in the order of --vary) from a generator seeded by (--seed, i) only. Lists and
distributions together are refused. A distribution that can give a value the key does not
accept (normal for a mass) is allowed: those runs are lines with their error.

--shard I/N runs slice I of 0..N-1: the runs floor(total*I/N) .. floor(total*(I+1)/N).
The shards' outputs concatenated in order are the unsharded output byte for byte, whatever
the threads, so a job array (Slurm, PBS, GNU parallel) can run one study on many machines.

Jobs (the quarter car only):
  freq            the ideal actuator's exact responses of --controller [optimal]: outputs
                  {controller, freq_hz: [..], body_db: [..], axle_db: [..], ..} (every
                  output of `freq`, the magnitudes of `freq --json`'s points)
  freq:hydraulic  the nonlinear responses through the rig's actuator of --controller
                  [sub-optimal]: outputs {controller, points: [{freq_hz, body_db, axle_db,
                  spool_saturated_fraction, peak_spool_m, periods, integrator}, ..]}, as
                  `freq --actuator hydraulic --json` gives them
  step            the exact step response of --controller [optimal] to a road step of
                  --amplitude [0.01 m] over --duration [3 s] every --time-step [1 ms]:
                  outputs {controller, metrics: [{output, final_value, peak_value,
                  peak_time_s, overshoot_percent, rise_time_s, settling_time_s, unit}, ..]}
                  as `step --json` gives them
  compare         the exact ride metrics (Lyapunov route) of --controller [every linear law,
                  or a list a,b,..] on an ISO 8608 road of class --road [C] at --speed
                  [20 m/s]: outputs {rows: [{controller, body_acceleration_rms,
                  weighted_acceleration_rms, comfort, suspension_travel_rms,
                  tyre_deflection_rms, tyre_load_ratio_rms, force_rms, power_mean,
                  power_abs_mean}, ..]} as the exact rows of `compare --json` give them

The grid is --from, --to, --points (default 15 points over 1-15 Hz) as in `freq`. Progress
goes to stderr when it is a terminal.";

const BATCH_EXAMPLES: &str = "\
Examples:
  suspension batch --vary vehicle.body_mass=70,72.3,75 --vary vehicle.axle_mass=10:14:3
  suspension batch --vary 'vehicle.body_mass=normal(72.3,5)' --n 1000 --seed 1 --out rows.jsonl
  suspension batch --vary 'hydraulic.spool_gain=lognormal(-9.2,0.2)' --n 100 \\
      --job freq:hydraulic --shard 3/8 --out part3.jsonl";

/// Arguments of `suspension batch`.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// Configuration (the base that every run changes).
    #[command(flatten)]
    pub config: ConfigArgs,

    /// A key and its values: KEY=a,b,c | KEY=lo:hi:count | KEY=normal(mean,sd) |
    /// KEY=uniform(lo,hi) | KEY=lognormal(mu_log,sigma_log) (repeatable).
    #[arg(long, value_name = "KEY=VALUES", required = true)]
    pub vary: Vec<String>,

    /// Number of runs of a sample (every --vary a distribution; refused for a grid).
    #[arg(long, value_name = "N")]
    pub n: Option<u64>,

    /// Seed of a sample's draws.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,

    /// The job of each run: freq, freq:hydraulic, step or compare.
    #[arg(long, value_name = "JOB", default_value = "freq")]
    pub job: String,

    /// Controller [default: optimal for freq and step, sub-optimal for freq:hydraulic,
    /// every linear law for compare, which takes a list NAME,NAME..].
    #[arg(long, value_name = "NAME")]
    pub controller: Option<String>,

    /// First frequency of the grid (Hz, > 0).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub from: f64,

    /// Last frequency of the grid (Hz, > --from).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 15.0,
        allow_hyphen_values = true
    )]
    pub to: f64,

    /// Number of grid points, from 2.
    #[arg(long, value_name = "N", default_value_t = 15)]
    pub points: usize,

    /// Space the grid logarithmically.
    #[arg(long)]
    pub log: bool,

    /// step: the road step's height (m, > 0) [default: 0.01].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub amplitude: Option<f64>,

    /// step: the response's length (s, > 0) [default: 3].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub duration: Option<f64>,

    /// step: the sample interval (s, > 0) [default: 0.001].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub time_step: Option<f64>,

    /// compare: the ISO 8608 road class, A (smoothest) to H [default: C].
    #[arg(long, value_name = "CLASS")]
    pub road: Option<String>,

    /// compare: the vehicle speed (m/s, > 0) [default: 20].
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    pub speed: Option<f64>,

    /// Run slice I of 0..N-1 of the runs (I/N).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,

    /// Threads over the runs [default: the available parallelism].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub threads: Option<u32>,

    /// freq:hydraulic: the integrator.
    #[command(flatten)]
    pub integrator: IntegratorArgs,

    /// Raise the work limits (runs, integration steps, memory) from the default budget to
    /// the large one.
    #[arg(long)]
    pub allow_large: bool,

    /// Write the JSON lines to FILE (written whole or not at all) instead of standard
    /// output (`-`: standard output).
    #[arg(long, value_name = "FILE.jsonl")]
    pub out: Option<PathBuf>,
}

// ------------------------------------------------------------------------ force-loop

const MARGINS_LONG_ABOUT: &str = "\
Stability margins of each linear law with the loop broken at the force input u, the whole
force between the masses (an ideal actuator delivers it, as the LQR is designed), in the
negative-feedback convention L(s) = −k (sI − A)⁻¹ b for a state feedback u = k x, and
L(s) = −K_c(s) P(s) for the LQG law (the standard LQR on the steady-state Kalman filter's
estimate from the sensors sensors.*, designed for the road and force error estimation.*;
loop-transfer recovery with estimation.ltr_force_noise > 0). The sub-optimal and
five-signal laws are taken as their equivalent state feedbacks. The H∞ laws (hinf-sf:
state feedback, hinf: the central controller from the sensors sensors.*, both by the
γ-iteration on the weights hinf.*) are broken at the same input.

  gain margins   the factors κ > 1 and κ < 1 nearest 1 at which κ L reaches −1 (dB;
                 none: ±inf), at the phase crossovers
  phase margin   180° + ∠L at the gain crossover |L| = 1 where it is smallest, with the
                 delay margin PM/ω_c
  disk margin    α = 2 / max|S − T| (Seiler, Packard & Gahinet 2020, symmetric disk):
                 every gain in [(2 − α)/(2 + α), (2 + α)/(2 − α)] together with a phase
                 change up to 2 atan(α/2) keeps the loop stable

The LQR guarantees a gain margin of [−6 dB, +inf) and 60° (Safonov & Athans 1977); the
LQG law has no guaranteed margins (Doyle 1978): try --set sensors.set=travel. The
crossovers come from a logarithmic sweep (200 points per decade, three decades beyond
the loop's poles) refined by bisection. --json prints every quantity with snake_case
keys that end in their unit.";

const MARGINS_EXAMPLES: &str = "\
Examples:
  suspension margins
  suspension margins --controller optimal,lqg --set sensors.set=travel
  suspension margins --controller lqg --set sensors.set=travel --set estimation.ltr_force_noise=1e4
  suspension margins --controller hinf-sf,hinf --set hinf.weighting=comfort
  suspension margins --json | jq '.laws[] | {controller, phase_margin}'";

/// Arguments of `suspension margins`.
#[derive(Debug, Args)]
pub struct MarginsArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// The controllers, comma separated: optimal, sub-optimal, five-signal,
    /// frequency-shaped, passive, skyhook, groundhook, hybrid, lqg, lqof, hinf-sf, hinf,
    /// preview; `all` for every linear law but the LQG, LQOF, H∞ and preview laws.
    #[arg(long, value_name = "NAMES", default_value = "all,lqg")]
    pub controller: String,

    /// Write one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

const BENCHMARK_LONG_ABOUT: &str = "\
The controller benchmark of the quarter car (thesis section 5.6, recommendation 2): every law
on the same ISO 8608 roads at one speed, each tuned by its configuration keys (stated in its
row), ranked on

  comfort        a_w, the ISO 2631-1 Wk-weighted RMS body acceleration (m/s²), and its rank
  road holding   the RMS dynamic tyre load over the static load (dimensionless)
  travel, force  the RMS suspension travel (m) and actuator force (N), the mean |power| (W)
  Pareto         on (a_w, tyre load): no other law is at least as good in both, better in one
  margins        gain, phase and disk margins at the force input (as `suspension margins`)
  robustness     each law designed on the nominal plant and run on plants with payload
                 U(0, p_max)·M2, tyre stiffness U(1 ± s_λ)·λ, spring U(1 ± s_s)·ks (keys
                 robustness.*): a seeded Monte Carlo (--samples, --seed) and the worst case
                 of the 27-plant grid of each range's ends and middle
  sensors        what the law feeds back, and how many sensors that takes

The linear laws' metrics are exact (one Lyapunov solve, scaled by the square root of each
class's road intensity); the semi-active laws are simulated on each class's seeded
white-velocity road (as `suspension compare`). The sensors of the acceleration-feedback laws
follow the true plant in the robustness study (their algebraic loops are solved again); the
LQG law keeps its nominal Kalman filter. The hydraulic parameters act only through the
nonlinear actuator and are not in the linear study. Quarter car only for now.";

const BENCHMARK_EXAMPLES: &str = "\
Examples:
  suspension benchmark
  suspension benchmark --classes C --samples 200 --plot pareto.svg
  suspension benchmark --set robustness.payload_max=1.0 --controllers optimal,sub-optimal,lqg
  suspension benchmark --csv - | column -s, -t
  suspension benchmark --json | jq '.rows[] | {controller, unstable: .monte_carlo.unstable}'";

/// Arguments of `suspension benchmark`.
#[derive(Debug, Args)]
pub struct BenchmarkArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// The controllers, comma separated; `all` is every law but the estimator,
    /// output-feedback, H∞ and preview laws, which are named on their own (lqg, lqof,
    /// hinf-sf, hinf, preview).
    #[arg(
        long,
        value_name = "NAMES",
        default_value = "all,lqg,lqof,hinf-sf,hinf,preview"
    )]
    pub controllers: String,

    /// ISO 8608 road classes, comma separated (A to H), each at its geometric-mean Gd(n0).
    #[arg(long, value_name = "CLASSES", default_value = "A,B,C,D")]
    pub classes: String,

    /// Vehicle speed (m/s, > 0).
    #[arg(
        long,
        value_name = "M/S",
        default_value_t = 20.0,
        allow_hyphen_values = true
    )]
    pub speed: f64,

    /// The road class of the robustness study and of the Pareto plot.
    #[arg(long, value_name = "CLASS", default_value = "C")]
    pub robustness_road: String,

    /// Monte Carlo plants of the robustness study (0: the grid only; at most 1000000).
    #[arg(long, value_name = "N", default_value_t = 1000)]
    pub samples: usize,

    /// Seed of the Monte Carlo plants and of the semi-active laws' simulated roads.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,

    /// Length of a semi-active law's simulated record after the warm-up (s, > 0).
    #[arg(long, value_name = "S", default_value_t = SIMULATION.duration_s,
          allow_hyphen_values = true)]
    pub duration: f64,

    /// Threads over the laws [default: the available parallelism].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub threads: Option<u32>,

    /// Write the Pareto plot of a_w against the tyre load on the robustness road to FILE
    /// (SVG; `-`: standard output); FILE.png writes a PNG at twice the SVG's size.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<std::path::PathBuf>,

    /// Write one CSV row per law and class to FILE (`-`: standard output, alone).
    #[arg(long, value_name = "FILE", conflicts_with = "json")]
    pub csv: Option<String>,

    /// Write one JSON object instead of the tables.
    #[arg(long)]
    pub json: bool,
}

const FORCE_LOOP_LONG_ABOUT: &str = "\
The force loop of the hydraulic actuator linearised at null (docs/model.md section 3.6; thesis
section 5.4; Merritt 1967):

  F(s) = [A Kq Kf Klc Fd(s) − A² s X_rel(s)] / [(Vt/(4β)) s + Kce + γ A Kq Kf Klc]

  Kq = Csp sqrt((Ps − Pe)/2)     flow gain at null (m²/s)
  Kce                            flow–pressure coefficient (leakage; m³/s/Pa)
  k_h = β (Ay²/Vy0 + Az²/Vz0)    hydraulic stiffness (N/m), with its natural frequencies
  c_eq = A²/(Kce + γ A Kq Kf Klc)  the damper the closed force loop puts in series between
                                 the masses (N·s/m)
  ω_F = k_h/c_eq                 force-tracking bandwidth with the load blocked

γ is the loop factor of the controller's acceleration feedback, 1 − g_a2/M2 + g_a1/M1
(1.748 for the sub-optimal law of the rig). When c_eq is comparable to the body's critical
damping 2 sqrt(ks M2), the axle locks to the body (the thesis's lock-up near 3.3 Hz). The
factor by which the loop gain (Csp·Kf) must grow to bring c_eq to --fraction of critical
damping is printed with the servo gain it implies; the thesis's \"about 50-fold\" is the
increase from Csp·Kf = 3e-9 to 150e-9 (c_eq ≈ 0.022 of critical).

The first-order loop cannot show what a lag in the error path does, so the whole closed
loop, with every configured option, is also linearised at rest and listed mode by mode
(eigenvalue, natural and damped frequency, damping ratio, growth rate), least damped
first: for the rig the lock-up pair −4.01 ± 20.97i /s (3.40 Hz, ζ = 0.188); with
--set hydraulic.drive_filter_cutoff=30 the 110 Hz hydraulic mode grows.

--json prints every quantity with snake_case keys that end in their unit.";

const FORCE_LOOP_EXAMPLES: &str = "\
Examples:
  suspension force-loop
  suspension force-loop --fraction 0.02 --json | jq .gain_factor
  suspension force-loop --set hydraulic.flow_coefficient=1.5e-3
  suspension force-loop --controller five-signal";

/// Arguments of `suspension force-loop`.
#[derive(Debug, Args)]
pub struct ForceLoopArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// The controller whose acceleration feedback sets the loop factor γ: optimal,
    /// sub-optimal, five-signal, frequency-shaped, passive, skyhook, groundhook, hybrid.
    #[arg(long, value_name = "NAME", default_value = "sub-optimal")]
    pub controller: String,

    /// The target c_eq as a fraction of the body's critical damping (finite, > 0).
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.1,
        allow_hyphen_values = true
    )]
    pub fraction: f64,

    /// Write one JSON object instead of the report.
    #[arg(long)]
    pub json: bool,
}

// ------------------------------------------------------------------------ size-valve

const SIZE_VALVE_LONG_ABOUT: &str = "\
Size the servo valve of the hydraulic actuator from the force-loop analysis (docs/model.md chapter 3
section 3.6; thesis section 5.4; Merritt 1967). Kf (the drive electronics) and the spool
limit Xmax are kept; the valve is resized through its flow coefficient Csp, so the flow
gain Csp·Kf and the loop gain Kq·Kf·Klc grow by the same factor m. Three criteria, each
a lower bound on m:

  lock-up damping   c_eq = A²/(Kce + γ A Kq Kf Klc·m) ≤ F · 2 sqrt(ks M2):
                    m_damping = (A²/(F c_crit) − Kce)/(γ A Kq Kf Klc)
  force bandwidth   ω_F = k_h/c_eq ≥ 2π f_bw (load blocked):
                    m_bw = (2π f_bw A²/k_h − Kce)/(γ A Kq Kf Klc); ≤ 1 is not binding
  flow capacity     the fully open valve passes the ideal loop's load flow on the sine
                    road (road.amplitude, 1–15 Hz at 0.05 Hz):
                    Q_L = X0 |A V + (Kce + jω Vt/(4β)) F/A| ≤ Csp Xmax sqrt((Ps − Pe − |P_L|)/2)

The recommended Csp is Csp · max(m_damping, m_bw, Csp_flow/Csp, 1); the criterion that
gives it governs. Rated flows are at the Moog rating, 70 bar total valve drop (35 bar per
metering edge): Q_R = Csp Xmax sqrt(35e5 Pa), shown beside the catalogue's 3.8 L/min of
the rig's Moog 077-101.

The default F = 0.02 asks about 55-fold on the rig; the thesis's \"about 50-fold\"
(Csp·Kf from 3e-9 to 150e-9) corresponds to c_eq ≈ 0.022 of critical (--target-fraction
0.022).

Then the simulated check (skipped with --no-check): the nonlinear hydraulic frequency
response on --points frequencies from 1 to 15 Hz, with the recommended Csp and with the
configured one, beside the ideal law: body and axle dB, the differences, the spool
saturation, and whether the recommended valve is within 1 dB of the ideal law.

Half and full car (vehicle.model = half | full): the actuator of every corner is sized for
the law's demand on an ISO 8608 road (--road-class, --speed; exact RMS values of the linear
loop, peaks at 3 RMS): the piston area (the peak force at 2/3 of Ps − Pe; the chamber
volumes follow the area), then Csp for the peak load flow, for an RMS force error of at
most 5 % of the RMS force, for lock-up and for the bandwidth, at the most demanding corner.
The check runs the nonlinear model at every corner on a seeded 10 s road of that spectrum,
sized and configured, and asks an RMS force error ≤ 10 % of the RMS force, the spool
clamped ≤ 1 % of the time and no cavitation. --points, --threads and --json are for the
quarter car.

--json prints current_flow_gain and required_flow_gain (Csp·Kf, m³/s per V per √Pa),
gain_factor, required_rated_flow_lpm, current_rated_flow_lpm, catalogue_rated_flow_lpm,
governing_criterion, damping_gain_factor, bandwidth_gain_factor, flow_capacity_gain_factor,
the flow-capacity details and, unless --no-check, check (rows and max differences).";

const SIZE_VALVE_EXAMPLES: &str = "\
Examples:
  suspension size-valve
  suspension size-valve --target-fraction 0.022        the thesis's 50-fold
  suspension size-valve --json --no-check | jq .gain_factor
  suspension size-valve --bandwidth 50 --points 29 --threads 4
  suspension size-valve --set hydraulic.spool_gain=2e-4
  suspension size-valve --preset passenger-car          every corner of the full car
  suspension size-valve --preset passenger-car --road-class D --speed 25";

/// Arguments of `suspension size-valve`.
#[derive(Debug, Args)]
pub struct SizeValveArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// The controller whose desired force the actuator tracks (it sets the loop factor γ
    /// and the ideal loop): optimal, sub-optimal, five-signal, frequency-shaped, passive,
    /// skyhook, groundhook, hybrid.
    #[arg(long, value_name = "NAME", default_value = "sub-optimal")]
    pub controller: String,

    /// F: the largest c_eq accepted, as a fraction of the body's critical damping
    /// (finite, > 0). The thesis's 50-fold is c_eq ≈ 0.022 of critical; 0.02 gives about
    /// 55-fold on the rig.
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.02,
        allow_hyphen_values = true
    )]
    pub target_fraction: f64,

    /// The smallest force bandwidth with the load blocked, ω_F/(2π) (Hz, finite, > 0);
    /// the thesis's range ends at 15 Hz.
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 15.0,
        allow_hyphen_values = true
    )]
    pub bandwidth: f64,

    /// Frequencies of the simulated check, evenly spaced from 1 to 15 Hz (2 to 10000).
    #[arg(long, value_name = "N", default_value_t = 15)]
    pub points: usize,

    /// Threads over the frequencies of the check [default: the available parallelism].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub threads: Option<u32>,

    /// Skip the simulated check (the sizing alone is immediate).
    #[arg(long)]
    pub no_check: bool,

    /// Half and full car: the ISO 8608 class (A–H) of the design road [default: C].
    #[arg(long, value_name = "CLASS")]
    pub road_class: Option<String>,

    /// Half and full car: the design speed (m/s) [default: 20].
    #[arg(long, value_name = "M_PER_S", allow_hyphen_values = true)]
    pub speed: Option<f64>,

    /// Write one JSON object instead of the report.
    #[arg(long)]
    pub json: bool,
}

/// Long help of `fit`.
pub const FIT_LONG_ABOUT: &str = "\
Estimate configuration parameters from measured data of the rig, as the thesis did for
Csp·Kf and the spool limit \"by trial and error\" (section 5.2): bounded nonlinear least
squares (projected Levenberg–Marquardt) from several starting points, on the nonlinear
hydraulic model driven by the chosen controller (its gains stay those of the nominal
design while the parameters change).

Data (--measured FILE, once for each file; CSV with a header row; separator , ; or tab,
taken from the header line; quoted fields, a UTF-8 byte-order mark, # comments and blank
lines are fine; in a ; or tab file numbers may have a decimal comma, one mark per file):
  frequency response  freq_hz, body_db, axle_db: 20 log10 of the peak-to-peak ratio to the
                      road's (thesis eq 5.1) at road amplitude road.amplitude; either dB
                      column may be missing, and cells may be empty
  step test           t, x1, x2 [, force]: s, m, m, N; the axle released at t = 0 from the
                      measured x1(0) on a flat road (the thesis's step test). The columns
                      of `suspension simulate --csv` are read too (time_s, axle_m, body_m,
                      force_n; road_m must be 0, the rest is ignored), so a simulated step
                      test (--input step:thesis) can be fitted as it is.
Column names are matched in any case; the unit suffix is optional (t or t_s, x1 or x1_m).

Residuals are weight × (model − measured). Default weights make 1 dB, 1 mm and 10 N count
alike (--weight body_db=1, axle_db=1, x1=1000, x2=1000, force=0.1, per unit); the
statistics assume one common noise variance of the weighted residuals, estimated from
them, so only the ratios of the weights matter for the standard errors.

Parameters (--params KEY1,KEY2,..): any numeric configuration keys (`suspension config
--list`). Bounds (--bounds KEY=LO:HI) default to [value/10, value·10] for a positive value;
a key whose value is ≤ 0 needs --bounds. Both bounds must be values the key accepts (a
key that takes only numbers > 0 refuses a bound ≤ 0). A key that takes only numbers > 0
is searched in log coordinates, over at most 6 decades (HI/LO ≤ 1e6); another key too
when its range is positive and spans a factor 100 or more.

Output: the estimates with standard errors and confidence intervals from the Jacobian at
the estimates (linearised; Bates & Watts 1988; for a parameter searched in log
coordinates the interval is p·exp(±t·se/p), in ln p, so always positive), the combination
a·b^β the data determine when two parameters are not separately identifiable (Csp·Kf
while the spool stays inside its limit) with its own relative error, the correlation matrix, the residual of
every data point, and warnings: a parameter the data do not depend on (for example the
spool limit when the spool never reaches it), estimates that are not separately
identifiable (without spool saturation only the product Csp·Kf matters, docs/model.md chapter 2), an
estimate on a bound, and a fit that did not converge. A fit that did not converge prints
its result, says so on stderr, and exits with status 3; with --json, `converged` is false.";

/// Examples of `fit`.
pub const FIT_EXAMPLES: &str = "\
Examples:
  suspension fit --measured data/examples/rig_frequency_response_synthetic.csv \\
      --params hydraulic.flow_coefficient,hydraulic.spool_limit
  suspension fit --measured data/examples/rig_step_synthetic.csv \\
      --params hydraulic.flow_coefficient --json
  suspension fit --measured freq.csv --measured step.csv \\
      --params hydraulic.flow_coefficient,vehicle.body_mass --bounds vehicle.body_mass=60:90";

/// Arguments of `suspension fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// Configuration (the starting values of the parameters and every fixed value).
    #[command(flatten)]
    pub config: ConfigArgs,

    /// A measured data file (CSV, , ; or tab separated): a frequency response (freq_hz,
    /// body_db, axle_db) or a step test (t, x1, x2 [, force], or simulate --csv output).
    /// Repeat for both kinds.
    #[arg(long, value_name = "FILE", required = true)]
    pub measured: Vec<PathBuf>,

    /// The configuration keys to estimate, comma separated.
    #[arg(long, value_name = "KEY1,KEY2,..", required = true)]
    pub params: String,

    /// Bounds of a parameter, KEY=LO:HI (repeatable); default [value/10, value·10].
    #[arg(long = "bounds", value_name = "KEY=LO:HI", allow_hyphen_values = true)]
    pub bounds: Vec<String>,

    /// Weight of a signal per unit, SIGNAL=W (repeatable; signals body_db, axle_db (1/dB),
    /// x1, x2 (1/m), force (1/N); 0 leaves a signal out).
    #[arg(long = "weight", value_name = "SIGNAL=W")]
    pub weights: Vec<String>,

    /// The controller the rig ran when measured.
    #[arg(long, value_name = "NAME", default_value = "sub-optimal")]
    pub controller: String,

    /// Starting points: the configured values, then seeded quasi-random points in the box
    /// (1 to 10 000).
    #[arg(long, value_name = "N", default_value_t = 4,
          value_parser = clap::value_parser!(u64).range(1..=suspension::identify::MAX_STARTS as u64))]
    pub starts: u64,

    /// Iterations per start.
    #[arg(long, value_name = "N", default_value_t = 100)]
    pub max_iterations: usize,

    /// Seed of the starting points.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,

    /// Confidence level of the intervals, in (0, 1).
    #[arg(
        long,
        value_name = "P",
        default_value_t = 0.95,
        allow_hyphen_values = true
    )]
    pub confidence: f64,

    /// Threads of each frequency sweep [default: all cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub threads: Option<u32>,

    /// Write an SVG of the measured data against the fitted model to FILE (`-`: standard
    /// output); FILE.png writes a PNG at twice the SVG's size, for slides.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,

    /// Write one JSON object instead of the report.
    #[arg(long)]
    pub json: bool,
}

/// Long help of `synthesize`.
pub const SYNTHESIZE_LONG_ABOUT: &str = "\
Write synthetic measured data of the rig: the nonlinear hydraulic model with the effective
configuration (the \"true\" parameters) driven by a controller, plus seeded Gaussian noise,
in the CSV format that `fit --measured` reads. The comment lines at the top say that the
data are synthetic, how they were made, and every configuration value that differs from the
preset, so a fit can be checked against the truth.

  --kind freq   freq_hz, body_db, axle_db: the sinusoidal steady state at road amplitude
                road.amplitude (thesis eq 5.1) on --points frequencies, evenly spaced from
                --min-hz to --max-hz (default 15 points, 1–15 Hz), noise σ = --noise-db
  --kind step   t, x1, x2, force: the thesis's step test (the axle released from 10.6 mm,
                --axle-offset) sampled every --sample-interval for --duration, noise
                σ = --noise-m on x1, x2 (x1(0) exact) and --noise-n on the force";

/// Examples of `synthesize`.
pub const SYNTHESIZE_EXAMPLES: &str = "\
Examples:
  suspension synthesize --kind freq > freq.csv
  suspension synthesize --kind freq --set hydraulic.spool_gain=3e-4 \\
      --set hydraulic.flow_coefficient=1e-5 --noise-db 0.2 --seed 7 --csv saturating.csv
  suspension synthesize --kind step --duration 1.5 --csv step.csv";

/// Arguments of `suspension synthesize`.
#[derive(Debug, Args)]
pub struct SynthesizeArgs {
    /// Configuration: the "true" parameters.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Frequency response or step test.
    #[arg(long, value_enum)]
    pub kind: DataKind,

    /// The controller the rig runs.
    #[arg(long, value_name = "NAME", default_value = "sub-optimal")]
    pub controller: String,

    /// Lowest frequency (Hz).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub min_hz: f64,

    /// Highest frequency (Hz).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 15.0,
        allow_hyphen_values = true
    )]
    pub max_hz: f64,

    /// Number of frequencies, evenly spaced.
    #[arg(long, value_name = "N", default_value_t = 15)]
    pub points: usize,

    /// σ of the noise on each dB value (dB).
    #[arg(
        long,
        value_name = "DB",
        default_value_t = 0.1,
        allow_hyphen_values = true
    )]
    pub noise_db: f64,

    /// Length of the step test (s).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1.5,
        allow_hyphen_values = true
    )]
    pub duration: f64,

    /// Sample interval of the step test (s).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.005,
        allow_hyphen_values = true
    )]
    pub sample_interval: f64,

    /// Release height of the axle in the step test (m).
    #[arg(long, value_name = "M", default_value_t = HydraulicModel::THESIS_STEP_AXLE_OFFSET_M,
          allow_hyphen_values = true)]
    pub axle_offset: f64,

    /// σ of the noise on each displacement sample (m).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 5e-5,
        allow_hyphen_values = true
    )]
    pub noise_m: f64,

    /// σ of the noise on each force sample (N).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 2.0,
        allow_hyphen_values = true
    )]
    pub noise_n: f64,

    /// Seed of the noise.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,

    /// Threads of the frequency sweep [default: all cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub threads: Option<u32>,

    /// Write the CSV to FILE (`-` or no flag: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// Long help of `report`.
pub const REPORT_LONG_ABOUT: &str = "\
Write the whole analysis of the configured suspension as one self-contained HTML page,
DIR/index.html (--out, default report/): inline SVG figures and CSS, no script, nothing
fetched, so it opens offline in any browser, and prints to A4 PDF from the browser (figures
never split, the contents as a table of contents). With the default preset it reproduces
the thesis and corrects it. The page opens with a summary of the findings (the lock-up
and its cause, the valve the rig needs, the errata, the best law on the roads), each
linked to where it is shown, then:

  1. the model: the quarter car and the hydraulic actuator, with their equations;
  2. the controller designs (LQR gains, sub-optimal and five-signal realisations,
     frequency-shaped gains and coefficients) beside the thesis's printed values, with
     the errata; closed-loop poles, frequencies and damping; performance indices;
  3. the thesis's figures recomputed: 5.1, 5.2 (linear frequency responses with the
     invariant points), 5.3/5.4 (the hydraulic loop at high servo gain against the
     theory), 5.8/5.9 (the rig's set-up and doubled gain: lock-up), 5.10 (step with and
     without leakage), 5.12/5.13 (steps for increasing Csp);
  4. the force-loop diagnosis and the valve sizing: why the rig locked up and what valve
     would fix it;
  5. beyond the thesis: every controller on ISO 8608 roads with ISO 2631 comfort, with
     passive and skyhook baselines;
  6. on the quarter car the controller benchmark (ranking on class C, Pareto figure,
     margins and robustness, sensors); on a half or full car (vehicle.model) the whole
     vehicle (modes, responses, comfort on classes A-D, the actuators' demands, the
     corners' invariant points);
  7. how the page was produced: the toolkit version, the configuration as TOML, the
     command;
  Appendix A. every configuration key, with its value, unit, meaning and where it comes
     from.

The data behind every figure and table is written beside the page as CSV,
DIR/data/<id>.csv (e.g. fig-5-8.csv, tab-5-ride.csv), and linked under it: one row per
point (panel, kind, series, then x and y with the axis labels' units in the header),
numbers in full precision, an empty cell where a value is not finite. CSV files of an
earlier run that the new page does not link (fig-*.csv, tab-*.csv) are removed; nothing
else in DIR/data is touched. With --single-file, or --out - (the page on standard
output), the page is one self-contained file whose data links are data: URLs, and
DIR/data is neither written nor cleaned.

The path of the page is printed. Progress goes to standard error when it is a terminal.
A configuration error or an impossible design stops with exit status 2 and leaves no page
behind (an existing page is kept as it was).";

/// Examples of `report`.
pub const REPORT_EXAMPLES: &str = "\
Examples:
  suspension report                                   # report/index.html for the thesis rig
  suspension report --out /tmp/heavier --set vehicle.body_mass=90
  suspension report --config my-car.toml --out my-car
  suspension report --single-file --out /tmp/one   # /tmp/one/index.html only, data inline";

/// Arguments of `suspension report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Configuration.
    #[command(flatten)]
    pub config: ConfigArgs,

    /// Directory of the page (created if missing); the page is DIR/index.html (`-`: the
    /// page on standard output).
    #[arg(long, value_name = "DIR", default_value = "report")]
    pub out: PathBuf,

    /// Threads of the nonlinear sweeps [default: all cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub threads: Option<u32>,

    /// One self-contained file: the figures' and tables' CSV as data: links in the page,
    /// no DIR/data directory (always so with `--out -`).
    #[arg(long)]
    pub single_file: bool,
}

/// Which data to synthesise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DataKind {
    /// A frequency response (freq_hz, body_db, axle_db).
    Freq,
    /// A step test (t, x1, x2, force).
    Step,
}

// ------------------------------------------------------------------------------ schema

const SCHEMA_LONG_ABOUT: &str = "\
The JSON Schema (draft 2020-12) of the document a command prints with --json, generated
from the same typed results the document is serialised from, so it always describes the
output exactly. Every document has the key schema_version; its value changes when a key
is renamed or removed or its meaning changes (adding a key keeps it). Without COMMAND, the
list of commands and whether each has a schema.";

const SCHEMA_EXAMPLES: &str = "\
Examples:
  suspension schema                       the commands with a JSON document
  suspension schema design > design.schema.json
  suspension schema force-loop | jq '.properties | keys'";

/// Arguments of `suspension schema`.
#[derive(Debug, Args)]
pub struct SchemaArgs {
    /// The command whose --json document to describe (design, riccati, freq, ...).
    #[arg(value_name = "COMMAND")]
    pub command: Option<String>,
}

const COMPLETIONS_LONG_ABOUT: &str = "\
Print a completion script for SHELL on standard output: the subcommands, their flags and
the values of the flags that take a fixed set of choices, generated from the same
definition as this help, so they never fall behind it. Load it in the shell's start-up
file or install it where the shell looks for completions (see the examples).";

const COMPLETIONS_EXAMPLES: &str = "\
Examples:
  suspension completions bash > ~/.local/share/bash-completion/completions/suspension
                                             bash (bash-completion 2 loads it on demand)
  suspension completions zsh > ~/.zfunc/_suspension
                                             zsh, with fpath=(~/.zfunc $fpath) before compinit
  suspension completions fish > ~/.config/fish/completions/suspension.fish
                                             fish
  source <(suspension completions bash)      this bash session only";

/// Arguments of `suspension completions`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell: bash, zsh, fish, elvish or powershell.
    #[arg(value_name = "SHELL")]
    pub shell: String,
}

const MAN_LONG_ABOUT: &str = "\
Print the manual page of suspension (roff, section 1) on standard output: the overview,
every option and the list of subcommands, generated from the same definition as this
help. With --out DIR, write instead one page per command into DIR: suspension.1 and
suspension-COMMAND.1 for each subcommand (each file whole or untouched).";

const MAN_EXAMPLES: &str = "\
Examples:
  suspension man | man -l -                  read it now
  suspension man > ~/.local/share/man/man1/suspension.1
                                             install the main page for `man suspension`
  suspension man --out ~/.local/share/man/man1
                                             every page, for `man suspension-design` too";

/// Arguments of `suspension man`.
#[derive(Debug, Args)]
pub struct ManArgs {
    /// Write one page per command (suspension.1, suspension-COMMAND.1) into this existing
    /// directory instead of printing the main page.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}
