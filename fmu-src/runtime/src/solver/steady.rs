//! The periodic steady state of a linear form: the motion every solution of
//! `ẋ = A·x + b + g·sin ψ`, `ψ̇ = Ω`, tends to when `A` is asymptotically stable, evaluated at
//! a given phase — so that a simulation can start on it instead of going through the start
//! transient.
//!
//! The phase is a multiple of one state (a crank angle, [`Harmonic`]) whose derivative is a
//! constant, so that state is a clock: its row of `A` and its column must be zero (nothing
//! feeds back into it, it feeds nothing linearly) and the forcing must not drive it. The other
//! states `x_r` obey `ẋ_r = A_r·x_r + b_r + g_r·sin ψ` with `A_r` the rest of `A`. By
//! superposition their steady motion is
//!
//! `x_r(ψ) = x_c + u·sin ψ + v·cos ψ`, `A_r·x_c = −b_r`, `(iΩ·I − A_r)·(u + i·v) = g_r`,
//!
//! the constant part the equilibrium of the constant forcing and the harmonic part the
//! particular solution the exact stepper uses (`Im(X·e^{iψ})`, [`super::exact`]), here from
//! the real form of the complex system, `[[−A_r, −Ω·I], [Ω·I, −A_r]]·[u; v] = [g_r; 0]`.
//! Both are unique when `A_r` has no eigenvalue on the imaginary axis; the steady state is the
//! limit of the motion only when every eigenvalue of `A_r` has a negative real part, which is
//! checked first (eigenvalues from nalgebra's real Schur decomposition, with a bounded number
//! of iterations): an undamped or unstable system is refused with a message.

use nalgebra::{DMatrix, DVector};

use crate::model::{Harmonic, LinearForm};

/// Sweeps of the Schur decomposition before the eigenvalue test gives up.
const MAX_SCHUR_ITERATIONS: usize = 10_000;

/// Overwrites every state of `x` except the phase state with the periodic steady state of
/// `form` at the phase `x` holds (the phase state is left as it is). A form without a harmonic
/// has its equilibrium `x_c` as steady state; then no state is a clock, and all of `x` is set.
/// `Err` says why there is no steady state to start from; `x` is then unchanged.
pub fn periodic_steady_state(form: &LinearForm, x: &mut [f64]) -> Result<(), String> {
    let n = form.a.nrows();
    if x.len() != n {
        return Err(format!("the linear form has {n} states, the state vector {}", x.len()));
    }
    let Reduced { rest, a, b } = reduced(form)?;
    check_stable(&a)?;
    let constant = a.clone().lu().solve(&(-&b)).ok_or("the state matrix is singular: the constant forcing has no unique equilibrium")?;
    let mut steady = constant;
    if let Some(h) = &form.harmonic {
        let (sin, cos) = h.phase(x).sin_cos();
        let (u, v) = harmonic_amplitudes(&a, h, &rest)?;
        steady += u * sin + v * cos;
    }
    if !steady.iter().all(|v| v.is_finite()) {
        return Err("the periodic steady state is not finite".into());
    }
    for (k, &i) in rest.iter().enumerate() {
        x[i] = steady[k];
    }
    Ok(())
}

/// A linear form without its clock: the states other than the harmonic's phase state
/// (`rest`, in order) and their rows and columns of `A` and entries of `b`.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduced {
    pub rest: Vec<usize>,
    pub a: DMatrix<f64>,
    pub b: DVector<f64>,
}

/// `form` without its clock, after checking that the phase state is one (its row and column of
/// `A` zero, the forcing not driving it) and that the form is finite and square.
pub fn reduced(form: &LinearForm) -> Result<Reduced, String> {
    let n = form.a.nrows();
    if form.a.ncols() != n || form.b.len() != n || form.harmonic.as_ref().is_some_and(|h| h.g.len() != n) {
        return Err(format!("the linear form has {}×{} A and {} b entries", n, form.a.ncols(), form.b.len()));
    }
    let clock = form.harmonic.as_ref().map(|h| h.phase_state);
    if let Some(p) = clock {
        let h = form.harmonic.as_ref().expect("a clock comes from a harmonic");
        if p >= n {
            return Err(format!("the harmonic's phase state {p} is not one of the {n} states"));
        }
        if (0..n).any(|j| form.a[(p, j)] != 0.0 || (j != p && form.a[(j, p)] != 0.0)) || h.g[p] != 0.0 {
            return Err(format!("state {p}, the harmonic's phase, is coupled to the other states: it is not a clock"));
        }
    }
    let rest: Vec<usize> = (0..n).filter(|&i| Some(i) != clock).collect();
    let m = rest.len();
    let a = DMatrix::from_fn(m, m, |i, j| form.a[(rest[i], rest[j])]);
    let b = DVector::from_fn(m, |i, _| form.b[rest[i]]);
    if !a.iter().chain(b.iter()).all(|v| v.is_finite()) {
        return Err("the linear form is not finite".into());
    }
    Ok(Reduced { rest, a, b })
}

