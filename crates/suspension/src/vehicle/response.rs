//! Closed loops of the half and full car driven by the road under each wheel, their
//! outputs, exact frequency responses with the wheelbase delay, and exact step responses.
//!
//! With a law u = F x + F_r z_r ([`super::design`]) the loop is
//! `ẋ = (A + B F) x + (B_r + B F_r) z_r`, and each output is `y = c x + d z_r`.
//!
//! **Inputs.** A road input is a vector of complex weights on the wheels: in phase (every
//! wheel the same road), anti-phase (the right wheels the negative of the left ones:
//! pure warp and roll excitation), or one wheel alone (a four-poster rig's single
//! actuator). At a speed V the rear wheels meet the front wheels' road L/V later, a factor
//! e^{−jωL/V} in the frequency domain, exactly. Without a speed the wheels move together
//! (a rig).
//!
//! **Steps.** The road steps up under the front wheels at t = 0 and under the rear ones
//! at t = L/V. The response is exact at every sample: the state is propagated with the
//! exact zero-order-hold discretisation, and a step that falls between two samples is
//! split there (x⁺ = Φ x + Γ0(h) u + Γ0(h − δ) Δu, with δ the step's offset into the
//! interval), so no interpolation error enters.

use nalgebra::{Complex, DMatrix, DVector, RowDVector};

use super::design::{closed_loop_matrix, CarLaw};
use super::model::{CarModel, HEAVE, PITCH, ROLL};
use super::VehicleModel;
use crate::analysis::AnalysisError;
use crate::linalg::expm::Discretisation;

/// What an output measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CarOutputKind {
    /// z, body heave at the CG (m).
    Heave,
    /// θ, pitch (rad, front up).
    Pitch,
    /// φ, roll (rad, left up; full car).
    Roll,
    /// z̈ (m/s²).
    HeaveAcceleration,
    /// θ̈ (rad/s²).
    PitchAcceleration,
    /// φ̈ (rad/s²; full car).
    RollAcceleration,
    /// a_z = z̈ + x_s θ̈ + y_s φ̈ at the seat (m/s²).
    SeatAcceleration,
    /// d_si = z_ui − z_bi, suspension travel at a corner (m).
    Travel,
    /// d_ti = z_ui − z_ri, dynamic tyre deflection at a corner (m).
    Tyre,
    /// k_t (z_ri − z_ui) over the static wheel load (1).
    TyreLoadRatio,
    /// u_i, the actuator force beyond the passive spring, damper and anti-roll bar (N).
    Force,
    /// ż_bi − ż_ui, the corner's extension rate (m/s); u_i times it is the power the
    /// actuator delivers.
    ExtensionRate,
}

/// One output: a kind, at a corner for the per-corner kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CarOutput {
    /// What it measures.
    pub kind: CarOutputKind,
    /// The corner's index for the per-corner kinds.
    pub corner: Option<usize>,
}

