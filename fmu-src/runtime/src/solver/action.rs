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
//!    `m` to `D⁻¹·z` `s` times, then multiply by `D`; the fewest stages are also the fewest
//!    products `s·m`.
//!
//! Degree: for `‖Y‖ ≤ θ`, `‖e^{Y} − T_m(Y)‖ ≤ Σ_{j>m} θ^j/j! ≤ θ^{m+1}/(m+1)!·(m+2)/(m+2−θ)`
//! (the tail against a geometric series of ratio `θ/(m+2)`) and `‖e^{Y}‖ ≥ e^{−θ}` (from
//! `1 = ‖e^{Y}e^{−Y}‖`), so a stage's relative truncation error is at most
//! `e^{θ}·(m+2)/(m+2−θ)·θ^{m+1}/(m+1)!`; `m` is the least degree that makes this at most
//! `2⁻⁵³` (unit roundoff), read from the table `THETA` of the largest `θ` each degree
//! allows. At `θ = 0.2` that is `m = 11`, at `θ = 1` `m = 18`: eleven products of a 9×9
//! matrix with a vector for a tractor step, against the 14×14 Padé exponential and the complex
//! 7×7 solve that the cached path needs when the form changed.
//!
//! Balancing once per pattern: `D` only decides `s` and `m` (see `Kernel::series`); any
//! `D` gives a valid bound, with the norm of the current `M` under it. So `D` is computed from
//! the binary exponents of `M`'s entries (each `|m_ij|` rounded down to a power of two) and
//! kept while those exponents stay the same: a form that changes a little at each step
//! (support stiffness, engine speed) is balanced once per change of an exponent, and each
//! step pays one pass comparing the exponents and one computing the norm. Since `D` is a
//! function of the exponents alone, the same `M` gets the same `D`, `s` and `m` — the same
//! bits — whatever was balanced before (a restored FMU state continues bitwise).
//!
//! Work is bounded: more than [`MAX_STAGES`] stages (a balanced `‖X‖₁ > 8`) or a matrix larger
//! than [`MAX_DIMENSION`] is declined, and the caller takes the scaling-and-squaring
//! exponential, whose cost grows with the logarithm of the norm only. The matrix is held by
//! columns padded with zeros to a multiple of four rows, and viewed as fixed-size arrays (one
//! instance of the kernel per dimension), so the compiler unrolls the products into whole
//! vector instructions; nothing allocates once the matrix buffer has its size.

use std::ops::{Index, IndexMut};

/// Most stages of the Taylor polynomial one action takes; beyond, [`ExpAction::apply`] declines.
pub const MAX_STAGES: usize = 8;

/// Largest `θ` of one stage.
const STAGE_NORM: f64 = 1.0;

/// Unit roundoff of `f64`.
#[cfg(test)]
const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// Highest degree of a stage: the least with `THETA[m] ≥ STAGE_NORM`.
const MAX_DEGREE: usize = 18;

/// `THETA[m]`: the largest `θ` (rounded down) with `e^{θ}·(m+2)/(m+2−θ)·θ^{m+1}/(m+1)! ≤ 2⁻⁵³`,
/// the stage norm degree `m` truncates to unit roundoff (module documentation; a test checks
/// each entry against the bound).
const THETA: [f64; MAX_DEGREE + 1] = [
    1.110222e-16, 1.490115e-08, 8.733436e-06, 2.271827e-04, 1.677830e-03, 6.555126e-03,
    1.771961e-02, 3.793823e-02, 6.939594e-02, 1.135365e-01, 1.711094e-01, 2.423046e-01,
    3.269033e-01, 4.244120e-01, 5.341682e-01, 6.554188e-01, 7.873756e-01, 9.292513e-01,
    1.080284,
];

/// Balancing sweeps at most (they usually settle after two or three).
const BALANCING_SWEEPS: usize = 6;

/// Largest dimension `N` of `M` the action handles (the model's states plus three); larger
/// systems are declined and take the exponential.
pub const MAX_DIMENSION: usize = 16;

/// The exponent field of an `f64`.
const EXPONENT: u64 = 0x7FF0_0000_0000_0000;

/// Rows of a column in the buffer: `n` rounded up to a multiple of four (one AVX register).
fn padded(n: usize) -> usize {
    n.div_ceil(4) * 4
}

/// The matrix of one action, and the balancing of the last pattern of exponents.
#[derive(Debug, Clone, Default)]
pub struct ExpAction {
    n: usize,
    /// `M` by columns of [`padded`]`(n)` rows, `(i, j)` at `j·rows + i`; the padding is zero.
    m: Vec<f64>,
    /// The exponent fields of `m` when `scale` was computed.
    exponents: Vec<u64>,
    /// `D` for `exponents` (the first `n` entries).
    scale: [f64; MAX_DIMENSION],
    /// Matrix–vector products of the last action (for tests and the solver log).
    pub products: usize,
    /// Balancings computed so far (for tests and benchmarks).
    pub balancings: usize,
}

