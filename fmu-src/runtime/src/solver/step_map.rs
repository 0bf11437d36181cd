//! The exact stepper's cached step as one affine map of the step's start.
//!
//! With `Φ`, `Γ` and the harmonic amplitude `X = P + iQ` fixed (the form and the step length
//! unchanged), the exact step of [`super::exact`]
//!
//! `x₁ = Φ·(x₀ − P·sin ψ₀ − Q·cos ψ₀) + Γ·b + P·sin(ψ₀ + Ωh) + Q·cos(ψ₀ + Ωh)`
//!
//! is, with `sin(ψ₀ + Ωh) = s₀·cos Ωh + c₀·sin Ωh` and `cos(ψ₀ + Ωh) = c₀·cos Ωh − s₀·sin Ωh`
//! (`s₀ = sin ψ₀`, `c₀ = cos ψ₀`), linear in `z = [x₀; s₀; c₀; 1]`:
//!
//! `x₁ = T·z`, `T = [Φ | u | v | w]`, `u = P·cos Ωh − Q·sin Ωh − Φ·P`,
//! `v = P·sin Ωh + Q·cos Ωh − Φ·Q`, `w = Γ·b`.
//!
//! `T` is formed once per form and step length; a step is then one `n × (n + 3)` product and
//! one `sin_cos` of the phase, which is what a step of a linear model must cost. The columns
//! are stored with their length rounded up to a multiple of four (zero rows below `n`), so the
//! product runs on whole blocks of four rows — two SSE2 or one AVX instruction per column and
//! block — with two partial sums per block (even and odd columns) to halve the chain of
//! dependent additions. AVX is used where the processor has it; the compiler neither reorders
//! nor fuses the operations for it, so both builds give the same bits (a test checks).

/// Rows per block of the product.
const BLOCK: usize = 4;

/// The product of one map for one state count: [`StepMap::apply`]'s contract.
type Kernel = fn(&StepMap, &mut [f64], f64, f64, &mut [f64]) -> bool;

/// `T` of one form and step length.
#[derive(Debug, Clone)]
pub(crate) struct StepMap {
    /// The step length integrated (the step clock's choice) the map belongs to.
    pub(crate) h: f64,
    /// State dimension.
    n: usize,
    /// Column length: `n` rounded up to a multiple of [`BLOCK`].
    stride: usize,
    /// The `n + 3` columns of `T`, each `stride / BLOCK` blocks of rows.
    columns: Vec<[f64; BLOCK]>,
    /// The harmonic's phase `ψ = factor · x[state]`, or `None` without a harmonic (then the
    /// columns `u` and `v` are zero and `s₀`, `c₀` are not computed).
    phase: Option<(usize, f64)>,
    /// The product for `n` states on this processor, chosen when the map is formed.
    kernel: Kernel,
}

/// What the map is formed from (all of length `n` or `n × n`, column-major).
pub(crate) struct Parts<'a> {
    pub phi: &'a [f64],
    pub gamma_b: &'a [f64],
    pub harmonic: Option<HarmonicParts<'a>>,
}

/// The harmonic forcing's part of a [`StepMap`]: its amplitude `X = P + iQ`, the rotation of
/// its phase over the step, and the phase `ψ = phase_factor · x[phase_state]`.
pub(crate) struct HarmonicParts<'a> {
    pub p: &'a [f64],
    pub q: &'a [f64],
    pub sin_wh: f64,
    pub cos_wh: f64,
    pub phase_state: usize,
    pub phase_factor: f64,
}

impl StepMap {
    /// Forms `T` for step length `h` from `parts` (module documentation).
    pub(crate) fn new(h: f64, n: usize, parts: Parts<'_>) -> StepMap {
        let stride = n.div_ceil(BLOCK) * BLOCK;
        let mut columns = vec![0.0; stride * (n + 3)];
        for j in 0..n {
            columns[j * stride..j * stride + n].copy_from_slice(&parts.phi[j * n..(j + 1) * n]);
        }
        let mut phase = None;
        if let Some(HarmonicParts { p, q, sin_wh: sw, cos_wh: cw, phase_state: state, phase_factor: factor }) = parts.harmonic {
            let (u, v) = columns[n * stride..(n + 2) * stride].split_at_mut(stride);
            for i in 0..n {
                let (mut phi_p, mut phi_q) = (0.0, 0.0);
                for j in 0..n {
                    phi_p += parts.phi[j * n + i] * p[j];
                    phi_q += parts.phi[j * n + i] * q[j];
                }
                u[i] = p[i] * cw - q[i] * sw - phi_p;
                v[i] = p[i] * sw + q[i] * cw - phi_q;
            }
            phase = Some((state, factor));
        }
        columns[(n + 2) * stride..(n + 2) * stride + n].copy_from_slice(parts.gamma_b);
        let columns = columns.chunks_exact(BLOCK).map(|b| [b[0], b[1], b[2], b[3]]).collect();
        StepMap { h, n, stride, columns, phase, kernel: kernel_for(n) }
    }

