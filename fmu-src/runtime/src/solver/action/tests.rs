//! Tests of the action of the exponential: the degree table against its bound, the plan, closed
//! forms and nalgebra's exponential, the kept balancing, and the AVX kernel against the plain one.

use super::*;
use nalgebra::{DMatrix, DVector};

fn fill(a: &mut ExpAction, m: &DMatrix<f64>) {
    let n = m.nrows();
    let mut matrix = a.matrix(n);
    for j in 0..n {
        for i in 0..n {
            matrix[(i, j)] = m[(i, j)];
        }
    }
}

fn action(m: &DMatrix<f64>, z: &[f64]) -> (Vec<f64>, usize) {
    let mut a = ExpAction::default();
    fill(&mut a, m);
    let mut z = z.to_vec();
    a.apply(&mut z).unwrap();
    (z, a.products)
}

/// The relative truncation bound of one stage (module documentation).
fn bound(theta: f64, m: usize) -> f64 {
    let factorial: f64 = (1..=m + 1).map(|k| k as f64).product();
    theta.exp() * (m + 2) as f64 / ((m + 2) as f64 - theta) * theta.powi(m as i32 + 1) / factorial
}

#[test]
fn the_degree_table_is_the_bound() {
    for (m, &theta) in THETA.iter().enumerate() {
        assert!(bound(theta, m) <= UNIT_ROUNDOFF, "θ_{m} = {theta} is within the bound");
        assert!(bound(theta * (1.0 + 1e-5), m) > UNIT_ROUNDOFF, "θ_{m} = {theta} is the largest to 1e-5");
    }
    const { assert!(THETA[MAX_DEGREE] >= STAGE_NORM && THETA[MAX_DEGREE - 1] < STAGE_NORM) };
    assert_eq!((degree(0.0), degree(0.2), degree(1.0)), (0, 11, 18));
    // The bound holds at the chosen degree and fails one below.
    for theta in [0.01, 0.1, 0.3, 0.7, 1.0] {
        let m = degree(theta);
        assert!(bound(theta, m) <= UNIT_ROUNDOFF && bound(theta, m - 1) > UNIT_ROUNDOFF, "θ = {theta}: m = {m}");
    }
}

/// Stages and degree: admissible (`θ ≤ 1` per stage, the bound met) and no admissible
/// choice takes fewer products.
#[test]
fn the_plan_takes_the_fewest_products() {
    assert_eq!(plan(0.0), Some((1, 0)));
    assert_eq!(plan(0.2), Some((1, 11)));
    assert_eq!(plan(8.5), None);
    assert_eq!(plan(f64::NAN), None);
    for k in 1..=800 {
        let norm = k as f64 * 0.01;
        let (s, m) = plan(norm).unwrap();
        assert!(norm / s as f64 <= STAGE_NORM && bound(norm / s as f64, m) <= UNIT_ROUNDOFF, "{norm}: {s}·{m}");
        for other in 1..=MAX_STAGES {
            let theta = norm / other as f64;
            if theta <= STAGE_NORM {
                let fewest = (0..=MAX_DEGREE).find(|&d| bound(theta, d) <= UNIT_ROUNDOFF).unwrap();
                assert!(s * m <= other * fewest, "{norm}: {s}·{m} against {other}·{fewest}");
            }
        }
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
    fill(&mut a, &DMatrix::from_column_slice(3, 3, &[0.0, f64::MAX, f64::MAX, 1e-300, 0.0, f64::MAX, 1.0, 1.0, 0.0]));
    let mut z = [1.0, 2.0, 3.0];
    assert!(matches!(a.apply(&mut z), Err(Declined::TooLarge { .. })));
    assert_eq!(z, [1.0, 2.0, 3.0]);
}

/// The AVX build of the kernel gives the bits of the plain one (odd and even dimensions).
#[test]
fn the_avx_kernel_rounds_as_the_plain_one() {
    fn compare<const N: usize, const P: usize>() {
        let m = DMatrix::from_fn(N, N, |i, j| {
            let k = j * N + i;
            ((k * 7919 % 101) as f64 - 50.0) * 1e-3 * if k.is_multiple_of(3) { 40.0 } else { 0.3 }
        });
        let mut a = ExpAction::default();
        fill(&mut a, &m);
        let z0: Vec<f64> = (0..N).map(|i| (i as f64 - 4.5) * 0.37).collect();
        let kernel = Kernel::<N, P>::new(&a.m);
        let (mut plain, mut fastest) = (z0.clone(), z0);
        let (mut d_plain, mut d_fastest) = ([1.0; N], [1.0; N]);
        let products = kernel.apply(&mut plain, &mut d_plain, true).unwrap();
        assert_eq!(kernel.apply_fastest(&mut fastest, &mut d_fastest, true).unwrap(), products);
        assert!(products > 0);
        assert_eq!(d_plain, d_fastest);
        assert_eq!(plain.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), fastest.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    }
    compare::<10, 12>();
    compare::<9, 12>();
    compare::<16, 16>();
}

/// A matrix whose entries keep their binary exponents reuses the balancing, and gets the
/// bits a fresh action computes for it (the balancing depends on the exponents alone); an
/// exponent that changes balances again.
#[test]
fn the_balancing_is_kept_while_the_exponents_are() {
    let base = DMatrix::from_row_slice(4, 4, &[
        0.0, 0.0, 1e-3, 0.0,
        0.0, 0.0, 0.0, 1e-3,
        -1.5, 0.2, -0.03, 0.0,
        0.3, -0.7, 0.0, -0.03,
    ]);
    let z0 = [1e-3, -2e-3, 0.3, 0.1];
    let mut kept = ExpAction::default();
    for k in 0..20 {
        let m = base.map(|v| v * (1.0 + 1e-3 * k as f64));
        fill(&mut kept, &m);
        let mut z = z0;
        kept.apply(&mut z).unwrap();
        let (fresh, _) = action(&m, &z0);
        assert_eq!(z.map(f64::to_bits).to_vec(), fresh.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), "step {k}");
    }
    assert_eq!(kept.balancings, 1);
    let mut m = base.clone();
    m[(2, 0)] = -2.5; // the exponent of 1.5 is 0, of 2.5 it is 1
    fill(&mut kept, &m);
    kept.apply(&mut z0.clone()).unwrap();
    assert_eq!(kept.balancings, 2);
}

#[test]
fn declines_what_it_should_not_do() {
    let mut a = ExpAction::default();
    fill(&mut a, &DMatrix::from_column_slice(2, 2, &[0.0, -100.0, 100.0, 0.0]));
    let mut z = [1.0, 2.0];
    assert!(matches!(a.apply(&mut z), Err(Declined::TooLarge { norm }) if norm == 100.0));
    a.matrix(2)[(0, 0)] = f64::NAN;
    assert_eq!(a.apply(&mut z), Err(Declined::NonFinite));
    a.matrix(2)[(0, 0)] = 1.0; // the scratch is reused: a sane matrix works again
    a.apply(&mut z).unwrap();
    assert!((z[0] - std::f64::consts::E).abs() < 1e-15 && z[1] == 2.0, "{z:?}");
    z = [1.0, 2.0];
    assert_eq!(z, [1.0, 2.0]);
}
