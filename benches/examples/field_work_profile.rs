//! Runs the field-work system (the `field_work` benchmark's run: Jacobi, 1 ms, 10 s, seven
//! variables recorded) a given number of times in one process, for a profiler:
//!
//! ```sh
//! cargo build --release -p benchmarks --example field_work_profile
//! perf record -g target/release/examples/field_work_profile 20
//! ```
//!
//! Prints the wall time per communication step of each run.

fn main() {
    let runs: usize = std::env::args().nth(1).map_or(10, |a| a.parse().expect("a number of runs"));
    let system = cosim::System::load(&benchmarks::field_work()).expect("loading the field-work system");
    let options = benchmarks::field_work_options();
    for _ in 0..runs {
        let started = std::time::Instant::now();
        let rows = cosim::run(&system, &options).expect("running the field-work system").len();
        let seconds = started.elapsed().as_secs_f64();
        println!("{rows} rows, {:.3} µs per communication step", seconds / (rows - 1) as f64 * 1e6);
    }
}