impl CarOutputKind {
    /// The key stem.
    pub fn stem(self) -> &'static str {
        match self {
            CarOutputKind::Heave => "heave",
            CarOutputKind::Pitch => "pitch",
            CarOutputKind::Roll => "roll",
            CarOutputKind::HeaveAcceleration => "heave_acceleration",
            CarOutputKind::PitchAcceleration => "pitch_acceleration",
            CarOutputKind::RollAcceleration => "roll_acceleration",
            CarOutputKind::SeatAcceleration => "seat_acceleration",
            CarOutputKind::Travel => "travel",
            CarOutputKind::Tyre => "tyre",
            CarOutputKind::TyreLoadRatio => "tyre_load",
            CarOutputKind::Force => "force",
            CarOutputKind::ExtensionRate => "extension_rate",
        }
    }

    /// SI unit of the output.
    pub fn unit(self) -> &'static str {
        match self {
            CarOutputKind::Heave | CarOutputKind::Travel | CarOutputKind::Tyre => "m",
            CarOutputKind::Pitch | CarOutputKind::Roll => "rad",
            CarOutputKind::HeaveAcceleration | CarOutputKind::SeatAcceleration => "m/s²",
            CarOutputKind::PitchAcceleration | CarOutputKind::RollAcceleration => "rad/s²",
            CarOutputKind::TyreLoadRatio => "1",
            CarOutputKind::Force => "N",
            CarOutputKind::ExtensionRate => "m/s",
        }
    }

    /// Unit per metre of road height, for frequency responses.
    pub fn per_road_unit(self) -> &'static str {
        match self {
            CarOutputKind::Heave | CarOutputKind::Travel | CarOutputKind::Tyre => "m/m",
            CarOutputKind::Pitch | CarOutputKind::Roll => "rad/m",
            CarOutputKind::HeaveAcceleration | CarOutputKind::SeatAcceleration => "(m/s²)/m",
            CarOutputKind::PitchAcceleration | CarOutputKind::RollAcceleration => "(rad/s²)/m",
            CarOutputKind::TyreLoadRatio => "1/m",
            CarOutputKind::Force => "N/m",
            CarOutputKind::ExtensionRate => "(m/s)/m",
        }
    }

    /// What it is, for people.
    pub fn description(self) -> &'static str {
        match self {
            CarOutputKind::Heave => "body heave z at the centre of gravity",
            CarOutputKind::Pitch => "body pitch θ (front up)",
            CarOutputKind::Roll => "body roll φ (left up)",
            CarOutputKind::HeaveAcceleration => "heave acceleration z''",
            CarOutputKind::PitchAcceleration => "pitch acceleration θ''",
            CarOutputKind::RollAcceleration => "roll acceleration φ''",
            CarOutputKind::SeatAcceleration => "vertical acceleration at the seat",
            CarOutputKind::Travel => "suspension travel z_u − z_b",
            CarOutputKind::Tyre => "dynamic tyre deflection z_u − z_r",
            CarOutputKind::TyreLoadRatio => "dynamic tyre load / static wheel load",
            CarOutputKind::Force => "actuator force",
            CarOutputKind::ExtensionRate => "extension rate z_b' − z_u'",
        }
    }

    /// True for the kinds that have one output per corner.
    pub fn per_corner(self) -> bool {
        matches!(
            self,
            CarOutputKind::Travel
                | CarOutputKind::Tyre
                | CarOutputKind::TyreLoadRatio
                | CarOutputKind::Force
                | CarOutputKind::ExtensionRate
        )
    }
}

impl CarOutput {
    /// The key: the stem, with `_fl` etc. for a corner.
    pub fn key(&self, model: &CarModel) -> String {
        match self.corner {
            Some(i) => format!("{}_{}", self.kind.stem(), model.corners[i].name),
            None => self.kind.stem().to_string(),
        }
    }

    /// Every output of a model: body motions, accelerations, then per-corner kinds.
    pub fn all(model: &CarModel) -> Vec<CarOutput> {
        let full = model.kind == VehicleModel::Full;
        let mut out: Vec<CarOutput> = [
            CarOutputKind::Heave,
            CarOutputKind::Pitch,
            CarOutputKind::Roll,
            CarOutputKind::HeaveAcceleration,
            CarOutputKind::PitchAcceleration,
            CarOutputKind::RollAcceleration,
            CarOutputKind::SeatAcceleration,
        ]
        .into_iter()
        .filter(|k| full || !matches!(k, CarOutputKind::Roll | CarOutputKind::RollAcceleration))
        .map(|kind| CarOutput { kind, corner: None })
        .collect();
        for kind in [
            CarOutputKind::Travel,
            CarOutputKind::Tyre,
            CarOutputKind::TyreLoadRatio,
            CarOutputKind::Force,
            CarOutputKind::ExtensionRate,
        ] {
            out.extend((0..model.corner_count()).map(|i| CarOutput {
                kind,
                corner: Some(i),
            }));
        }
        out
    }

    /// The output of `key` (`heave`, `travel_fl`, …) on `model`.
    pub fn parse(model: &CarModel, key: &str) -> Option<CarOutput> {
        Self::all(model).into_iter().find(|o| o.key(model) == key)
    }
}

