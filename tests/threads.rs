//! Instances on threads: eight TractorEngine instances of the packaged binary, each on its own
//! thread with its own inputs, give results bitwise equal to the same eight run one after the
//! other. So nothing of one instance leaks into another, and the live-instance registry lets
//! eight threads call the library at the same time without a wrong answer.

use std::ffi::{c_int, CString};
use std::ptr::null;
use std::sync::Barrier;

use fmu_tests::host::{Api, Log};
use tractor_engine::interface::{vr, INFO};

const OK: c_int = 0;
const CO_SIMULATION: c_int = 1;
const INSTANCES: usize = 8;
/// Simulated time per instance, s, in steps of `STEP`.
const STOP: f64 = 4.0;
const STEP: f64 = 1e-3;

/// Instance `k`'s scenario: its own speed and support; odd instances have a progressive
/// (cubic) support, so Dormand–Prince integrates them, even ones are integrated exactly; the
/// road under the front wheels is a sine of the instance's own frequency, set before each step.
fn run(api: &Api, k: usize) -> Vec<u64> {
    let log = Log::new();
    let callbacks = log.callbacks();
    let name = CString::new(format!("thread-{k}")).unwrap();
    let guid = CString::new(INFO.guid).unwrap();
    let steps = (STOP / STEP).round() as usize;
    let mut trace = Vec::with_capacity(3 * steps);
    // SAFETY: the functions of the FMU binary with the arguments FMI 2.0 prescribes: NUL-terminated
    // strings, one-element arrays for n = 1, and a component used only on this thread and only
    // until it is freed; `callbacks` and `log` outlive the instance.
    unsafe {
        let c = (api.fmi2Instantiate)(name.as_ptr(), CO_SIMULATION, guid.as_ptr(), null(), &callbacks, 0, 0);
        assert!(!c.is_null(), "instance {k}: {:?}", log.take());
        assert_eq!((api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 1, STOP), OK);
        assert_eq!((api.fmi2EnterInitializationMode)(c), OK);
        let parameters = [
            (vr::OMEGA, 60.0 + 18.0 * k as f64),
            (vr::C_D, 250e3 + 12.5e3 * k as f64),
            (vr::C_D3, if k % 2 == 1 { 1e11 } else { 0.0 }),
        ];
        for (reference, value) in parameters {
            assert_eq!((api.fmi2SetReal)(c, &reference, 1, &value), OK);
        }
        assert_eq!((api.fmi2ExitInitializationMode)(c), OK);
        let frequency = 1.0 + 0.25 * k as f64;
        let outputs = [vr::Y_D, vr::PHI, vr::F_D];
        let mut values = [0.0; 3];
        for i in 0..steps {
            let t = i as f64 * STEP;
            let z1 = 0.01 * (2.0 * std::f64::consts::PI * frequency * t).sin();
            assert_eq!((api.fmi2SetReal)(c, &vr::Z1, 1, &z1), OK);
            assert_eq!((api.fmi2DoStep)(c, t, STEP, 1), OK, "instance {k} at t = {t}: {:?}", log.take());
            assert_eq!((api.fmi2GetReal)(c, outputs.as_ptr(), 3, values.as_mut_ptr()), OK);
            trace.extend(values.map(f64::to_bits));
        }
        (api.fmi2FreeInstance)(c);
    }
    assert!(log.take().iter().all(|e| e.status == OK), "instance {k} logged a problem");
    trace
}

#[test]
fn eight_instances_on_eight_threads_equal_a_sequential_run_bit_for_bit() {
    let binary = fmu_tests::unpacked_tractor_fmu().join("binaries/linux64/TractorEngine.so");
    let api = Api::load(&binary).unwrap();
    let sequential: Vec<Vec<u64>> = (0..INSTANCES).map(|k| run(&api, k)).collect();
    let barrier = Barrier::new(INSTANCES);
    let parallel: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..INSTANCES)
            .map(|k| {
                let (api, barrier) = (&api, &barrier);
                scope.spawn(move || {
                    barrier.wait();
                    run(api, k)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for k in 0..INSTANCES {
        assert_eq!(parallel[k].len(), sequential[k].len());
        let first = parallel[k].iter().zip(&sequential[k]).position(|(a, b)| a != b);
        assert_eq!(first, None, "instance {k} differs from its sequential run at value {first:?}");
    }
    // The scenarios really differ, so equality above is not trivially true.
    for k in 1..INSTANCES {
        assert_ne!(sequential[k], sequential[0], "instance {k} ran the same scenario as instance 0");
    }
}
