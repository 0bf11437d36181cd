//! Rust source for a sorted model: a crate whose `lib.rs` implements the runtime's `Model`
//! trait and exports it with `export_fmi2!`.
//!
//! The generated model keeps every Real in one array indexed by value reference. An
//! evaluation copies the store into a stack array, puts the state in, runs the blocks in
//! order — explicit assignments, dense linear solves (Gaussian elimination with partial
//! pivoting), Newton iterations for non-linear loops — and reads derivatives and outputs
//! from the array. A failed solve leaves NaN, which the runtime reports as a discarded step.

use std::fmt::Write;

use fmu_package::interface::{Interface, Type};
use fmu_runtime::{Causality, Initial, Start, Variability};

use crate::analysis::{Solution, SortedModel};
use crate::expr::{Builtin, Expr};
use crate::flat::{Statement, Type as FlatType, Variability as FlatVariability};
use crate::symbolic::differentiate;

mod hybrid;

/// Where a flat variable's value lives in generated code.
struct Names<'a> {
    sorted: &'a SortedModel,
    vrs: Vec<u32>,
    /// Per variable: whether it changes with the integration (depends on a state or time).
    integrated: Vec<bool>,
}

impl Names<'_> {
    fn var(&self, i: usize) -> String {
        let vr = self.vrs[i];
        match self.sorted.model.variables[i].ty {
            FlatType::Real => format!("v[{vr}]"),
            FlatType::Integer => format!("(ints[{vr}] as f64)"),
            FlatType::Boolean => format!("(bools[{vr}] as u8 as f64)"),
        }
    }
}

fn number(c: f64) -> String {
    if c.is_nan() {
        "f64::NAN".into()
    } else if c.is_infinite() {
        if c > 0.0 { "f64::INFINITY".into() } else { "f64::NEG_INFINITY".into() }
    } else {
        format!("{c:?}f64")
    }
}

/// A Rust expression for `e`; `var` names a variable.
fn rust(e: &Expr, var: &dyn Fn(usize) -> String) -> String {
    let r = |x: &Expr| rust(x, var);
    match e {
        Expr::Const(c) => number(*c),
        Expr::Var(i) => var(*i),
        Expr::Time => "t".into(),
        Expr::Neg(a) => format!("(-{})", r(a)),
        Expr::Add(a, b) => format!("({} + {})", r(a), r(b)),
        Expr::Sub(a, b) => format!("({} - {})", r(a), r(b)),
        Expr::Mul(a, b) => format!("({} * {})", r(a), r(b)),
        Expr::Div(a, b) => format!("({} / {})", r(a), r(b)),
        Expr::Pow(a, b) => match b.constant() {
            Some(n) if n.fract() == 0.0 && n.abs() < 64.0 => format!("{}.powi({})", r(a), n as i32),
            _ => format!("{}.powf({})", r(a), r(b)),
        },
        Expr::Call(f, args) => {
            let a = r(&args[0]);
            match f {
                Builtin::Atan2 => format!("{a}.atan2({})", r(&args[1])),
                Builtin::Min => format!("{a}.min({})", r(&args[1])),
                Builtin::Max => format!("{a}.max({})", r(&args[1])),
                Builtin::Mod => format!("modelica_mod({a}, {})", r(&args[1])),
                Builtin::Rem => format!("modelica_rem({a}, {})", r(&args[1])),
                Builtin::Div => format!("({a} / {}).trunc()", r(&args[1])),
                Builtin::Sign => format!("modelica_sign({a})"),
                Builtin::Log => format!("{a}.ln()"),
                other => format!("{a}.{}()", other.name()),
            }
        }
        Expr::Function(f, args) => format!("f{f}({})", args.iter().map(r).collect::<Vec<_>>().join(", ")),
        Expr::Compare(rel, a, b) => format!("truth({} {} {})", r(a), rel.symbol(), r(b)),
        Expr::And(a, b) => format!("truth({} != 0.0 && {} != 0.0)", r(a), r(b)),
        Expr::Or(a, b) => format!("truth({} != 0.0 || {} != 0.0)", r(a), r(b)),
        Expr::Not(a) => format!("truth({} == 0.0)", r(a)),
        Expr::If(c, a, b) => format!("(if {} != 0.0 {{ {} }} else {{ {} }})", r(c), r(a), r(b)),
    }
}

fn string(s: &str) -> String {
    format!("{s:?}")
}

