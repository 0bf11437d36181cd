//! The output `delta`, the stroke of the power-unit support (docs/model.md, section 2.2: the
//! support's extension `δ = l_s·β`, its power-unit end minus its frame end), checked against
//! what it must satisfy without the model's own formula for it:
//!
//! - the geometry, through other outputs: `λ·(y_d − y_frame)` with the frame's displacement
//!   under the power unit's centre of mass interpolated between the axles' `y1`, `y2`;
//! - the force law: without damping `F_d = c_d·δ + c_d3·δ³`, with damping
//!   `F_d − c_d·δ = α_d·dδ/dt`, `dδ/dt` by central differences of `delta` in time;
//! - its first derivative from `fmi2GetRealOutputDerivatives` (the model's exact directional
//!   derivative) against the same differences;
//! - its sign: pushed up by the imbalance from rest, the power unit extends its support.
//!
//! Each check runs with the support off the centre of mass (`l_s ≠ l_g`, `λ ≈ 1.33`) and
//! `d ≠ 1`, so that a missing lever ratio, a wrong sign or the power unit's displacement taken
//! for the stroke fails it by tens of per cent.

use fmu_runtime::Slave;
use tractor_engine::interface::vr;
use tractor_engine::TractorEngine;

const L_G: f64 = 0.45;
const L_S: f64 = 0.6;
const D: f64 = 1.1;

