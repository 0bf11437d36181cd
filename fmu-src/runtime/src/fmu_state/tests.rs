//! FMU state on a forced van der Pol oscillator `ẍ = μ(1 − x²)ẋ − x + u`: non-linear, so the
//! error-controlled integrators run — Dormand–Prince for μ = 1, and for μ = 1000 (stiff) the
//! switch to Rodas, so that their memory and the switch time must survive a state round trip.

use std::path::Path;

use super::format::{decode, encode, MAGIC};
use super::FmuState;
use crate::slave::Slave;
use crate::state_machine::State;
use crate::variables::{Causality::*, Initial, Start, Type, Variability::*};
use crate::{DefaultExperiment, Model, ModelInfo, Status, Store, Variable};

const X: u32 = 0;
const V: u32 = 1;
const MU: u32 = 2;
const U: u32 = 3;
const FLAG: u32 = 0;

static VARIABLES: [Variable; 5] = [
    Variable::real("x", X, Output, Continuous, "m", "position").with_initial(Initial::Exact).with_start(2.0),
    Variable::real("v", V, Output, Continuous, "m/s", "velocity").with_initial(Initial::Exact).with_start(0.0),
    Variable::real("mu", MU, Parameter, Fixed, "1", "damping").with_initial(Initial::Exact).with_start(1.0).with_min(0.0),
    Variable::real("u", U, Input, Continuous, "m/s2", "forcing").with_start(0.0),
    Variable {
        name: "flag",
        value_reference: FLAG,
        description: "a Boolean, to be serialized",
        causality: Input,
        variability: Discrete,
        initial: None,
        ty: Type::Boolean,
        start: Start::Boolean(false),
    },
];

static INFO: ModelInfo = ModelInfo {
    model_name: "VanDerPol",
    model_identifier: "VanDerPol",
    guid: "{van-der-pol-state-test}",
    description: "",
    author: "",
    version: "1",
    variables: &VARIABLES,
    units: &[],
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, tolerance: 1e-6, step_size: 0.01 },
    states: &[X, V],
    dependencies: &[],
    event_indicators: 0,
    internal_slots: (0, 0, 0),
};

#[derive(Default)]
struct VanDerPol;

impl Model for VanDerPol {
    fn instantiate(_resources: Option<&Path>) -> Result<Self, String> {
        Ok(VanDerPol)
    }
    fn info(&self) -> &'static ModelInfo {
        &INFO
    }
    fn check(&self, _store: &Store) -> Result<(), String> {
        Ok(())
    }
    fn initial_state(&self, store: &Store, x: &mut [f64]) -> Result<(), String> {
        x.copy_from_slice(&[store.reals[X as usize], store.reals[V as usize]]);
        Ok(())
    }
    fn derivatives(&self, store: &Store, _t: f64, x: &[f64], dx: &mut [f64]) {
        let (mu, u) = (store.reals[MU as usize], store.reals[U as usize]);
        dx[0] = x[1];
        dx[1] = mu * (1.0 - x[0] * x[0]) * x[1] - x[0] + u;
    }
    fn calculate_values(&self, store: &mut Store, _t: f64, x: &[f64]) {
        store.reals[X as usize] = x[0];
        store.reals[V as usize] = x[1];
    }
}

fn initialized(mu: f64) -> Slave<VanDerPol> {
    let mut s = Slave::<VanDerPol>::new("vdp", None, false);
    s.setup_experiment(Some(1e-6), 0.0, Some(100.0)).unwrap();
    s.enter_initialization_mode().unwrap();
    s.set_real(&[MU], &[mu]).unwrap();
    s.exit_initialization_mode().unwrap();
    s
}

/// Steps from the slave's time, changing the input on the way; every output's bits.
fn run(s: &mut Slave<VanDerPol>, steps: usize, h: f64) -> Vec<u64> {
    let mut out = Vec::new();
    for i in 0..steps {
        if i % 7 == 3 {
            s.set_real(&[U], &[(i as f64 * 0.1).sin()]).unwrap();
        }
        s.do_step(s.time(), h).unwrap();
        let mut y = [0.0; 2];
        s.get_real(&[X, V], &mut y).unwrap();
        out.extend(y.map(f64::to_bits));
        out.push(s.time().to_bits());
    }
    out
}