/// A road input pattern on the wheels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CarInput {
    /// Every wheel meets the same road (the rear ones L/V later at a speed).
    InPhase,
    /// The right wheels meet the negative of the left wheels' road (full car).
    AntiPhase,
    /// One wheel alone, by its index.
    Corner(usize),
}

impl CarInput {
    /// The names accepted on `model`: `in-phase`, `anti-phase` (full car) and the corners.
    pub fn names(model: &CarModel) -> Vec<String> {
        let mut v = vec!["in-phase".to_string()];
        if model.kind == VehicleModel::Full {
            v.push("anti-phase".to_string());
        }
        v.extend(model.corners.iter().map(|c| c.name.to_string()));
        v
    }

    /// The input of `name` on `model`.
    pub fn parse(model: &CarModel, name: &str) -> Option<CarInput> {
        match name {
            "in-phase" => Some(CarInput::InPhase),
            "anti-phase" if model.kind == VehicleModel::Full => Some(CarInput::AntiPhase),
            _ => model.corner_index(name).map(CarInput::Corner),
        }
    }

    /// The name of the input.
    pub fn name(&self, model: &CarModel) -> String {
        match self {
            CarInput::InPhase => "in-phase".into(),
            CarInput::AntiPhase => "anti-phase".into(),
            CarInput::Corner(i) => model.corners[*i].name.into(),
        }
    }

    /// Each wheel's amplitude and delay (s) for a road at `speed_m_per_s` (None: no delay).
    pub fn wheels(&self, model: &CarModel, speed_m_per_s: Option<f64>) -> Vec<(f64, f64)> {
        let delay = speed_m_per_s.map_or(0.0, |v| model.wheelbase_m / v);
        model
            .corners
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let amplitude = match self {
                    CarInput::InPhase => 1.0,
                    CarInput::AntiPhase => {
                        if c.y_m >= 0.0 {
                            1.0
                        } else {
                            -1.0
                        }
                    }
                    CarInput::Corner(k) => {
                        if *k == i {
                            1.0
                        } else {
                            0.0
                        }
                    }
                };
                let tau = match (self, c.axle) {
                    (CarInput::Corner(_), _) | (_, super::model::Axle::Front) => 0.0,
                    (_, super::model::Axle::Rear) => delay,
                };
                (amplitude, tau)
            })
            .collect()
    }
}

/// A closed loop of a half or full car.
#[derive(Debug, Clone, PartialEq)]
pub struct CarClosedLoop {
    /// The model.
    pub model: CarModel,
    /// The law.
    pub law: CarLaw,
    /// A + B F (states × states).
    pub a: DMatrix<f64>,
    /// B_r + B F_r (states × corners): the road heights' input.
    pub b: DMatrix<f64>,
}

impl CarClosedLoop {
    /// The loop of `law` on `model`.
    pub fn new(model: &CarModel, law: &CarLaw) -> Self {
        let a = closed_loop_matrix(model, law);
        let b = model.road_matrix() + model.input_matrix() * &law.road_gain;
        Self {
            model: model.clone(),
            law: law.clone(),
            a,
            b,
        }
    }

    /// True when every pole has Re < 0.
    pub fn is_stable(&self) -> bool {
        crate::linalg::eigenvalues(&self.a).is_some_and(|e| e.iter().all(|l| l.re < 0.0))
    }

    /// `Ok` when the loop is asymptotically stable; else [`AnalysisError::Unstable`] with
    /// its least stable pole (rad/s), since a spectral integral of an unstable loop is
    /// infinite.
    ///
    /// # Errors
    /// [`AnalysisError::Unstable`].
    pub fn require_stable(&self) -> Result<(), AnalysisError> {
        if self.is_stable() {
            return Ok(());
        }
        let worst = crate::linalg::eigenvalues(&self.a)
            .unwrap_or_default()
            .into_iter()
            .max_by(|a, b| a.re.total_cmp(&b.re))
            .unwrap_or_default();
        Err(AnalysisError::Unstable {
            re: worst.re,
            im: worst.im,
        })
    }

