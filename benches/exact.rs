//! The exact stepper alone, on TractorEngine's linear form (no FMI calls): what one step costs
//! when the form is the same as the last step's (`Φ·x` with cached matrices), and when the
//! support stiffness `c_d` and the engine speed `omega` change at every step, as in the
//! field-work system — by the action of the exponential on the state (what the stepper does)
//! and, for comparison, by forming `e^{A·h}` (14×14 Van Loan block) and the harmonic solution
//! (complex 7×7) anew at every step (what it did before). Each iteration of the changing cases
//! also asks the model for its form, as the runtime does after a change.
//!
//! Run: `cargo bench -p benchmarks --bench exact`; figures are in docs/benchmarks.md.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use fmu_runtime::solver::exact::ExactStepper;
use fmu_runtime::{LinearForm, Model, Store};
use tractor_engine::interface::vr;
use tractor_engine::TractorEngine;

fn exact_step(c: &mut Criterion) {
    let model = TractorEngine::default();
    let mut store = Store::with_start_values(model.info());
    store.reals[vr::OMEGA as usize] = 200.0;
    let n = model.info().states.len();
    let mut x = vec![0.0; n];
    model.initial_state(&store, &mut x).unwrap();
    let mut form = LinearForm::zeros(n);
    assert!(model.linear_form(&store, &mut form));
    let h = 1e-3;
    let mut group = c.benchmark_group("exact_step");
    group.throughput(Throughput::Elements(1));

    let mut stepper = ExactStepper::new();
    let mut k: u64 = 0;
    group.bench_function("tractor_same_form", |b| {
        b.iter(|| {
            stepper.step(&form, &mut x, h, k as f64 * h).unwrap();
            k += 1;
            x[3]
        })
    });

    for (name, by_exponential) in [("tractor_new_form_every_step_action", false), ("tractor_new_form_every_step_exponential", true)] {
        let mut stepper = ExactStepper::new();
        let mut k: u64 = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                let s = (k as f64 * 1e-3).sin();
                store.reals[vr::C_D as usize] = 300e3 + 50e3 * s;
                store.reals[vr::OMEGA as usize] = 150.0 + 40.0 * s;
                model.linear_form(&store, &mut form);
                if by_exponential {
                    stepper.set_last_form(&form); // take the cached path, which recomputes
                } else {
                    stepper.form_changed();
                }
                stepper.step(&form, &mut x, h, k as f64 * h).unwrap();
                k += 1;
                x[3]
            })
        });
    }
    group.finish();
}

criterion_group!(benches, exact_step);
criterion_main!(benches);