fn initialized(reals: &[(u32, f64)]) -> Slave<TractorEngine> {
    let mut s: Slave<TractorEngine> = Slave::new("stroke", None, false);
    s.setup_experiment(Some(1e-12), 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    let geometry = [(vr::L_G, L_G), (vr::L_S, L_S), (vr::D, D)];
    let (vrs, values): (Vec<u32>, Vec<f64>) = geometry.iter().chain(reals).copied().unzip();
    s.set_real(&vrs, &values).unwrap();
    s.exit_initialization_mode().unwrap();
    s
}

fn get(s: &mut Slave<TractorEngine>, v: u32) -> f64 {
    let mut value = [0.0];
    s.get_real(&[v], &mut value).unwrap();
    value[0]
}

/// `λ·(y_d − y_frame)`, the frame's displacement `d` ahead of the centre of mass from the
/// axles: `y2` at `−a`, `y1` at `b = L − a`.
fn stroke_from_the_axles(s: &mut Slave<TractorEngine>) -> f64 {
    let (y1, y2, y_d, a, l) = (get(s, vr::Y1), get(s, vr::Y2), get(s, vr::Y_D), get(s, vr::A), get(s, vr::L));
    let frame = y2 + (a + D) * (y1 - y2) / l;
    L_S / L_G * (y_d - frame)
}

/// At the static equilibrium the support is undeflected although the frame and the power unit
/// are displaced; while the tractor moves, `delta` is the stroke of the geometry, and a change
/// of the support's stiffness between steps moves the force, not the stroke.
#[test]
fn delta_is_the_stroke_of_the_geometry() {
    let mut s = initialized(&[(vr::M_RES, 3000.0), (vr::Z1, 0.01), (vr::Z2, -0.004), (vr::OMEGA, 120.0)]);
    let (delta, y_d) = (get(&mut s, vr::DELTA), get(&mut s, vr::Y_D));
    assert!(y_d.abs() > 1e-3, "the static loads displace the power unit: y_d = {y_d}");
    assert!(delta.abs() <= 1e-12 * y_d.abs(), "undeflected at the static equilibrium: δ = {delta}");
    let mut largest: f64 = 0.0;
    for n in 0..400 {
        s.do_step(n as f64 * 1e-3, 1e-3).unwrap();
        let (delta, expected) = (get(&mut s, vr::DELTA), stroke_from_the_axles(&mut s));
        // The axles' displacements are about 1e-2 m, the stroke about 1e-4 m: the
        // interpolation loses 1e-16·1e-2 to rounding.
        assert!((delta - expected).abs() <= 1e-16 + 1e-9 * expected.abs(), "t = {}: delta {delta}, geometry {expected}", s.time());
        largest = largest.max(delta.abs());
    }
    assert!(largest > 1e-5, "the support must move in this test: largest stroke {largest:e} m");
    let (delta, force) = (get(&mut s, vr::DELTA), get(&mut s, vr::F_D));
    s.set_real(&[vr::C_D], &[200e3]).unwrap();
    assert_eq!(get(&mut s, vr::DELTA).to_bits(), delta.to_bits(), "the stroke is continuous");
    assert!(get(&mut s, vr::F_D) != force, "the force jumps");
}

/// Without a damper the support force is its spring's: `F_d = c_d·δ + c_d3·δ³`, linear and with
/// a hardening term large enough to matter.
#[test]
fn without_damping_the_force_is_the_spring_of_the_stroke() {
    for c_d3 in [0.0, 2e12] {
        let mut s = initialized(&[(vr::ALPHA_D, 0.0), (vr::C_D3, c_d3), (vr::OMEGA, 60.0), (vr::C_D, 250e3)]);
        let (mut peak, mut cubic): (f64, f64) = (0.0, 0.0);
        let mut worst: f64 = 0.0;
        for n in 0..600 {
            s.do_step(n as f64 * 1e-3, 1e-3).unwrap();
            let (delta, force) = (get(&mut s, vr::DELTA), get(&mut s, vr::F_D));
            worst = worst.max((force - (250e3 * delta + c_d3 * delta.powi(3))).abs());
            peak = peak.max(force.abs());
            cubic = cubic.max((c_d3 * delta.powi(3)).abs());
        }
        // The same products as the model's, in another order: rounding of a force of 1e2 N.
        assert!(worst <= 1e-12 * peak, "c_d3 = {c_d3:e}: F_d off c_d·δ + c_d3·δ³ by {worst:e} N (peak {peak:e} N)");
        assert!(peak > 10.0, "peak force {peak} N");
        if c_d3 > 0.0 {
            assert!(cubic > 0.1 * peak, "the cubic term must matter: {cubic:e} N of {peak:e} N");
        }
    }
}

/// With a damper, `F_d − c_d·δ = α_d·dδ/dt`, with `dδ/dt` by central differences of the output
/// over steps of `h = 2e-5 s`; the output derivative the FMU reports for `delta` is the same
/// rate.
///
/// Tolerance: the stroke is the harmonic response at `ω = 200 rad/s` plus the start transient
/// at the power unit's mode (≈ 32 rad/s), so the central difference is off by about
/// `(ω·h)²/6 ≈ 3e-6` of the rate; rounding in the exact steps (states of 1e-3 m to 1e-16,
/// divided by `2h`) adds about 1e-11 m/s against rates of 1e-1 m/s. 2e-5 of the largest rate
/// leaves a margin of ten; a wrong sign or lever ratio errs by the rate itself.
#[test]
fn the_damper_sees_the_rate_of_the_stroke() {
    let (c_d, alpha_d) = (300e3, 8000.0);
    let mut s = initialized(&[(vr::ALPHA_D, alpha_d), (vr::C_D, c_d), (vr::OMEGA, 200.0)]);
    let h = 2e-5;
    let steps = 10_000; // 0.2 s: the start transient and 6 periods of the excitation
    let mut strokes = Vec::with_capacity(steps + 1);
    let mut dampers = Vec::with_capacity(steps + 1);
    let mut reported = Vec::with_capacity(steps + 1);
    for n in 0..=steps {
        if n > 0 {
            s.do_step((n - 1) as f64 * h, h).unwrap();
        }
        let (delta, force) = (get(&mut s, vr::DELTA), get(&mut s, vr::F_D));
        strokes.push(delta);
        dampers.push(force - c_d * delta);
        let mut rate = [0.0];
        s.get_real_output_derivatives(&[vr::DELTA], &[1], &mut rate).unwrap();
        reported.push(rate[0]);
    }
    let rates: Vec<f64> = (1..steps).map(|n| (strokes[n + 1] - strokes[n - 1]) / (2.0 * h)).collect();
    let largest = rates.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    assert!(largest > 1e-2, "the support must move: largest rate {largest:e} m/s");
    let (mut worst_force, mut worst_rate): (f64, f64) = (0.0, 0.0);
    for (i, rate) in rates.iter().enumerate() {
        let n = i + 1;
        worst_force = worst_force.max((dampers[n] - alpha_d * rate).abs() / (alpha_d * largest));
        worst_rate = worst_rate.max((reported[n] - rate).abs() / largest);
    }
    println!("largest rate {largest:.3e} m/s; F_d − c_d·δ − α_d·δ̇: {worst_force:.2e}, output derivative: {worst_rate:.2e} of α_d·max|δ̇|");
    assert!(worst_force <= 2e-5, "F_d − c_d·δ differs from α_d·dδ/dt by {worst_force:e} of its peak");
    assert!(worst_rate <= 2e-5, "the output derivative of delta differs from dδ/dt by {worst_rate:e} of its peak");
}

/// From rest, the imbalance `U·ω²·sin θ` first pushes the power unit up: its end of the support
/// rises above the frame's, the support extends (`δ > 0`), and pulls the frame up (`F_d > 0`).
#[test]
fn pushed_up_the_support_extends() {
    let mut s = initialized(&[(vr::OMEGA, 100.0)]);
    // A quarter of a period: the force is upward all along.
    let quarter = std::f64::consts::FRAC_PI_2 / 100.0;
    s.do_step(0.0, quarter).unwrap();
    let (delta, force, y_d) = (get(&mut s, vr::DELTA), get(&mut s, vr::F_D), get(&mut s, vr::Y_D));
    assert!(y_d > 0.0 && delta > 0.0 && force > 0.0, "y_d = {y_d}, δ = {delta}, F_d = {force}");
    // The frame has barely moved: the stroke is nearly λ times the power unit's rise.
    assert!((delta / (L_S / L_G * y_d) - 1.0).abs() < 0.1, "δ = {delta}, λ·y_d = {}", L_S / L_G * y_d);
}
