//! `fmi2GetDirectionalDerivative` and the `ModelStructure` dependencies, through the C API of
//! the packaged binaries (loaded with `dlopen`):
//!
//! - TractorEngine.fmu and the FMU moc compiles from examples/TractorEngine.mo: every
//!   (unknown, known) pair of outputs and derivatives × states and inputs, at several operating
//!   points (linear and cubic supports), against central differences computed here, in
//!   process, through the tractor-engine rlib's `Model::calculate_values`;
//! - in initialization mode (the runtime differentiates numerically through the static
//!   equilibrium), against central differences through `Model::initial_state`;
//! - the model structure read back from modelDescription.xml: a pair not listed has a zero
//!   derivative at every point tried, a listed pair a non-zero one at some point, and a
//!   `constant` or `fixed` pair the same derivative at every point (the points differ in
//!   states and inputs only).

use std::collections::BTreeMap;
use std::ffi::{c_int, CString};
use std::path::{Path, PathBuf};
use std::ptr::null;

use fmu_runtime::{Model, Store};
use fmu_tests::host::{Api, Component, Log};
use modeldesc::{DependencyKind, ModelDescription, Unknown};
use tractor_engine::interface::{vr, INFO, STATES};
use tractor_engine::TractorEngine;

const OK: c_int = 0;
const INPUTS: [u32; 6] = [vr::OMEGA, vr::C_D, vr::ALPHA_D, vr::M_RES, vr::Z1, vr::Z2];

/// One instance of a packaged FMU, addressed by the hand-written model's names.
struct Instance {
    api: Api,
    _log: Box<Log>,
    c: Component,
    md: ModelDescription,
    /// The FMU's value reference of each name.
    vr: BTreeMap<String, u32>,
}

impl Instance {
    fn open(dir: &Path) -> Instance {
        let md = modeldesc::read(&std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap()).unwrap();
        let identifier = &md.co_simulation.as_ref().unwrap().model_identifier;
        let api = Api::load(&dir.join(format!("binaries/linux64/{identifier}.so"))).unwrap();
        let log = Log::new();
        let (name, guid) = (CString::new("directional").unwrap(), CString::new(md.guid.clone()).unwrap());
        let callbacks = log.callbacks();
        // SAFETY: valid NUL-terminated strings and callbacks that outlive the instance.
        let c = unsafe { (api.fmi2Instantiate)(name.as_ptr(), 1, guid.as_ptr(), null(), &callbacks, 0, 0) };
        assert!(!c.is_null());
        let vr = md.model_variables.iter().filter(|v| v.as_real().is_some()).map(|v| (v.name.clone(), v.value_reference)).collect();
        Instance { api, _log: log, c, md, vr }
    }

    /// The FMU's value reference of the hand-written model's Real `v`.
    fn map(&self, v: u32) -> u32 {
        let name = INFO.real(v).unwrap().name;
        *self.vr.get(name).unwrap_or_else(|| panic!("the FMU has no Real \"{name}\""))
    }

    fn set(&self, v: u32, value: f64) {
        let r = self.map(v);
        // SAFETY: one value reference and one value.
        assert_eq!(unsafe { (self.api.fmi2SetReal)(self.c, &r, 1, &value) }, OK, "setting {}", INFO.real(v).unwrap().name);
    }

    fn get(&self, v: u32) -> f64 {
        let (r, mut value) = (self.map(v), 0.0);
        // SAFETY: one value reference and room for one value.
        assert_eq!(unsafe { (self.api.fmi2GetReal)(self.c, &r, 1, &mut value) }, OK);
        value
    }

