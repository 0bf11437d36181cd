//! Frequency response of a linear model to its harmonic forcing: amplitude and phase of every
//! output against the forcing speed, from one complex linear solve per speed.
//!
//! The model's [`LinearForm`] at the chosen parameter values is `ẋ = A·x + b + g·sin ψ`, the
//! phase `ψ = k·θ` a multiple of a clock state `θ` (the crank angle, `θ̇ = ω`, so `Ω = k·ω`).
//! Without the clock, `A_r` is the rest of `A` ([`steady::reduced`]). When every eigenvalue of
//! `A_r` has a negative real part ([`steady::check_stable`]) every motion tends to the periodic
//! steady state whose harmonic part is `x_r(ψ) = Im(X·e^{iψ})` with
//!
//! `(iΩ·I − A_r)·X = g_r`,
//!
//! a complex `n − 1` system solved by LU with partial pivoting (nalgebra) at each speed.
//!
//! The outputs are read off the model itself, not from a hand-kept output matrix: for a linear
//! model its `calculate_values` is affine in the state and in `sin ψ`, `y = C·x_r + d·sin ψ +
//! y₀`, so the output phasor `Y = C·X + d` (with `y(ψ) = Im(Y·e^{iψ})` about its mean) follows
//! from three evaluations: `Re Y = y(x_r = Re X, ψ = π/2) − y₀` and `Im Y = y(x_r = Im X,
//! ψ = 0) − y₀`, `y₀ = y(0, ψ = 0)`. The amplitude is `|Y|` and the phase `arg Y`:
//! `y = |Y|·sin(ψ + arg Y)`, so a negative phase is a lag behind `sin ψ`, the imbalance force
//! `F_u = U·Ω²·sin ψ`. The constant part (the equilibrium under `b`: the reaction moment's
//! static deflection) is not part of the response.

use fmu_runtime::nalgebra::{Complex, DMatrix, DVector};
use fmu_runtime::solver::steady;
use fmu_runtime::variables::{Causality, Store, Type};
use fmu_runtime::{LinearForm, Model};

/// Why a frequency response cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrequencyError {
    #[error("{0:?} is not a variable of the model")]
    UnknownVariable(String),
    #[error("{0:?} is not a parameter or an input of the model, so it cannot be set")]
    NotSettable(String),
    #[error("{name} = {value} is not a finite number")]
    NotFinite { name: String, value: f64 },
    #[error("the speed {0} rad/s is not positive")]
    Speed(f64),
    #[error("the parameter values are rejected by the model: {0}")]
    Rejected(String),
    #[error("the model has no linear form at these parameter values (a non-linear support, c_d3 > 0?)")]
    NotLinear,
    #[error("the model has no harmonic forcing at these parameter values")]
    NoForcing,
    #[error("{0}")]
    NoSteadyState(String),
}

/// Amplitudes and phases of every output at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// The value of the speed variable (rad/s).
    pub speed: f64,
    /// Forcing frequency `Ω = k·ω` (rad/s).
    pub frequency: f64,
    /// Amplitude `|Y|` of each output, in the order of [`Response::outputs`] (SI units).
    pub amplitude: Vec<f64>,
    /// Phase `arg Y` of each output (rad, in (−π, π]), relative to `sin ψ`.
    pub phase: Vec<f64>,
}

/// A frequency response: the outputs' names and one [`Point`] per speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    pub outputs: Vec<&'static str>,
    /// SI unit of each output ("" where the model declares none).
    pub units: Vec<&'static str>,
    pub points: Vec<Point>,
}

impl Response {
    /// Index of output `name` in [`Response::outputs`].
    pub fn output(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|&o| o == name)
    }

    /// `(speed, amplitude, phase)` of output `name` at every speed.
    pub fn curve(&self, name: &str) -> Option<Vec<(f64, f64, f64)>> {
        let i = self.output(name)?;
        Some(self.points.iter().map(|p| (p.speed, p.amplitude[i], p.phase[i])).collect())
    }
}