fn option_f64(x: Option<f64>) -> String {
    x.map_or("None".into(), |v| format!("Some({})", number(v)))
}

/// The interface as Rust source: the `ModelInfo` static.
fn info_source(info: &Interface) -> String {
    let mut out = String::new();
    writeln!(out, "static VARIABLES: [Variable; {}] = [", info.variables.len()).unwrap();
    for v in &info.variables {
        let ty = match &v.ty {
            Type::Real { unit, display_unit, min, max, nominal, derivative_of } => format!(
                "Type::Real {{ unit: {}, display_unit: {}, min: {}, max: {}, nominal: {}, derivative_of: {:?} }}",
                unit.as_deref().map_or("None".into(), |u| format!("Some({})", string(u))),
                display_unit.as_deref().map_or("None".into(), |u| format!("Some({})", string(u))),
                option_f64(*min),
                option_f64(*max),
                option_f64(*nominal),
                derivative_of
            ),
            Type::Integer { min, max } => format!("Type::Integer {{ min: {min:?}, max: {max:?} }}"),
            Type::Boolean => "Type::Boolean".into(),
        };
        let start = match v.start {
            Start::None => "Start::None".into(),
            Start::Real(x) => format!("Start::Real({})", number(x)),
            Start::Integer(x) => format!("Start::Integer({x})"),
            Start::Boolean(x) => format!("Start::Boolean({x})"),
        };
        let causality = match v.causality {
            Causality::Parameter => "Parameter",
            Causality::CalculatedParameter => "CalculatedParameter",
            Causality::Input => "Input",
            Causality::Output => "Output",
            Causality::Local => "Local",
            Causality::Independent => "Independent",
        };
        let variability = match v.variability {
            Variability::Constant => "Constant",
            Variability::Fixed => "Fixed",
            Variability::Tunable => "Tunable",
            Variability::Discrete => "Discrete",
            Variability::Continuous => "Continuous",
        };
        let initial = match v.initial {
            None => "None",
            Some(Initial::Exact) => "Some(Initial::Exact)",
            Some(Initial::Approx) => "Some(Initial::Approx)",
            Some(Initial::Calculated) => "Some(Initial::Calculated)",
        };
        writeln!(
            out,
            "    Variable {{ name: {}, value_reference: {}, description: {}, causality: Causality::{causality}, variability: Variability::{variability}, initial: {initial}, ty: {ty}, start: {start} }},",
            string(&v.name), v.value_reference, string(&v.description)
        )
        .unwrap();
    }
    writeln!(out, "];").unwrap();
    writeln!(out, "static UNITS: [Unit; {}] = [", info.units.len()).unwrap();
    for u in &info.units {
        let display: Vec<String> = u
            .display_units
            .iter()
            .map(|d| format!("DisplayUnit {{ name: {}, factor: {}, offset: {} }}", string(&d.name), number(d.factor), number(d.offset)))
            .collect();
        writeln!(out, "    Unit {{ name: {}, exponents: {:?}, factor: {}, offset: 0.0, display_units: &[{}] }},",
            string(&u.name), u.exponents, number(u.factor), display.join(", ")).unwrap();
    }
    writeln!(out, "];").unwrap();
    writeln!(out, "static STATES: [u32; {}] = {:?};", info.states.len(), info.states).unwrap();
    writeln!(out, "static DEPENDENCIES: [Dependency; {}] = [", info.dependencies.len()).unwrap();
    for d in &info.dependencies {
        let kinds: Vec<String> = d.kinds.iter().map(|k| format!("DependencyKind::{k:?}")).collect();
        writeln!(out, "    Dependency {{ unknown: {}, on: &{:?}, kinds: &[{}], integers: &{:?}, initial: {} }},",
            d.unknown, d.on, kinds.join(", "), d.integers, d.initial).unwrap();
    }
    writeln!(out, "];").unwrap();
    let e = info.default_experiment;
    writeln!(
        out,
        "pub static INFO: ModelInfo = ModelInfo {{ model_name: {}, model_identifier: {}, guid: {}, description: {}, author: {}, version: {}, variables: &VARIABLES, units: &UNITS, default_experiment: DefaultExperiment {{ start_time: {}, stop_time: {}, tolerance: {}, step_size: {} }}, states: &STATES, dependencies: &DEPENDENCIES, event_indicators: {}, internal_slots: {:?} }};",
        string(&info.model_name), string(&info.model_identifier), string(&info.guid), string(&info.description), string(&info.author), string(&info.version),
        number(e.start_time), number(e.stop_time), number(e.tolerance), number(e.step_size), info.event_indicators, info.internal_slots
    )
    .unwrap();
    out
}