    /// `∂unknowns/∂known` (hand-written value references) from the FMU.
    fn derivative(&self, unknowns: &[u32], known: u32) -> Vec<f64> {
        let unknowns: Vec<u32> = unknowns.iter().map(|&u| self.map(u)).collect();
        let known = self.map(known);
        let mut out = vec![f64::NAN; unknowns.len()];
        // SAFETY: arrays of the lengths passed.
        let status = unsafe {
            (self.api.fmi2GetDirectionalDerivative)(self.c, unknowns.as_ptr(), unknowns.len(), &known, 1, &1.0, out.as_mut_ptr())
        };
        assert_eq!(status, OK, "{:?}", self._log.take());
        out
    }

    /// The hand-written model's store and state at the FMU's current point.
    fn point(&self) -> (Store, Vec<f64>) {
        let mut store = Store::with_start_values(&INFO);
        for v in INFO.variables.iter().filter(|v| v.is_real()) {
            if self.vr.contains_key(v.name) {
                store.reals[v.value_reference as usize] = self.get(v.value_reference);
            }
        }
        let k = self.md.model_variables.iter().find(|v| v.name == "k").unwrap().value_reference;
        let mut order: c_int = 0;
        // SAFETY: one value reference and room for one value.
        assert_eq!(unsafe { (self.api.fmi2GetInteger)(self.c, &k, 1, &mut order) }, OK);
        store.integers[vr::K as usize] = order;
        let x = STATES.iter().map(|&s| store.reals[s as usize]).collect();
        (store, x)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the live instance of this library.
        unsafe { (self.api.fmi2FreeInstance)(self.c) }
    }
}

fn unpack(fmu: &Path, name: &str) -> PathBuf {
    let dir = fmu_build::target_dir().join("fmu-tests").join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap().extract(&dir).unwrap();
    dir
}

