//! Exact discretization of a linear model over one communication step.
//!
//! For `ẋ = A·x + b + g·sin(ψ₀ + Ω·τ)` with everything constant over the step of length `h`:
//!
//! `x(h) = Φ·(x₀ − x_p(0)) + x_p(h) + Γ·b`, where `Φ = e^{A·h}`, `Γ = ∫₀ʰ e^{A·s} ds`, and
//! `x_p(τ) = Im(X·e^{i(ψ₀ + Ω·τ)})` with `(iΩ·I − A)·X = g` is the particular solution of the
//! harmonic forcing.
//!
//! `Φ` and `Γ` come from one matrix exponential of the block matrix `[[A, I], [0, 0]]·h`
//! (C. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans. Automat.
//! Control 23 (1978) 395–404), computed by nalgebra's scaling-and-squaring Padé algorithm; they
//! are recomputed only when `A` or `h` change. `X` is recomputed only when `A`, `Ω` or `g`
//! change. When `iΩ` is (numerically) an eigenvalue of `A` — undamped resonance, where the
//! particular solution above does not exist — the step falls back to the exponential of the
//! system augmented with the oscillator `ṡ = Ω·c, ċ = −Ω·s` driving the forcing, which is exact
//! in every case.
//!
//! Ramp inputs (FMI 2.0 input derivatives) add a forcing growing linearly over the step,
//! `ẋ = A·x + b + b₁·τ + …` ([`ExactStepper::step_with_ramp`]). By superposition its part of
//! `x(h)` is `Γ₂·b₁` with `Γ₂ = ∫₀ʰ e^{A·(h−s)}·s ds`, the top-right block of the exponential of
//! `[[A, I, 0], [0, 0, I], [0, 0, 0]]·h` (Van Loan, the same paper); cached with `A` and `h`.
//!
//! **When the form changes.** A co-simulation that moves the support's stiffness, damping or the
//! engine speed at every step would pay the exponential (and the harmonic solve) at every step
//! and use it once. So a step whose `A` or harmonic forcing differs from the previous step's
//! does not form `Φ`, `Γ` or `X`: it applies `e^{M·h}` to one vector ([`super::action`], Taylor
//! series with scaling, matrix–vector products only), with `M` the system augmented with the
//! constant forcing and the oscillator `[sin ψ, cos ψ]` of the harmonic — the same augmented
//! system as at resonance, so no particular solution is needed. A step with the same `A` and
//! harmonic as the previous one (only `b` may differ) takes the cached path above, computing
//! `Φ` and `Γ` if they are missing. The choice depends only on the last step's form; an FMU
//! state records whether the form its values give is that form ([`ExactStepper::continues_with`];
//! when it is not, taking the state makes the original forget its last form too,
//! [`ExactStepper::forget_last_form`]), so a restored instance chooses as the original does.
//! Both paths are exact to rounding; they differ by a few ulps.
//!
//! Steps on a host's clock — `h = t_{k+1} − t_k` that differs from the reference step by the
//! rounding of the times — reuse the exponentials; the step length integrated is chosen by
//! [`StepClock`] (`super::step_clock`, with the bound and why it does not change the result).
//!
//! Guards (see [`super`], "Bounded work"): an exponential is computed only of a finite matrix
//! whose 1-norm is at most [`MAX_EXPONENT_NORM`], and the harmonic amplitude is used only when
//! finite; otherwise the step fails with the state unchanged, before nalgebra's panicking or
//! non-terminating paths are reached.

use nalgebra::{Complex, DMatrix, DVector};

use super::action::{Declined, ExpAction, MAX_DIMENSION};
use super::step_clock::StepClock;
use super::step_map::{HarmonicParts, Parts, StepMap};
use super::SolverError;
use crate::model::{Harmonic, LinearForm};
use crate::variables::SinCosMemo;

/// Largest 1-norm of a matrix whose exponential the stepper computes. nalgebra's Padé
/// approximation forms powers up to the tenth of its argument before scaling, so the norm must
/// stay far below `1e30` for them to be finite; at `1e10` it squares about 31 times, where the
/// rounding error of the squarings is still small. A step of the tractor at its default
/// parameters has `‖A·h‖₁ ≈ 3·10³·h/s`, so the limit allows steps of about a month.
pub const MAX_EXPONENT_NORM: f64 = 1e10;