/// The `n × n` matrix of an [`ExpAction`] being filled: `m[(i, j)] = v`, or a column at once.
pub struct Matrix<'a> {
    n: usize,
    /// Rows of a column in `m` ([`padded`]).
    rows: usize,
    m: &'a mut [f64],
}

impl Matrix<'_> {
    /// Column `j` (its `n` entries).
    pub fn column(&mut self, j: usize) -> &mut [f64] {
        assert!(j < self.n, "column {j} is inside the {0}×{0} matrix", self.n);
        &mut self.m[j * self.rows..j * self.rows + self.n]
    }
}

impl Index<(usize, usize)> for Matrix<'_> {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        assert!(i < self.n && j < self.n, "({i}, {j}) is inside the {0}×{0} matrix", self.n);
        &self.m[j * self.rows + i]
    }
}

impl IndexMut<(usize, usize)> for Matrix<'_> {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        assert!(i < self.n && j < self.n, "({i}, {j}) is inside the {0}×{0} matrix", self.n);
        &mut self.m[j * self.rows + i]
    }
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

/// The least degree `m` with `THETA[m] ≥ θ`, for `θ ≤ STAGE_NORM`.
fn degree(theta: f64) -> usize {
    THETA.iter().position(|&limit| theta <= limit).unwrap_or(MAX_DEGREE)
}

/// Stages `s` and degree `m` for the balanced norm `norm`: the fewest stages with
/// `norm/s ≤ STAGE_NORM`, which for this table are also the fewest products `s·m` (a test
/// compares every admissible `s`), or `None` when more than [`MAX_STAGES`] would be needed.
fn plan(norm: f64) -> Option<(usize, usize)> {
    if norm.is_nan() || norm > MAX_STAGES as f64 * STAGE_NORM {
        return None;
    }
    let stages = ((norm / STAGE_NORM).ceil() as usize).max(1);
    Some((stages, degree(norm / stages as f64)))
}

impl ExpAction {
    /// The `n × n` matrix `M` to fill, set to zero.
    pub fn matrix(&mut self, n: usize) -> Matrix<'_> {
        if self.n != n {
            self.n = n;
            self.m = vec![0.0; n * padded(n)];
            self.exponents = vec![u64::MAX; n * padded(n)]; // no pattern balanced yet
        } else {
            self.m.fill(0.0);
        }
        Matrix { n, rows: padded(n), m: &mut self.m }
    }

    /// `z ← e^{M}·z` for the matrix filled through [`ExpAction::matrix`]. On `Err`, `z` is
    /// unchanged.
    pub fn apply(&mut self, z: &mut [f64]) -> Result<(), Declined> {
        assert_eq!(z.len(), self.n, "the vector has the matrix's dimension");
        self.products = 0;
        // One pass: has an exponent changed since the last balancing, is an entry not finite?
        let (mut changed, mut non_finite) = (0u64, 0u64);
        for (v, &e) in self.m.iter().zip(&self.exponents) {
            let exponent = v.to_bits() & EXPONENT;
            changed |= exponent ^ e;
            non_finite |= u64::from(exponent == EXPONENT);
        }
        if non_finite != 0 {
            return Err(Declined::NonFinite);
        }
        let rebalance = changed != 0;
        if rebalance {
            for (e, v) in self.exponents.iter_mut().zip(&self.m) {
                *e = v.to_bits() & EXPONENT;
            }
            self.balancings += 1;
        }
        macro_rules! dispatch {
            ($($n:literal $rows:literal)*) => {
                match self.n {
                    0 => Ok(0),
                    $($n => {
                        let scale = (&mut self.scale[..$n]).try_into().expect("n entries");
                        Kernel::<$n, $rows>::new(&self.m).apply_fastest(z, scale, rebalance)
                    })*
                    _ => Err(Declined::TooManyStates),
                }
            };
        }
        let result = dispatch!(1 4 2 4 3 4 4 4 5 8 6 8 7 8 8 8 9 12 10 12 11 12 12 12 13 16 14 16 15 16 16 16);
        if result.is_err() && rebalance {
            self.exponents.fill(u64::MAX); // the scale was not computed for them
        }
        self.products = result?;
        Ok(())
    }
}

/// One action on an `N × N` matrix whose columns are padded to `P` rows, viewed as arrays so
/// that the compiler unrolls and vectorizes the products of the small systems this is for.
struct Kernel<'a, const N: usize, const P: usize> {
    /// Columns of `M`.
    columns: &'a [[f64; P]; N],
}

impl<'a, const N: usize, const P: usize> Kernel<'a, N, P> {
    fn new(m: &'a [f64]) -> Self {
        let (columns, _) = m.as_chunks::<P>();
        Kernel { columns: columns.try_into().expect("N columns of P rows") }
    }