    /// `y = c x + d z_r` of an output: (c, d) with c of length states and d of length
    /// corners.
    pub fn output_map(&self, output: CarOutput) -> (RowDVector<f64>, RowDVector<f64>) {
        let m = &self.model;
        let n = m.coordinates();
        let nc = m.corner_count();
        let mut c = RowDVector::zeros(2 * n);
        let mut d = RowDVector::zeros(nc);
        let acceleration = |k: usize, c: &mut RowDVector<f64>, d: &mut RowDVector<f64>, w: f64| {
            *c += self.a.row(n + k) * w;
            *d += self.b.row(n + k) * w;
        };
        let full = m.kind == VehicleModel::Full;
        match output.kind {
            CarOutputKind::Heave => c[HEAVE] = 1.0,
            CarOutputKind::Pitch => c[PITCH] = 1.0,
            CarOutputKind::Roll => {
                if full {
                    c[ROLL] = 1.0;
                }
            }
            CarOutputKind::HeaveAcceleration => acceleration(HEAVE, &mut c, &mut d, 1.0),
            CarOutputKind::PitchAcceleration => acceleration(PITCH, &mut c, &mut d, 1.0),
            CarOutputKind::RollAcceleration => {
                if full {
                    acceleration(ROLL, &mut c, &mut d, 1.0);
                }
            }
            CarOutputKind::SeatAcceleration => {
                acceleration(HEAVE, &mut c, &mut d, 1.0);
                acceleration(PITCH, &mut c, &mut d, m.seat_m.0);
                if full {
                    acceleration(ROLL, &mut c, &mut d, m.seat_m.1);
                }
            }
            kind => {
                let i = output.corner.unwrap_or(0).min(nc - 1);
                match kind {
                    CarOutputKind::Travel => {
                        c.columns_mut(0, n).copy_from(&m.travels.row(i));
                    }
                    CarOutputKind::Tyre | CarOutputKind::TyreLoadRatio => {
                        let scale = if kind == CarOutputKind::Tyre {
                            1.0
                        } else {
                            -m.corners[i].values.tyre_stiffness / m.static_wheel_load_n[i]
                        };
                        c.columns_mut(0, n).copy_from(&(m.axles.row(i) * scale));
                        d[i] = -scale;
                    }
                    CarOutputKind::Force => {
                        c.copy_from(&self.law.state_gain.row(i));
                        d.copy_from(&self.law.road_gain.row(i));
                    }
                    _ => {
                        c.columns_mut(n, n).copy_from(&(-m.travels.row(i)));
                    }
                }
            }
        }
        (c, d)
    }
}

/// One frequency response: for every output, H(f) per metre of road at the reference
/// wheel, on a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct CarFrequencyResponse {
    /// The grid (Hz).
    pub frequencies_hz: Vec<f64>,
    /// The outputs, in the order of `values`.
    pub outputs: Vec<CarOutput>,
    /// values[k][i]: output k at frequency i.
    pub values: Vec<Vec<Complex<f64>>>,
}

/// The transfer matrix H(jω) = C (jωI − A)⁻¹ B + D of the rows `maps` (outputs × corners).
pub fn transfer_matrix(
    closed_loop: &CarClosedLoop,
    maps: &[(RowDVector<f64>, RowDVector<f64>)],
    f_hz: f64,
) -> Result<DMatrix<Complex<f64>>, AnalysisError> {
    let n = closed_loop.a.nrows();
    let nc = closed_loop.b.ncols();
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let mut m = closed_loop.a.map(|v| Complex::new(-v, 0.0));
    for k in 0..n {
        m[(k, k)] += Complex::new(0.0, w);
    }
    let rhs = closed_loop.b.map(|v| Complex::new(v, 0.0));
    let x = m
        .lu()
        .solve(&rhs)
        .ok_or(AnalysisError::SingularAt { frequency_hz: f_hz })?;
    let mut h = DMatrix::zeros(maps.len(), nc);
    for (k, (c, d)) in maps.iter().enumerate() {
        for j in 0..nc {
            let mut s = Complex::new(d[j], 0.0);
            for i in 0..n {
                s += x[(i, j)] * c[i];
            }
            h[(k, j)] = s;
        }
    }
    if h.iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
        return Err(AnalysisError::SingularAt { frequency_hz: f_hz });
    }
    Ok(h)
}

