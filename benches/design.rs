//! Support design: the frequency response and the schedule optimiser (`tools/studies`).
//!
//! - `frequency_response/10000_speeds`: amplitude and phase of every TractorEngine output at
//!   10 000 crank speeds from 50 to 220 rad/s (one complex solve per speed), one support.
//! - `schedule/35_speeds`: `studies schedule`'s optimisation with its defaults (35 speeds
//!   50–220 rad/s, the default range and weight): a 9 × 9 scan and a Nelder–Mead run per speed.
//!
//! Run: `cargo bench -p benchmarks --bench design`; figures are recorded in docs/benchmarks.md.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use studies::frequency::{frequency_response, speeds};
use studies::schedule::{optimise, Bounds, Objective, Request};
use tractor_engine::TractorEngine;

fn design(c: &mut Criterion) {
    let omegas = speeds(50.0, 220.0, 10_000);
    let model = TractorEngine::default();
    let mut group = c.benchmark_group("frequency_response");
    group.throughput(Throughput::Elements(omegas.len() as u64));
    group.bench_function("10000_speeds", |b| {
        b.iter(|| frequency_response(&model, &[("c_d", 300e3), ("alpha_d", 3000.0)], "omega", &omegas).unwrap().points.len())
    });
    group.finish();
    let request = Request::over(50.0, 220.0, 35, Bounds::default(), Objective::default()).unwrap();
    let mut group = c.benchmark_group("schedule");
    group.sample_size(10);
    group.bench_function("35_speeds", |b| b.iter(|| optimise(&request).unwrap().len()));
    group.finish();
}

criterion_group!(benches, design);
criterion_main!(benches);
