//! Instances on threads: eight TractorEngine instances through `fmi-import`, each making
//! `STEPS` communication steps of 1 ms (set four inputs, step, get four outputs, with the road
//! input changing every step), run one after the other (`sequential`) and each on its own
//! thread (`eight_threads`). The ratio is the parallel speed-up of the runtime: calls on
//! different instances take no common lock.
//!
//! Run: `cargo bench -p benchmarks --bench threads`; figures are in docs/benchmarks.md.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

const INSTANCES: usize = 8;
const STEPS: usize = 2000;

struct Engine {
    instance: fmi_import::Instance,
    inputs: [u32; 4],
    outputs: [u32; 4],
    speed: f64,
    time: f64,
}

impl Engine {
    fn new(fmu: &fmi_import::Fmu, k: usize) -> Engine {
        let reference = |name: &str| fmu.variable(name).unwrap().value_reference;
        let mut instance = fmu.instantiate(&format!("bench-{k}"), false).unwrap();
        instance.setup_experiment(None, 0.0, None).unwrap();
        instance.enter_initialization_mode().unwrap();
        instance.exit_initialization_mode().unwrap();
        Engine {
            instance,
            inputs: ["omega", "c_d", "z1", "M_res"].map(reference),
            outputs: ["y_d", "phi", "F_d", "y1"].map(reference),
            speed: 80.0 + 15.0 * k as f64,
            time: 0.0,
        }
    }

    /// `STEPS` steps; returns the last y_d so that nothing is optimised away.
    fn run(&mut self) -> f64 {
        let h = 1e-3;
        let mut values = [0.0; 4];
        for _ in 0..STEPS {
            let z1 = 0.01 * (7.0 * self.time).sin();
            self.instance.set_real(&self.inputs, &[self.speed, 300e3, z1, 5000.0]).unwrap();
            self.instance.do_step(self.time, h).unwrap();
            self.instance.get_real(&self.outputs, &mut values).unwrap();
            self.time += h;
        }
        values[0]
    }
}

fn eight_instances(c: &mut Criterion) {
    let fmu = fmi_import::Fmu::open(benchmarks::tractor_fmu()).unwrap();
    let mut engines: Vec<Engine> = (0..INSTANCES).map(|k| Engine::new(&fmu, k)).collect();
    let mut group = c.benchmark_group("eight_instances");
    group.sample_size(20);
    group.throughput(Throughput::Elements((INSTANCES * STEPS) as u64));
    group.bench_function("sequential", |b| b.iter(|| engines.iter_mut().map(Engine::run).sum::<f64>()));
    group.bench_function("eight_threads", |b| {
        b.iter(|| {
            std::thread::scope(|scope| {
                let handles: Vec<_> = engines.iter_mut().map(|e| scope.spawn(move || e.run())).collect();
                handles.into_iter().map(|h| h.join().unwrap()).sum::<f64>()
            })
        })
    });
    group.finish();
}

criterion_group!(benches, eight_instances);
criterion_main!(benches);