fn compiled_tractor() -> PathBuf {
    let root = fmu_build::workspace_root();
    let out = fmu_build::target_dir().join("fmu-tests").join(format!("moc-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let text = std::fs::read_to_string(root.join("examples/TractorEngine.mo")).unwrap();
    let file = moc::syntax::SourceFile::new("TractorEngine.mo", text);
    unpack(&moc::build_fmu(&file, None, &out).unwrap(), "moc-tractor")
}

/// Scale of a Real of the hand-written model at its value: `max(|value|, nominal)`.
fn scale(v: u32, value: f64) -> f64 {
    let nominal = match INFO.real(v).unwrap().ty {
        fmu_runtime::Type::Real { nominal: Some(n), .. } => n,
        _ => 1.0,
    };
    value.abs().max(nominal)
}

/// Central differences of `unknowns` with respect to `known`, in process: at the state `x`
/// (outside initialization) or through the initial state (`initializing`).
fn reference(store: &Store, x: &[f64], t: f64, unknowns: &[u32], known: u32, initializing: bool) -> Vec<f64> {
    let model = TractorEngine::default();
    let h = 1e-5 * scale(known, if let Some(i) = STATES.iter().position(|&s| s == known) { x[i] } else { store.reals[known as usize] });
    let at = |sign: f64| -> Vec<f64> {
        let (mut s, mut x) = (store.clone(), x.to_vec());
        match STATES.iter().position(|&s| s == known) {
            Some(i) if !initializing => x[i] += sign * h,
            _ => s.reals[known as usize] += sign * h,
        }
        if initializing {
            model.initial_state(&s, &mut x).unwrap();
        }
        model.calculate_values(&mut s, t, &x);
        unknowns.iter().map(|&u| s.reals[u as usize]).collect()
    };
    let (plus, minus) = (at(1.0), at(-1.0));
    plus.iter().zip(&minus).map(|(p, m)| (p - m) / (2.0 * h)).collect()
}

/// Outputs and derivatives of the hand-written model.
fn step_unknowns() -> Vec<u32> {
    INFO.variables
        .iter()
        .filter(|v| v.causality == fmu_runtime::Causality::Output || matches!(v.ty, fmu_runtime::Type::Real { derivative_of: Some(_), .. }))
        .map(|v| v.value_reference)
        .collect()
}

/// Brings an instance to an operating point: parameters, inputs, some steps.
fn operate(f: &Instance, parameters: &[(u32, f64)], inputs: &[(u32, f64)], steps: usize) {
    // SAFETY: a live instance.
    unsafe {
        assert_eq!((f.api.fmi2SetupExperiment)(f.c, 1, 1e-10, 0.0, 0, 0.0), OK);
        assert_eq!((f.api.fmi2EnterInitializationMode)(f.c), OK);
    }
    for &(v, value) in parameters.iter().chain(inputs) {
        f.set(v, value);
    }
    // SAFETY: a live instance.
    unsafe { assert_eq!((f.api.fmi2ExitInitializationMode)(f.c), OK) };
    for n in 0..steps {
        // SAFETY: a live instance.
        unsafe { assert_eq!((f.api.fmi2DoStep)(f.c, n as f64 * 0.01, 0.01, 1), OK) };
    }
    // Inputs changed after the last step: the derivatives are at the new inputs.
    for &(v, value) in inputs {
        f.set(v, value * 1.1);
    }
}

/// Compares the FMU's `∂unknown/∂known` for every pair with the in-process reference; returns
/// the largest error, relative to the row's largest scaled entry.
fn compare(f: &Instance, unknowns: &[u32], knowns: &[u32], t: f64, initializing: bool) -> f64 {
    let (store, x) = f.point();
    let value = |v: u32| store.reals[v as usize];
    let mut fmu = Vec::new();
    let mut expected = Vec::new();
    for &k in knowns {
        fmu.push(f.derivative(unknowns, k));
        expected.push(reference(&store, &x, t, unknowns, k, initializing));
    }
    let mut worst = 0.0f64;
    for (i, &u) in unknowns.iter().enumerate() {
        let row = |j: usize, k: u32| expected[j][i].abs() * scale(k, value(k));
        // Relative to the row's largest scaled entry, or to a thousandth of the unknown's own
        // scale where every entry is smaller (a row of rounding noise, like the support force
        // at the static equilibrium, which is zero).
        let row_scale = knowns.iter().enumerate().map(|(j, &k)| row(j, k)).fold(1e-3 * scale(u, value(u)), f64::max);
        for (j, &k) in knowns.iter().enumerate() {
            let error = (fmu[j][i] - expected[j][i]).abs() * scale(k, value(k)) / row_scale;
            let names = (INFO.real(u).unwrap().name, INFO.real(k).unwrap().name);
            assert!(error <= 1e-6,
                "∂{}/∂{}: FMU {:e}, central differences {:e}", names.0, names.1, fmu[j][i], expected[j][i]);
            worst = worst.max(error);
        }
    }
    worst
}

/// Values by value reference of the hand-written model.
type Values = Vec<(u32, f64)>;
/// Derivatives at one point: `(unknown index, known index)` → (derivative, scale of the pair).
type Table = BTreeMap<(usize, usize), (f64, f64)>;

/// The operating points: (parameters, inputs, steps).
fn operating_points() -> Vec<(Values, Values, usize)> {
    vec![
        (vec![], vec![(vr::OMEGA, 180.0)], 37),
        (vec![(vr::C_D3, 1e12)], vec![(vr::OMEGA, 150.0), (vr::ALPHA_D, 4000.0), (vr::Z1, 0.01), (vr::M_RES, 2000.0)], 23),
        (vec![(vr::C_D3, 5e11), (vr::THETA_0, 1.0), (vr::M_D, 450.0)], vec![(vr::C_D, 250e3), (vr::Z2, -0.004), (vr::OMEGA, 90.0)], 5),
    ]
}

fn check_step_derivatives(dir: &Path, what: &str) {
    let unknowns = step_unknowns();
    let knowns: Vec<u32> = STATES.iter().chain(&INPUTS).copied().collect();
    for (parameters, inputs, steps) in operating_points() {
        let f = Instance::open(dir);
        if let Err(errors) = modeldesc::validate(&f.md) {
            panic!("{what}: the model description is invalid: {errors:?}");
        }
        operate(&f, &parameters, &inputs, steps);
        let worst = compare(&f, &unknowns, &knowns, steps as f64 * 0.01, false);
        println!("{what}, c_d3 = {:e}, {steps} steps: largest relative difference {worst:.2e}", f.get(vr::C_D3));
    }
}

#[test]
fn tractor_directional_derivatives_match_central_differences() {
    check_step_derivatives(fmu_tests::unpacked_tractor_fmu(), "TractorEngine.fmu");
}

#[test]
fn compiled_tractor_directional_derivatives_match_central_differences() {
    check_step_derivatives(&compiled_tractor(), "moc TractorEngine");
}

#[test]
fn initialization_derivatives_go_through_the_static_equilibrium() {
    let f = Instance::open(fmu_tests::unpacked_tractor_fmu());
    // SAFETY: a live instance.
    unsafe {
        assert_eq!((f.api.fmi2SetupExperiment)(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((f.api.fmi2EnterInitializationMode)(f.c), OK);
    }
    for (v, value) in [(vr::Z1, 0.01), (vr::Z2, -0.003), (vr::M_RES, 2000.0), (vr::C_D3, 1e12), (vr::THETA_0, 0.7)] {
        f.set(v, value);
    }
    let unknowns = [vr::Y1, vr::Y_D, vr::F_D, vr::F_U, vr::Y_C, vr::DER_Y_D_DOT, vr::M2, vr::A];
    let knowns = [vr::C_D, vr::Z1, vr::M_RES, vr::OMEGA, vr::M_TR, vr::L, vr::D, vr::U, vr::THETA_0];
    let worst = compare(&f, &unknowns, &knowns, 0.0, true);
    println!("initialization mode: largest relative difference {worst:.2e}");
}

/// The dependencies of `unknown` as (known index → kind), or `None` for "all".
fn declared(u: &Unknown) -> Option<BTreeMap<usize, DependencyKind>> {
    let deps = u.dependencies.as_ref()?;
    let kinds = u.dependencies_kind.clone().unwrap_or_else(|| vec![DependencyKind::Dependent; deps.len()]);
    Some(deps.iter().copied().zip(kinds).collect())
}

/// Each listed pair non-zero at some point, each pair not listed zero at all, constant and
/// fixed pairs the same everywhere; `tables` holds the derivatives at the points tried.
/// With `undeclared_allowed`, an unknown without a `dependencies` list (FMI: on all knowns) is
/// skipped instead of failing the check.
fn check_structure(list: &[Unknown], knowns: &[usize], tables: &[Table], what: &str, undeclared_allowed: bool) {
    for u in list {
        let Some(deps) = declared(u) else {
            assert!(undeclared_allowed, "{what}: unknown {} declares no dependencies", u.index);
            continue;
        };
        for &k in knowns {
            let values: Vec<(f64, f64)> = tables.iter().map(|t| t[&(u.index, k)]).collect();
            let tiny = |&(d, s): &(f64, f64)| d.abs() <= 1e-9 * s;
            match deps.get(&k) {
                None => assert!(values.iter().all(tiny), "{what}: {} on {} is not declared but {values:?}", u.index, k),
                Some(kind) => {
                    assert!(!values.iter().all(tiny), "{what}: {} on {} is declared but zero at every point {values:?}", u.index, k);
                    if matches!(kind, DependencyKind::Constant | DependencyKind::Fixed) {
                        let first = values[0].0;
                        assert!(values.iter().all(|v| (v.0 - first).abs() <= 1e-9 * first.abs()), "{what}: {} on {} is {kind} but {values:?}", u.index, k);
                    }
                }
            }
        }
    }
}

#[test]
fn the_model_structure_lists_exactly_the_non_zero_derivatives() {
    let dir = fmu_tests::unpacked_tractor_fmu();
    let md = Instance::open(dir).md.clone();
    let index = |v: u32| 1 + md.model_variables.iter().position(|x| x.as_real().is_some() && x.value_reference == v).unwrap();
    let vr_of = |i: usize| md.model_variables[i - 1].value_reference;
    assert!(md.co_simulation.as_ref().unwrap().provides_directional_derivative == Some(true));

    // Outputs and derivatives on states and inputs, at the operating points.
    let knowns: Vec<u32> = STATES.iter().chain(&INPUTS).copied().collect();
    let structure = &md.model_structure;
    let step_list: Vec<Unknown> = structure.outputs.iter().chain(&structure.derivatives).cloned().collect();
    let mut tables = Vec::new();
    for (parameters, inputs, steps) in operating_points().into_iter().filter(|p| p.0.is_empty() || p.0[0].0 == vr::C_D3) {
        let f = Instance::open(dir);
        operate(&f, &parameters[..parameters.len().min(1)], &inputs, steps);
        let (store, x) = f.point();
        let unknowns: Vec<u32> = step_list.iter().map(|u| vr_of(u.index)).collect();
        let mut table = BTreeMap::new();
        for &k in &knowns {
            let d = f.derivative(&unknowns, k);
            let known_value = STATES.iter().position(|&s| s == k).map_or(store.reals[k as usize], |i| x[i]);
            for (u, &value) in unknowns.iter().zip(&d) {
                let pair_scale = scale(*u, store.reals[*u as usize]) / scale(k, known_value);
                table.insert((index(*u), index(k)), (value, pair_scale));
            }
        }
        tables.push(table);
    }
    let known_indices: Vec<usize> = knowns.iter().map(|&k| index(k)).collect();
    check_structure(&step_list, &known_indices, &tables, "Outputs/Derivatives", false);

    // Initial unknowns on inputs and exact Real parameters, at initialization points.
    let init_knowns: Vec<u32> = INFO
        .variables
        .iter()
        .filter(|v| v.is_real() && (v.causality == fmu_runtime::Causality::Input || v.causality == fmu_runtime::Causality::Parameter))
        .map(|v| v.value_reference)
        .collect();
    let mut tables = Vec::new();
    for (z1, m_res, c_d3, theta_0) in [(0.01, 2000.0, 0.0, 0.3), (-0.02, -500.0, 1e12, 1.1), (0.005, 0.0, 3e11, 2.0)] {
        let f = Instance::open(dir);
        // SAFETY: a live instance.
        unsafe {
            assert_eq!((f.api.fmi2SetupExperiment)(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((f.api.fmi2EnterInitializationMode)(f.c), OK);
        }
        for (v, value) in [(vr::Z1, z1), (vr::Z2, z1 / 3.0), (vr::M_RES, m_res), (vr::C_D3, c_d3), (vr::THETA_0, theta_0)] {
            f.set(v, value);
        }
        let (store, _) = f.point();
        let unknowns: Vec<u32> = structure.initial_unknowns.iter().map(|u| vr_of(u.index)).collect();
        let mut table = BTreeMap::new();
        for &k in &init_knowns {
            let d = f.derivative(&unknowns, k);
            for (u, &value) in unknowns.iter().zip(&d) {
                let pair_scale = scale(*u, store.reals[*u as usize]) / scale(k, store.reals[k as usize]);
                table.insert((index(*u), index(k)), (value, pair_scale));
            }
        }
        tables.push(table);
    }
    let known_indices: Vec<usize> = init_knowns.iter().map(|&k| index(k)).collect();
    // The kinds of initial unknowns are only dependent or constant, and constant ones are
    // checked at points that differ in the knowns; the structure check covers both. The states
    // and what is computed from them declare no list: with `start_steady` (a Boolean known)
    // they depend on every input and parameter.
    let declared_count = structure.initial_unknowns.iter().filter(|u| u.dependencies.is_some()).count();
    assert!(declared_count >= 7, "only {declared_count} initial unknowns declare their dependencies");
    check_structure(&structure.initial_unknowns, &known_indices, &tables, "InitialUnknowns", true);
}

/// A table FMU (the field-work example's support schedule, a lookup on `omega`): the slope of
/// each output through `fmi2GetDirectionalDerivative` against difference quotients of the
/// FMU's own outputs through `fmi2SetReal`/`fmi2GetReal` — central inside a segment, forward at
/// a breakpoint (the right-hand slope, the documented choice), zero beyond the last row — and
/// its model structure: each output on the input, `dependent`.
#[test]
fn table_slopes_match_difference_quotients_of_the_outputs() {
    let root = fmu_build::workspace_root();
    let out = fmu_build::target_dir().join("fmu-tests").join(format!("table-build-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let fmu = fmu_build::build_table_fmu(&root.join("examples/field-work/support-schedule.csv"), "SupportController", "schedule", &out, &fmu_build::Options::release()).unwrap();
    let dir = unpack(&fmu, "table");
    let md = modeldesc::read(&std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap()).unwrap();
    for u in &md.model_structure.outputs {
        assert_eq!(u.dependencies, Some(vec![1]), "output {} on omega", u.index);
        assert_eq!(u.dependencies_kind, Some(vec![DependencyKind::Dependent]));
    }
    let api = Api::load(&dir.join("binaries/linux64/SupportController.so")).unwrap();
    let log = Log::new();
    let callbacks = log.callbacks();
    let (name, guid) = (CString::new("table").unwrap(), CString::new(md.guid.clone()).unwrap());
    let resources = CString::new(format!("file://{}", dir.join("resources").display())).unwrap();
    // SAFETY: valid NUL-terminated strings and callbacks that outlive the instance.
    let c = unsafe { (api.fmi2Instantiate)(name.as_ptr(), 1, guid.as_ptr(), resources.as_ptr(), &callbacks, 0, 0) };
    assert!(!c.is_null(), "{:?}", log.take());
    let outputs = [1u32, 2];
    let at = |omega: f64| -> [f64; 2] {
        let mut values = [0.0; 2];
        // SAFETY: a live instance; arrays of the lengths passed.
        unsafe {
            assert_eq!((api.fmi2SetReal)(c, &0, 1, &omega), OK);
            assert_eq!((api.fmi2GetReal)(c, outputs.as_ptr(), 2, values.as_mut_ptr()), OK);
        }
        values
    };
    // SAFETY: a live instance.
    unsafe {
        assert_eq!((api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((api.fmi2EnterInitializationMode)(c), OK);
        assert_eq!((api.fmi2ExitInitializationMode)(c), OK);
    }
    let h = 1e-3;
    for (omega, forward) in [(50.0, false), (120.0, false), (150.0, true), (230.0, false), (300.0, false)] {
        let quotient: Vec<f64> = if forward {
            let (a, b) = (at(omega), at(omega + h));
            (0..2).map(|k| (b[k] - a[k]) / h).collect()
        } else {
            let (a, b) = (at(omega - h), at(omega + h));
            (0..2).map(|k| (b[k] - a[k]) / (2.0 * h)).collect()
        };
        at(omega);
        let mut slope = [f64::NAN; 2];
        // SAFETY: a live instance; arrays of the lengths passed.
        let status = unsafe { (api.fmi2GetDirectionalDerivative)(c, outputs.as_ptr(), 2, &0, 1, &1.0, slope.as_mut_ptr()) };
        assert_eq!(status, OK, "{:?}", log.take());
        for k in 0..2 {
            assert!((slope[k] - quotient[k]).abs() <= 1e-6 * quotient[k].abs().max(1.0), "omega {omega}: slope {slope:?}, quotient {quotient:?}");
        }
    }
    assert_eq!(at(300.0), at(300.0 + 1.0), "held beyond the last row");
    // SAFETY: the live instance.
    unsafe { (api.fmi2FreeInstance)(c) };
}