/// `‖m‖₁`, the largest column sum of magnitudes; NaN when an entry is NaN, infinite when one
/// is infinite.
fn one_norm(m: &DMatrix<f64>) -> f64 {
    let mut largest: f64 = 0.0;
    for column in m.column_iter() {
        let sum: f64 = column.iter().map(|v| v.abs()).sum();
        if sum.is_nan() {
            return f64::NAN;
        }
        largest = largest.max(sum);
    }
    largest
}

/// `e^{m}`, or the error refusing it (see [`MAX_EXPONENT_NORM`]).
fn checked_exp(m: &DMatrix<f64>, time: f64) -> Result<DMatrix<f64>, SolverError> {
    let norm = one_norm(m);
    if norm.is_nan() || norm > MAX_EXPONENT_NORM {
        return Err(SolverError::ExponentTooLarge { time, norm });
    }
    let e = m.exp();
    if e.iter().all(|v| v.is_finite()) {
        Ok(e)
    } else {
        Err(SolverError::NonFinite { time })
    }
}

/// Below this ratio of smallest to largest pivot, `iΩ·I − A` is treated as singular.
const RESONANCE_PIVOT_RATIO: f64 = 1e-10;

/// Exact stepper with its caches.
#[derive(Debug, Clone, Default)]
pub struct ExactStepper {
    homogeneous: Option<Homogeneous>,
    harmonic: Option<HarmonicSolution>,
    /// The form may have changed since the last step: compare it with `last`.
    form_changed: bool,
    /// The form may have changed since the caches were filled: compare before reuse.
    verify_caches: bool,
    /// `A` and the harmonic forcing of the last step, to tell whether the next step's differ.
    last: Option<LastForm>,
    action: ExpAction,
    work: Work,
    /// `Γ₂` for a ramp forcing, with the `A` and `h` it belongs to.
    ramp: Option<(DMatrix<f64>, f64, DMatrix<f64>)>,
    /// Matrix exponentials computed so far (for the solver log and the caching tests).
    pub exponentials: usize,
    /// Steps taken by the action of the exponential so far.
    pub actions: usize,
    /// The step length integrated, and the state's lag behind the FMU's time.
    clock: StepClock,
    /// The cached path as one affine map ([`StepMap`]), for the form of the last step and the
    /// length in it; `None` after the form may have changed.
    map: Option<StepMap>,
}

/// What decides whether a step can use the cached `Φ`, `Γ` and `X`: the system matrix and the
/// harmonic forcing (not `b`, whose part `Γ·b` is cheap to recompute).
#[derive(Debug, Clone)]
struct LastForm {
    a: DMatrix<f64>,
    /// `(g, Ω)` of a non-zero harmonic forcing.
    harmonic: Option<(DVector<f64>, f64)>,
}

impl LastForm {
    fn matches(&self, a: &DMatrix<f64>, harmonic: Option<&Harmonic>) -> bool {
        self.a.shape() == a.shape()
            && self.a.as_slice() == a.as_slice()
            && match (&self.harmonic, harmonic) {
                (None, None) => true,
                (Some((g, w)), Some(hm)) => *w == hm.frequency && g.as_slice() == hm.g.as_slice(),
                _ => false,
            }
    }

    fn record(&mut self, a: &DMatrix<f64>, harmonic: Option<&Harmonic>) {
        if self.a.shape() == a.shape() {
            self.a.as_mut_slice().copy_from_slice(a.as_slice());
        } else {
            self.a = a.clone();
        }
        match (&mut self.harmonic, harmonic) {
            (Some((g, w)), Some(hm)) if g.len() == hm.g.len() => {
                g.as_mut_slice().copy_from_slice(hm.g.as_slice());
                *w = hm.frequency;
            }
            (slot, hm) => *slot = hm.map(|hm| (hm.g.clone(), hm.frequency)),
        }
    }
}