/// Restores the checksum after a deliberate change, so that the checks behind it are reached.
fn rechecksum(bytes: &mut [u8]) {
    let n = bytes.len() - 8;
    let sum = bytes[..n].iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3));
    bytes[n..].copy_from_slice(&sum.to_le_bytes());
}

#[test]
fn continuing_from_a_restored_state_is_bitwise_identical() {
    for mu in [1.0, 1000.0] {
        let mut s = initialized(mu);
        run(&mut s, 150, 0.02);
        let state = s.get_fmu_state().unwrap();
        let original = run(&mut s, 300, 0.02);
        if mu == 1000.0 {
            assert!(s.stiffness_detected_at().is_some(), "mu = 1000 must switch to Rodas");
        }
        // The same instance.
        s.set_fmu_state(&state).unwrap();
        assert_eq!(run(&mut s, 300, 0.02), original, "mu = {mu}: same instance");
        // A fresh instance, through the bytes.
        let bytes = s.serialize_fmu_state(&state).unwrap();
        let mut fresh = initialized(mu);
        let restored = fresh.deserialize_fmu_state(&bytes).unwrap();
        assert_eq!(encode(&restored), bytes, "decode ∘ encode is the identity");
        fresh.set_fmu_state(&restored).unwrap();
        assert_eq!(run(&mut fresh, 300, 0.02), original, "mu = {mu}: fresh instance from bytes");
    }
}

#[test]
fn the_integrators_memory_is_part_of_the_state() {
    // The stiff run switches to Rodas at some time; a state taken after the switch carries it,
    // and Rodas's controller memory, into a fresh instance.
    let mut s = initialized(1000.0);
    run(&mut s, 400, 0.02);
    let switched = s.stiffness_detected_at().expect("switched to Rodas");
    let state = s.get_fmu_state().unwrap();
    assert_eq!(state.stiff_since, Some(switched));
    assert!(state.rodas.next_step.is_some() && state.rodas.last_accepted.is_some());
    assert!(state.dopri5.next_step.is_some());
    let bytes = s.serialize_fmu_state(&state).unwrap();
    let mut fresh = initialized(1000.0);
    let restored = fresh.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(restored.rodas.next_step, state.rodas.next_step);
    assert_eq!(restored.rodas.last_accepted, state.rodas.last_accepted);
    assert_eq!((restored.dopri5.stiff_steps, restored.dopri5.err_old), (state.dopri5.stiff_steps, state.dopri5.err_old));
    fresh.set_fmu_state(&restored).unwrap();
    assert_eq!(fresh.stiffness_detected_at(), Some(switched));
    // Without the memory (restarted integrators) the continuation differs: the memory
    // matters. (Long communication steps, so that each holds several internal steps.)
    let original = run(&mut s, 20, 1.0);
    assert_eq!(run(&mut fresh, 20, 1.0), original);
    s.set_fmu_state(&state).unwrap();
    s.rodas.restart();
    assert_ne!(run(&mut s, 20, 1.0), original, "Rodas's memory must matter");
    let mut s = initialized(1.0);
    run(&mut s, 10, 0.5);
    let state = s.get_fmu_state().unwrap();
    let original = run(&mut s, 10, 0.5);
    s.set_fmu_state(&state).unwrap();
    s.dopri5.restart();
    assert_ne!(run(&mut s, 10, 0.5), original, "Dormand-Prince's memory must matter");
    s.set_fmu_state(&state).unwrap();
    assert_eq!(run(&mut s, 10, 0.5), original);
}

