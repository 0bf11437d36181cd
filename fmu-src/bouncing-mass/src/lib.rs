//! A mass dropped onto a rigid floor: the project's model with state events at analytic times.
//!
//! The mass (height `h` above the floor, velocity `v`, upward positive) is released at rest from
//! `h0` and falls under gravity `g`: `ḣ = v`, `v̇ = −g`, linear in the state, so the runtime's
//! exact stepper integrates it. The event indicator is the height: an impact is the crossing of
//! `h` into `h ≤ 0` while falling. At an impact the velocity is reversed and scaled by the
//! coefficient of restitution `e` (Newton's impact law), and the height is set to the smallest
//! positive number, so that the indicator is in the domain the mass rebounds into. A rebound
//! slower than `v_rest` leaves the mass resting on the floor (`resting`, derivatives zero,
//! indicator constant): without that threshold the impacts accumulate at a finite time, as for
//! the ideal bouncing ball, and the runtime's bound on events per step ends the run.
//!
//! The impact times are analytic: with `v₁ = √(2·g·h0)`, the first impact is at `t₁ = v₁/g` and
//! the k-th rebound lasts `2·eᵏ·v₁/g`, so `t_{k+1} = t_k + 2·eᵏ·v₁/g` ([`impact_time`]).
//!
//! The model's discrete variables — the number of impacts, the time of the last and `resting`
//! — change only in [`Model::event_update`], so it serves Model Exchange (`fmi2GetEventIndicators`,
//! `fmi2NewDiscreteStates`) as it serves the runtime's event handling in co-simulation.

pub mod interface;

use std::path::Path;

use fmu_runtime::{EventUpdate, LinearForm, Model, ModelInfo, Store};

use interface::vr;

/// The model; it has no data besides its interface.
#[derive(Debug, Clone, Copy, Default)]
pub struct BouncingMass;

/// The parameters, read from the store.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameters {
    pub h0: f64,
    pub e: f64,
    pub g: f64,
    pub v_rest: f64,
}

impl Parameters {
    pub fn from_store(store: &Store) -> Parameters {
        let r = |vr: u32| store.reals[vr as usize];
        Parameters { h0: r(vr::H0), e: r(vr::E), g: r(vr::G), v_rest: r(vr::V_REST) }
    }
}

/// The time of the k-th impact (k from 1) of a mass dropped at t = 0, and its rebound speed,
/// from the closed form in the module documentation (without the rest threshold).
pub fn impact_time(p: &Parameters, k: u32) -> (f64, f64) {
    let v1 = (2.0 * p.g * p.h0).sqrt();
    let mut t = v1 / p.g;
    for j in 1..k {
        t += 2.0 * p.e.powi(j as i32) * v1 / p.g;
    }
    (t, p.e.powi(k as i32) * v1)
}

fn resting(store: &Store) -> bool {
    store.booleans[vr::RESTING as usize]
}

impl Model for BouncingMass {
    fn instantiate(_resources: Option<&Path>) -> Result<Self, String> {
        Ok(BouncingMass)
    }

    fn info(&self) -> &'static ModelInfo {
        &interface::INFO
    }

    fn check(&self, store: &Store) -> Result<(), String> {
        let p = Parameters::from_store(store);
        if p.h0.is_nan() || p.h0 < f64::MIN_POSITIVE {
            return Err(format!("h0 = {} m: the mass must start above the floor", p.h0));
        }
        if !(0.0..=1.0).contains(&p.e) {
            return Err(format!("e = {}: the coefficient of restitution must be in [0, 1]", p.e));
        }
        if p.g.is_nan() || p.g < f64::MIN_POSITIVE {
            return Err(format!("g = {} m/s2 must be positive", p.g));
        }
        if p.v_rest < 0.0 {
            return Err(format!("v_rest = {} m/s must not be negative", p.v_rest));
        }
        Ok(())
    }

    fn initial_state(&self, store: &Store, x: &mut [f64]) -> Result<(), String> {
        x[0] = store.reals[vr::H0 as usize];
        x[1] = 0.0;
        Ok(())
    }

    fn derivatives(&self, store: &Store, _t: f64, x: &[f64], dx: &mut [f64]) {
        if resting(store) {
            dx.fill(0.0);
        } else {
            dx[0] = x[1];
            dx[1] = -store.reals[vr::G as usize];
        }
    }

    fn calculate_values(&self, store: &mut Store, t: f64, x: &[f64]) {
        let mut dx = [0.0; 2];
        self.derivatives(store, t, x, &mut dx);
        store.reals[vr::H as usize] = x[0];
        store.reals[vr::V as usize] = x[1];
        store.reals[vr::DER_H as usize] = dx[0];
        store.reals[vr::DER_V as usize] = dx[1];
    }

    fn linear_form(&self, store: &Store, form: &mut LinearForm) -> bool {
        form.a.fill(0.0);
        form.b.fill(0.0);
        form.harmonic = None;
        if !resting(store) {
            form.a[(0, 1)] = 1.0;
            form.b[1] = -store.reals[vr::G as usize];
        }
        true
    }

    fn event_indicators(&self, store: &Store, _t: f64, x: &[f64], z: &mut [f64]) {
        z[0] = if resting(store) { 1.0 } else { x[0] };
    }

    fn event_update(&self, store: &mut Store, t: f64, x: &mut [f64]) -> Result<EventUpdate, String> {
        if resting(store) || x[0] > 0.0 || x[1] >= 0.0 {
            return Ok(EventUpdate::default());
        }
        let p = Parameters::from_store(store);
        store.integers[vr::IMPACTS as usize] += 1;
        store.reals[vr::T_IMPACT as usize] = t;
        let rebound = -p.e * x[1];
        if rebound < p.v_rest || rebound == 0.0 {
            store.booleans[vr::RESTING as usize] = true;
            x[0] = 0.0;
            x[1] = 0.0;
        } else {
            x[0] = f64::MIN_POSITIVE;
            x[1] = rebound;
        }
        Ok(EventUpdate { states_changed: true, ..EventUpdate::default() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_dense_and_states_are_declared() {
        let info = &interface::INFO;
        let (reals, integers, booleans) = info.store_sizes();
        assert_eq!((reals, integers, booleans), (9, 1, 1));
        for (i, &vr) in interface::STATES.iter().enumerate() {
            let derivative = info.variables.iter().find(|v| matches!(v.ty, fmu_runtime::Type::Real { derivative_of: Some(s), .. } if s == vr));
            assert!(derivative.is_some(), "state {i} has a derivative");
        }
    }

    /// The closed form against a direct sum for e = 1/2: the impacts approach t₁ + 2v₁/g.
    #[test]
    fn impact_times_accumulate_at_the_geometric_limit() {
        let p = Parameters { h0: 1.0, e: 0.5, g: 9.81, v_rest: 0.0 };
        let v1 = (2.0 * 9.81f64).sqrt();
        let (t1, r1) = impact_time(&p, 1);
        assert!((t1 - (2.0 / 9.81f64).sqrt()).abs() < 1e-15 && (r1 - 0.5 * v1).abs() < 1e-15);
        let (t60, _) = impact_time(&p, 60);
        assert!((t60 - (t1 + 2.0 * v1 / 9.81)).abs() < 1e-14, "{t60}");
    }
}
