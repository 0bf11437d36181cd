//! The action of the matrix exponential on one vector, `e^{M}·z`, without forming `e^{M}`.
//!
//! The exact stepper needs `e^{A·h}` itself only when it can use it for many steps. When the
//! form changes at every step (a co-simulation whose inputs move the support stiffness, damping
//! or engine speed each step), one step needs only the exponential's action on one vector: the
//! state augmented with the constant forcing and the oscillator of the harmonic forcing
//! ([`super::exact`]). This module computes that action with matrix–vector products only.
//!
//! Algorithm: the truncated Taylor series with scaling of A. H. Al-Mohy and N. J. Higham,
//! "Computing the action of the matrix exponential, with an application to exponential
//! integrators", SIAM J. Sci. Comput. 33(2) (2011) 488–511, with a diagonal balancing in place
//! of their norm estimates of the matrix powers, and without their shift by `trace(M)/N` (it
//! would multiply the states that only integrate — a crank angle of 10⁴ rad, the constant 1 —
//! by `e^{μ}` and back, costing their last bits, for no gain on a lightly damped system):
//!
//! 1. balance: `X = D⁻¹·M·D` with `D` diagonal powers of two (exact in floating point),
//!    chosen by sweeps after Parlett and Reinsch that equalise each state's off-diagonal row
//!    and column sums. A mechanical system `[[0, I], [−K, −C]]` has `‖·‖₁ ≈ ‖K‖`, its balanced form
//!    `≈ √‖K‖ + ‖C‖`, the size of its frequencies;
//! 2. with `s` stages and `θ = ‖X‖₁/s ≤ 1`, apply the Taylor polynomial `T_m(X/s)` of degree
//!    `m` to `D⁻¹·z` `s` times, then multiply by `D`.
//!
//! Degree: for `‖Y‖ ≤ θ`, `‖e^{Y} − T_m(Y)‖ ≤ Σ_{j>m} θ^j/j! ≤ e^{θ}·θ^{m+1}/(m+1)!` and
//! `‖e^{Y}‖ ≥ e^{−θ}` (from `1 = ‖e^{Y}e^{−Y}‖`), so a stage's relative truncation error is
//! at most `e^{2θ}·θ^{m+1}/(m+1)!`; `m` is the least degree that makes this at most
//! `2⁻⁵³` (unit roundoff). At `θ = 0.5` that is `m = 14`, at `θ = 1` `m = 18`: about 15
//! products of a 10×10 matrix with a vector for a tractor step, against the 14×14 Padé
//! exponential and the complex 7×7 solve that the cached path needs when the form changed.
//!
//! Work is bounded: more than [`MAX_STAGES`] stages (a balanced `‖X‖₁ > 8`) or a matrix larger
//! than [`MAX_DIMENSION`] is declined, and the caller takes the scaling-and-squaring
//! exponential, whose cost grows with the logarithm of the norm only. The matrix is copied into
//! fixed-size arrays (one instance of the kernel per dimension), so the compiler unrolls and
//! vectorizes the products; nothing allocates once the matrix buffer has its size.

/// Most stages of the Taylor polynomial one action takes; beyond, [`ExpAction::apply`] declines.
pub const MAX_STAGES: usize = 8;

/// Largest `θ` of one stage.
const STAGE_NORM: f64 = 1.0;

/// Unit roundoff of `f64`.
const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// Balancing sweeps at most (they usually settle after two or three).
const BALANCING_SWEEPS: usize = 6;

/// Largest dimension `N` of `M` the action handles (the model's states plus three); larger
/// systems are declined and take the exponential.
pub const MAX_DIMENSION: usize = 16;

/// The matrix of one action.
#[derive(Debug, Clone, Default)]
pub struct ExpAction {
    n: usize,
    /// `M`, column-major (`(i, j)` at `j·n + i`), as the caller filled it.
    m: Vec<f64>,
    /// Matrix–vector products of the last action (for tests and the solver log).
    pub products: usize,
}

/// Why an action was not computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Declined {
    /// `M` has an entry that is not finite.
    NonFinite,
    /// More than [`MAX_STAGES`] stages would be needed: take the exponential.
    TooLarge { norm: f64 },
    /// `M` is larger than [`MAX_DIMENSION`].
    TooManyStates,
}

