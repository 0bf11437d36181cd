//! A plain loop of TractorEngine's set + step + get through `fmi-import`, for profilers
//! (`perf record`, `valgrind --tool=callgrind`): the iteration of
//! `tractor_engine/*step_1ms_through_fmi_import` in benches/steps.rs without criterion's
//! statistics around it. `cubic` steps with a cubic support term (`c_d3 = 1e12`), integrated by
//! Dormand–Prince instead of the exact stepper.
//!
//! Run: `cargo run --release -p profiling --example hot_loop -- [constant|grid|cubic] [iterations]`;
//! prints the mean time per iteration (a rough figure; the benchmark is the measurement).

fn main() {
    let mut args = std::env::args().skip(1);
    let mode = args.next().unwrap_or_else(|| "constant".to_owned());
    let (grid, cubic) = match mode.as_str() {
        "constant" => (false, false),
        "grid" => (true, false),
        "cubic" => (false, true),
        other => panic!("unknown mode {other:?}: constant, grid or cubic"),
    };
    let iterations: u64 = args.next().map_or(10_000_000, |n| n.parse().expect("a number of iterations"));
    let fmu = fmi_import::Fmu::open(benchmarks::tractor_fmu()).unwrap();
    let (inputs, outputs) = benchmarks::tractor_references(&fmu);
    let parameters: &[(&str, f64)] = if cubic { &[("c_d3", 1e12)] } else { &[] };
    let mut instance = benchmarks::stepping_instance_with(&fmu, "hot-loop", parameters);
    let clock = |k: u64| (k * 1_000_000) as f64 / 1e9;
    let mut values = [0.0; 4];
    let mut sum = 0.0;
    let start = std::time::Instant::now();
    let mut t = 0.0;
    for k in 0..iterations {
        let h = if grid { clock(k + 1) - clock(k) } else { 1e-3 };
        instance.set_real(&inputs, &[200.0, 300e3, 3000.0, 5000.0]).unwrap();
        instance.do_step(t, h).unwrap();
        instance.get_real(&outputs, &mut values).unwrap();
        t = if grid { clock(k + 1) } else { t + h };
        sum += values[0];
    }
    let elapsed = start.elapsed();
    println!("{} iterations ({}), {:.1} ns per iteration (checksum {sum:e})",
        iterations, mode, elapsed.as_nanos() as f64 / iterations as f64);
}
