//! What each call of TractorEngine's set + step + get costs alone through `fmi-import`, for
//! profiling the per-call work: `cargo run --release -p profiling --example call_costs`.
//! Prints the mean time per call of `fmi2SetReal` (the same four inputs), `fmi2GetReal`
//! (four outputs) and `fmi2DoStep` (1 ms), each in a loop of its own; `-- N set|get|step` runs
//! only that loop, N times (for `perf record`).

fn main() {
    let iterations: u32 = std::env::args().nth(1).map_or(2_000_000, |n| n.parse().expect("a number of iterations"));
    let only = std::env::args().nth(2);
    let runs = |name: &str| only.as_deref().is_none_or(|o| o == name);
    let fmu = fmi_import::Fmu::open(benchmarks::tractor_fmu()).unwrap();
    let (inputs, outputs) = benchmarks::tractor_references(&fmu);
    let mut instance = benchmarks::stepping_instance(&fmu, "call-costs");
    let per_call = |started: std::time::Instant| started.elapsed().as_nanos() as f64 / iterations as f64;
    instance.set_real(&inputs, &[200.0, 300e3, 3000.0, 5000.0]).unwrap();
    let started = std::time::Instant::now();
    for _ in 0..if runs("set") { iterations } else { 0 } {
        instance.set_real(&inputs, &[200.0, 300e3, 3000.0, 5000.0]).unwrap();
    }
    let set = per_call(started);
    let mut values = [0.0; 4];
    let started = std::time::Instant::now();
    for _ in 0..if runs("get") { iterations } else { 0 } {
        instance.get_real(&outputs, &mut values).unwrap();
    }
    let get = per_call(started);
    let started = std::time::Instant::now();
    for k in 0..if runs("step") { iterations } else { 0 } {
        instance.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let step = per_call(started);
    println!("fmi2SetReal {set:.1} ns, fmi2GetReal {get:.1} ns, fmi2DoStep {step:.1} ns");
}
