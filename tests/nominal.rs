//! The error scale of the adaptive integrators on a state far from 1: the pad isolator of
//! `examples/PadIsolator.mo` (a deflection of about 0.1 mm, declared without `nominal`),
//! compiled by moc, packaged, loaded with `dlopen` and stepped through the C API at the
//! tolerance fmpy passes (1e-6) on a 1 ms grid whose step is `t_{k+1} − t_k`. The reference is
//! a classical fourth-order Runge–Kutta integration of the same equations written here, with a
//! step of 10 µs (its error, about `(h·ω)⁴` of the amplitude with `h·ω < 1e-3`, is far below
//! what is asserted; halving the step changes it by less than 1e-12 of the range, checked
//! below). The claim: the largest error of each state over the run is at most 1e-5 of the
//! state's range, with and without a declared `nominal`; with a nominal of 1 (the scale an
//! undeclared state used to get) it is above 1e-4 on steps of 20 ms and more.

use std::collections::BTreeMap;
use std::ffi::{c_int, CString};
use std::path::{Path, PathBuf};
use std::ptr::null;

use fmu_tests::host::{Api, Component, Log};

const OK: c_int = 0;
const TOLERANCE: f64 = 1e-6;
const STOP: f64 = 2.0;
/// Communication grids: fmpy's default (stop time / 500), and 20 ms and 100 ms steps in which the
/// integrator chooses its internal steps.
const GRIDS: [usize; 3] = [500, 100, 20];
/// RK4 steps of the reference per 20 ms communication step (10 µs each).
const REFERENCE_SUBSTEPS: usize = 2000;

/// The parameters of examples/PadIsolator.mo (their start values in the model).
struct Pad {
    m: f64,
    k: f64,
    x_p: f64,
    d: f64,
    f0: f64,
    omega: f64,
}

const PAD: Pad = Pad { m: 120.0, k: 4.7e5, x_p: 0.5e-3, d: 400.0, f0: 12.0, omega: 75.0 };

impl Pad {
    /// `(ẋ, v̇)` of the model's equations.
    fn derivatives(&self, t: f64, [x, v]: [f64; 2]) -> [f64; 2] {
        let force = self.k * x * (1.0 + (x / self.x_p).powi(2)) + self.d * v;
        [v, (self.f0 * (self.omega * t).sin() - force) / self.m]
    }

