//! State events through the C API: BouncingMass.fmu, packaged and loaded with `dlopen`, stepped
//! at communication steps of 1 ms, 10 ms and 100 ms. Impact times, the height at every
//! communication point and the number of impacts are compared with the closed form
//! (`bouncing_mass::impact_time`); the ideal ball (no rest threshold), whose impacts accumulate
//! at a finite time, must end in `fmi2Discard` from the bound on events per step.

use std::ffi::{c_int, CString};
use std::ptr::null;

use bouncing_mass::interface::{vr, INFO};
use bouncing_mass::{impact_time, Parameters};
use fmu_tests::host::{Api, Component, Log};

const OK: c_int = 0;
const DISCARD: c_int = 2;
const CO_SIMULATION: c_int = 1;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

fn api() -> Api {
    Api::load(&fmu_tests::unpacked_bouncing_mass_fmu().join("binaries/linux64/BouncingMass.so")).unwrap()
}

/// The defaults of the model description.
fn defaults(v_rest: f64) -> Parameters {
    Parameters { h0: 1.0, e: 0.5, g: 9.81, v_rest }
}

/// The analytic height at `t` of a mass dropped at t = 0, and the number of impacts until then.
fn analytic_height(p: &Parameters, t: f64) -> (f64, i32) {
    let (t1, _) = impact_time(p, 1);
    if t < t1 {
        return (p.h0 - 0.5 * p.g * t * t, 0);
    }
    let mut k = 1;
    loop {
        let (tk, rebound) = impact_time(p, k);
        if rebound < p.v_rest {
            return (0.0, k as i32);
        }
        let (next, _) = impact_time(p, k + 1);
        if t < next {
            let s = t - tk;
            return (rebound * s - 0.5 * p.g * s * s, k as i32);
        }
        k += 1;
    }
}

/// An instance in StepComplete at t = 0 with `v_rest` set.
fn initialized(api: &Api, log: &Log, v_rest: f64) -> Component {
    let name = CString::new("bouncing").unwrap();
    let guid = CString::new(INFO.guid).unwrap();
    let callbacks = log.callbacks();
    // SAFETY: the library's functions called with valid strings, callbacks that outlive the
    // instance, and arrays of the lengths passed.
    unsafe {
        let c = (api.fmi2Instantiate)(name.as_ptr(), CO_SIMULATION, guid.as_ptr(), null(), &callbacks, 0, 0);
        assert!(!c.is_null());
        assert_eq!((api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 1, 2.0), OK);
        assert_eq!((api.fmi2EnterInitializationMode)(c), OK);
        assert_eq!((api.fmi2SetReal)(c, &vr::V_REST, 1, &v_rest), OK);
        assert_eq!((api.fmi2ExitInitializationMode)(c), OK);
        c
    }
}

fn get_real(api: &Api, c: Component, vr: u32) -> f64 {
    let mut value = f64::NAN;
    // SAFETY: one value reference, one value.
    assert_eq!(unsafe { (api.fmi2GetReal)(c, &vr, 1, &mut value) }, OK);
    value
}

fn get_impacts(api: &Api, c: Component) -> i32 {
    let mut value = -1;
    // SAFETY: one value reference, one value.
    assert_eq!(unsafe { (api.fmi2GetInteger)(c, &vr::IMPACTS, 1, &mut value) }, OK);
    value
}

#[test]
fn impact_times_and_heights_match_the_closed_form_at_every_step_size() {
    let api = api();
    let p = defaults(0.01);
    let total = (1..).find(|&k| impact_time(&p, k).1 < p.v_rest).expect("the rebounds decay") as i32;
    for step in [1e-3, 1e-2, 0.1] {
        let log = Log::new();
        let c = initialized(&api, &log, p.v_rest);
        let steps = (2.0f64 / step).round() as usize;
        let (mut worst_time, mut worst_height, mut most_in_one_step): (f64, f64, i32) = (0.0, 0.0, 0);
        let mut impacts = 0;
        for i in 0..steps {
            let t = i as f64 * step;
            // SAFETY: a live instance.
            assert_eq!(unsafe { (api.fmi2DoStep)(c, t, step, 1) }, OK, "step {step} at t = {t}: {:?}", log.take());
            let now = get_impacts(&api, c);
            if now > impacts {
                let (analytic, _) = impact_time(&p, now as u32);
                worst_time = worst_time.max((get_real(&api, c, vr::T_IMPACT) - analytic).abs());
                most_in_one_step = most_in_one_step.max(now - impacts);
                impacts = now;
            }
            let (h, k) = analytic_height(&p, t + step);
            assert_eq!(now, k, "step {step}: impacts by t = {}", t + step);
            worst_height = worst_height.max((get_real(&api, c, vr::H) - h).abs());
        }
        eprintln!("step {step}: {impacts} impacts, impact times within {worst_time:.1e} s, heights within {worst_height:.1e} m, up to {most_in_one_step} impacts in one step");
        assert_eq!(impacts, total, "step {step}");
        // Measured: at most 8e-12 s; 1e-10 s leaves a margin of ten.
        assert!(worst_time <= 1e-10, "step {step}: impact times off by {worst_time:e} s");
        assert!(worst_height <= 1e-9, "step {step}: heights off by {worst_height:e} m");
        if step >= 1e-2 {
            // The later rebounds last 14 ms, 7 ms, ...: several impacts fall into one step.
            assert!(most_in_one_step >= 2, "step {step}: at most {most_in_one_step} impacts in one step");
        }
        let mut resting = 0;
        // SAFETY: one value reference, one value.
        assert_eq!(unsafe { (api.fmi2GetBoolean)(c, &vr::RESTING, 1, &mut resting) }, OK);
        assert_eq!(resting, 1, "step {step}: the mass rests at the end");
        // SAFETY: a live instance, freed once.
        unsafe { (api.fmi2FreeInstance)(c) };
    }
}