/// The harmonic forcing that needs the oscillator: present, non-zero and at a non-zero frequency.
fn oscillating(form: &LinearForm) -> Option<&Harmonic> {
    form.harmonic.as_ref().filter(|hm| hm.frequency != 0.0 && hm.g.as_slice().iter().any(|&v| v != 0.0))
}

#[derive(Debug, Clone)]
struct Homogeneous {
    a: DMatrix<f64>,
    h: f64,
    phi: DMatrix<f64>,
    gamma: DMatrix<f64>,
}

#[derive(Debug, Clone)]
struct HarmonicSolution {
    a: DMatrix<f64>,
    g: DVector<f64>,
    frequency: f64,
    /// Real and imaginary parts of `X`, or `None` at resonance (use the augmented exponential).
    amplitude: Option<(DVector<f64>, DVector<f64>)>,
}

/// Scratch vectors, so that a step allocates nothing once the caches are filled.
#[derive(Debug, Clone, Default)]
struct Work {
    x0: DVector<f64>,
    b: DVector<f64>,
    x1: DVector<f64>,
    /// `Γ·b`, while the step map is formed.
    gamma_b: DVector<f64>,
    /// The augmented state of an action step, and the states it keeps.
    z: Vec<f64>,
    kept: Vec<usize>,
}

/// `out = m·v` for a square column-major matrix (small: a plain loop beats the general gemv).
fn mat_vec(out: &mut DVector<f64>, m: &DMatrix<f64>, v: &DVector<f64>) {
    out.fill(0.0);
    mat_vec_add(out, m, v);
}

/// `out += m·v`.
fn mat_vec_add(out: &mut DVector<f64>, m: &DMatrix<f64>, v: &DVector<f64>) {
    let n = v.len();
    let (m, v, out) = (m.as_slice(), v.as_slice(), out.as_mut_slice());
    for (j, &vj) in v.iter().enumerate() {
        let column = &m[j * n..(j + 1) * n];
        for (o, &mij) in out.iter_mut().zip(column) {
            *o += mij * vj;
        }
    }
}

impl ExactStepper {
    pub fn new() -> ExactStepper {
        ExactStepper::default()
    }

    /// Tells the stepper that the next form may differ from the last one. Until then it trusts
    /// its caches without comparing matrices.
    pub fn form_changed(&mut self) {
        self.form_changed = true;
        self.verify_caches = true;
        self.map = None;
    }

    /// Whether a step under `next` would find the `A` and harmonic forcing of the last step
    /// (and so take the cached path).
    pub fn continues_with(&self, next: &LinearForm) -> bool {
        self.last.as_ref().is_some_and(|l| l.matches(&next.a, oscillating(next)))
    }

    /// Forgets the last step's form: the next step takes the action of the exponential.
    pub fn forget_last_form(&mut self) {
        self.last = None;
        self.form_changed();
    }

    /// Takes `form` as the last step's form: a next step under the same `A` and harmonic
    /// forcing takes the cached path (after checking the caches against it).
    pub fn set_last_form(&mut self, form: &LinearForm) {
        self.form_changed();
        self.continues(form);
        self.form_changed();
    }

    /// Whether this step continues the last step's `A` and harmonic forcing; records them.
    fn continues(&mut self, form: &LinearForm) -> bool {
        let harmonic = oscillating(form);
        let same = match &self.last {
            Some(_) if !self.form_changed => true,
            Some(l) => l.matches(&form.a, harmonic),
            None => false,
        };
        if self.form_changed || self.last.is_none() {
            match &mut self.last {
                Some(l) => l.record(&form.a, harmonic),
                None => self.last = Some(LastForm { a: form.a.clone(), harmonic: harmonic.map(|hm| (hm.g.clone(), hm.frequency)) }),
            }
        }
        self.form_changed = false;
        same
    }

    /// The step clock ([`StepClock`]).
    pub fn clock(&self) -> StepClock {
        self.clock
    }

    /// Continues with `clock` (restoring an FMU state).
    pub fn set_clock(&mut self, clock: StepClock) {
        self.clock = clock;
    }

    /// Advances `x` over the host's step `h` from `t0` under `form` (integrating the length
    /// [`StepClock`] chooses, within rounding of the times of `h`). On error `x` and the clock
    /// are unchanged.
    pub fn step(&mut self, form: &LinearForm, x: &mut [f64], h: f64, t0: f64) -> Result<(), SolverError> {
        self.step_sharing(form, x, h, t0, &SinCosMemo::default())
    }