    /// `(x, v)` at `t_k = k·STOP/steps` for k = 0..=steps, by RK4 with `substeps` per interval.
    fn reference(&self, steps: usize, substeps: usize) -> Vec<[f64; 2]> {
        let mut y = [0.0, 0.0];
        let mut out = vec![y];
        for k in 0..steps {
            let t0 = k as f64 * STOP / steps as f64;
            let h = STOP / steps as f64 / substeps as f64;
            for j in 0..substeps {
                let t = t0 + j as f64 * h;
                let add = |y: [f64; 2], k: [f64; 2], c: f64| [y[0] + c * k[0], y[1] + c * k[1]];
                let k1 = self.derivatives(t, y);
                let k2 = self.derivatives(t + h / 2.0, add(y, k1, h / 2.0));
                let k3 = self.derivatives(t + h / 2.0, add(y, k2, h / 2.0));
                let k4 = self.derivatives(t + h, add(y, k3, h));
                for i in 0..2 {
                    y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            out.push(y);
        }
        out
    }
}

/// Compiles `source` (a variant of the pad isolator) with moc and unpacks the FMU.
fn compile(source: &str, name: &str) -> PathBuf {
    let out = fmu_build::target_dir().join("fmu-tests").join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let file = moc::syntax::SourceFile::new("PadIsolator.mo", source.to_owned());
    let fmu = moc::build_fmu(&file, None, &out).unwrap_or_else(|e| panic!("moc build {name}: {e}"));
    let dir = out.join("unpacked");
    zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap().extract(&dir).unwrap();
    dir
}

fn model_source() -> String {
    std::fs::read_to_string(fmu_build::workspace_root().join("examples/PadIsolator.mo")).unwrap()
}

/// Runs the packaged FMU in `dir` as a co-simulation slave at `TOLERANCE` on a grid of `steps`
/// communication steps and returns `(x, v)` at every communication point, and the nominals the
/// FMU declares for them.
fn simulate(dir: &Path, steps: usize) -> (Vec<[f64; 2]>, [Option<f64>; 2]) {
    let md = modeldesc::read(&std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap()).unwrap();
    let identifier = &md.co_simulation.as_ref().unwrap().model_identifier;
    let api = Api::load(&dir.join(format!("binaries/linux64/{identifier}.so"))).unwrap();
    let reals: BTreeMap<&str, (u32, Option<f64>)> = md
        .model_variables
        .iter()
        .filter_map(|v| v.as_real().map(|r| (v.name.as_str(), (v.value_reference, r.nominal))))
        .collect();
    let vrs = [reals["x"].0, reals["v"].0];
    let log = Log::new();
    let (name, guid) = (CString::new("pad").unwrap(), CString::new(md.guid.clone()).unwrap());
    let callbacks = log.callbacks();
    // SAFETY: valid NUL-terminated strings and callbacks that outlive the instance.
    let c: Component = unsafe { (api.fmi2Instantiate)(name.as_ptr(), 1, guid.as_ptr(), null(), &callbacks, 0, 0) };
    assert!(!c.is_null());
    let mut out = Vec::with_capacity(steps + 1);
    let mut y = [0.0; 2];
    // SAFETY: a live instance; arrays of the lengths passed.
    unsafe {
        assert_eq!((api.fmi2SetupExperiment)(c, 1, TOLERANCE, 0.0, 1, STOP), OK);
        assert_eq!((api.fmi2EnterInitializationMode)(c), OK);
        assert_eq!((api.fmi2ExitInitializationMode)(c), OK);
        assert_eq!((api.fmi2GetReal)(c, vrs.as_ptr(), 2, y.as_mut_ptr()), OK);
        out.push(y);
        for k in 0..steps {
            let (t, t_next) = (k as f64 * STOP / steps as f64, (k + 1) as f64 * STOP / steps as f64);
            assert_eq!((api.fmi2DoStep)(c, t, t_next - t, 1), OK, "step at t = {t}: {:?}", log.take());
            assert_eq!((api.fmi2GetReal)(c, vrs.as_ptr(), 2, y.as_mut_ptr()), OK);
            out.push(y);
        }
        (api.fmi2FreeInstance)(c);
    }
    (out, [reals["x"].1, reals["v"].1])
}

/// The largest error of each state relative to its range over the run.
fn relative_errors(run: &[[f64; 2]], reference: &[[f64; 2]]) -> [f64; 2] {
    std::array::from_fn(|i| {
        let (lo, hi) = reference.iter().fold((f64::MAX, f64::MIN), |(lo, hi), y| (lo.min(y[i]), hi.max(y[i])));
        let error = run.iter().zip(reference).map(|(a, b)| (a[i] - b[i]).abs()).fold(0.0, f64::max);
        error / (hi - lo)
    })
}

/// The largest errors relative to the ranges of `x` and `v` of the FMU in `dir` on each grid.
fn errors_on_the_grids(dir: &Path, label: &str) -> Vec<[f64; 2]> {
    GRIDS
        .iter()
        .map(|&steps| {
            let reference = PAD.reference(steps, REFERENCE_SUBSTEPS * GRIDS[1] / steps);
            let (run, _) = simulate(dir, steps);
            let errors = relative_errors(&run, &reference);
            println!("{label}, {} ms steps: largest error / range: x {:.3e}, v {:.3e}", 1e3 * STOP / steps as f64, errors[0], errors[1]);
            errors
        })
        .collect()
}

#[test]
fn the_reference_is_converged() {
    let steps = GRIDS[1];
    let (fine, finer) = (PAD.reference(steps, REFERENCE_SUBSTEPS), PAD.reference(steps, 2 * REFERENCE_SUBSTEPS));
    let change = relative_errors(&fine, &finer);
    assert!(change.iter().all(|&c| c < 1e-12), "halving the RK4 step changes the reference by {change:?} of the ranges");
    let amplitude = PAD.reference(GRIDS[0], REFERENCE_SUBSTEPS / 5).iter().map(|y| y[0].abs()).fold(0.0, f64::max);
    println!("largest deflection {amplitude:.3e} m");
    assert!((0.5e-4..2e-4).contains(&amplitude), "the deflection reaches {amplitude} m, not about 0.1 mm");
}

#[test]
fn a_tenth_of_a_millimetre_without_nominal_is_integrated_to_its_own_scale() {
    let dir = compile(&model_source(), "pad-isolator");
    assert_eq!(simulate(&dir, 1).1, [None, None], "the example declares no nominal for x and v");
    let errors = errors_on_the_grids(&dir, "no nominal");
    assert!(errors.iter().flatten().all(|&e| e <= 1e-5), "errors {errors:?} of the ranges exceed 1e-5");
}

/// The example with `nominal` declared on x and v, as a model of another name (the shared
/// libraries of the variants are loaded into one process).
fn with_nominals(x: &str, v: &str, name: &str) -> String {
    model_source()
        .replace("output Real x(unit = \"m\",", &format!("output Real x(unit = \"m\", nominal = {x},"))
        .replace("output Real v(unit = \"m/s\",", &format!("output Real v(unit = \"m/s\", nominal = {v},"))
        .replace("PadIsolator", name)
}

#[test]
fn a_declared_nominal_is_the_error_scale() {
    let dir = compile(&with_nominals("1e-4", "1e-2", "PadIsolatorNominal"), "pad-isolator-nominal");
    assert_eq!(simulate(&dir, 1).1, [Some(1e-4), Some(1e-2)], "the nominals reach modelDescription.xml");
    let errors = errors_on_the_grids(&dir, "nominal 1e-4 m, 1e-2 m/s");
    assert!(errors.iter().flatten().all(|&e| e <= 1e-5), "errors {errors:?} of the ranges exceed 1e-5");
}

#[test]
fn nominal_one_is_the_wrong_scale_for_this_state() {
    // A declared nominal of 1 is the scale an undeclared state had before the running
    // magnitude (and the one importers assume): on the longer steps the error is hundreds of
    // times larger, which is what the running scale repairs.
    let dir = compile(&with_nominals("1", "1", "PadIsolatorUnit"), "pad-isolator-unit");
    let errors = errors_on_the_grids(&dir, "nominal 1 m, 1 m/s");
    assert!(errors[1].iter().chain(&errors[2]).all(|&e| e > 1e-4), "errors {errors:?}: nominal 1 was expected to be too coarse");
}