/// The least degree `m` with `e^{2θ}·θ^{m+1}/(m+1)! ≤ u` (module documentation).
fn degree(theta: f64) -> usize {
    if theta == 0.0 {
        return 0;
    }
    let bound = UNIT_ROUNDOFF * (-2.0 * theta).exp();
    // term = θ^{m+1}/(m+1)!
    let mut m = 0;
    let mut term = theta;
    while term > bound {
        m += 1;
        term *= theta / (m + 1) as f64;
    }
    m
}

impl ExpAction {
    /// The `n × n` matrix `M` to fill, column-major (`(i, j)` at `j·n + i`), set to zero.
    pub fn matrix(&mut self, n: usize) -> &mut [f64] {
        if self.n != n {
            self.n = n;
            self.m = vec![0.0; n * n];
        } else {
            self.m.fill(0.0);
        }
        &mut self.m
    }

    /// `z ← e^{M}·z` for the matrix filled through [`ExpAction::matrix`]. On `Err`, `z` is
    /// unchanged.
    pub fn apply(&mut self, z: &mut [f64]) -> Result<(), Declined> {
        assert_eq!(z.len(), self.n, "the vector has the matrix's dimension");
        self.products = 0;
        if !self.m.iter().all(|v| v.is_finite()) {
            return Err(Declined::NonFinite);
        }
        macro_rules! dispatch {
            ($($n:literal)*) => {
                match self.n {
                    0 => Ok(0),
                    $($n => Kernel::<$n>::new(&self.m).apply_fastest(z),)*
                    _ => Err(Declined::TooManyStates),
                }
            };
        }
        self.products = dispatch!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)?;
        Ok(())
    }
}

/// One action on an `N × N` matrix held in arrays, so that the compiler unrolls and vectorizes
/// the products of the small systems this is for.
struct Kernel<const N: usize> {
    /// Columns of `M`.
    columns: [[f64; N]; N],
}

impl<const N: usize> Kernel<N> {
    fn new(m: &[f64]) -> Self {
        let mut columns = [[0.0; N]; N];
        for (j, column) in columns.iter_mut().enumerate() {
            column.copy_from_slice(&m[j * N..(j + 1) * N]);
        }
        Kernel { columns }
    }

