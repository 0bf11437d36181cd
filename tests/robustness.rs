//! Extreme values through the C API of the packaged TractorEngine binary (loaded with
//! `dlopen`): the minimal reproducers an independent fuzzer found — hangs, `fmi2Fatal`, NaN
//! outputs reported with `fmi2OK`, a step slack that grew with the step size, status messages
//! silenced by `fmi2SetDebugLogging`, a declared minimum the model refused. Each must now be
//! answered `fmi2Error` or `fmi2Discard` with a message, and leave the instance usable.
//!
//! A watchdog thread aborts the whole test process when a test has not finished after
//! [`WATCHDOG`]: a hang becomes a failure instead of a stuck run. No timing is asserted
//! otherwise.

use std::ffi::{c_int, CString};
use std::ptr::null;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use fmu_tests::host::{Api, Component, Log, LogEntry};
use tractor_engine::interface::{vr, INFO};

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;
const FATAL: c_int = 4;

/// Longest a test may run once the FMU is loaded.
const WATCHDOG: Duration = Duration::from_secs(30);

/// Aborts the process unless dropped within [`WATCHDOG`].
struct Watchdog(Arc<AtomicBool>);

impl Watchdog {
    fn start(test: &'static str) -> Watchdog {
        let done = Arc::new(AtomicBool::new(false));
        let flag = done.clone();
        std::thread::spawn(move || {
            let start = Instant::now();
            while !flag.load(Ordering::Relaxed) {
                if start.elapsed() > WATCHDOG {
                    eprintln!("watchdog: {test} did not finish within {WATCHDOG:?}: a call hangs");
                    std::process::abort();
                }
                std::thread::sleep(Duration::from_millis(50));
            }
        });
        Watchdog(done)
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// The number of Real value references.
const REALS: u32 = 46;

struct Fmu {
    api: Api,
    log: Box<Log>,
    c: Component,
    _watchdog: Watchdog,
}

impl Fmu {
    /// An instance in state Instantiated, the watchdog running.
    fn instantiated(test: &'static str) -> Fmu {
        let binary = fmu_tests::unpacked_tractor_fmu().join("binaries/linux64/TractorEngine.so");
        let api = Api::load(&binary).unwrap();
        let log = Log::new();
        let callbacks = log.callbacks();
        let (name, guid) = (CString::new("robust").unwrap(), CString::new(INFO.guid).unwrap());
        // SAFETY: valid C strings and callbacks that outlive the instance (the log is boxed
        // and kept in the returned value).
        let c = unsafe { (api.fmi2Instantiate)(name.as_ptr(), 1, guid.as_ptr(), null(), &callbacks, 0, 0) };
        assert!(!c.is_null());
        Fmu { api, log, c, _watchdog: Watchdog::start(test) }
    }

    /// An instance in state StepComplete at t = 0 (start 0, no stop time).
    fn initialized(test: &'static str) -> Fmu {
        let f = Fmu::instantiated(test);
        f.initialize_expecting(OK);
        f
    }

    fn initialize_expecting(&self, exit: c_int) {
        // SAFETY: a live instance of this library.
        unsafe {
            assert_eq!((self.api.fmi2SetupExperiment)(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((self.api.fmi2EnterInitializationMode)(self.c), OK);
            assert_eq!((self.api.fmi2ExitInitializationMode)(self.c), exit, "{:?}", self.log.take());
        }
    }

    fn set(&self, pairs: &[(u32, f64)]) -> c_int {
        let (vrs, values): (Vec<u32>, Vec<f64>) = pairs.iter().copied().unzip();
        // SAFETY: both arrays hold `len` elements.
        unsafe { (self.api.fmi2SetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: a live instance.
        unsafe { (self.api.fmi2DoStep)(self.c, t, h, 1) }
    }

    /// Every Real, and the status of reading them.
    fn reals(&self) -> (c_int, Vec<f64>) {
        let vrs: Vec<u32> = (0..REALS).collect();
        let mut values = vec![0.0; vrs.len()];
        // SAFETY: both arrays hold `len` elements.
        let status = unsafe { (self.api.fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        (status, values)
    }

    /// Asserts an Error or Discard answer with one message under its status category that
    /// contains every fragment.
    #[track_caller]
    fn expect_rejected(&self, status: c_int, fragments: &[&str]) -> LogEntry {
        let entries = self.log.take();
        assert!(status == ERROR || status == DISCARD, "status {status}, log {entries:?}");
        assert_eq!(entries.len(), 1, "{entries:?}");
        let e = entries.into_iter().next().unwrap();
        assert_eq!(e.status, status);
        assert_eq!(e.category, if status == ERROR { "logStatusError" } else { "logStatusDiscard" });
        for f in fragments {
            assert!(e.message.contains(f), "{:?} lacks {f:?}", e.message);
        }
        e
    }

    /// Whatever the answer was, every Real the host can read is finite.
    #[track_caller]
    fn assert_readable_and_finite(&self) {
        let (status, values) = self.reals();
        assert_eq!(status, OK, "{:?}", self.log.take());
        for (vr, v) in values.iter().enumerate() {
            assert!(v.is_finite(), "value reference {vr} reads {v}");
        }
    }

    fn reset_is_ok(&self) {
        // SAFETY: a live instance.
        assert_eq!(unsafe { (self.api.fmi2Reset)(self.c) }, OK, "{:?}", self.log.take());
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { (self.api.fmi2FreeInstance)(self.c) };
    }
}

/// 1. A support stiffness of 1e100 N/m made nalgebra's matrix exponential square forever; a
///    tyre damping of 4.7e44 set before initialization did the same on a 0.1 s step.
#[test]
fn huge_stiffness_or_damping_ends_the_step_with_discard() {
    let f = Fmu::initialized("huge stiffness");
    assert_eq!(f.set(&[(vr::C_D, 1e100)]), OK);
    let s = f.step(0.0, 0.01);
    f.expect_rejected(s, &["fmi2DoStep", "exponential", "communication steps"]);
    f.assert_readable_and_finite();
    f.reset_is_ok();

    let f = Fmu::instantiated("huge damping");
    assert_eq!(f.set(&[(vr::ALPHA2, 4.7e44)]), OK);
    f.initialize_expecting(OK);
    let s = f.step(0.0, 0.1);
    f.expect_rejected(s, &["fmi2DoStep", "exponential"]);
    f.assert_readable_and_finite();
}

/// 2. Damping 8e19 with a ground input of 1.4e300 m reached a panic inside nalgebra's Padé
///    solve: fmi2Fatal, and a dead instance. Now the step is refused and reset works.
#[test]
fn overflowing_inputs_never_give_fatal() {
    let f = Fmu::initialized("overflowing inputs");
    let before = f.reals().1;
    let s = f.set(&[(vr::ALPHA_D, 8e19), (vr::Z2, 1.4e300)]);
    assert_ne!(s, FATAL);
    if s == OK {
        let s = f.step(0.0, 0.001);
        f.expect_rejected(s, &["fmi2DoStep"]);
    } else {
        f.expect_rejected(s, &["fmi2SetReal"]);
        assert_eq!(f.reals().1, before, "a rejected call changes nothing");
    }
    f.assert_readable_and_finite();
    f.reset_is_ok();
    f.initialize_expecting(OK);
    assert_eq!(f.step(0.0, 0.001), OK, "{:?}", f.log.take());
}

/// 3. A resistance moment of 1e300 N·m stepped "OK" and then F_d read NaN; omega = 1e200
///    (or 1e300 before initialization) gave F_u = NaN with OK.
#[test]
fn non_finite_outputs_are_never_reported_ok() {
    let f = Fmu::initialized("huge moment");
    let s = f.set(&[(vr::M_RES, 1e300)]);
    if s == OK {
        let s = f.step(0.0, 0.001);
        f.expect_rejected(s, &["fmi2DoStep", "would be"]);
    } else {
        f.expect_rejected(s, &["fmi2SetReal"]);
    }
    f.assert_readable_and_finite();

    let f = Fmu::initialized("huge speed");
    let before = f.reals().1;
    let s = f.set(&[(vr::OMEGA, 1e200)]);
    f.expect_rejected(s, &["fmi2SetReal", "\"F_u\"", "nothing was changed"]);
    assert_eq!(f.reals().1, before, "a rejected call changes nothing");
    assert_eq!(f.step(0.0, 0.001), OK, "the instance goes on with the old speed: {:?}", f.log.take());

    let f = Fmu::instantiated("huge speed before initialization");
    assert_eq!(f.set(&[(vr::OMEGA, 1e300)]), OK); // nothing is calculated before initialization
    f.initialize_expecting(ERROR);
    f.expect_rejected(ERROR, &["fmi2ExitInitializationMode", "\"F_u\""]);
}

/// 3, continued: the rejected fmi2ExitInitializationMode names the variable and leaves the
/// instance in initialization mode, where a sane speed lets it finish.
#[test]
fn a_rejected_initialization_names_the_variable_and_can_be_repeated() {
    let f = Fmu::instantiated("rejected initialization");
    assert_eq!(f.set(&[(vr::OMEGA, 1e300)]), OK);
    // SAFETY: a live instance.
    unsafe {
        assert_eq!((f.api.fmi2SetupExperiment)(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((f.api.fmi2EnterInitializationMode)(f.c), OK);
        let s = (f.api.fmi2ExitInitializationMode)(f.c);
        f.expect_rejected(s, &["fmi2ExitInitializationMode", "\"F_u\"", "NaN"]);
        let (status, _) = f.reals();
        f.expect_rejected(status, &["fmi2GetReal", "\"F_u\""]);
        assert_eq!(f.set(&[(vr::OMEGA, 150.0)]), OK);
        assert_eq!((f.api.fmi2ExitInitializationMode)(f.c), OK, "{:?}", f.log.take());
    }
    assert_eq!(f.step(0.0, 0.01), OK);
    f.assert_readable_and_finite();
}

/// 4. The communication-point check scaled its slack with the step size: a step of 1e9 s
///    "starting" at 0.5 while the FMU was at 0 was accepted.
#[test]
fn the_communication_point_slack_does_not_grow_with_the_step() {
    let f = Fmu::initialized("slack");
    for (t, h) in [(0.5, 1e9), (1e-4, 1e6), (1e-300, 1.0)] {
        let s = f.step(t, h);
        f.expect_rejected(s, &["fmi2DoStep", "is not the FMU's time 0"]);
    }
    assert_eq!(f.step(0.0, 1.0), OK);
    // Relative to the time: 1 + 1e-12 is the FMU's time 1, 1 + 1e-6 is not.
    assert_eq!(f.step(1.0 + 1e-12, 1.0), OK);
    let s = f.step(2.0 + 1e-6, 1e9);
    f.expect_rejected(s, &["is not the FMU's time"]);
}

/// 4, continued: the stop-time check likewise.
#[test]
fn the_stop_time_slack_does_not_grow_with_the_step() {
    let f = Fmu::instantiated("stop slack");
    // SAFETY: a live instance.
    unsafe {
        assert_eq!((f.api.fmi2SetupExperiment)(f.c, 0, 0.0, 0.0, 1, 1.0), OK);
        assert_eq!((f.api.fmi2EnterInitializationMode)(f.c), OK);
        assert_eq!((f.api.fmi2ExitInitializationMode)(f.c), OK);
    }
    let s = f.step(0.0, 1.0 + 1e-6);
    f.expect_rejected(s, &["past the stopTime 1"]);
    assert_eq!(f.step(0.0, 1.0 + 1e-13), OK);
}

/// 5. fmi2SetDebugLogging(fmi2False, 0, NULL) switched off the status messages too.
#[test]
fn switching_debug_logging_off_keeps_the_status_messages() {
    let f = Fmu::initialized("logging");
    // SAFETY: a live instance; no categories.
    assert_eq!(unsafe { (f.api.fmi2SetDebugLogging)(f.c, 0, 0, null()) }, OK);
    let s = f.step(3.0, 0.1);
    f.expect_rejected(s, &["fmi2DoStep", "currentCommunicationPoint"]);
    let s = f.set(&[(vr::OMEGA, f64::NAN)]);
    f.expect_rejected(s, &["fmi2SetReal", "not a finite number"]);
    // Named explicitly, a status category does go off.
    let name = CString::new("logStatusError").unwrap();
    let names = [name.as_ptr()];
    // SAFETY: one valid category name.
    assert_eq!(unsafe { (f.api.fmi2SetDebugLogging)(f.c, 0, 1, names.as_ptr()) }, OK);
    assert_eq!(f.step(3.0, 0.1), ERROR);
    assert!(f.log.take().is_empty());
}

/// 6. c_d declared min = 0, but a stiffness of 0 failed the next step: now the declared
///    minimum is the model's (positive), and fmi2SetReal refuses 0.
#[test]
fn a_value_the_model_refuses_is_outside_its_declared_range() {
    let f = Fmu::initialized("declared range");
    let before = f.reals().1;
    let s = f.set(&[(vr::C_D, 0.0)]);
    f.expect_rejected(s, &["fmi2SetReal", "\"c_d\"", "outside its range"]);
    assert_eq!(f.reals().1, before);
    assert_eq!(f.set(&[(vr::C_D, f64::MIN_POSITIVE)]), OK, "{:?}", f.log.take());
    assert_eq!(f.step(0.0, 0.01), OK, "{:?}", f.log.take());
    f.assert_readable_and_finite();
}

/// Found by the call fuzzer: in initialization mode, with a power-unit mass `m_d` of 1.2e-132 kg
/// (inside its declared range), the numerical directional derivative with respect to `m_d`
/// stepped by 0.01 kg — to a negative mass, whose mass matrix is not positive definite — and
/// the model's equations panicked (`fmi2Fatal`). The runtime now evaluates the model only where its check accepts the
/// perturbed values, shrinking the difference step near the edge of the valid range.
#[test]
fn a_directional_derivative_at_the_edge_of_the_valid_range_is_not_fatal() {
    let f = Fmu::instantiated("directional derivative at the edge");
    // SAFETY: a live instance; every array holds as many elements as passed.
    unsafe {
        assert_eq!((f.api.fmi2SetupExperiment)(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((f.api.fmi2EnterInitializationMode)(f.c), OK);
        assert_eq!(f.set(&[(vr::M1, f64::MIN_POSITIVE), (vr::M_D, 1.1565656803354361e-132), (vr::Z2, 1000.0)]), OK);
        let unknowns = [vr::DER_Y_D, vr::Y1_DOT, vr::Y_C];
        let mut derivative = [0.0; 3];
        for seed in [-1e-310, 1.0] {
            let s = (f.api.fmi2GetDirectionalDerivative)(f.c, unknowns.as_ptr(), 3, &vr::M_D, 1, &seed, derivative.as_mut_ptr());
            let entries = f.log.take();
            assert!(s == OK || s == ERROR, "status {s}: {entries:?}");
            if s == OK {
                assert!(derivative.iter().all(|d| d.is_finite()), "{derivative:?}");
            } else {
                assert!(entries.len() == 1 && entries[0].message.contains("fmi2GetDirectionalDerivative"), "{entries:?}");
            }
        }
        assert_eq!(f.set(&[(vr::M1, 1560.0), (vr::M_D, 430.0), (vr::Z2, 0.0)]), OK);
        assert_eq!((f.api.fmi2ExitInitializationMode)(f.c), OK, "{:?}", f.log.take());
    }
    f.assert_readable_and_finite();
}