fn statements(out: &mut String, body: &[Statement], names: &[String], depth: usize) {
    let pad = "    ".repeat(depth);
    let var = |i: usize| names[i].clone();
    for s in body {
        match s {
            Statement::Assign(i, e) => writeln!(out, "{pad}{} = {};", names[*i], rust(e, &var)).unwrap(),
            Statement::If(branches, otherwise) => {
                for (k, (c, b)) in branches.iter().enumerate() {
                    let keyword = if k == 0 { "if" } else { "} else if" };
                    writeln!(out, "{pad}{keyword} {} != 0.0 {{", rust(c, &var)).unwrap();
                    statements(out, b, names, depth + 1);
                }
                if !otherwise.is_empty() {
                    writeln!(out, "{pad}}} else {{").unwrap();
                    statements(out, otherwise, names, depth + 1);
                }
                writeln!(out, "{pad}}}").unwrap();
            }
            Statement::For { index, from, step, to, body } => {
                let i = &names[*index];
                writeln!(out, "{pad}{{ let (from, step, to) = ({}, {}, {});", rust(from, &var), rust(step, &var), rust(to, &var)).unwrap();
                writeln!(out, "{pad}let mut k = 0.0f64; loop {{ {i} = from + k * step; if (step > 0.0 && {i} > to) || (step < 0.0 && {i} < to) || step == 0.0 {{ break; }} k += 1.0;").unwrap();
                statements(out, body, names, depth + 1);
                writeln!(out, "{pad}}} }}").unwrap();
            }
            Statement::While(c, body) => {
                writeln!(out, "{pad}while {} != 0.0 {{", rust(c, &var)).unwrap();
                statements(out, body, names, depth + 1);
                writeln!(out, "{pad}}}").unwrap();
            }
            Statement::Return => writeln!(out, "{pad}return {};", names.get(usize::MAX).cloned().unwrap_or_else(|| "output".into())).unwrap(),
            Statement::Break => writeln!(out, "{pad}break;").unwrap(),
        }
    }
}