#[test]
fn the_error_scale_reached_is_part_of_the_state() {
    // Neither state declares a nominal: x starts at 2, v at 0 (the floor), and both scales
    // follow the limit cycle's swings (|x| up to about 2, |v| up to about 2.7).
    let rtol = 1e-6;
    let mut s = initialized(1.0);
    let start = s.dopri5.atol.clone();
    assert_eq!(start, vec![rtol * 2.0, rtol * crate::solver::scale::FLOOR]);
    run(&mut s, 100, 0.05);
    let state = s.get_fmu_state().unwrap();
    assert!(state.dopri5.atol[1] > rtol * 2.0, "the scale of v followed its swings: {:?}", state.dopri5.atol);
    assert_eq!(state.rodas.atol, state.dopri5.atol, "one scale for both integrators");
    let bytes = s.serialize_fmu_state(&state).unwrap();
    let mut fresh = initialized(1.0);
    let restored = fresh.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!((&restored.dopri5.atol, &restored.dopri5.follows), (&state.dopri5.atol, &vec![true, true]));
    assert_eq!((&restored.rodas.atol, &restored.rodas.follows), (&state.rodas.atol, &vec![true, true]));
    let original = run(&mut s, 20, 0.5);
    fresh.set_fmu_state(&restored).unwrap();
    assert_eq!(run(&mut fresh, 20, 0.5), original);
    // The scale matters: continuing with the scale of the start gives other bits.
    s.set_fmu_state(&state).unwrap();
    s.dopri5.atol = start;
    assert_ne!(run(&mut s, 20, 0.5), original, "the error scale must matter");
}

#[test]
fn a_state_restores_the_state_machine_and_the_settings() {
    let mut s = Slave::<VanDerPol>::new("vdp", None, false);
    let instantiated = s.get_fmu_state().unwrap();
    s.setup_experiment(Some(1e-4), 1.0, Some(3.0)).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    s.do_step(1.0, 0.5).unwrap();
    s.terminate().unwrap();
    let terminated = s.get_fmu_state().unwrap();
    s.set_fmu_state(&instantiated).unwrap();
    assert_eq!((s.state(), s.time(), s.tolerance, s.stop_time), (State::Instantiated, 0.0, None, None));
    s.set_fmu_state(&terminated).unwrap();
    assert_eq!((s.state(), s.time(), s.tolerance, s.stop_time), (State::Terminated, 1.5, Some(1e-4), Some(3.0)));
    assert!(s.do_step(1.5, 0.1).is_err(), "Terminated again");
}

#[test]
fn a_state_of_another_model_is_rejected_and_changes_nothing() {
    let mut s = initialized(1.0);
    run(&mut s, 10, 0.01);
    let before = s.get_fmu_state().unwrap();
    let mut foreign: FmuState = before.clone();
    foreign.guid = "{another-model}";
    foreign.model_identifier = "Other";
    foreign.time = 99.0;
    let e = s.set_fmu_state(&foreign).unwrap_err();
    assert_eq!(e.status, Status::Error);
    assert!(e.message.contains("fmi2SetFMUstate") && e.message.contains("\"Other\""), "{}", e.message);
    assert!(s.serialize_fmu_state(&foreign).unwrap_err().message.contains("{another-model}"));
    let mut short = before.clone();
    short.x.pop();
    assert!(s.set_fmu_state(&short).unwrap_err().message.contains("states"));
    assert_eq!(s.time(), before.time);
    assert_eq!(encode(&s.get_fmu_state().unwrap()), encode(&before));
}

#[test]
fn wrong_states_are_rejected() {
    let mut s = initialized(1.0);
    let state = s.get_fmu_state().unwrap();
    s.enter_fatal(crate::state_machine::Call::DoStep, "test");
    for e in [s.get_fmu_state().unwrap_err(), s.set_fmu_state(&state).unwrap_err(), s.free_fmu_state().unwrap_err()] {
        assert!(e.message.contains("not allowed in state Fatal"), "{}", e.message);
    }
}