/// `(u, v)` of the harmonic part `u·sin ψ + v·cos ψ` for the reduced matrix `a`.
fn harmonic_amplitudes(a: &DMatrix<f64>, h: &Harmonic, rest: &[usize]) -> Result<(DVector<f64>, DVector<f64>), String> {
    let m = a.nrows();
    let omega = h.frequency;
    if !omega.is_finite() || !h.g.iter().all(|v| v.is_finite()) {
        return Err("the harmonic forcing is not finite".into());
    }
    let mut system = DMatrix::zeros(2 * m, 2 * m);
    system.view_mut((0, 0), (m, m)).copy_from(&(-a));
    system.view_mut((m, m), (m, m)).copy_from(&(-a));
    for i in 0..m {
        system[(i, m + i)] = -omega;
        system[(m + i, i)] = omega;
    }
    let mut rhs = DVector::zeros(2 * m);
    for (k, &i) in rest.iter().enumerate() {
        rhs[k] = h.g[i];
    }
    let uv = system.lu().solve(&rhs).ok_or("the forcing frequency is an eigenfrequency of the undamped system (resonance)")?;
    Ok((uv.rows(0, m).into_owned(), uv.rows(m, m).into_owned()))
}

/// `Ok` when every eigenvalue of `a` has a negative real part.
pub fn check_stable(a: &DMatrix<f64>) -> Result<(), String> {
    if a.nrows() == 0 {
        return Ok(());
    }
    let schur = nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, MAX_SCHUR_ITERATIONS)
        .ok_or("the eigenvalues of the state matrix did not converge")?;
    let eigenvalues = schur.complex_eigenvalues();
    // The largest real part, against the size of the matrix: a damping too small to tell
    // from rounding counts as none.
    let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let slowest = eigenvalues.iter().max_by(|p, q| p.re.total_cmp(&q.re)).expect("at least one eigenvalue");
    if slowest.re >= -1e-12 * scale {
        return Err(format!(
            "the system is not asymptotically stable (an eigenvalue {:.6e}{:+.6e}i has no negative real part), so no periodic steady state is approached",
            slowest.re, slowest.im));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillator `ÿ + 2ζω₀·ẏ + ω₀²·y = f₀ + F·sin θ`, `θ̇ = Ω`: states `(y, ẏ, θ)`.
    fn oscillator(zeta: f64, w0: f64, f0: f64, force: f64, omega: f64) -> LinearForm {
        let mut form = LinearForm::zeros(3);
        form.a[(0, 1)] = 1.0;
        form.a[(1, 0)] = -w0 * w0;
        form.a[(1, 1)] = -2.0 * zeta * w0;
        form.b[1] = f0;
        form.b[2] = omega;
        let mut g = DVector::zeros(3);
        g[1] = force;
        form.harmonic = Some(Harmonic { g, frequency: omega, phase_state: 2, phase_factor: 1.0 });
        form
    }

    /// Against the textbook steady response `y = f₀/ω₀² + Y·sin(θ − φ)`, with
    /// `Y = F/√((ω₀² − Ω²)² + (2ζω₀Ω)²)` and `tan φ = 2ζω₀Ω/(ω₀² − Ω²)`.
    #[test]
    fn the_damped_oscillator_against_its_closed_form() {
        let (zeta, w0, f0, force, omega) = (0.05, 30.0, 9.81, 2.0, 41.0);
        let form = oscillator(zeta, w0, f0, force, omega);
        for theta in [0.0, 0.7, 2.0, 5.5, 1234.5] {
            let mut x = [f64::NAN, f64::NAN, theta];
            periodic_steady_state(&form, &mut x).unwrap();
            let (re, im) = (w0 * w0 - omega * omega, 2.0 * zeta * w0 * omega);
            let amplitude = force / (re * re + im * im).sqrt();
            let lag = im.atan2(re);
            let y = f0 / (w0 * w0) + amplitude * (theta - lag).sin();
            let y_dot = amplitude * omega * (theta - lag).cos();
            // sin(θ − φ) of the reference rounds θ − φ: an error of ε·θ in the phase.
            let tolerance = 1e-14 * theta.max(1.0);
            assert!((x[0] - y).abs() <= tolerance * y.abs().max(amplitude), "θ = {theta}: y {} against {y}", x[0]);
            assert!((x[1] - y_dot).abs() <= tolerance * amplitude * omega, "θ = {theta}: ẏ {} against {y_dot}", x[1]);
            assert_eq!(x[2], theta, "the clock is left as it is");
        }
    }

    #[test]
    fn an_undamped_or_coupled_system_is_refused() {
        let mut x = [0.0, 0.0, 0.0];
        let undamped = oscillator(0.0, 30.0, 1.0, 1.0, 10.0);
        assert!(periodic_steady_state(&undamped, &mut x).unwrap_err().contains("not asymptotically stable"));
        let mut coupled = oscillator(0.1, 30.0, 1.0, 1.0, 10.0);
        coupled.a[(1, 2)] = 1.0;
        assert!(periodic_steady_state(&coupled, &mut x).unwrap_err().contains("not a clock"));
        assert_eq!(x, [0.0, 0.0, 0.0], "nothing written");
    }
}
