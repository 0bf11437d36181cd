//! Finite answers only: the guard that keeps NaN and infinity away from the host.
//!
//! Every Real of the store is scanned whenever the calculated variables are recomputed:
//!
//! - after initialization (`fmi2ExitInitializationMode`, and reads in initialization mode);
//! - after every communication step — the calculated variables are computed right after the
//!   integration instead of at the next read, so that the step itself can fail;
//! - after an `fmi2Set*` that changed a value in initialization mode or between steps, when
//!   the model's [`Model::check`] accepts the new values (a check that fails is reported, as
//!   before, by the next `fmi2DoStep` or `fmi2ExitInitializationMode`: parameters may pass
//!   through inconsistent combinations while a host sets them one by one).
//!
//! A value that is NaN or infinite fails the call and names the variable: `fmi2Error` for a
//! `Set*` or initialization, with everything the call touched restored from a [`Snapshot`]
//! taken before it; `fmi2Discard` for a step, with the state put back where the step began
//! (`fmi2LastSuccessfulTime` is the step's start).
//!
//! Cost on the hot path: one copy of the Reals (`Set*`) or of the state vector (`fmi2DoStep`)
//! into buffers the instance keeps — on the short exact step, not even that: the step map's
//! product leaves the start state in the snapshot's buffer (`Snapshot::x_mut`) — and one
//! branch-free scan of the Reals (an OR of the bits of `v − v`; the variable is looked for only
//! when one is not finite); nothing is allocated.

use crate::model::Model;
use crate::slave::{FmiResult, Kind, Slave};
use crate::state_machine::{Call, State};

/// What a rejected call must put back: the Reals (calculated variables included), the state
/// vector, the times and the bookkeeping flags. The buffers are reused from call to call.
#[derive(Debug, Clone, Default)]
pub(crate) struct Snapshot {
    reals: Vec<f64>,
    x: Vec<f64>,
    time: f64,
    last_successful_time: f64,
    inputs_changed: bool,
    values_stale: bool,
    form_valid: bool,
}

impl Snapshot {
    /// Where [`Slave::save_state`] keeps the state vector, for a step that copies it there
    /// itself.
    pub(crate) fn x_mut(&mut self) -> &mut [f64] {
        &mut self.x
    }
}

/// Whether every value is finite, by a scan without branches the compiler vectorizes: `v − v`
/// is `+0` (all bits zero) for a finite `v` and NaN for NaN and ±∞, so the OR of the bits of
/// all differences is zero exactly when every value is finite. Compiled for AVX where the
/// processor has it (four values per instruction instead of two).
#[inline]
fn all_finite(values: &[f64]) -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the processor supports AVX (detected just above), the one requirement of
        // `all_finite_avx`.
        return unsafe { all_finite_avx(values) };
    }
    all_finite_scan(values)
}

/// # Safety
/// The processor must support AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn all_finite_avx(values: &[f64]) -> bool {
    use std::arch::x86_64::{
        __m256i, _mm256_castpd_si256, _mm256_loadu_pd, _mm256_loadu_si256, _mm256_maskload_pd, _mm256_or_pd,
        _mm256_setzero_pd, _mm256_sub_pd, _mm256_testz_si256,
    };
    // Lane masks for a tail of 0 to 3 values: the sign bit of each lane read.
    const TAIL: [[i64; 4]; 4] = [[0, 0, 0, 0], [-1, 0, 0, 0], [-1, -1, 0, 0], [-1, -1, -1, 0]];
    let (mut even, mut odd) = (_mm256_setzero_pd(), _mm256_setzero_pd());
    let mut eights = values.chunks_exact(8);
    for eight in &mut eights {
        // SAFETY: `eight` holds eight f64, the 64 bytes the two unaligned loads read.
        let (v, w) = unsafe { (_mm256_loadu_pd(eight.as_ptr()), _mm256_loadu_pd(eight.as_ptr().add(4))) };
        even = _mm256_or_pd(even, _mm256_sub_pd(v, v));
        odd = _mm256_or_pd(odd, _mm256_sub_pd(w, w));
    }
    let rest = eights.remainder();
    let (four, tail) = rest.split_at(rest.len() & !3);
    if !four.is_empty() {
        // SAFETY: `four` holds four f64.
        let v = unsafe { _mm256_loadu_pd(four.as_ptr()) };
        even = _mm256_or_pd(even, _mm256_sub_pd(v, v));
    }
    if !tail.is_empty() {
        // SAFETY: the mask has its sign bit set in the first `tail.len()` lanes only, so the
        // masked load reads those values of `tail` and nothing past it (the other lanes are 0).
        let v = unsafe {
            let mask = _mm256_loadu_si256(TAIL[tail.len()].as_ptr() as *const __m256i);
            _mm256_maskload_pd(tail.as_ptr(), mask)
        };
        odd = _mm256_or_pd(odd, _mm256_sub_pd(v, v));
    }
    // Every bit of every lane (a NaN's sign bit may be clear, so the sign bits would not do).
    let bits = _mm256_castpd_si256(_mm256_or_pd(even, odd));
    _mm256_testz_si256(bits, bits) == 1
}

/// The bits of `v − v`: zero exactly when `v` is finite.
#[inline(always)]
#[allow(clippy::eq_op)] // the difference of a value with itself is the point
pub(crate) fn residue(v: f64) -> u64 {
    (v - v).to_bits()
}