    /// [`ExactStepper::step`], taking the sine and cosine of the starting phase through `trig`
    /// (the instance store's memo, where the model's `calculate_values` at the end of the last
    /// step may have left them).
    pub fn step_sharing(&mut self, form: &LinearForm, x: &mut [f64], h: f64, t0: f64, trig: &SinCosMemo) -> Result<(), SolverError> {
        self.advance(form, x, h, t0, trig).map(|_| ())
    }

    /// [`ExactStepper::step`], returning the length integrated.
    #[inline]
    fn advance(&mut self, form: &LinearForm, x: &mut [f64], host_step: f64, t0: f64, trig: &SinCosMemo) -> Result<f64, SolverError> {
        let mut x0 = std::mem::take(&mut self.work.x1);
        let mapped = self.advance_mapped(x, host_step, t0, trig, x0.as_mut_slice());
        self.work.x1 = x0;
        match mapped {
            Some(stepped) => stepped,
            None => {
                let (h, clock) = self.clock.plan(host_step, t0);
                self.advance_anew(form, x, h, clock, t0, trig)
            }
        }
    }

    /// `ExactStepper::advance` when the form is the last step's and its step map is formed
    /// for the length this step integrates: one product, the start state copied to `x0` (of the
    /// length of `x`). `None`, and nothing changed, when the map does not apply.
    #[inline]
    pub fn advance_mapped(&mut self, x: &mut [f64], host_step: f64, t0: f64, trig: &SinCosMemo, x0: &mut [f64]) -> Option<Result<f64, SolverError>> {
        let (h, clock) = self.clock.plan(host_step, t0);
        let map = self.map.as_ref().filter(|map| !self.form_changed && map.h == h && x0.len() == x.len())?;
        let (s0, c0) = map.phase(x).map_or((0.0, 1.0), |phase| trig.sin_cos(phase));
        let finite = map.apply(x, s0, c0, x0);
        Some(self.mapped(finite, t0, h, clock))
    }

    /// [`ExactStepper::advance`] when the step map does not apply: the action of the
    /// exponential, the resonant step, or the cached path forming the map.
    #[inline(never)]
    fn advance_anew(&mut self, form: &LinearForm, x: &mut [f64], h: f64, clock: StepClock, t0: f64, trig: &SinCosMemo) -> Result<f64, SolverError> {
        let n = x.len();
        if self.work.x0.len() != n {
            self.work = Work {
                x0: DVector::zeros(n),
                b: DVector::zeros(n),
                x1: DVector::zeros(n),
                gamma_b: DVector::zeros(n),
                z: Vec::with_capacity(n + 3),
                kept: Vec::with_capacity(n),
            };
        }
        self.work.x0.copy_from_slice(x);
        self.work.b.copy_from(&form.b);
        let mut harmonic = form.harmonic.as_ref().filter(|hm| hm.g.as_slice().iter().any(|&v| v != 0.0));
        let phase = harmonic.map_or(0.0, |hm| hm.phase(x));
        // A harmonic at zero frequency is the constant forcing g·sin ψ₀ of this step alone.
        let mut folded = false;
        if let Some(hm) = harmonic {
            if hm.frequency == 0.0 {
                self.work.b.axpy(phase.sin(), &hm.g, 1.0);
                harmonic = None;
                folded = true;
            }
        }
        if !self.continues(form) && self.action_step(form, harmonic, phase, h) {
            self.actions += 1;
            return self.finish(x, t0, h, clock);
        }
        self.refresh_homogeneous(&form.a, h, t0)?;
        let resonant = match harmonic {
            Some(hm) => {
                self.refresh_harmonic(&form.a, &hm.g, hm.frequency, t0)?;
                self.harmonic.as_ref().is_some_and(|c| c.amplitude.is_none())
            }
            None => false,
        };
        self.verify_caches = false;
        if resonant {
            let hm = harmonic.expect("resonance needs a harmonic");
            let Work { x0, b, .. } = &self.work;
            let z = augmented_step(&form.a, b, &hm.g, hm.frequency, x0, phase, h, t0)?;
            self.exponentials += 1;
            self.work.x1.copy_from(&z);
            return self.finish(x, t0, h, clock);
        }
        let c = self.homogeneous.as_ref().expect("refreshed above");
        let Work { b, gamma_b, x1, .. } = &mut self.work;
        mat_vec(gamma_b, &c.gamma, b);
        let amplitude = self.harmonic.as_ref().and_then(|c| c.amplitude.as_ref());
        let parts = Parts {
            phi: c.phi.as_slice(),
            gamma_b: gamma_b.as_slice(),
            harmonic: harmonic.zip(amplitude).map(|(hm, (p, q))| {
                let (sin_wh, cos_wh) = (hm.frequency * h).sin_cos();
                HarmonicParts { p: p.as_slice(), q: q.as_slice(), sin_wh, cos_wh, phase_state: hm.phase_state, phase_factor: hm.phase_factor }
            }),
        };
        let map = StepMap::new(h, n, parts);
        let (s0, c0) = map.phase(x).map_or((0.0, 1.0), |phase| trig.sin_cos(phase));
        let finite = map.apply(x, s0, c0, x1.as_mut_slice());
        // A folded harmonic makes `b` depend on the phase: the map holds for this step only.
        self.map = (!folded).then_some(map);
        self.mapped(finite, t0, h, clock)
    }