/// The transfer matrix of output rows to weighted road inputs through the Hessenberg form
/// of the loop ([`crate::linalg::hessenberg`], Laub 1981): the loop matrix is reduced
/// once, and each frequency costs O(n²) per input instead of a dense complex LU. Equal to
/// [`transfer_matrix`] times the input weights to rounding (tested).
#[derive(Debug, Clone, PartialEq)]
pub struct CarTransfer {
    realisation: crate::linalg::hessenberg::HessenbergRealisation,
}

impl CarTransfer {
    /// The outputs `maps` (rows `y = c x + d z_r`) for the road inputs given by the columns
    /// of `input_weights` (corners × inputs: input j moves corner i's road by weight
    /// (i, j); the identity gives [`transfer_matrix`]).
    ///
    /// # Errors
    /// [`AnalysisError::NonFinite`] when the loop, an output row or a weight is not finite
    /// or the shapes disagree.
    pub fn new(
        closed_loop: &CarClosedLoop,
        maps: &[(RowDVector<f64>, RowDVector<f64>)],
        input_weights: &DMatrix<f64>,
    ) -> Result<Self, AnalysisError> {
        let n = closed_loop.a.nrows();
        let nc = closed_loop.b.ncols();
        let fail = || AnalysisError::NonFinite {
            what: "the closed loop's state-space model".into(),
        };
        if input_weights.nrows() != nc || maps.iter().any(|(c, d)| c.len() != n || d.len() != nc) {
            return Err(fail());
        }
        let c = DMatrix::from_fn(maps.len(), n, |k, i| maps[k].0[i]);
        let d = DMatrix::from_fn(maps.len(), nc, |k, i| maps[k].1[i]);
        let b = &closed_loop.b * input_weights;
        let d = d * input_weights;
        let realisation =
            crate::linalg::hessenberg::HessenbergRealisation::new(&closed_loop.a, &b, &c, &d)
                .ok_or_else(fail)?;
        Ok(Self { realisation })
    }

    /// The number of outputs (rows).
    pub fn outputs(&self) -> usize {
        self.realisation.outputs()
    }

    /// The number of inputs (columns).
    pub fn inputs(&self) -> usize {
        self.realisation.inputs()
    }

    /// H(j2πf) into `out`, row-major outputs × inputs (f in Hz).
    ///
    /// # Errors
    /// [`AnalysisError::SingularAt`] when j2πf I − A is singular to working precision or a
    /// value is not finite (also for `out` of the wrong length).
    pub fn evaluate(&mut self, f_hz: f64, out: &mut [Complex<f64>]) -> Result<(), AnalysisError> {
        let w = 2.0 * std::f64::consts::PI * f_hz;
        if self.realisation.evaluate(w, out) {
            Ok(())
        } else {
            Err(AnalysisError::SingularAt { frequency_hz: f_hz })
        }
    }

    /// H(j2πf) as a matrix (outputs × inputs).
    ///
    /// # Errors
    /// As [`CarTransfer::evaluate`].
    pub fn matrix(&mut self, f_hz: f64) -> Result<DMatrix<Complex<f64>>, AnalysisError> {
        let (p, q) = (self.outputs(), self.inputs());
        let mut out = vec![Complex::new(0.0, 0.0); p * q];
        self.evaluate(f_hz, &mut out)?;
        Ok(DMatrix::from_row_slice(p, q, &out))
    }
}