/// The blocks as Rust statements over `v` (and, at events, `ints` and `bools`): at `event`s
/// every block, otherwise only those of continuous unknowns (discrete ones hold their values).
fn blocks(out: &mut String, sorted: &SortedModel, names: &Names, event: bool) {
    let var = |i: usize| names.var(i);
    for (k, block) in sorted.blocks.iter().enumerate() {
        match block {
            Solution::Explicit { variable, value } if sorted.model.variables[*variable].is_discrete() => {
                if event {
                    writeln!(out, "    {};", hybrid::assignment(names, *variable, value)).unwrap();
                }
            }
            Solution::Explicit { variable, value } => {
                writeln!(out, "    {} = {};", names.var(*variable), rust(value, &var)).unwrap();
            }
            Solution::Linear { unknowns, matrix, rhs } => {
                let m = unknowns.len();
                writeln!(out, "    {{ // block {k}: linear system of {m}").unwrap();
                writeln!(out, "        let mut a = [[0.0f64; {m}]; {m}]; let mut b = [0.0f64; {m}];").unwrap();
                for (i, row) in matrix.iter().enumerate() {
                    for (j, e) in row.iter().enumerate() {
                        if e.constant() != Some(0.0) {
                            writeln!(out, "        a[{i}][{j}] = {};", rust(e, &var)).unwrap();
                        }
                    }
                    writeln!(out, "        b[{i}] = {};", rust(&rhs[i], &var)).unwrap();
                }
                writeln!(out, "        solve(&mut a, &mut b);").unwrap();
                for (j, &u) in unknowns.iter().enumerate() {
                    writeln!(out, "        {} = b[{j}];", names.var(u)).unwrap();
                }
                writeln!(out, "    }}").unwrap();
            }
            Solution::Nonlinear { unknowns, residuals, jacobian } => {
                let m = unknowns.len();
                writeln!(out, "    {{ // block {k}: non-linear system of {m}, Newton").unwrap();
                writeln!(out, "        let mut converged = false;").unwrap();
                // From the current values, then (where the Jacobian is singular there or the
                // iteration does not converge) from points moved by ±1 and 0.1 of their size.
                let starts: Vec<String> = unknowns.iter().map(|&u| names.var(u)).collect();
                writeln!(out, "        let start = [{}];", starts.join(", ")).unwrap();
                writeln!(out, "        'attempts: for shift in [0.0f64, 1.0, -1.0, 0.1] {{").unwrap();
                for (c, &u) in unknowns.iter().enumerate() {
                    writeln!(out, "        {} = start[{c}] + shift * start[{c}].abs().max(1.0);", names.var(u)).unwrap();
                }
                // A step that increases the residual is halved (up to 40 times) before the next.
                writeln!(out, "        let (mut last_norm, mut last_step, mut halvings) = (f64::INFINITY, [0.0f64; {m}], 0);").unwrap();
                writeln!(out, "        for _ in 0..200 {{").unwrap();
                writeln!(out, "            let mut r = [0.0f64; {m}]; let mut a = [[0.0f64; {m}]; {m}];").unwrap();
                for (i, res) in residuals.iter().enumerate() {
                    writeln!(out, "            r[{i}] = {};", rust(res, &var)).unwrap();
                }
                writeln!(out, "            let norm = r.iter().map(|x| x * x).sum::<f64>();").unwrap();
                writeln!(out, "            if norm > last_norm && halvings < 40 {{").unwrap();
                for (c, &u) in unknowns.iter().enumerate() {
                    writeln!(out, "                last_step[{c}] *= 0.5; {} += last_step[{c}];", names.var(u)).unwrap();
                }
                writeln!(out, "                halvings += 1; continue;\n            }}").unwrap();
                writeln!(out, "            halvings = 0; last_norm = norm;").unwrap();
                match jacobian {
                    Some(j) => {
                        for (i, row) in j.iter().enumerate() {
                            for (c, e) in row.iter().enumerate() {
                                writeln!(out, "            a[{i}][{c}] = {};", rust(e, &var)).unwrap();
                            }
                        }
                    }
                    None => {
                        for (c, &u) in unknowns.iter().enumerate() {
                            let x = names.var(u);
                            writeln!(out, "            {{ let keep = {x}; let dx = 1e-7 * keep.abs().max(1.0); {x} = keep + dx;").unwrap();
                            for (i, res) in residuals.iter().enumerate() {
                                writeln!(out, "              a[{i}][{c}] = ({} - r[{i}]) / dx;", rust(res, &var)).unwrap();
                            }
                            writeln!(out, "              {x} = keep; }}").unwrap();
                        }
                    }
                }
                // Where the Jacobian is singular, a Levenberg–Marquardt step: (JᵀJ + λI)·s = Jᵀr.
                writeln!(out, "            let j = a; let mut step = r; solve(&mut a, &mut step);").unwrap();
                writeln!(out, "            if !step.iter().all(|s| s.is_finite()) {{").unwrap();
                writeln!(out, "                let mut n = [[0.0f64; {m}]; {m}]; let mut g = [0.0f64; {m}];").unwrap();
                writeln!(out, "                for p in 0..{m} {{ for q in 0..{m} {{ for k in 0..{m} {{ n[p][q] += j[k][p] * j[k][q]; }} }} for k in 0..{m} {{ g[p] += j[k][p] * r[k]; }} }}").unwrap();
                writeln!(out, "                let scale = (0..{m}).map(|p| n[p][p]).fold(0.0f64, f64::max).max(1e-300);").unwrap();
                writeln!(out, "                for p in 0..{m} {{ n[p][p] += 1e-9 * scale; }}").unwrap();
                writeln!(out, "                solve(&mut n, &mut g); step = g;").unwrap();
                writeln!(out, "            }}").unwrap();
                writeln!(out, "            let mut size = 0.0f64; last_step = step;").unwrap();
                for (c, &u) in unknowns.iter().enumerate() {
                    let x = names.var(u);
                    writeln!(out, "            {x} -= step[{c}]; size = size.max(step[{c}].abs() / {x}.abs().max(1e-10));").unwrap();
                }
                writeln!(out, "            if !size.is_finite() {{ continue 'attempts; }} if size < 1e-13 {{ converged = true; break 'attempts; }}").unwrap();
                writeln!(out, "        }}").unwrap();
                writeln!(out, "        }}").unwrap();
                writeln!(out, "        if !converged {{").unwrap();
                for &u in unknowns {
                    writeln!(out, "            {} = f64::NAN;", names.var(u)).unwrap();
                }
                writeln!(out, "        }}").unwrap();
                writeln!(out, "    }}").unwrap();
            }
        }
    }
}

