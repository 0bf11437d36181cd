//! Communication steps per second.
//!
//! - `tractor_engine_step`: TractorEngine.fmu alone through `fmi-import`, as a master drives it:
//!   each iteration sets the four inputs a coupled system feeds (omega, c_d, alpha_d, M_res),
//!   makes one 1 ms step and reads four outputs (y_d, phi, F_d, y1). `step_1ms_through_fmi_import`
//!   steps with a constant `h = 1e-3`; `grid_step_1ms_through_fmi_import` as a master on a
//!   nanosecond clock does (libcosim, `cosim`): `t_k = k·10⁶ ns / 10⁹`, `h = t_{k+1} − t_k`, an
//!   `h` that differs from `1e-3` in its last bits in most steps; `cubic_step_1ms_through_fmi_import`
//!   with a cubic support term (`c_d3 = 1e12 N/m³`), which the exact stepper cannot take, so
//!   that every step integrates the model's right-hand side (Dormand–Prince).
//! - `field_work_10s`: the three-FMU field-work system through `cosim` (Jacobi, 1 ms), 10 s
//!   = 10 000 communication steps per iteration, recording seven variables.
//!
//! Run: `cargo bench -p benchmarks`; figures are recorded in docs/benchmarks.md.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn tractor_engine_step(c: &mut Criterion) {
    let fmu = fmi_import::Fmu::open(benchmarks::tractor_fmu()).unwrap();
    let (inputs, outputs) = benchmarks::tractor_references(&fmu);
    let mut instance = benchmarks::stepping_instance(&fmu, "bench");
    let h = 1e-3;
    let mut k: u64 = 0;
    let mut values = [0.0; 4];
    let mut group = c.benchmark_group("tractor_engine");
    group.throughput(Throughput::Elements(1));
    group.bench_function("step_1ms_through_fmi_import", |b| {
        b.iter(|| {
            instance.set_real(&inputs, &[200.0, 300e3, 3000.0, 5000.0]).unwrap();
            instance.do_step(k as f64 * h, h).unwrap();
            instance.get_real(&outputs, &mut values).unwrap();
            k += 1;
            values[0]
        })
    });
    let mut k: u64 = 0;
    let clock = |k: u64| (k * 1_000_000) as f64 / 1e9;
    let mut grid = benchmarks::stepping_instance(&fmu, "bench-grid");
    group.bench_function("grid_step_1ms_through_fmi_import", |b| {
        b.iter(|| {
            let (t, next) = (clock(k), clock(k + 1));
            grid.set_real(&inputs, &[200.0, 300e3, 3000.0, 5000.0]).unwrap();
            grid.do_step(t, next - t).unwrap();
            grid.get_real(&outputs, &mut values).unwrap();
            k += 1;
            values[0]
        })
    });
    // A cubic support term: no linear form, so each step is Dormand–Prince on the model's
    // right-hand side, called through the C ABI's boxed model.
    let mut cubic = benchmarks::stepping_instance_with(&fmu, "bench-cubic", &[("c_d3", 1e12)]);
    let mut k: u64 = 0;
    group.bench_function("cubic_step_1ms_through_fmi_import", |b| {
        b.iter(|| {
            cubic.set_real(&inputs, &[200.0, 300e3, 3000.0, 5000.0]).unwrap();
            cubic.do_step(k as f64 * h, h).unwrap();
            cubic.get_real(&outputs, &mut values).unwrap();
            k += 1;
            values[0]
        })
    });
    group.finish();
}

fn field_work_10s(c: &mut Criterion) {
    let system = cosim::System::load(&benchmarks::field_work()).unwrap();
    let options = benchmarks::field_work_options();
    let mut group = c.benchmark_group("field_work");
    group.sample_size(10);
    group.throughput(Throughput::Elements(10_000));
    group.bench_function("three_fmus_10s_1ms_jacobi", |b| b.iter(|| cosim::run(&system, &options).unwrap().len()));
    group.finish();
}

criterion_group!(benches, tractor_engine_step, field_work_10s);
criterion_main!(benches);