/// The frequency response of every output in `outputs` to the road input `input` at
/// `speed_m_per_s` (None: no wheelbase delay), exact (one complex solve per frequency).
pub fn car_frequency_response(
    closed_loop: &CarClosedLoop,
    outputs: &[CarOutput],
    input: CarInput,
    speed_m_per_s: Option<f64>,
    frequencies_hz: &[f64],
) -> Result<CarFrequencyResponse, AnalysisError> {
    let maps: Vec<_> = outputs.iter().map(|&o| closed_loop.output_map(o)).collect();
    let wheels = input.wheels(&closed_loop.model, speed_m_per_s);
    let mut values = vec![Vec::with_capacity(frequencies_hz.len()); outputs.len()];
    for &f in frequencies_hz {
        if !(f.is_finite() && f > 0.0) {
            return Err(AnalysisError::Grid(format!(
                "frequency {f} Hz: every frequency must be finite and > 0"
            )));
        }
        let h = transfer_matrix(closed_loop, &maps, f)?;
        let w = 2.0 * std::f64::consts::PI * f;
        let p: Vec<Complex<f64>> = wheels
            .iter()
            .map(|&(a, tau)| Complex::from_polar(a, -w * tau))
            .collect();
        for (k, column) in values.iter_mut().enumerate() {
            let mut s = Complex::new(0.0, 0.0);
            for (j, pj) in p.iter().enumerate() {
                s += h[(k, j)] * pj;
            }
            column.push(s);
        }
    }
    Ok(CarFrequencyResponse {
        frequencies_hz: frequencies_hz.to_vec(),
        outputs: outputs.to_vec(),
        values,
    })
}

/// A road step: the input's pattern of `amplitude_m` (the rear wheels L/V later at a
/// speed), sampled every `time_step_s` from 0 for `samples` samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarStep {
    /// Which wheels step, and with which sign.
    pub input: CarInput,
    /// V (m/s) for the wheelbase delay L/V; None: every wheel at t = 0.
    pub speed_m_per_s: Option<f64>,
    /// Step height (m).
    pub amplitude_m: f64,
    /// Sample interval h (s).
    pub time_step_s: f64,
    /// Number of samples, from t = 0.
    pub samples: usize,
}