/// The frequency response of `model` at `parameters` (name, value: any Real parameter or input)
/// for each value of the speed variable `speed` (rad/s) in `speeds`.
pub fn frequency_response<M: Model>(model: &M, parameters: &[(&str, f64)], speed: &str, speeds: &[f64]) -> Result<Response, FrequencyError> {
    let info = model.info();
    let mut store = Store::with_start_values(info);
    let settable = |name: &str| -> Result<u32, FrequencyError> {
        let v = info.variables.iter().find(|v| v.name == name && matches!(v.ty, Type::Real { .. })).ok_or_else(|| FrequencyError::UnknownVariable(name.into()))?;
        match v.causality {
            Causality::Parameter | Causality::Input => Ok(v.value_reference),
            _ => Err(FrequencyError::NotSettable(name.into())),
        }
    };
    for &(name, value) in parameters {
        let vr = settable(name)?;
        if !value.is_finite() {
            return Err(FrequencyError::NotFinite { name: name.into(), value });
        }
        store.reals[vr as usize] = value;
    }
    let speed_vr = settable(speed)? as usize;
    let outputs: Vec<_> = info.variables.iter().filter(|v| v.causality == Causality::Output && matches!(v.ty, Type::Real { .. })).collect();
    let n = info.states.len();
    let mut form = LinearForm::zeros(n);
    let mut checked: Option<DMatrix<f64>> = None;
    let mut points = Vec::with_capacity(speeds.len());
    let y = |store: &mut Store, x: &[f64]| -> Vec<f64> {
        model.calculate_values(store, 0.0, x);
        outputs.iter().map(|v| store.reals[v.value_reference as usize]).collect()
    };
    for &omega in speeds {
        if !(omega > 0.0 && omega.is_finite()) {
            return Err(FrequencyError::Speed(omega));
        }
        store.reals[speed_vr] = omega;
        model.check(&store).map_err(FrequencyError::Rejected)?;
        if !model.linear_form(&store, &mut form) {
            return Err(FrequencyError::NotLinear);
        }
        let harmonic = form.harmonic.clone().ok_or(FrequencyError::NoForcing)?;
        let reduced = steady::reduced(&form).map_err(FrequencyError::NoSteadyState)?;
        // The eigenvalues once per state matrix: a sweep over the speed alone keeps `A`.
        if checked.as_ref() != Some(&reduced.a) {
            steady::check_stable(&reduced.a).map_err(FrequencyError::NoSteadyState)?;
            checked = Some(reduced.a.clone());
        }
        let frequency = harmonic.frequency;
        let m = reduced.rest.len();
        let system = DMatrix::from_fn(m, m, |i, j| Complex::new(-reduced.a[(i, j)], if i == j { frequency } else { 0.0 }));
        let g = DVector::from_fn(m, |i, _| Complex::new(harmonic.g[reduced.rest[i]], 0.0));
        let phasor = system.lu().solve(&g).ok_or_else(|| FrequencyError::NoSteadyState(format!("iΩ·I − A is singular at Ω = {frequency} rad/s")))?;
        let mut x = vec![0.0; n];
        let y0 = y(&mut store, &x);
        let clock = harmonic.phase_state;
        x[clock] = std::f64::consts::FRAC_PI_2 / harmonic.phase_factor;
        for (k, &i) in reduced.rest.iter().enumerate() {
            x[i] = phasor[k].re;
        }
        let re = y(&mut store, &x);
        x[clock] = 0.0;
        for (k, &i) in reduced.rest.iter().enumerate() {
            x[i] = phasor[k].im;
        }
        let im = y(&mut store, &x);
        let output: Vec<Complex<f64>> = (0..outputs.len()).map(|j| Complex::new(re[j] - y0[j], im[j] - y0[j])).collect();
        points.push(Point { speed: omega, frequency, amplitude: output.iter().map(|c| c.norm()).collect(), phase: output.iter().map(|c| c.arg()).collect() });
    }
    let units = outputs.iter().map(|v| match v.ty { Type::Real { unit, .. } => unit.unwrap_or(""), _ => "" }).collect();
    Ok(Response { outputs: outputs.iter().map(|v| v.name).collect(), units, points })
}

/// The response as CSV: the speed in rad/s and rpm, then the amplitude (SI unit) and the phase
/// (rad) of every output, every number in full (shortest round trip).
pub fn to_csv(response: &Response) -> String {
    let mut csv = String::from("omega [rad/s],omega [rpm]");
    for (name, unit) in response.outputs.iter().zip(&response.units) {
        let unit = if unit.is_empty() { "1" } else { unit };
        csv.push_str(&format!(",amplitude {name} [{unit}],phase {name} [rad]"));
    }
    csv.push('\n');
    for p in &response.points {
        csv.push_str(&format!("{},{}", p.speed, rpm(p.speed)));
        for (a, f) in p.amplitude.iter().zip(&p.phase) {
            csv.push_str(&format!(",{a},{f}"));
        }
        csv.push('\n');
    }
    csv
}

/// A crank speed in rad/s as revolutions per minute.
pub fn rpm(omega: f64) -> f64 {
    omega * 60.0 / std::f64::consts::TAU
}

/// `count` speeds evenly spaced from `from` to `to` (both included).
pub fn speeds(from: f64, to: f64, count: usize) -> Vec<f64> {
    match count {
        0 => Vec::new(),
        1 => vec![from],
        _ => (0..count).map(|i| from + (to - from) * i as f64 / (count - 1) as f64).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tractor_engine::TractorEngine;

    fn model() -> TractorEngine {
        TractorEngine::default()
    }

    #[test]
    fn bad_parameters_are_named() {
        let m = model();
        let e = frequency_response(&m, &[("c_x", 1.0)], "omega", &[100.0]).unwrap_err();
        assert_eq!(e, FrequencyError::UnknownVariable("c_x".into()));
        let e = frequency_response(&m, &[("y_d", 1.0)], "omega", &[100.0]).unwrap_err();
        assert_eq!(e, FrequencyError::NotSettable("y_d".into()));
        let e = frequency_response(&m, &[("c_d", -1.0)], "omega", &[100.0]).unwrap_err();
        assert!(matches!(e, FrequencyError::Rejected(ref s) if s.contains("c_d")), "{e}");
        let e = frequency_response(&m, &[], "omega", &[0.0]).unwrap_err();
        assert_eq!(e, FrequencyError::Speed(0.0));
        let e = frequency_response(&m, &[("c_d3", 1e9)], "omega", &[100.0]).unwrap_err();
        assert_eq!(e, FrequencyError::NotLinear);
    }

    /// The imbalance force is an output: its phasor is `U·Ω²` at phase 0, whatever the supports.
    #[test]
    fn the_forcing_output_has_its_own_amplitude_and_zero_phase() {
        let r = frequency_response(&model(), &[("c_d", 300e3)], "omega", &[80.0, 150.0]).unwrap();
        let f_u = r.output("F_u").unwrap();
        for p in &r.points {
            let store = Store::with_start_values(model().info());
            let u = store.reals[tractor_engine::interface::vr::U as usize];
            let expected = u * p.frequency * p.frequency;
            assert!((p.amplitude[f_u] - expected).abs() <= 1e-12 * expected, "{} vs {expected}", p.amplitude[f_u]);
            assert!(p.phase[f_u].abs() <= 1e-12);
        }
    }
}