    /// [`Kernel::apply`] compiled for AVX where the processor has it (four products per
    /// instruction instead of two). The compiler neither reorders nor fuses floating-point
    /// operations for it, so the results are bitwise those of the plain build (a test checks).
    fn apply_fastest(&self, z: &mut [f64]) -> Result<usize, Declined> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the processor supports AVX (detected just above), the one requirement of
            // `apply_avx`.
            return unsafe { self.apply_avx(z) };
        }
        self.apply(z)
    }

    /// # Safety
    /// The processor must support AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn apply_avx(&self, z: &mut [f64]) -> Result<usize, Declined> {
        self.apply(z)
    }

    /// The action; returns the number of matrix–vector products.
    ///
    /// The balancing `D` only decides the degree and the stages: since its entries are powers
    /// of two, the series evaluated for `D⁻¹·M·D` on `D⁻¹·z` and scaled back by `D` rounds
    /// exactly as the series for `M` on `z` (every product and sum of a row is scaled by the
    /// same power of two), so the series runs on `M` itself.
    #[inline(always)]
    fn apply(&self, z: &mut [f64]) -> Result<usize, Declined> {
        let (scale, inverse) = self.balance();
        let norm = self.balanced_norm(&scale, &inverse);
        let stages = (norm / STAGE_NORM).ceil().max(1.0);
        if stages > MAX_STAGES as f64 {
            return Err(Declined::TooLarge { norm });
        }
        let stages = stages as usize;
        let m = degree(norm / stages as f64);
        let inverse_stages = 1.0 / stages as f64;
        let mut sum = [0.0; N];
        sum.copy_from_slice(z);
        for _ in 0..stages {
            // sum ← Σ_{j=0}^{m} (M/s)^j sum / j!, each term from the last.
            let mut term = sum;
            for j in 1..=m {
                let factor = inverse_stages / j as f64;
                let mut next = [0.0; N];
                for (column, &tk) in self.columns.iter().zip(&term) {
                    let tk = tk * factor;
                    for (o, &x) in next.iter_mut().zip(column) {
                        *o += x * tk;
                    }
                }
                term = next;
                for (s, t) in sum.iter_mut().zip(&term) {
                    *s += t;
                }
            }
        }
        z.copy_from_slice(&sum);
        Ok(stages * m)
    }

    /// Parlett–Reinsch balancing with powers of two: for each state, scale its column up and
    /// its row down (or the other way) by 2 while that brings the two off-diagonal 1-norms of
    /// `D⁻¹·M·D` closer, until a sweep changes nothing. The sums of all states are kept up to
    /// date by vector updates when one state's scale changes (recomputing one state's sums
    /// would be chains of dependent additions). Returns `D` and `D⁻¹`.
    #[inline(always)]
    fn balance(&self) -> ([f64; N], [f64; N]) {
        // |m_ij| off the diagonal, by columns and by rows.
        let mut columns = [[0.0; N]; N];
        let mut rows = [[0.0; N]; N];
        for (j, column) in self.columns.iter().enumerate() {
            for (i, &v) in column.iter().enumerate() {
                let v = if i == j { 0.0 } else { v.abs() };
                columns[j][i] = v;
                rows[i][j] = v;
            }
        }
        let (mut scale, mut inverse) = ([1.0; N], [1.0; N]);
        // column_sum[i] = Σ_r |m_ri|/d_r, row_sum[i] = Σ_c |m_ic|·d_c (so that state i's column
        // of D⁻¹·M·D sums d_i·column_sum[i] and its row row_sum[i]/d_i).
        let (mut column_sum, mut row_sum) = ([0.0; N], [0.0; N]);
        for r in 0..N {
            for (s, &v) in column_sum.iter_mut().zip(&rows[r]) {
                *s += v;
            }
            for (s, &v) in row_sum.iter_mut().zip(&columns[r]) {
                *s += v;
            }
        }
        for _ in 0..BALANCING_SWEEPS {
            let mut changed = false;
            for i in 0..N {
                let (mut column, mut row) = (scale[i] * column_sum[i], inverse[i] * row_sum[i]);
                // Positive and finite, or the loops below would not end (a sum of large entries
                // can overflow; halving infinity leaves it infinite).
                if !(column > 0.0 && row > 0.0 && column.is_finite() && row.is_finite()) {
                    continue;
                }
                let (c0, r0) = (column, row);
                let mut f = 1.0;
                while column < row / 2.0 {
                    column *= 2.0;
                    row /= 2.0;
                    f *= 2.0;
                }
                while column >= row * 2.0 {
                    column /= 2.0;
                    row *= 2.0;
                    f /= 2.0;
                }
                if f == 1.0 || column + row >= 0.95 * (c0 + r0) {
                    continue;
                }
                changed = true;
                let (old_scale, old_inverse) = (scale[i], inverse[i]);
                scale[i] *= f;
                inverse[i] = 1.0 / scale[i];
                // State i's entries in the other states' sums: row i of |M| in the column sums,
                // column i in the row sums.
                let (d_inverse, d_scale) = (inverse[i] - old_inverse, scale[i] - old_scale);
                for (s, &v) in column_sum.iter_mut().zip(&rows[i]) {
                    *s += v * d_inverse;
                }
                for (s, &v) in row_sum.iter_mut().zip(&columns[i]) {
                    *s += v * d_scale;
                }
            }
            if !changed {
                break;
            }
        }
        (scale, inverse)
    }

    /// `‖D⁻¹·M·D‖₁`: column `j` sums `|m_ij|·d_j/d_i`.
    #[inline(always)]
    fn balanced_norm(&self, scale: &[f64; N], inverse: &[f64; N]) -> f64 {
        let mut sums = [0.0; N];
        for (column, sum) in self.columns.iter().zip(sums.iter_mut()) {
            let mut partial = [0.0; 4];
            for (k, (v, di)) in column.iter().zip(inverse).enumerate() {
                partial[k % 4] += v.abs() * di;
            }
            *sum = partial.iter().sum();
        }
        sums.iter().zip(scale).map(|(s, d)| s * d).fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn action(m: &DMatrix<f64>, z: &[f64]) -> (Vec<f64>, usize) {
        let mut a = ExpAction::default();
        a.matrix(m.nrows()).copy_from_slice(m.as_slice());
        let mut z = z.to_vec();
        a.apply(&mut z).unwrap();
        (z, a.products)
    }

    #[test]
    fn degrees_follow_the_bound() {
        assert_eq!(degree(0.0), 0);
        assert_eq!(degree(0.5), 14);
        assert_eq!(degree(1.0), 18);
        // The bound holds at the chosen degree and fails one below.
        for theta in [0.01, 0.1, 0.3, 0.7, 1.0] {
            let m = degree(theta);
            let bound = |m: usize| (2.0 * theta).exp() * theta.powi(m as i32 + 1) / (1..=m + 1).map(|k| k as f64).product::<f64>();
            assert!(bound(m) <= UNIT_ROUNDOFF && bound(m - 1) > UNIT_ROUNDOFF, "θ = {theta}: m = {m}");
        }
    }

    /// A rotation: e^{[[0, ω], [−ω, 0]]·t}·(0, 1) = (sin ωt, cos ωt), here over several stages.
    #[test]
    fn rotates_as_the_oscillator_does() {
        let (w, t) = (400.0, 0.01);
        let m = DMatrix::from_row_slice(2, 2, &[0.0, w * t, -w * t, 0.0]);
        let (z, products) = action(&m, &[0.0, 1.0]);
        assert!((z[0] - (w * t).sin()).abs() < 1e-15 && (z[1] - (w * t).cos()).abs() < 1e-15, "{z:?}");
        assert!(products > 18, "4 rad need several stages: {products} products");
    }

    /// A stiff, strongly non-normal mechanical matrix `[[0, I], [−K, −C]]·h` against
    /// nalgebra's scaling-and-squaring Padé exponential.
    #[test]
    fn agrees_with_the_exponential_of_a_stiff_non_normal_matrix() {
        let (k1, k2, k12, c) = (2.0e6, 8.0e5, -3.0e5, 40.0);
        let h = 1e-3;
        let a = DMatrix::from_row_slice(4, 4, &[
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            -k1, -k12, -c, 0.0,
            -k12, -k2, 0.0, -c,
        ]) * h;
        let z0 = [1e-3, -2e-3, 0.3, 0.1];
        let expected = a.exp() * DVector::from_row_slice(&z0);
        let (z, products) = action(&a, &z0);
        for i in 0..4 {
            let scale = expected.amax();
            assert!((z[i] - expected[i]).abs() <= 1e-14 * scale, "{i}: {} vs {}", z[i], expected[i]);
        }
        // ‖A·h‖₁ ≈ 2300 (more stages than allowed); balanced, below 3.
        assert!(products <= 3 * 18, "{products} products");
    }

    /// Entries whose sums overflow (found by the call fuzzer: the balancing's halving loop
    /// never ended on an infinite sum): the action declines, in bounded time.
    #[test]
    fn overflowing_sums_are_declined() {
        let mut a = ExpAction::default();
        a.matrix(3).copy_from_slice(&[0.0, f64::MAX, f64::MAX, 1e-300, 0.0, f64::MAX, 1.0, 1.0, 0.0]);
        let mut z = [1.0, 2.0, 3.0];
        assert!(matches!(a.apply(&mut z), Err(Declined::TooLarge { .. })));
        assert_eq!(z, [1.0, 2.0, 3.0]);
    }

    /// The AVX build of the kernel gives the bits of the plain one.
    #[test]
    fn the_avx_kernel_rounds_as_the_plain_one() {
        let mut m = [0.0; 100];
        for (k, v) in m.iter_mut().enumerate() {
            *v = ((k * 7919 % 101) as f64 - 50.0) * 1e-3 * if k % 3 == 0 { 40.0 } else { 0.3 };
        }
        let z0: Vec<f64> = (0..10).map(|i| (i as f64 - 4.5) * 0.37).collect();
        let kernel = Kernel::<10>::new(&m);
        let (mut plain, mut fastest) = (z0.clone(), z0);
        let products = kernel.apply(&mut plain).unwrap();
        assert_eq!(kernel.apply_fastest(&mut fastest).unwrap(), products);
        assert!(products > 0);
        assert_eq!(plain.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), fastest.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    }

    #[test]
    fn declines_what_it_should_not_do() {
        let mut a = ExpAction::default();
        a.matrix(2).copy_from_slice(&[0.0, -100.0, 100.0, 0.0]);
        let mut z = [1.0, 2.0];
        assert!(matches!(a.apply(&mut z), Err(Declined::TooLarge { norm }) if norm == 100.0));
        a.matrix(2)[0] = f64::NAN;
        assert_eq!(a.apply(&mut z), Err(Declined::NonFinite));
        a.matrix(2)[0] = 1.0; // the scratch is reused: a sane matrix works again
        a.apply(&mut z).unwrap();
        assert!((z[0] - std::f64::consts::E).abs() < 1e-15 && z[1] == 2.0, "{z:?}");
        z = [1.0, 2.0];
        assert_eq!(z, [1.0, 2.0]);
    }
}