/// The exact response to a road step; `emit(t, values)` gets the outputs at each sample,
/// in the order of `outputs`.
pub fn car_step_response_into<F>(
    closed_loop: &CarClosedLoop,
    outputs: &[CarOutput],
    step: &CarStep,
    mut emit: F,
) -> Result<(), AnalysisError>
where
    F: FnMut(f64, &[f64]) -> Result<(), AnalysisError>,
{
    let maps: Vec<_> = outputs.iter().map(|&o| closed_loop.output_map(o)).collect();
    let wheels = step.input.wheels(&closed_loop.model, step.speed_m_per_s);
    let (h, amplitude_m, samples) = (step.time_step_s, step.amplitude_m, step.samples);
    let disc = Discretisation::new(&closed_loop.a, &closed_loop.b, h)?;
    // The step times (s), each with its jump vector.
    let mut times: Vec<f64> = wheels.iter().map(|&(_, tau)| tau).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let nc = wheels.len();
    let jumps: Vec<(f64, DVector<f64>)> = times
        .iter()
        .map(|&t| {
            let v = DVector::from_iterator(
                nc,
                wheels
                    .iter()
                    .map(|&(a, tau)| if tau == t { a * amplitude_m } else { 0.0 }),
            );
            (t, v)
        })
        .collect();
    // Steps that fall strictly inside an interval (k h, (k+1) h): the partial hold.
    let mut partial: Vec<(usize, DMatrix<f64>, DVector<f64>)> = Vec::new();
    for (t, v) in &jumps {
        let k = (t / h).floor();
        let offset = t - k * h;
        if offset > 1e-12 * h && (h - offset) > 1e-12 * h {
            let rest = Discretisation::new(&closed_loop.a, &closed_loop.b, h - offset)?;
            partial.push((k as usize, rest.hold_input, v.clone()));
        }
    }
    let on_grid = |t: f64, at: f64| -> bool {
        // A step at `t` counts from sample time `at` when it is there or earlier (to
        // rounding of the grid).
        t <= at + 1e-12 * h
    };
    let mut x = DVector::zeros(closed_loop.a.nrows());
    let mut u = DVector::zeros(nc);
    let mut y = vec![0.0; outputs.len()];
    for k in 0..samples {
        let t = k as f64 * h;
        // The road at t_k (right-continuous): every jump at or before t_k.
        u.fill(0.0);
        for (tj, v) in &jumps {
            if on_grid(*tj, t) {
                u += v;
            }
        }
        for (o, (c, d)) in maps.iter().enumerate() {
            y[o] = (c * &x)[0] + (d * &u)[0];
        }
        if y.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::NonFinite {
                what: "the step response".into(),
            });
        }
        emit(t, &y)?;
        let mut next = &disc.transition * &x + &disc.hold_input * &u;
        for (kk, rest, v) in &partial {
            if *kk == k {
                next += rest * v;
            }
        }
        x = next;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Study;
    use crate::vehicle::design::{car_law, CarController};

    /// The Hessenberg route (Laub) against the dense complex LU route, every output of the
    /// full car, every law, at frequencies from below the body modes to far above the
    /// wheel hop. Both solve (jωI − A) X = B backward stably: each computed column x̂_j is
    /// exact for a matrix within c n ε ‖jωI − A‖ of the true one, so
    /// ‖x̂_j − x_j‖ ≤ c n ε κ ‖x_j‖ with κ the condition number of jωI − A (from its
    /// singular values), and an output row c_k adds its own rounding n ε ‖c_k‖ ‖x_j‖. With
    /// c = 10 (the growth of partial pivoting on these matrices is small) the two routes
    /// agree within 2 · 10 n ε (κ + 1) ‖c_k‖ ‖x_j‖ + 4 ε |d_kj|.
    #[test]
    fn the_hessenberg_route_equals_the_lu_route() {
        let study = Study::PASSENGER_CAR;
        let model = CarModel::of_kind(&study.car, VehicleModel::Full);
        let outputs = CarOutput::all(&model);
        let mut worst: f64 = 0.0;
        for controller in CarController::ALL {
            let law = car_law(&study, &model, controller, None).unwrap();
            let cl = CarClosedLoop::new(&model, &law);
            let maps: Vec<_> = outputs.iter().map(|&o| cl.output_map(o)).collect();
            let nc = cl.b.ncols();
            let n = cl.a.nrows();
            let mut fast = CarTransfer::new(&cl, &maps, &DMatrix::identity(nc, nc)).unwrap();
            for f in [0.02, 0.5, 1.1, 3.0, 9.5, 14.0, 60.0, 800.0, 2.0e4] {
                let lu = transfer_matrix(&cl, &maps, f).unwrap();
                let h = fast.matrix(f).unwrap();
                let w = std::f64::consts::TAU * f;
                let mut m = cl.a.map(|v| Complex::new(-v, 0.0));
                for k in 0..n {
                    m[(k, k)] += Complex::new(0.0, w);
                }
                let sv = m.clone().singular_values();
                let kappa = sv.max() / sv.min();
                let x = m.lu().solve(&cl.b.map(|v| Complex::new(v, 0.0))).unwrap();
                let eps = f64::EPSILON;
                for (k, (c, d)) in maps.iter().enumerate() {
                    for j in 0..nc {
                        let bound = 2.0
                            * 10.0
                            * n as f64
                            * eps
                            * (kappa + 1.0)
                            * c.norm()
                            * x.column(j).norm()
                            + 4.0 * eps * d[j].abs();
                        let diff = (h[(k, j)] - lu[(k, j)]).norm();
                        if bound > 0.0 {
                            worst = worst.max(diff / bound);
                        }
                        assert!(
                            diff <= bound,
                            "{controller:?} {} at {f} Hz, wheel {j}: {} vs {} (κ = {kappa:e})",
                            outputs[k].key(&model),
                            h[(k, j)],
                            lu[(k, j)]
                        );
                    }
                }
            }
        }
        eprintln!("Hessenberg vs LU: largest difference / bound = {worst:e}");
    }
}