    /// After a [`StepMap::apply`]: the clock moves on when the step's end was finite (and
    /// stored); the length integrated, or the error.
    #[inline]
    fn mapped(&mut self, finite: bool, t0: f64, h: f64, clock: StepClock) -> Result<f64, SolverError> {
        if !finite {
            return Err(SolverError::NonFinite { time: t0 });
        }
        self.clock = clock;
        Ok(h)
    }

    /// `x ← x₁` when finite, and the clock moves on; returns the length integrated.
    #[inline]
    fn finish(&mut self, x: &mut [f64], t0: f64, h: f64, clock: StepClock) -> Result<f64, SolverError> {
        let x1 = self.work.x1.as_slice();
        if !x1.iter().fold(true, |finite, v| finite & v.is_finite()) {
            return Err(SolverError::NonFinite { time: t0 });
        }
        for (xi, &v) in x.iter_mut().zip(x1) {
            *xi = v;
        }
        self.clock = clock;
        Ok(h)
    }

    /// `x₁ = e^{M·h}·[x₀; 1; sin ψ; cos ψ]` restricted to `x`, with `M` the system augmented with
    /// the constant forcing `b` (in `work.b`) and the oscillator of the harmonic forcing (when
    /// present). A state that only integrates its constant rate — its row and column of `A` and
    /// its harmonic forcing zero, such as a crank angle — is left out of `M` and advanced as
    /// `x + b·h`: the phase state of the harmonic forcing when it is one, and when `M` would
    /// exceed [`MAX_DIMENSION`] every such state. Another such state stays in `M`, where its
    /// zero column adds nothing to the other states and its row adds `b·h` (in one stage the
    /// bits of `x + b·h`). False when the action declines (too large or not finite): the caller
    /// takes the exponential, which refuses or computes it.
    #[inline(never)] // its own entry in a profile
    fn action_step(&mut self, form: &LinearForm, harmonic: Option<&Harmonic>, phase: f64, h: f64) -> bool {
        let n = form.a.nrows();
        let a = form.a.as_slice();
        // The states in M: when they fit, all but the phase state of the harmonic forcing if it
        // only integrates its rate (one state to look at); otherwise those with a non-zero entry
        // in their column or row of A, or forced (the column's first entries usually decide).
        let uncoupled = |k: usize| {
            a[k * n..(k + 1) * n].iter().all(|&v| v == 0.0)
                && (0..n).all(|j| a[j * n + k] == 0.0)
                && harmonic.is_none_or(|hm| hm.g[k] == 0.0)
        };
        let kept = &mut self.work.kept;
        kept.clear();
        if n + 3 <= MAX_DIMENSION {
            let phase = form.harmonic.as_ref().map(|hm| hm.phase_state).filter(|&k| k < n && uncoupled(k));
            kept.extend((0..n).filter(|&k| Some(k) != phase));
        } else {
            kept.extend((0..n).filter(|&k| !uncoupled(k)));
        }
        let nk = kept.len();
        // The kept states are the first nk (a clock such as the crank angle comes last): copy
        // column prefixes.
        let leading = kept.last().is_none_or(|&last| last + 1 == nk);
        let size = nk + 1 + if harmonic.is_some() { 2 } else { 0 };
        let mut m = self.action.matrix(size);
        for (jj, &j) in kept.iter().enumerate() {
            let column = &a[j * n..(j + 1) * n];
            let out = &mut m.column(jj)[..nk];
            if leading {
                for (o, &v) in out.iter_mut().zip(&column[..nk]) {
                    *o = v * h;
                }
            } else {
                for (o, &i) in out.iter_mut().zip(kept.iter()) {
                    *o = column[i] * h;
                }
            }
        }
        let b = self.work.b.as_slice();
        for (out, &i) in m.column(nk).iter_mut().zip(kept.iter()) {
            *out = b[i] * h;
        }
        if let Some(hm) = harmonic {
            let (s, c) = (nk + 1, nk + 2);
            for (out, &i) in m.column(s).iter_mut().zip(kept.iter()) {
                *out = hm.g[i] * h;
            }
            // d/dt sin ψ = Ω·cos ψ, d/dt cos ψ = −Ω·sin ψ.
            m[(s, c)] = hm.frequency * h;
            m[(c, s)] = -hm.frequency * h;
        }
        let x0 = self.work.x0.as_slice();
        let z = &mut self.work.z;
        z.clear();
        z.extend(kept.iter().map(|&i| x0[i]));
        z.push(1.0);
        if harmonic.is_some() {
            let (s, c) = phase.sin_cos();
            z.push(s);
            z.push(c);
        }
        match self.action.apply(z) {
            Ok(()) => {
                let x1 = self.work.x1.as_mut_slice();
                for k in 0..n {
                    x1[k] = x0[k] + b[k] * h; // the clocks; the others are overwritten next
                }
                for (ii, &i) in kept.iter().enumerate() {
                    x1[i] = z[ii];
                }
                true
            }
            Err(Declined::NonFinite | Declined::TooLarge { .. } | Declined::TooManyStates) => false,
        }
    }