    /// The harmonic's phase at `x`, when the map has a harmonic.
    pub(crate) fn phase(&self, x: &[f64]) -> Option<f64> {
        self.phase.map(|(state, factor)| factor * x[state])
    }

    /// `x ← x₁ = T·[x; sin ψ₀; cos ψ₀; 1]` when every entry of `x₁` is finite, with `(s0, c0)`
    /// the sine and cosine of the phase at `x` (ignored without a harmonic); false, and `x`
    /// unchanged, otherwise. `x0` (length `n`) receives the state the step started from.
    #[inline]
    pub(crate) fn apply(&self, x: &mut [f64], s0: f64, c0: f64, x0: &mut [f64]) -> bool {
        debug_assert!(x.len() == self.n && x0.len() == self.n);
        (self.kernel)(self, x, s0, c0, x0)
    }

    /// # Safety
    /// The processor must support AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn apply_avx<const B: usize, const C: usize>(&self, x: &mut [f64], s0: f64, c0: f64, x0: &mut [f64]) -> bool {
        self.apply_fixed::<B, C>(x, s0, c0, x0)
    }

    /// [`StepMap::apply`] for `C = n + 3` columns of `B` blocks of rows, unrolled, with the rows
    /// held in registers and the even and odd columns summed apart; `x₁` is checked for NaN and
    /// infinity in registers (the OR of the bits of `v − v`, as in `crate::finite`) before it is
    /// stored.
    #[inline(always)]
    fn apply_fixed<const B: usize, const C: usize>(&self, x: &mut [f64], s0: f64, c0: f64, x0: &mut [f64]) -> bool {
        let n = C - 3;
        let (columns, x, x0) = (&self.columns[..B * C], &mut x[..n], &mut x0[..n]);
        let mut z = [1.0; C];
        z[..n].copy_from_slice(x);
        x0.copy_from_slice(x);
        z[n] = s0;
        z[n + 1] = c0;
        let mut even = [[0.0; BLOCK]; B];
        let mut odd = [[0.0; BLOCK]; B];
        let add = |sums: &mut [[f64; BLOCK]; B], j: usize| {
            for (sum, rows) in sums.iter_mut().zip(&columns[j * B..(j + 1) * B]) {
                for (s, &t) in sum.iter_mut().zip(rows) {
                    *s += t * z[j];
                }
            }
        };
        for j in (0..C).step_by(2) {
            add(&mut even, j);
            if j + 1 < C {
                add(&mut odd, j + 1);
            }
        }
        let mut x1 = [0.0; C];
        let mut bits = 0;
        for i in 0..n {
            x1[i] = even[i / BLOCK][i % BLOCK] + odd[i / BLOCK][i % BLOCK];
            bits |= crate::finite::residue(x1[i]);
        }
        if bits != 0 {
            return false;
        }
        x.copy_from_slice(&x1[..n]);
        true
    }

    /// The same product for more states than the fixed kernels cover, one block of rows at a
    /// time (the same sums in the same order), from the start state copied to `x0`.
    fn apply_any(&self, x: &mut [f64], s0: f64, c0: f64, x0: &mut [f64]) -> bool {
        let n = self.n;
        let blocks = self.stride / BLOCK;
        x0.copy_from_slice(x);
        for (b, out) in x.chunks_mut(BLOCK).enumerate() {
            let (mut even, mut odd) = ([0.0; BLOCK], [0.0; BLOCK]);
            for (j, column) in self.columns.chunks_exact(blocks).enumerate() {
                let zj = if j < n { x0[j] } else { [s0, c0, 1.0][j - n] };
                let sums = if j % 2 == 0 { &mut even } else { &mut odd };
                for (s, &t) in sums.iter_mut().zip(&column[b]) {
                    *s += t * zj;
                }
            }
            for (o, (e, d)) in out.iter_mut().zip(even.iter().zip(&odd)) {
                *o = e + d;
            }
        }
        if !x.iter().all(|v| v.is_finite()) {
            x.copy_from_slice(x0);
            return false;
        }
        true
    }
}

/// The kernel for `n` states: unrolled for up to 16 (AVX where the processor has it), the
/// general loop beyond.
fn kernel_for(n: usize) -> Kernel {
    #[cfg(target_arch = "x86_64")]
    let avx = std::arch::is_x86_feature_detected!("avx");
    #[cfg(not(target_arch = "x86_64"))]
    let avx = false;
    macro_rules! choose {
        ($(($n:literal, $blocks:literal, $columns:literal))*) => {
            match n {
                $($n => fixed::<$blocks, $columns>(avx),)*
                _ => |m, x, s0, c0, x0| m.apply_any(x, s0, c0, x0),
            }
        };
    }
    choose!((1, 1, 4) (2, 1, 5) (3, 1, 6) (4, 1, 7) (5, 2, 8) (6, 2, 9) (7, 2, 10) (8, 2, 11)
        (9, 3, 12) (10, 3, 13) (11, 3, 14) (12, 3, 15) (13, 4, 16) (14, 4, 17) (15, 4, 18) (16, 4, 19))
}