    /// [`Kernel::apply`] compiled for AVX and FMA where the processor has them (four products
    /// per instruction, and a fused multiply–add instead of two roundings). The series rounds
    /// through explicit fused multiply–adds in both builds, and the compiler neither reorders
    /// nor fuses floating-point operations on its own, so the results are bitwise those of
    /// the plain build (a test checks).
    fn apply_fastest(&self, z: &mut [f64], scale: &mut [f64; N], rebalance: bool) -> Result<usize, Declined> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") && std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the processor supports AVX and FMA (detected just above), the one
            // requirement of `apply_avx`.
            return unsafe { self.apply_avx(z, scale, rebalance) };
        }
        self.apply(z, scale, rebalance)
    }

    /// # Safety
    /// The processor must support AVX and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,fma")]
    unsafe fn apply_avx(&self, z: &mut [f64], scale: &mut [f64; N], rebalance: bool) -> Result<usize, Declined> {
        self.apply(z, scale, rebalance)
    }

    /// The action, balancing first when `rebalance` (else `scale` holds `D` of this pattern);
    /// returns the number of matrix–vector products.
    #[inline(always)]
    fn apply(&self, z: &mut [f64], scale: &mut [f64; N], rebalance: bool) -> Result<usize, Declined> {
        if rebalance {
            *scale = self.balance();
        }
        let norm = self.balanced_norm(scale);
        let (stages, degree) = plan(norm).ok_or(Declined::TooLarge { norm })?;
        let mut v = [0.0; P];
        v[..N].copy_from_slice(z);
        self.series(&mut v, stages, degree);
        z.copy_from_slice(&v[..N]);
        Ok(stages * degree)
    }

    /// `v ← T_m(M/s)^s·v`, each term from the last: `t_j = (M/s)·t_{j−1}/j`.
    ///
    /// The balancing `D` only decides the degree and the stages: since its entries are powers
    /// of two, the series evaluated for `D⁻¹·M·D` on `D⁻¹·z` and scaled back by `D` rounds
    /// exactly as the series for `M` on `z` (every product and sum of a row is scaled by the
    /// same power of two), so the series runs on `M` itself. A product sums its columns in four
    /// accumulators (four chains of fused multiply–adds a quarter as long).
    #[inline(always)]
    fn series(&self, v: &mut [f64; P], stages: usize, degree: usize) {
        let inverse_stages = 1.0 / stages as f64;
        let mut sum = *v;
        for _ in 0..stages {
            let mut term = sum;
            for j in 1..=degree {
                let factor = inverse_stages / j as f64;
                // Four accumulators, column k in accumulator k mod 4.
                let mut acc = [[0.0; P]; 4];
                for (k, column) in self.columns.iter().enumerate() {
                    let (a, out) = (term[k], &mut acc[k % 4]);
                    for i in 0..P {
                        out[i] = column[i].mul_add(a, out[i]);
                    }
                }
                for i in 0..P {
                    term[i] = ((acc[0][i] + acc[1][i]) + (acc[2][i] + acc[3][i])) * factor;
                    sum[i] += term[i];
                }
            }
        }
        *v = sum;
    }

    /// Parlett–Reinsch balancing with powers of two of the matrix `|M|` with each entry rounded
    /// down to a power of two (so that `D` depends on the exponents alone, module
    /// documentation): for each state, scale its column up and its row down (or the other way)
    /// by 2 while that brings the two off-diagonal 1-norms of `D⁻¹·|M|·D` closer, until a sweep
    /// changes nothing. The sums of all states are kept up to date by vector updates when one
    /// state's scale changes (recomputing one state's sums would be chains of dependent
    /// additions). Returns `D`.
    #[inline(always)]
    fn balance(&self) -> [f64; N] {
        // The rounded |m_ij| off the diagonal, by columns and by rows.
        let mut columns = [[0.0; N]; N];
        let mut rows = [[0.0; N]; N];
        for (j, column) in self.columns.iter().enumerate() {
            for (i, &v) in column[..N].iter().enumerate() {
                let v = if i == j { 0.0 } else { f64::from_bits(v.to_bits() & EXPONENT) };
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
        scale
    }

    /// `‖D⁻¹·M·D‖₁`: column `j` sums `|m_ij|·d_j/d_i` (the padding rows are zero). The entries
    /// are finite (checked before), so the sums are finite or `+∞`, never NaN.
    #[inline(always)]
    fn balanced_norm(&self, scale: &[f64; N]) -> f64 {
        let mut inverse = [1.0; P];
        for (di, d) in inverse.iter_mut().zip(scale) {
            *di = 1.0 / d;
        }
        let mut sums = [0.0; N];
        for ((column, d), sum) in self.columns.iter().zip(scale).zip(sums.iter_mut()) {
            let mut lanes = [0.0; 4];
            for (rows, inverse) in column.chunks_exact(4).zip(inverse.chunks_exact(4)) {
                for l in 0..4 {
                    lanes[l] += rows[l].abs() * inverse[l];
                }
            }
            *sum = ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) * d;
        }
        sums.iter().fold(0.0, |norm: f64, &sum| norm.max(sum))
    }
}

#[cfg(test)]
mod tests;