#[test]
fn accumulating_impacts_end_in_discard_at_the_accumulation_time() {
    let api = api();
    let log = Log::new();
    let c = initialized(&api, &log, 0.0);
    let p = defaults(0.0);
    // The impacts accumulate at t₁ + 2·v₁·e/(g·(1 − e)).
    let (t1, v1) = (impact_time(&p, 1).0, (2.0 * p.g * p.h0).sqrt());
    let limit = t1 + 2.0 * v1 * p.e / (p.g * (1.0 - p.e));
    let step = 1e-2;
    let mut t = 0.0;
    let status = loop {
        // SAFETY: a live instance.
        let status = unsafe { (api.fmi2DoStep)(c, t, step, 1) };
        if status != OK || t > 1.9 {
            break status;
        }
        t += step;
    };
    assert_eq!(status, DISCARD, "the ideal ball must not reach t = {t}");
    let messages = log.take();
    assert!(
        messages.iter().any(|m| m.status == DISCARD && m.message.contains("more than 1000 events in one communication step")),
        "{messages:?}"
    );
    let mut last = f64::NAN;
    let mut terminated = -1;
    // SAFETY: a live instance, one value each.
    unsafe {
        assert_eq!((api.fmi2GetRealStatus)(c, LAST_SUCCESSFUL_TIME, &mut last), OK);
        assert_eq!((api.fmi2GetBooleanStatus)(c, TERMINATED, &mut terminated), OK);
    }
    eprintln!("ideal ball: discarded at {last} s after {} impacts; accumulation time {limit} s", get_impacts(&api, c));
    assert!((last - limit).abs() < 1e-6 && last > t, "stopped at {last}, impacts accumulate at {limit}");
    assert_eq!(terminated, 0, "a discarded step is not a termination");
    assert!(get_impacts(&api, c) > 1000);
    // SAFETY: a live instance, freed once.
    unsafe { (api.fmi2FreeInstance)(c) };
}

#[test]
fn the_model_description_counts_the_event_indicator() {
    let xml = std::fs::read_to_string(fmu_tests::unpacked_bouncing_mass_fmu().join("modelDescription.xml")).unwrap();
    assert!(xml.contains("numberOfEventIndicators=\"1\""), "{}", &xml[..400]);
}

/// Found by the call fuzzer: a communication step of 5e-324 s (the smallest subnormal) made
/// the exact stepper's sub-intervals of the step vanish (5e-324 / 8 = 0), and the event loop
/// never advanced: `fmi2DoStep` did not return. It now ends with `fmi2Discard` and a message,
/// the mass where it was. The call runs on a thread of its own, so that a hang fails the test
/// instead of stalling the run.
#[test]
fn a_subnormal_communication_step_returns() {
    let (sender, receiver) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let api = api();
        let log = Log::new();
        let c = initialized(&api, &log, 0.01);
        let h_before = get_real(&api, c, vr::H);
        // SAFETY: a live instance of this library.
        let status = unsafe { (api.fmi2DoStep)(c, 0.0, 5e-324, 1) };
        let entries = log.take();
        let h_after = get_real(&api, c, vr::H);
        // SAFETY: a live instance, freed once.
        unsafe { (api.fmi2FreeInstance)(c) };
        let _ = sender.send((status, entries, h_before, h_after));
    });
    let (status, entries, h_before, h_after) = receiver
        .recv_timeout(std::time::Duration::from_secs(30))
        .expect("fmi2DoStep(0, 5e-324) did not return within 30 s");
    assert!(status == OK || status == DISCARD, "status {status}: {entries:?}");
    if status == DISCARD {
        assert_eq!(entries.len(), 1, "{entries:?}");
        assert!(entries[0].message.contains("fmi2DoStep"), "{entries:?}");
    }
    assert_eq!(h_after, h_before, "a step of 5e-324 s moves nothing");
}