    /// Advances `x` by `h` under `form` plus the ramp forcing `b₁·τ` (τ the time since `t0`).
    /// On error `x` is unchanged.
    pub fn step_with_ramp(&mut self, form: &LinearForm, b1: &DVector<f64>, x: &mut [f64], h: f64, t0: f64) -> Result<(), SolverError> {
        let x0 = x.to_vec();
        let clock = self.clock;
        let h = self.advance(form, x, h, t0, &SinCosMemo::default())?;
        let fresh = matches!(&self.ramp, Some((a, hh, _)) if *hh == h && *a == form.a);
        if !fresh {
            let n = form.a.nrows();
            let mut block = DMatrix::zeros(3 * n, 3 * n);
            block.view_mut((0, 0), (n, n)).copy_from(&form.a);
            block.view_mut((0, n), (n, n)).fill_with_identity();
            block.view_mut((n, 2 * n), (n, n)).fill_with_identity();
            let e = (block * h).exp();
            self.exponentials += 1;
            self.ramp = Some((form.a.clone(), h, e.view((0, 2 * n), (n, n)).into_owned()));
        }
        let (_, _, gamma2) = self.ramp.as_ref().expect("filled above");
        let mut ramp_part = DVector::zeros(x.len());
        mat_vec(&mut ramp_part, gamma2, b1);
        for (xi, r) in x.iter_mut().zip(ramp_part.iter()) {
            *xi += r;
        }
        if x.iter().any(|v| !v.is_finite()) {
            x.copy_from_slice(&x0);
            self.clock = clock;
            return Err(SolverError::NonFinite { time: t0 });
        }
        Ok(())
    }