#[test]
fn decoding_names_what_is_wrong() {
    let mut s = initialized(1.0);
    run(&mut s, 10, 0.01);
    let state = s.get_fmu_state().unwrap();
    let good = encode(&state);
    let reject = |bytes: &[u8], fragment: &str| {
        let why = decode(bytes, &INFO).expect_err(fragment);
        assert!(why.contains(fragment), "{why:?} lacks {fragment:?}");
    };
    reject(&[], "magic");
    reject(&good[..5], "magic");
    reject(&MAGIC, "truncated");
    let mut b = good.clone();
    b[8] = 1;
    reject(&b, "format version 1");
    reject(&good[..good.len() - 1], "truncated or extended");
    let mut b = good.clone();
    b.push(0);
    reject(&b, "truncated or extended");
    let mut b = good.clone();
    b[40] ^= 1;
    reject(&b, "checksum");
    // Changes behind a valid checksum: the field checks.
    let body = 20; // magic, version, length
    let guid_at = body + 4;
    let mut b = good.clone();
    b[guid_at + 1] = b'X';
    rechecksum(&mut b);
    reject(&b, "not by this FMU \"VanDerPol\"");
    let counts_at = guid_at + INFO.guid.len() + 4 + INFO.model_identifier.len();
    let mut b = good.clone();
    b[counts_at] += 1;
    rechecksum(&mut b);
    reject(&b, "this FMU has 4, 0, 1 and 2");
    let interface_at = counts_at + 16;
    let mut b = good.clone();
    b[interface_at] = 2;
    rechecksum(&mut b);
    reject(&b, "interface code 2");
    let machine_at = interface_at + 1;
    for (code, fragment) in [(3, "StepInProgress"), (8, "Fatal"), (9, "EventMode"), (11, "code 11")] {
        let mut b = good.clone();
        b[machine_at] = code;
        rechecksum(&mut b);
        reject(&b, fragment);
    }
    let mut b = good.clone();
    b[machine_at + 1] = 3;
    rechecksum(&mut b);
    reject(&b, "integrator code 3");
    let mut b = good.clone();
    b[machine_at + 2] = 32;
    rechecksum(&mut b);
    reject(&b, "flags");
    let time_at = machine_at + 3 + 8;
    let mut b = good.clone();
    b[time_at..time_at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    rechecksum(&mut b);
    reject(&b, "the time is NaN");
    let stop_at = time_at + 24;
    let mut b = good.clone();
    b[stop_at] = 2;
    rechecksum(&mut b);
    reject(&b, "presence byte of the stop time");
    let mut b = good.clone();
    b[stop_at + 1..stop_at + 9].copy_from_slice(&(-1.0f64).to_le_bytes());
    rechecksum(&mut b);
    reject(&b, "stop time -1 is before the start time 0");
    let tolerance_at = stop_at + 9;
    let mut b = good.clone();
    b[tolerance_at + 1..tolerance_at + 9].copy_from_slice(&2.0f64.to_le_bytes());
    rechecksum(&mut b);
    reject(&b, "the tolerance is 2, not in (0, 1)");
    let reals_at = tolerance_at + 18;
    let mut b = good.clone();
    b[reals_at + 8 * MU as usize..][..8].copy_from_slice(&f64::INFINITY.to_le_bytes());
    rechecksum(&mut b);
    reject(&b, "\"mu\" is inf");
    let mut b = good.clone();
    b[reals_at + 8 * MU as usize..][..8].copy_from_slice(&(-1.0f64).to_le_bytes());
    rechecksum(&mut b);
    reject(&b, "\"mu\" is outside its range");
    let booleans_at = reals_at + 8 * 4;
    let mut b = good.clone();
    b[booleans_at] = 7;
    rechecksum(&mut b);
    reject(&b, "Boolean value 0 is the byte 7");
    let x_at = booleans_at + 1;
    let mut b = good.clone();
    b[x_at + 8..][..8].copy_from_slice(&f64::NAN.to_le_bytes());
    rechecksum(&mut b);
    reject(&b, "x[1] is NaN");
    let rtol_at = x_at + 16;
    let mut b = good.clone();
    b[rtol_at..rtol_at + 8].copy_from_slice(&0.0f64.to_le_bytes());
    rechecksum(&mut b);
    reject(&b, "Dormand-Prince rtol is 0");
    // The decoded good state is the state.
    assert_eq!(encode(&decode(&good, &INFO).unwrap()), good);
}
