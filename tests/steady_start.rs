//! `start_steady = true` through the packaged TractorEngine.fmu: the run starts on the periodic
//! steady state, so its first second is the response a run from rest reaches only after its
//! start transient has died out.
//!
//! At a fixed speed the steady response is a function of the crank angle `ω·t + θ₀`, so the
//! runs are compared at equal crank angles: (a) a steady start at t = 25 s with
//! `theta_0 = ω·25 s` against the run from rest on [25, 26] s, at the default speed; (b) a speed
//! for which 25 s is a whole number of periods (800 revolutions), so that a steady start at
//! t = 0 with `theta_0 = 0` is compared with the run from rest on [25, 26] s sample by sample.
//! The run from rest is itself checked to have settled: its distance from the steady run at
//! 25 s is the remaining transient.

use std::ffi::{c_int, CString};
use std::ptr::null;

use fmu_tests::host::{Api, Component, Log};
use tractor_engine::interface::{vr, INFO};

const OK: c_int = 0;
const ERROR: c_int = 3;
const H: f64 = 1e-3;

struct Run {
    api: Api,
    log: Box<Log>,
    c: Component,
    t: f64,
    start: f64,
    k: u64,
}

impl Run {
    /// An instance initialized at `start` with the given Reals and `start_steady`; `Err` with the
    /// log when fmi2ExitInitializationMode refuses.
    fn new(start: f64, reals: &[(u32, f64)], steady: bool) -> Result<Run, String> {
        let api = Api::load(&fmu_tests::unpacked_tractor_fmu().join("binaries/linux64/TractorEngine.so"))?;
        let log = Log::new();
        let callbacks = log.callbacks();
        let (name, guid) = (CString::new("steady").unwrap(), CString::new(INFO.guid).unwrap());
        // SAFETY: valid strings and callbacks; the log lives as long as the instance.
        let c = unsafe { (api.fmi2Instantiate)(name.as_ptr(), 1, guid.as_ptr(), null(), &callbacks, 0, 0) };
        assert!(!c.is_null(), "{:?}", log.take());
        let (vrs, values): (Vec<u32>, Vec<f64>) = reals.iter().copied().unzip();
        let flag = i32::from(steady);
        // SAFETY: a live component; arrays of matching lengths.
        let exit = unsafe {
            assert_eq!((api.fmi2SetupExperiment)(c, 0, 0.0, start, 0, 0.0), OK);
            assert_eq!((api.fmi2EnterInitializationMode)(c), OK);
            assert_eq!((api.fmi2SetReal)(c, vrs.as_ptr(), vrs.len(), values.as_ptr()), OK, "{:?}", log.take());
            assert_eq!((api.fmi2SetBoolean)(c, &vr::START_STEADY, 1, &flag), OK, "{:?}", log.take());
            (api.fmi2ExitInitializationMode)(c)
        };
        let run = Run { api, log, c, t: start, start, k: 0 };
        match exit {
            OK => Ok(run),
            status => {
                assert_eq!(status, ERROR);
                Err(run.log.take().into_iter().map(|e| e.message).collect::<Vec<_>>().join("\n"))
            }
        }
    }

    fn y_d(&self) -> f64 {
        let mut value = f64::NAN;
        // SAFETY: one value reference, room for one value.
        assert_eq!(unsafe { (self.api.fmi2GetReal)(self.c, &vr::Y_D, 1, &mut value) }, OK);
        value
    }

    /// Steps of `H` on the grid `start + k·H` until `until`.
    fn run_to(&mut self, until: f64) {
        while self.t < until - H / 2.0 {
            // SAFETY: a live component.
            let status = unsafe { (self.api.fmi2DoStep)(self.c, self.t, H, 1) };
            assert_eq!(status, OK, "{:?}", self.log.take());
            self.k += 1;
            self.t = self.start + self.k as f64 * H;
        }
    }

    /// `y_d` at every grid point of the next `seconds`, both ends included.
    fn record(&mut self, seconds: f64) -> Vec<f64> {
        let end = self.t + seconds;
        let mut y = vec![self.y_d()];
        while self.t < end - H / 2.0 {
            self.run_to(self.t + H);
            y.push(self.y_d());
        }
        y
    }
}

impl Drop for Run {
    fn drop(&mut self) {
        // SAFETY: the component is live and freed once.
        unsafe { (self.api.fmi2FreeInstance)(self.c) }
    }
}

fn amplitude(y: &[f64]) -> f64 {
    let (lo, hi) = y.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
    (hi - lo) / 2.0
}

fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// From rest on [0, 26] s; returns `y_d` on [25, 26] s.
fn from_rest(omega: f64) -> Vec<f64> {
    let mut rest = Run::new(0.0, &[(vr::OMEGA, omega)], false).unwrap();
    rest.run_to(25.0);
    rest.record(1.0)
}

#[test]
fn a_steady_start_at_25_s_continues_as_the_run_from_rest() {
    let omega = 200.0;
    let settled = from_rest(omega);
    let mut steady = Run::new(25.0, &[(vr::OMEGA, omega), (vr::THETA_0, omega * 25.0)], true).unwrap();
    let y = steady.record(1.0);
    let (a, d) = (amplitude(&y), largest_difference(&y, &settled));
    eprintln!("ω = {omega} rad/s: amplitude {a:.6e} m, largest difference on [25, 26] s {d:.3e} m = {:.3e} of it", d / a);
    assert!(a > 5e-4 && a < 6e-4, "the paper's amplitude, 0.55 mm: {a}");
    assert!(d <= 1e-6 * a, "y_d differs by {d:e} m, {:e} of the amplitude", d / a);
}

#[test]
fn a_steady_start_at_0_s_is_the_run_from_rest_800_revolutions_later() {
    let omega = 2.0 * std::f64::consts::PI * 800.0 / 25.0; // 25 s = 800 periods
    let settled = from_rest(omega);
    let mut steady = Run::new(0.0, &[(vr::OMEGA, omega)], true).unwrap();
    let y = steady.record(1.0);
    let (a, d) = (amplitude(&y), largest_difference(&y, &settled));
    eprintln!("ω = {omega} rad/s: amplitude {a:.6e} m, largest difference [0, 1] s against [25, 26] s {d:.3e} m = {:.3e} of it", d / a);
    assert!(d <= 1e-6 * a, "y_d differs by {d:e} m, {:e} of the amplitude", d / a);
    // Started from rest instead, the first second is far from it: the start transient.
    let mut rest = Run::new(0.0, &[(vr::OMEGA, omega)], false).unwrap();
    let transient = largest_difference(&rest.record(1.0), &settled);
    eprintln!("from rest, the first second differs by {transient:.3e} m = {:.3} of the amplitude", transient / a);
    assert!(transient > 0.1 * a, "{transient}");
}

#[test]
fn a_steady_start_with_a_non_linear_support_is_refused_with_a_message() {
    let why = Run::new(0.0, &[(vr::C_D3, 1e12)], true).err().expect("refused");
    assert!(why.contains("fmi2ExitInitializationMode") && why.contains("start_steady") && why.contains("c_d3"), "{why}");
    let why = Run::new(0.0, &[(vr::ALPHA1, 0.0), (vr::ALPHA2, 0.0), (vr::ALPHA_D, 0.0)], true).err().expect("refused");
    assert!(why.contains("not asymptotically stable"), "{why}");
}