/// The residuals of a block, `r(u, w) = 0`, and its unknowns.
fn residuals(block: &Solution) -> (Vec<usize>, Vec<Expr>) {
    match block {
        Solution::Explicit { variable, value } => (vec![*variable], vec![Expr::sub(Expr::Var(*variable), value.clone())]),
        Solution::Linear { unknowns, matrix, rhs } => {
            let rows = matrix
                .iter()
                .zip(rhs)
                .map(|(row, b)| {
                    let lhs = row.iter().zip(unknowns).fold(Expr::Const(0.0), |acc, (a, &u)| Expr::add(acc, Expr::mul(a.clone(), Expr::Var(u))));
                    Expr::sub(lhs, b.clone())
                })
                .collect();
            (unknowns.clone(), rows)
        }
        Solution::Nonlinear { unknowns, residuals, .. } => (unknowns.clone(), residuals.clone()),
    }
}

/// Forward sensitivities through the blocks: `d[w]` is the change of Real `w` for the seed
/// already in `d`, for every variable in evaluation order, each block solving
/// `∂r/∂u · du = −Σ_w ∂r/∂w · d[w]` (the implicit-function theorem; for an explicit block
/// `∂r/∂u = 1`). The knowns `w` of a block are the Reals that `varying` admits. `None` when
/// some partial derivative has no symbolic form.
fn sensitivities(sorted: &SortedModel, names: &Names, varying: &dyn Fn(usize) -> bool) -> Option<String> {
    let var = |i: usize| names.var(i);
    let mut body = String::new();
    for block in &sorted.blocks {
        if matches!(block, Solution::Explicit { variable, .. } if sorted.model.variables[*variable].is_discrete()) {
            continue; // constant between events
        }
        let (unknowns, residuals) = residuals(block);
        let m = unknowns.len();
        let mut known: Vec<usize> = residuals.iter().flat_map(|r| r.variables()).filter(|&w| varying(w) && !unknowns.contains(&w)).collect();
        known.sort_unstable();
        known.dedup();
        writeln!(body, "        {{ let mut a = [[0.0f64; {m}]; {m}]; let mut b = [0.0f64; {m}];").unwrap();
        for (i, r) in residuals.iter().enumerate() {
            for (c, &u) in unknowns.iter().enumerate() {
                let p = differentiate(r, u).ok()?;
                if p.constant() != Some(0.0) {
                    writeln!(body, "          a[{i}][{c}] = {};", rust(&p, &var)).unwrap();
                }
            }
            let mut terms = Vec::new();
            for &w in &known {
                let p = differentiate(r, w).ok()?;
                if p.constant() != Some(0.0) {
                    terms.push(format!("{} * d[{}]", rust(&p, &var), names.vrs[w]));
                }
            }
            if !terms.is_empty() {
                writeln!(body, "          b[{i}] = -({});", terms.join(" + ")).unwrap();
            }
        }
        writeln!(body, "          solve(&mut a, &mut b);").unwrap();
        for (c, &u) in unknowns.iter().enumerate() {
            writeln!(body, "          d[{}] = b[{c}];", names.vrs[u]).unwrap();
        }
        writeln!(body, "        }}").unwrap();
    }
    Some(body)
}

/// `Model::jacobian`: the [`sensitivities`] of the derivatives for a unit seed on each state.
fn jacobian(sorted: &SortedModel, names: &Names, n_reals: usize) -> Option<String> {
    let model = &sorted.model;
    let varying = |i: usize| {
        let v = &model.variables[i];
        v.ty == FlatType::Real && matches!(v.variability, FlatVariability::Continuous | FlatVariability::Discrete) && v.causality != crate::flat::Causality::Input
    };
    let body = sensitivities(sorted, names, &varying)?;
    let mut out = String::new();
    writeln!(out, "    fn jacobian(&self, s: &Store, t: f64, x: &[f64], jac: &mut fmu_runtime::nalgebra::DMatrix<f64>) -> bool {{").unwrap();
    writeln!(out, "        let mut v = [0.0f64; {n_reals}]; v.copy_from_slice(&s.reals); let (ints, bools) = (&s.integers, &s.booleans);").unwrap();
    writeln!(out, "        for (k, &i) in STATE_VRS.iter().enumerate() {{ v[i] = x[k]; }}").unwrap();
    writeln!(out, "        evaluate(&mut v, ints, bools, t);").unwrap();
    writeln!(out, "        for j in 0..STATE_VRS.len() {{").unwrap();
    writeln!(out, "        let mut d = [0.0f64; {n_reals}]; d[STATE_VRS[j]] = 1.0;").unwrap();
    out.push_str(&body);
    writeln!(out, "        for (k, &i) in DERIVATIVE_VRS.iter().enumerate() {{ jac[(k, j)] = d[i]; }}").unwrap();
    writeln!(out, "        }}\n        jac.iter().all(|x| x.is_finite())\n    }}").unwrap();
    Some(out)
}

