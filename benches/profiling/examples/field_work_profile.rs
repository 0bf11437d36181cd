//! Runs the field-work system (the `field_work` benchmark's run: Jacobi, 1 ms, 10 s, seven
//! variables recorded) a given number of times in one process, for a profiler:
//!
//! ```sh
//! cargo build --release -p profiling --example field_work_profile
//! perf record -g target/release/examples/field_work_profile 20
//! ```
//!
//! Prints the wall time per communication step of each run and, on Linux, the time the thread
//! spent on a processor (`/proc/thread-self/schedstat`), which other processes on a shared
//! machine inflate less.

/// Nanoseconds this thread has run on a processor, where the system tells.
fn cpu_time() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat").ok()?.split_whitespace().next()?.parse().ok()
}

fn main() {
    let runs: usize = std::env::args().nth(1).map_or(10, |a| a.parse().expect("a number of runs"));
    let system = cosim::System::load(&benchmarks::field_work()).expect("loading the field-work system");
    let options = benchmarks::field_work_options();
    for _ in 0..runs {
        let (started, cpu_started) = (std::time::Instant::now(), cpu_time());
        let rows = cosim::run(&system, &options).expect("running the field-work system").len();
        let (seconds, cpu) = (started.elapsed().as_secs_f64(), cpu_time());
        let steps = (rows - 1) as f64;
        match cpu_started.zip(cpu) {
            Some((a, b)) => println!(
                "{rows} rows, {:.3} µs per communication step ({:.3} µs on the processor)",
                seconds / steps * 1e6,
                (b - a) as f64 / steps * 1e-3
            ),
            None => println!("{rows} rows, {:.3} µs per communication step", seconds / steps * 1e6),
        }
    }
}