    /// Fills `Φ = e^{A·h}` and `Γ = ∫₀ʰ e^{A·s} ds` unless the cache holds them for `A` and `h`.
    /// On error (see [`checked_exp`]) the cache is left empty.
    fn refresh_homogeneous(&mut self, a: &DMatrix<f64>, h: f64, time: f64) -> Result<(), SolverError> {
        let fresh = matches!(&self.homogeneous, Some(c) if c.h == h && (!self.verify_caches || c.a == *a));
        if fresh {
            return Ok(());
        }
        self.homogeneous = None;
        let n = a.nrows();
        let mut block = DMatrix::zeros(2 * n, 2 * n);
        block.view_mut((0, 0), (n, n)).copy_from(&(a * h));
        block.view_mut((0, n), (n, n)).fill_with_identity();
        block.view_mut((0, n), (n, n)).scale_mut(h);
        let e = checked_exp(&block, time)?;
        self.exponentials += 1;
        self.homogeneous = Some(Homogeneous {
            a: a.clone(),
            h,
            phi: e.view((0, 0), (n, n)).into_owned(),
            gamma: e.view((0, n), (n, n)).into_owned(),
        });
        Ok(())
    }

    /// Solves `(iΩ·I − A)·X = g` unless the cache holds the solution for `A`, `Ω` and `g`.
    /// An amplitude that is not finite (forcing or frequency too large) is an error, and the
    /// cache is left empty.
    fn refresh_harmonic(&mut self, a: &DMatrix<f64>, g: &DVector<f64>, frequency: f64, time: f64) -> Result<(), SolverError> {
        // An unchanged form has the frequency and forcing it had: compare only after a change.
        let fresh = matches!(&self.harmonic,
            Some(c) if !self.verify_caches || (c.frequency == frequency && c.g == *g && c.a == *a));
        if fresh {
            return Ok(());
        }
        self.harmonic = None;
        if !frequency.is_finite() || !g.iter().all(|v| v.is_finite()) || !a.iter().all(|v| v.is_finite()) {
            return Err(SolverError::NonFinite { time });
        }
        let n = a.nrows();
        let m = DMatrix::from_fn(n, n, |i, j| {
            let diagonal = if i == j { frequency } else { 0.0 };
            Complex::new(-a[(i, j)], diagonal)
        });
        let lu = m.lu();
        let pivots: Vec<f64> = (0..n).map(|i| lu.u()[(i, i)].norm()).collect();
        let largest = pivots.iter().cloned().fold(0.0, f64::max);
        let smallest = pivots.iter().cloned().fold(f64::INFINITY, f64::min);
        let amplitude = if largest > 0.0 && smallest >= RESONANCE_PIVOT_RATIO * largest {
            lu.solve(&g.map(|v| Complex::new(v, 0.0))).map(|x| (x.map(|c| c.re), x.map(|c| c.im)))
        } else {
            None
        };
        if let Some((p, q)) = &amplitude {
            if !p.iter().chain(q.iter()).all(|v| v.is_finite()) {
                return Err(SolverError::NonFinite { time });
            }
        }
        self.harmonic = Some(HarmonicSolution { a: a.clone(), g: g.clone(), frequency, amplitude });
        Ok(())
    }
}

/// One step of the system augmented with `[1, sin ψ, cos ψ]`: exact at resonance.
#[allow(clippy::too_many_arguments)]
fn augmented_step(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    g: &DVector<f64>,
    frequency: f64,
    x0: &DVector<f64>,
    phase: f64,
    h: f64,
    time: f64,
) -> Result<DVector<f64>, SolverError> {
    let n = x0.len();
    let mut m = DMatrix::zeros(n + 3, n + 3);
    m.view_mut((0, 0), (n, n)).copy_from(a);
    m.view_mut((0, n), (n, 1)).copy_from(b);
    m.view_mut((0, n + 1), (n, 1)).copy_from(g);
    m[(n + 1, n + 2)] = frequency;
    m[(n + 2, n + 1)] = -frequency;
    let e = checked_exp(&(m * h), time)?;
    let mut z0 = DVector::zeros(n + 3);
    z0.rows_mut(0, n).copy_from(x0);
    z0[n] = 1.0;
    z0[n + 1] = phase.sin();
    z0[n + 2] = phase.cos();
    Ok((e * z0).rows(0, n).into_owned())
}

#[cfg(test)]
mod tests;