/// `Model::directional_derivative`: the [`sensitivities`] of every Real for the seed `dx` on
/// the states and `d_reals` on the parameters and inputs, the calculated parameters' changes
/// first (from their bindings). `d_out` receives the change of every Real, the seeds included.
fn directional_derivative(sorted: &SortedModel, names: &Names, n_reals: usize) -> Option<String> {
    let var = |i: usize| names.var(i);
    let model = &sorted.model;
    let real = |i: usize| model.variables[i].ty == FlatType::Real;
    let mut out = String::new();
    writeln!(out, "    fn directional_derivative(&self, s: &Store, t: f64, x: &[f64], dx: &[f64], d_reals: &[f64], d_out: &mut [f64]) -> bool {{").unwrap();
    writeln!(out, "        let mut v = [0.0f64; {n_reals}]; v.copy_from_slice(&s.reals); let (ints, bools) = (&s.integers, &s.booleans);").unwrap();
    writeln!(out, "        parameters(&mut v, ints, bools);").unwrap();
    writeln!(out, "        for (k, &i) in STATE_VRS.iter().enumerate() {{ v[i] = x[k]; }}").unwrap();
    writeln!(out, "        evaluate(&mut v, ints, bools, t);").unwrap();
    writeln!(out, "        let mut d = [0.0f64; {n_reals}]; d.copy_from_slice(d_reals);").unwrap();
    writeln!(out, "        for (k, &i) in STATE_VRS.iter().enumerate() {{ d[i] = dx[k]; }}").unwrap();
    for &p in &sorted.calculated_parameters {
        let binding = model.variables[p].binding.as_ref().expect("a calculated parameter has a binding");
        let mut terms = Vec::new();
        for w in binding.variables().into_iter().filter(|&w| real(w)) {
            let partial = differentiate(binding, w).ok()?;
            if partial.constant() != Some(0.0) {
                terms.push(format!("{} * d[{}]", rust(&partial, &var), names.vrs[w]));
            }
        }
        let value = if terms.is_empty() { "0.0f64".to_owned() } else { terms.join(" + ") };
        writeln!(out, "        d[{}] = {value};", names.vrs[p]).unwrap();
    }
    out.push_str(&sensitivities(sorted, names, &real)?);
    writeln!(out, "        d_out.copy_from_slice(&d);").unwrap();
    writeln!(out, "        d.iter().all(|x| x.is_finite())\n    }}").unwrap();
    Some(out)
}