/// The unrolled kernel of `B` blocks and `C` columns, compiled for AVX when `avx` (the
/// processor has it).
fn fixed<const B: usize, const C: usize>(avx: bool) -> Kernel {
    #[cfg(target_arch = "x86_64")]
    if avx {
        return |m, x, s0, c0, x0| {
            // SAFETY: this kernel is chosen only where the processor supports AVX, the one
            // requirement of `apply_avx`.
            unsafe { m.apply_avx::<B, C>(x, s0, c0, x0) }
        };
    }
    let _ = avx;
    |m, x, s0, c0, x0| m.apply_fixed::<B, C>(x, s0, c0, x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A map, with what it was formed from: `Φ`, `Γ·b`, `P`, `Q`, `sin Ωh`, `cos Ωh`.
    type Formed = (StepMap, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, f64, f64);

    /// A map with every kind of column, against `T·z` written out.
    fn map(n: usize) -> Formed {
        let phi: Vec<f64> = (0..n * n).map(|k| ((k * 7919 % 101) as f64 - 50.0) * 1e-2).collect();
        let gamma_b: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.3).collect();
        let p: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let q: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3).cos()).collect();
        let (sw, cw) = 0.4f64.sin_cos();
        let harmonic = HarmonicParts { p: &p, q: &q, sin_wh: sw, cos_wh: cw, phase_state: n - 1, phase_factor: 2.0 };
        let parts = Parts { phi: &phi, gamma_b: &gamma_b, harmonic: Some(harmonic) };
        (StepMap::new(1e-3, n, parts), phi, gamma_b, p, q, sw, cw)
    }

    #[test]
    fn the_map_is_the_exact_step_formula() {
        for n in [1, 3, 4, 7, 8, 13, 20] {
            let (m, phi, gamma_b, p, q, sw, cw) = map(n);
            let x0: Vec<f64> = (0..n).map(|i| 1.0 / (i as f64 + 1.5)).collect();
            let (s0, c0) = m.phase(&x0).expect("a harmonic").sin_cos();
            let mut x1 = x0.clone();
            let mut start = vec![0.0; n];
            assert!(m.apply(&mut x1, s0, c0, &mut start));
            assert_eq!(start, x0, "the start state is handed back");
            // Φ·(x₀ − P s₀ − Q c₀) + Γb + P s₁ + Q c₁.
            let (s1, c1) = (s0 * cw + c0 * sw, c0 * cw - s0 * sw);
            for i in 0..n {
                let mut expected = gamma_b[i] + p[i] * s1 + q[i] * c1;
                for j in 0..n {
                    expected += phi[j * n + i] * (x0[j] - p[j] * s0 - q[j] * c0);
                }
                assert!((x1[i] - expected).abs() <= 1e-14 * (1.0 + expected.abs()), "n = {n}, row {i}: {} vs {expected}", x1[i]);
            }
        }
    }

    /// The AVX build gives the bits of the plain one.
    #[test]
    fn the_avx_product_rounds_as_the_plain_one() {
        let (m, ..) = map(7);
        let x0: Vec<f64> = (0..7).map(|i| (i as f64 - 3.1) * 0.37).collect();
        let (mut plain, mut fastest, mut any) = (x0.clone(), x0.clone(), x0.clone());
        assert!(m.apply_fixed::<2, 10>(&mut plain, 0.3, -0.9, &mut [0.0; 7]));
        let avx = std::arch::is_x86_feature_detected!("avx");
        assert!(fixed::<2, 10>(avx)(&m, &mut fastest, 0.3, -0.9, &mut [0.0; 7]));
        assert!(m.apply_any(&mut any, 0.3, -0.9, &mut [0.0; 7]));
        assert_eq!(plain.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), any.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        assert_eq!(plain.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), fastest.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    }

    /// A step whose end is not finite leaves the state as it was, on every kernel.
    #[test]
    fn a_non_finite_end_is_not_stored() {
        for n in [7, 20] {
            let (m, ..) = map(n);
            let mut x: Vec<f64> = (0..n).map(|i| i as f64).collect();
            x[2] = f64::INFINITY;
            let before = x.clone();
            assert!(!m.apply(&mut x, 0.3, -0.9, &mut vec![0.0; n]), "n = {n}");
            assert_eq!(x, before);
            assert!(!m.apply(&mut x, f64::NAN, -0.9, &mut vec![0.0; n]));
            assert_eq!(x, before);
        }
    }
}
