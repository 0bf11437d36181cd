//! The runtime's short path for the usual exact step (`Slave::mapped_step`) gives the bits of
//! its general path. An instance logging under `logSolver` always takes the general path, so
//! two instances, one quiet and one logging, are stepped side by side on a host's time grid
//! (the step length changing in its last bits), with inputs changed between steps, and must
//! agree exactly in every state and output after every step.

use std::sync::{Arc, Mutex};

use fmu_runtime::Slave;
use tractor_engine::interface::vr;
use tractor_engine::TractorEngine;

fn initialized(s: &mut Slave<TractorEngine>) {
    s.setup_experiment(None, 0.0, Some(0.35)).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
}

#[test]
fn the_short_path_gives_the_bits_of_the_general_one() {
    // A host's nanosecond grid, and a host computing `t = k·h` in floating point (whose `t`
    // differs from the FMU's `t + h` in the last bit now and then).
    compare_paths(|k| (k * 1_000_000) as f64 / 1e9);
    compare_paths(|k| k as f64 * 1e-3);
}

fn compare_paths(clock: impl Fn(u64) -> f64) {
    let mut quiet: Slave<TractorEngine> = Slave::new("quiet", None, false);
    let messages = Arc::new(Mutex::new(Vec::<String>::new()));
    let sink = {
        let messages = Arc::clone(&messages);
        Box::new(move |_: fmu_runtime::Status, category: &str, message: &str| {
            if category == "logSolver" {
                messages.lock().unwrap().push(message.to_owned());
            }
        })
    };
    let mut logging: Slave<TractorEngine> = Slave::new("logging", Some(sink), true);
    logging.set_debug_logging(true, &["logSolver"]).unwrap();
    initialized(&mut quiet);
    initialized(&mut logging);
    let outputs = [vr::Y_D, vr::PHI, vr::F_D, vr::Y1, vr::DER_Y_D_DOT];
    let steps = 350;
    for k in 0..steps {
        // New inputs now and then: the form changes, the map is formed again.
        let inputs = match k {
            0..=99 => [200.0, 300e3, 3000.0],
            100..=199 => [150.0, 300e3, 3000.0],
            _ => [150.0, 250e3, 6000.0],
        };
        for s in [&mut quiet, &mut logging] {
            s.set_real(&[vr::OMEGA, vr::C_D, vr::ALPHA_D], &inputs).unwrap();
            s.do_step(clock(k), clock(k + 1) - clock(k)).unwrap();
        }
        assert_eq!(quiet.continuous_state(), logging.continuous_state(), "state after step {k}");
        let (mut a, mut b) = ([0.0; 5], [0.0; 5]);
        quiet.get_real(&outputs, &mut a).unwrap();
        logging.get_real(&outputs, &mut b).unwrap();
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "outputs after step {k}");
        assert_eq!(quiet.time(), logging.time());
    }
    let messages = messages.lock().unwrap();
    assert_eq!(messages.len(), steps as usize, "the logging instance reports every step");
    assert!(messages.iter().all(|m| m.ends_with("exact discretization")), "{:?}", &messages[..3]);
    // The stop time holds on both paths: a step past it is refused.
    assert!(quiet.do_step(clock(steps), 0.01).is_err());
    assert!(logging.do_step(clock(steps), 0.01).is_err());
}