/// The generated crate's `lib.rs`.
pub fn generate(sorted: &SortedModel, info: &Interface) -> String {
    let names = Names { sorted, vrs: crate::interface::value_references(sorted), integrated: hybrid::integrated(sorted) };
    let var = |i: usize| names.var(i);
    let n_reals = info.store_sizes().0;
    let mut out = String::new();
    writeln!(out, "//! Generated by moc from model {}. Do not edit: edit the .mo file and rebuild.", sorted.model.name).unwrap();
    writeln!(out, "#![allow(unused, clippy::all)]").unwrap();
    writeln!(out, "use fmu_runtime::{{Causality, DefaultExperiment, Dependency, DependencyKind, DisplayUnit, EventUpdate, Initial, Model, ModelInfo, Start, Store, Type, Unit, Variability, Variable}};").unwrap();
    out.push_str(&info_source(info));
    out.push_str(RUNTIME_HELPERS);
    for (k, f) in sorted.model.functions.iter().enumerate() {
        let mut locals: Vec<String> = (0..f.inputs.len() + 1 + f.locals.len()).map(|i| format!("l{i}")).collect();
        let args: Vec<String> = (0..f.inputs.len()).map(|i| format!("mut l{i}: f64")).collect();
        writeln!(out, "/// function {}", f.name).unwrap();
        writeln!(out, "fn f{k}({}) -> f64 {{", args.join(", ")).unwrap();
        for i in f.inputs.len()..locals.len() {
            writeln!(out, "    let mut l{i} = 0.0f64;").unwrap();
        }
        let output = format!("l{}", f.inputs.len());
        let local_var = |i: usize| format!("l{i}");
        for (i, e) in &f.defaults {
            writeln!(out, "    l{i} = {};", rust(e, &local_var)).unwrap();
        }
        locals.push(output.clone());
        let mut body = String::new();
        statements(&mut body, &f.body, &locals, 1);
        out.push_str(&body.replace("return output;", &format!("return {output};")));
        writeln!(out, "    {output}").unwrap();
        writeln!(out, "}}").unwrap();
    }
    // Evaluation of calculated parameters and blocks.
    writeln!(out, "fn parameters(v: &mut [f64; {n_reals}], ints: &[i32], bools: &[bool]) {{").unwrap();
    for &p in &sorted.calculated_parameters {
        let binding = sorted.model.variables[p].binding.as_ref().expect("a calculated parameter has a binding");
        writeln!(out, "    {} = {};", names.var(p), rust(binding, &var)).unwrap();
    }
    writeln!(out, "}}").unwrap();
    writeln!(out, "fn evaluate(v: &mut [f64; {n_reals}], ints: &[i32], bools: &[bool], t: f64) {{").unwrap();
    blocks(&mut out, sorted, &names, false);
    writeln!(out, "}}").unwrap();
    let hybrid = sorted.model.is_hybrid();
    if hybrid {
        out.push_str(&hybrid::functions(sorted, &names, info));
    }
    // The Model implementation.
    let state_vrs: Vec<u32> = sorted.states.iter().map(|&x| names.vrs[x]).collect();
    let der_vrs: Vec<u32> = sorted.derivatives.iter().map(|&d| names.vrs[d]).collect();
    writeln!(out, "const STATE_VRS: [usize; {}] = {:?};", state_vrs.len(), state_vrs.iter().map(|&v| v as usize).collect::<Vec<_>>()).unwrap();
    writeln!(out, "const DERIVATIVE_VRS: [usize; {}] = {:?};", der_vrs.len(), der_vrs.iter().map(|&v| v as usize).collect::<Vec<_>>()).unwrap();
    writeln!(out, "#[derive(Default)]\npub struct Generated;").unwrap();
    writeln!(out, "impl Model for Generated {{").unwrap();
    writeln!(out, "    fn instantiate(_resources: Option<&std::path::Path>) -> Result<Self, String> {{ Ok(Generated) }}").unwrap();
    writeln!(out, "    fn info(&self) -> &'static ModelInfo {{ &INFO }}").unwrap();
    writeln!(out, "    fn check(&self, _s: &Store) -> Result<(), String> {{ Ok(()) }}").unwrap();
    if !sorted.model.assertions.is_empty() {
        writeln!(out, "    fn check_assertions(&self, s: &Store, t: f64, warn: &mut dyn FnMut(&str)) -> Result<(), String> {{").unwrap();
        writeln!(out, "        let v = &s.reals; let (ints, bools) = (&s.integers, &s.booleans);").unwrap();
        for (a, site) in sorted.model.assertions.iter().zip(&sorted.assertion_sites) {
            let condition = rust(&a.condition, &var);
            if a.warning {
                let text = format!("assertion (a warning) at {site} not met: {}", a.message);
                writeln!(out, "        if !(({condition}) != 0.0) {{ warn({text:?}); }}").unwrap();
            } else {
                let text = format!("the assertion at {site} is violated: {}", a.message);
                writeln!(out, "        if !(({condition}) != 0.0) {{ return Err(format!(\"{{}} (t = {{t}})\", {text:?})); }}").unwrap();
            }
        }
        writeln!(out, "        Ok(())\n    }}").unwrap();
        writeln!(out, "    fn has_assertions(&self) -> bool {{ true }}").unwrap();
    }
    writeln!(out, "    fn origin(&self, vr: u32) -> Option<&'static str> {{\n        match vr {{").unwrap();
    for (i, site) in sorted.sites.iter().enumerate() {
        if let (Some(site), FlatType::Real) = (site, sorted.model.variables[i].ty) {
            writeln!(out, "            {} => Some({site:?}),", names.vrs[i]).unwrap();
        }
    }
    writeln!(out, "            _ => None,\n        }}\n    }}").unwrap();
    writeln!(out, "    fn initial_state(&self, s: &Store, x: &mut [f64]) -> Result<(), String> {{").unwrap();
    writeln!(out, "        let mut v = [0.0f64; {n_reals}]; v.copy_from_slice(&s.reals); let (ints, bools) = (&s.integers, &s.booleans); let t = 0.0f64;").unwrap();
    writeln!(out, "        parameters(&mut v, ints, bools);").unwrap();
    for (k, &x) in sorted.states.iter().enumerate() {
        let state = &sorted.model.variables[x];
        let exact = info.variables.iter().any(|iv| iv.value_reference == names.vrs[x] && iv.is_real() && iv.initial == Some(Initial::Exact));
        let assigned = sorted.initial_assignments.iter().find(|(y, _)| *y == x).map(|(_, e)| e);
        let value = match assigned {
            Some(e) => rust(e, &var),
            None if exact => names.var(x),
            None => state.start.as_ref().map_or("0.0f64".into(), |e| rust(e, &var)),
        };
        writeln!(out, "        x[{k}] = {value};").unwrap();
    }
    writeln!(out, "        Ok(())\n    }}").unwrap();
    writeln!(out, "    fn derivatives(&self, s: &Store, t: f64, x: &[f64], dx: &mut [f64]) {{").unwrap();
    writeln!(out, "        let mut v = [0.0f64; {n_reals}]; v.copy_from_slice(&s.reals); let (ints, bools) = (&s.integers, &s.booleans);").unwrap();
    writeln!(out, "        for (k, &i) in STATE_VRS.iter().enumerate() {{ v[i] = x[k]; }}").unwrap();
    writeln!(out, "        evaluate(&mut v, ints, bools, t);").unwrap();
    writeln!(out, "        for (k, &i) in DERIVATIVE_VRS.iter().enumerate() {{ dx[k] = v[i]; }}").unwrap();
    writeln!(out, "    }}").unwrap();
    writeln!(out, "    fn calculate_values(&self, s: &mut Store, t: f64, x: &[f64]) {{").unwrap();
    writeln!(out, "        let mut v = [0.0f64; {n_reals}]; v.copy_from_slice(&s.reals);").unwrap();
    writeln!(out, "        {{ let (ints, bools) = (&s.integers, &s.booleans);").unwrap();
    writeln!(out, "        parameters(&mut v, ints, bools);").unwrap();
    writeln!(out, "        for (k, &i) in STATE_VRS.iter().enumerate() {{ v[i] = x[k]; }}").unwrap();
    writeln!(out, "        evaluate(&mut v, ints, bools, t); }}").unwrap();
    writeln!(out, "        s.reals.copy_from_slice(&v);").unwrap();
    writeln!(out, "    }}").unwrap();
    if hybrid {
        out.push_str(&hybrid::methods(sorted, &names, n_reals));
    }
    if let Some(j) = jacobian(sorted, &names, n_reals) {
        out.push_str(&j);
    }
    if let Some(j) = directional_derivative(sorted, &names, n_reals) {
        out.push_str(&j);
    }
    writeln!(out, "}}").unwrap();
    writeln!(out, "fmu_runtime::export_fmi2!(Generated);").unwrap();
    out
}

