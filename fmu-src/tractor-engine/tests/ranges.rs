//! The declared ranges of TractorEngine's parameters and inputs are exactly what the model
//! accepts: every value inside a variable's declared `[min, max]` passes `fmi2SetReal` and the
//! model's own check (unless a cross-variable rule of the check, computed independently here,
//! is broken), and every value outside is rejected by `fmi2SetReal`.

use fmu_runtime::{Causality, Model, Slave, Store, Type, Variable};
use proptest::prelude::*;
use tractor_engine::interface::{vr, INFO, VARIABLES};
use tractor_engine::TractorEngine;

/// The Real parameters and inputs (the variables a host sets).
fn settable() -> Vec<&'static Variable> {
    VARIABLES
        .iter()
        .filter(|v| v.is_real() && matches!(v.causality, Causality::Parameter | Causality::Input))
        .collect()
}

fn range(v: &Variable) -> (f64, f64) {
    match v.ty {
        Type::Real { min, max, .. } => (min.unwrap_or(f64::MIN), max.unwrap_or(f64::MAX)),
        _ => unreachable!("Real variables only"),
    }
}

/// The check's rules across variables, written out from docs/model.md: the power unit and
/// the front-axle load are parts of the tractor's mass, and the frame's pitch inertia exceeds
/// the moment of its own offset centre of mass (a positive-definite mass matrix).
fn cross_rules_hold(s: &Store) -> bool {
    let r = |v: u32| s.reals[v as usize];
    let (m_tr, m_d, m1, j0, d) = (r(vr::M_TR), r(vr::M_D), r(vr::M1), r(vr::J0), r(vr::D));
    let m_f = m_tr - m_d;
    let x_f = -m_d * d / m_f;
    m_d < m_tr && m1 < m_tr && j0 > m_f * x_f * x_f
}

/// Any double of interest: ends and neighbours of the ranges used here, zero, the smallest
/// normal and denormal doubles, and values spread over all decades of either sign. Clamped
/// into a range, it lands on the range's ends as well as inside.
fn any_value() -> impl Strategy<Value = f64> {
    let spread = (-308.0f64..308.0, any::<bool>()).prop_map(|(e, negative)| {
        let m = 10f64.powf(e);
        if negative { -m } else { m }
    });
    prop_oneof![
        Just(0.0),
        Just(f64::MIN_POSITIVE),
        Just(next_up(f64::MIN_POSITIVE)),
        Just(f64::from_bits(1)),
        Just(f64::MAX),
        Just(f64::MIN),
        spread,
        -1e6f64..1e6,
    ]
}

fn next_up(x: f64) -> f64 {
    if x == f64::MAX { x } else if x == 0.0 { f64::from_bits(1) } else if x > 0.0 { f64::from_bits(x.to_bits() + 1) } else { f64::from_bits(x.to_bits() - 1) }
}

fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

fn slave() -> Slave<TractorEngine> {
    Slave::new("ranges", None, false)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn values_inside_the_declared_range_pass_the_check(which in 0..settable().len(), x in any_value()) {
        let v = settable()[which];
        let (lo, hi) = range(v);
        let value = x.clamp(lo, hi);
        let mut s = slave();
        prop_assert!(s.set_real(&[v.value_reference], &[value]).is_ok(), "{} = {value} rejected by fmi2SetReal", v.name);
        let mut store = Store::with_start_values(&INFO);
        store.reals[v.value_reference as usize] = value;
        if cross_rules_hold(&store) {
            let check = TractorEngine::default().check(&store);
            prop_assert!(check.is_ok(), "{} = {value} inside [{lo}, {hi}] fails the check: {check:?}", v.name);
        }
    }

    #[test]
    fn values_outside_the_declared_range_are_rejected(which in 0..settable().len(), below in any::<bool>(), far in 0.0f64..308.0) {
        let v = settable()[which];
        let (lo, hi) = range(v);
        // An unbounded side has only infinity beyond it.
        let value = match (below, far < 1.0) {
            (true, _) if lo == f64::MIN => f64::NEG_INFINITY,
            (false, _) if hi == f64::MAX => f64::INFINITY,
            (true, true) => next_down(lo),
            (true, false) => lo - 10f64.powf(far),
            (false, true) => next_up(hi),
            (false, false) => hi + 10f64.powf(far),
        };
        prop_assume!(value < lo || value > hi);
        let mut s = slave();
        let err = s.set_real(&[v.value_reference], &[value]);
        prop_assert!(err.is_err(), "{} = {value} outside [{lo}, {hi}] accepted", v.name);
        let message = err.unwrap_err().message;
        prop_assert!(message.contains("outside its range") || message.contains("not a finite number"), "{message}");
    }
}

/// The smallest accepted value of each bounded quantity passes the check; the largest
/// rejected one — the denormal just below — is refused by fmi2SetReal; and the check itself
/// refuses it too when it arrives by another way (a start value, a Rust caller).
#[test]
fn the_bounds_of_positive_quantities_agree() {
    for v in settable().into_iter().filter(|v| matches!(v.ty, Type::Real { min: Some(_), .. })) {
        let (lo, _) = range(v);
        let mut store = Store::with_start_values(&INFO);
        store.reals[v.value_reference as usize] = next_down(lo);
        assert!(TractorEngine::default().check(&store).is_err(), "{} = {:e} below its min passes the check", v.name, next_down(lo));
        store.reals[v.value_reference as usize] = lo;
        if cross_rules_hold(&store) {
            assert!(TractorEngine::default().check(&store).is_ok(), "{} = {lo:e} (its min) fails the check", v.name);
        }
    }
}