fn all_finite_scan(values: &[f64]) -> bool {
    let mut chunks = values.chunks_exact(2);
    let lanes = chunks.by_ref().fold([0u64; 2], |lanes, chunk| {
        [lanes[0] | residue(chunk[0]), lanes[1] | residue(chunk[1])]
    });
    let rest = chunks.remainder().iter().fold(0, |acc, &v| acc | residue(v));
    (lanes[0] | lanes[1] | rest) == 0
}

impl<M: Model> Slave<M> {
    /// The first Real variable whose value is NaN or infinite, with that value.
    /// The first Real without a finite value: the variable as the messages name it (quoted, and
    /// with the equation computing it where the model tells, [`Model::origin`]) and the value.
    #[inline]
    pub(crate) fn first_non_finite(&self) -> Option<(String, f64)> {
        if all_finite(&self.store.reals) {
            return None;
        }
        self.describe_non_finite()
    }

    /// [`Slave::first_non_finite`] once a Real is known not to be finite: which, and named how.
    #[cold]
    #[inline(never)]
    fn describe_non_finite(&self) -> Option<(String, f64)> {
        let (vr, &value) = self.store.reals.iter().enumerate().find(|(_, v)| !v.is_finite())?;
        let name = self.index.variable(Kind::Real, vr as u32).map_or("<no variable>", |v| v.name);
        Some(match self.model.origin(vr as u32) {
            Some(origin) => (format!("\"{name}\" (computed by {origin})"), value),
            None => (format!("\"{name}\""), value),
        })
    }

    /// Copies what a `Set*` may change (see [`Snapshot`]).
    pub(crate) fn save_snapshot(&mut self) {
        let s = &mut self.snapshot;
        s.reals.clone_from(&self.store.reals);
        s.x.clone_from(&self.x);
        s.time = self.time;
        s.last_successful_time = self.last_successful_time;
        s.inputs_changed = self.inputs_changed;
        s.values_stale = self.values_stale;
        s.form_valid = self.form_valid;
    }

    /// Puts back what [`Slave::save_snapshot`] copied.
    pub(crate) fn restore_snapshot(&mut self) {
        let s = &self.snapshot;
        self.store.reals.clone_from(&s.reals);
        self.x.clone_from(&s.x);
        self.time = s.time;
        self.last_successful_time = s.last_successful_time;
        self.inputs_changed = s.inputs_changed;
        self.values_stale = s.values_stale;
        self.form_valid = s.form_valid;
    }

    /// Copies the state vector at the start of a step.
    #[inline]
    pub(crate) fn save_state(&mut self) {
        match self.snapshot.x.len() == self.x.len() {
            true => self.snapshot.x.copy_from_slice(&self.x),
            false => self.snapshot.x.clone_from(&self.x),
        }
    }

    /// Where [`Slave::save_state`] keeps the state vector (for a step that saves it itself).
    /// Puts back the state vector saved by [`Slave::save_state`].
    pub(crate) fn restore_state(&mut self) {
        self.x.clone_from(&self.snapshot.x);
    }

    /// After a `Set*` wrote its values (with [`Slave::save_snapshot`] taken before): recomputes
    /// the calculated variables where they are defined and rejects the call, restoring the
    /// snapshot, when one of them is not finite. The caller has already marked the values
    /// changed.
    pub(crate) fn check_values_after_set(&mut self, call: Call) -> FmiResult {
        if !matches!(self.state, State::InitializationMode | State::StepComplete) {
            return Ok(()); // nothing is calculated before initialization
        }
        if self.model.check(&self.store).is_err() {
            return Ok(()); // reported by the call that needs consistent values
        }
        if self.state == State::StepComplete && !self.model.has_discrete_states() {
            // Checked: the next step need not check them again (a model with discrete states
            // keeps the mark, and its next step begins with an event).
            self.inputs_changed = false;
        }
        if self.state == State::InitializationMode {
            // Outputs during initialization follow the initial state of the current values.
            let mut x = vec![0.0; self.x.len()];
            if self.model.initial_state(&self.store, &mut x).is_err() {
                return Ok(()); // reported by fmi2ExitInitializationMode
            }
            self.x = x;
            self.time = self.start_time;
        }
        self.model.calculate_values(&mut self.store, self.time, &self.x);
        if let Some((name, value)) = self.first_non_finite() {
            self.restore_snapshot();
            return Err(self.error(call, format!(
                "rejected: with these values the variable {name} would be {value}; nothing was changed")));
        }
        if self.state == State::StepComplete {
            self.values_stale = false;
        } else {
            self.time = self.snapshot.time;
            self.last_successful_time = self.snapshot.last_successful_time;
            self.values_stale = false;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{all_finite, all_finite_scan};

    /// Both builds of the scan (AVX where the processor has it, and the plain one), with NaNs of
    /// either sign.
    #[test]
    fn the_scan_finds_every_non_finite_value_at_every_position() {
        for scan in [all_finite as fn(&[f64]) -> bool, all_finite_scan] {
            for n in 0..19 {
                let mut values: Vec<f64> = (0..n).map(|i| f64::MAX * if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
                assert!(scan(&values), "{n} finite values, the largest magnitudes included");
                for i in 0..n {
                    for bad in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                        let keep = values[i];
                        values[i] = bad;
                        assert!(!scan(&values), "{bad} at {i} of {n}");
                        values[i] = keep;
                    }
                }
            }
            // +∞ and −∞ together must not cancel.
            assert!(!scan(&[f64::INFINITY, f64::NEG_INFINITY]));
            // Nothing past the end is read: a NaN right behind the slice does not count.
            for n in 0..19 {
                let mut values = vec![1.0; n + 4];
                values[n..].fill(f64::NAN);
                assert!(scan(&values[..n]), "{n} values before NaNs");
            }
        }
    }
}