const RUNTIME_HELPERS: &str = r#"
fn truth(b: bool) -> f64 { if b { 1.0 } else { 0.0 } }
fn modelica_sign(x: f64) -> f64 { if x > 0.0 { 1.0 } else if x < 0.0 { -1.0 } else { 0.0 } }
fn modelica_mod(x: f64, y: f64) -> f64 { x - (x / y).floor() * y }
fn modelica_rem(x: f64, y: f64) -> f64 { x - (x / y).trunc() * y }
/// Gaussian elimination with partial pivoting; a singular matrix leaves NaN in `b`.
fn solve<const M: usize>(a: &mut [[f64; M]; M], b: &mut [f64; M]) {
    for c in 0..M {
        let p = (c..M).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs())).unwrap_or(c);
        if a[p][c] == 0.0 || !a[p][c].is_finite() { b.fill(f64::NAN); return; }
        a.swap(c, p); b.swap(c, p);
        for r in c + 1..M {
            let f = a[r][c] / a[c][c];
            if f != 0.0 { for k in c..M { a[r][k] -= f * a[c][k]; } b[r] -= f * b[c]; }
        }
    }
    for c in (0..M).rev() {
        let mut s = b[c];
        for k in c + 1..M { s -= a[c][k] * b[k]; }
        b[c] = s / a[c][c];
    }
}
"#;
