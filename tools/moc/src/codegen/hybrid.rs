//! Generated code for the events of a hybrid model: the event iteration, the event indicators
//! and the time events of `sample`.
//!
//! **The event iteration** (`events`, behind `Model::initial_update` and
//! `Model::event_update`) follows the Modelica specification, section 8.6. At an event it first
//! evaluates the continuous equations with the discrete values held — the left limits — and
//! sets every `pre(v)` to them. Then, in rounds: the `sample`s whose instant it is are set
//! active, every equation is evaluated with the relations recomputed (`evaluate_event`), the
//! fired `reinit`s change the state and a fired `terminate` ends the iteration; when no
//! `pre(v)` differs from its `v` and no state changed, the active samples are advanced to their
//! next instant and one more round runs with them off; otherwise `pre(v) := v` and another
//! round begins. At most [`MAX_EVENT_ROUNDS`] rounds: more is an error naming the time.
//!
//! **Initialization** is one evaluation with `initial()` true, the `pre` values at the start
//! values and no sample active, then the event iteration at the start time without `initial()`,
//! where `sample(start, …)` with `start` the start time fires. From the same parameters and
//! start values it gives the same values however often it runs.
//!
//! **Between events** the discrete variables hold: the continuous evaluation skips their
//! assignments, and a relation that generates events is read from its variable. Its event
//! indicator tells the runtime where it would change.

use std::fmt::Write;

use fmu_package::Interface;

use super::{rust, Names};
use crate::analysis::SortedModel;
use crate::expr::Expr;
use crate::flat::{Role, Type};

/// Rounds of the event iteration at one instant before it gives up.
pub const MAX_EVENT_ROUNDS: usize = 100;

/// The storage of variable `i` as a place to write: `v[…]`, `ints[…]` or `bools[…]`.
fn slot(names: &Names, i: usize) -> String {
    let vr = names.vrs[i];
    match names.sorted.model.variables[i].ty {
        Type::Real => format!("v[{vr}]"),
        Type::Integer => format!("ints[{vr}]"),
        Type::Boolean => format!("bools[{vr}]"),
    }
}

/// `variable := value` with `value` a Rust `f64` expression, converted to the variable's type.
pub(super) fn assign(names: &Names, i: usize, value: &str) -> String {
    let place = slot(names, i);
    match names.sorted.model.variables[i].ty {
        Type::Real => format!("{place} = {value}"),
        Type::Integer => format!("{place} = ({value}) as i32"),
        Type::Boolean => format!("{place} = ({value}) != 0.0"),
    }
}

/// Per variable, whether it changes with the integration: a state, or computed from one or
/// from time (in the blocks' order, each after what it uses).
pub(super) fn integrated(sorted: &SortedModel) -> Vec<bool> {
    let mut integrated = vec![false; sorted.model.variables.len()];
    for &x in &sorted.states {
        integrated[x] = true;
    }
    fn uses(e: &Expr, integrated: &[bool]) -> bool {
        matches!(e, Expr::Time) || matches!(e, Expr::Var(i) if integrated[*i]) || e.children().iter().any(|c| uses(c, integrated))
    }
    for block in &sorted.blocks {
        let (unknowns, expressions): (Vec<usize>, Vec<&Expr>) = match block {
            crate::analysis::Solution::Explicit { variable, value } => (vec![*variable], vec![value]),
            crate::analysis::Solution::Linear { unknowns, matrix, rhs } => (unknowns.clone(), matrix.iter().flatten().chain(rhs).collect()),
            crate::analysis::Solution::Nonlinear { unknowns, residuals, .. } => (unknowns.clone(), residuals.iter().collect()),
        };
        if expressions.iter().any(|e| uses(e, &integrated)) {
            for u in unknowns {
                integrated[u] = true;
            }
        }
    }
    integrated
}

/// The assignment `variable := value` of a discrete variable at an event; for a relation that
/// generates events of the integration (its indicator `z` depends on a state or time): the
/// other value than at the event's start where `z` is exactly zero, outside the
/// initialization and the event iteration at the start time — the integrator (the host's, in
/// Model Exchange) located the crossing on that point. A relation of inputs and discrete values is evaluated as written.
pub(super) fn assignment(names: &Names, i: usize, value: &Expr) -> String {
    let var = |i: usize| names.var(i);
    let model = &names.sorted.model;
    let located = |z: &Expr| z.variables().iter().any(|&w| names.integrated[w]) || z.has_time();
    match model.indicators.iter().find(|d| d.relation == i && located(&d.z)) {
        Some(d) => format!(
            "{} = {{ let z = {}; if z == 0.0 && !initial {{ !bools[{}] }} else {{ {} != 0.0 }} }}",
            slot(names, i),
            rust(&d.z, &var),
            names.vrs[d.left],
            rust(value, &var)
        ),
        None => assign(names, i, &rust(value, &var)),
    }
}

/// The free functions: `evaluate_event`, `copy_pre`, `pre_differs`, `react` and `events`.
pub(super) fn functions(sorted: &SortedModel, names: &Names, info: &Interface) -> String {
    let model = &sorted.model;
    let var = |i: usize| names.var(i);
    let (nr, ni, nb) = info.store_sizes();
    let arrays = format!("v: &mut [f64; {nr}], ints: &mut [i32; {ni}], bools: &mut [bool; {nb}]");
    let mut out = String::new();
    writeln!(out, "const MAX_EVENT_ROUNDS: usize = {MAX_EVENT_ROUNDS};").unwrap();
    // Every equation, the relations recomputed; a torn loop through discrete variables repeats
    // until they settle.
    let mut pass = String::new();
    super::blocks(&mut pass, sorted, names, true);
    // Whether the values settled (a torn loop may find no consistent discrete values).
    writeln!(out, "fn evaluate_event({arrays}, t: f64, initial: bool) -> bool {{").unwrap();
    if sorted.torn {
        let discrete_reals: Vec<String> = (0..model.variables.len())
            .filter(|&i| model.variables[i].ty == Type::Real && model.variables[i].is_discrete() && !model.variables[i].is_parameter())
            .map(|i| slot(names, i))
            .collect();
        let reals = format!("[{}]", discrete_reals.iter().map(|s| format!("{s}.to_bits()")).collect::<Vec<_>>().join(", "));
        writeln!(out, "    for _ in 0..MAX_EVENT_ROUNDS {{").unwrap();
        writeln!(out, "    let before: (_, _, [u64; {}]) = (*ints, *bools, {reals});", discrete_reals.len()).unwrap();
        out.push_str(&pass);
        writeln!(out, "    if before == (*ints, *bools, {reals}) {{ return true; }}").unwrap();
        writeln!(out, "    }}").unwrap();
        writeln!(out, "    false").unwrap();
    } else {
        out.push_str(&pass);
        writeln!(out, "    true").unwrap();
    }
    writeln!(out, "}}").unwrap();
    // The discrete assignments alone, from the values at hand: at the initialization, where the
    // start values are the guesses a torn loop begins from.
    writeln!(out, "fn evaluate_discrete({arrays}, t: f64, initial: bool) {{").unwrap();
    for block in &sorted.blocks {
        if let crate::analysis::Solution::Explicit { variable, value } = block {
            if model.variables[*variable].is_discrete() {
                writeln!(out, "    {};", assignment(names, *variable, value)).unwrap();
            }
        }
    }
    writeln!(out, "}}").unwrap();
    // pre(v) := v, and whether some pre(v) differs from v.
    let pres: Vec<(usize, usize)> = (0..model.variables.len())
        .filter_map(|p| match model.variables[p].role {
            Role::Pre(of) => Some((p, of)),
            _ => None,
        })
        .collect();
    writeln!(out, "fn copy_pre({arrays}) {{").unwrap();
    for &(p, of) in &pres {
        writeln!(out, "    {} = {};", slot(names, p), slot(names, of)).unwrap();
    }
    writeln!(out, "}}").unwrap();
    writeln!(out, "fn pre_differs({arrays}) -> bool {{").unwrap();
    let differs: Vec<String> = pres
        .iter()
        .map(|&(p, of)| match model.variables[p].ty {
            Type::Real => format!("{}.to_bits() != {}.to_bits()", slot(names, p), slot(names, of)),
            _ => format!("{} != {}", slot(names, p), slot(names, of)),
        })
        .collect();
    writeln!(out, "    false{}", differs.iter().map(|d| format!(" || {d}")).collect::<String>()).unwrap();
    writeln!(out, "}}").unwrap();
    // The fired reinits and terminations of a round.
    writeln!(out, "fn react({arrays}, t: f64, x: &mut [f64], update: &mut EventUpdate) -> Result<bool, String> {{").unwrap();
    writeln!(out, "    let mut changed = false;").unwrap();
    writeln!(out, "    let mut new: [Option<f64>; {}] = [None; {}];", model.reinits.len(), model.reinits.len()).unwrap();
    for (k, r) in model.reinits.iter().enumerate() {
        writeln!(out, "    if {} != 0.0 {{ new[{k}] = Some({}); }}", rust(&r.fire, &var), rust(&r.value, &var)).unwrap();
    }
    for (k, r) in model.reinits.iter().enumerate() {
        let x = sorted.states.iter().position(|&s| s == r.state).expect("reinit of a state, checked by the analysis");
        let name = &model.variables[r.state].name;
        writeln!(out, "    if let Some(value) = new[{k}] {{").unwrap();
        writeln!(out, "        if !value.is_finite() {{ return Err(format!(\"reinit({name}, ...) at t = {{t}} s gives {{value}}\")); }}").unwrap();
        writeln!(out, "        x[{x}] = value; v[{}] = value; changed = true;", names.vrs[r.state]).unwrap();
        writeln!(out, "    }}").unwrap();
    }
    for term in &model.terminations {
        writeln!(out, "    if {} != 0.0 {{ update.terminate = true; update.reason = Some({:?}); }}", rust(&term.fire, &var), term.message).unwrap();
    }
    writeln!(out, "    update.states_changed |= changed;").unwrap();
    writeln!(out, "    Ok(changed)").unwrap();
    writeln!(out, "}}").unwrap();
    out.push_str(&events(sorted, names, &pres, (nr, ni, nb)));
    out
}

/// The `events` function: the initialization (`initial`) or the event iteration at `t`.
fn events(sorted: &SortedModel, names: &Names, pres: &[(usize, usize)], (nr, ni, nb): (usize, usize, usize)) -> String {
    let model = &sorted.model;
    let var = |i: usize| names.var(i);
    let initial = model.variables.iter().position(|v| v.role == Role::Initial);
    let mut out = String::new();
    writeln!(out, "fn unsettled(t: f64) -> String {{ format!(\"at t = {{t}} s the equations of a loop through discrete values have no consistent solution: they did not settle in {{MAX_EVENT_ROUNDS}} passes\") }}").unwrap();
    writeln!(out, "fn events(s: &mut Store, t: f64, x: &mut [f64], initial: bool) -> Result<EventUpdate, String> {{").unwrap();
    writeln!(out, "    let mut v = [0.0f64; {nr}]; v.copy_from_slice(&s.reals);").unwrap();
    writeln!(out, "    let mut ints = [0i32; {ni}]; ints.copy_from_slice(&s.integers);").unwrap();
    writeln!(out, "    let mut bools = [false; {nb}]; bools.copy_from_slice(&s.booleans);").unwrap();
    writeln!(out, "    parameters(&mut v, &ints, &bools);").unwrap();
    writeln!(out, "    for (k, &i) in STATE_VRS.iter().enumerate() {{ v[i] = x[k]; }}").unwrap();
    writeln!(out, "    let mut update = EventUpdate::default();").unwrap();
    writeln!(out, "    let tolerance = 1e-12 * t.abs().max(1.0);").unwrap();
    writeln!(out, "    if initial {{").unwrap();
    // pre values at the start values (a state's: its initial value).
    for &(p, of) in pres {
        let v = &model.variables[of];
        let value = if sorted.states.contains(&of) {
            names.var(of)
        } else {
            v.start.as_ref().map_or("0.0f64".into(), |e| rust(e, &var))
        };
        writeln!(out, "        {};", assign(names, p, &value)).unwrap();
    }
    for sample in &model.samples {
        let (start, interval) = (rust(&sample.start, &var), rust(&sample.interval, &var));
        writeln!(out, "        {{ let (start, interval) = ({start}, {interval});").unwrap();
        writeln!(out, "          if !(interval > 0.0 && interval.is_finite() && start.is_finite()) {{ return Err(format!(\"sample(start = {{start}}, interval = {{interval}}): the interval must be a positive number\")); }}").unwrap();
        writeln!(out, "          v[{}] = ((t - start) / interval - 1e-9).ceil().max(0.0); bools[{}] = false; }}", names.vrs[sample.count], names.vrs[sample.active]).unwrap();
    }
    if let Some(i) = initial {
        writeln!(out, "        bools[{}] = true;", names.vrs[i]).unwrap();
    }
    if sorted.torn {
        writeln!(out, "        evaluate_discrete(&mut v, &mut ints, &mut bools, t, true);").unwrap();
    }
    writeln!(out, "        if !evaluate_event(&mut v, &mut ints, &mut bools, t, true) {{ return Err(unsettled(t)); }}").unwrap();
    writeln!(out, "        react(&mut v, &mut ints, &mut bools, t, x, &mut update)?;").unwrap();
    if let Some(i) = initial {
        writeln!(out, "        bools[{}] = false;", names.vrs[i]).unwrap();
    }
    writeln!(out, "    }} else {{").unwrap();
    writeln!(out, "        evaluate(&mut v, &ints, &bools, t);").unwrap();
    for d in &model.indicators {
        writeln!(out, "        bools[{}] = bools[{}];", names.vrs[d.left], names.vrs[d.relation]).unwrap();
    }
    writeln!(out, "    }}").unwrap();
    writeln!(out, "    copy_pre(&mut v, &mut ints, &mut bools);").unwrap();
    writeln!(out, "    let mut settled = update.terminate;").unwrap();
    writeln!(out, "    let mut round = 0;").unwrap();
    writeln!(out, "    while !settled && round < MAX_EVENT_ROUNDS {{").unwrap();
    writeln!(out, "        round += 1;").unwrap();
    for sample in &model.samples {
        let (start, interval) = (rust(&sample.start, &var), rust(&sample.interval, &var));
        writeln!(out, "        bools[{}] = {start} + v[{}] * {interval} <= t + tolerance;", names.vrs[sample.active], names.vrs[sample.count]).unwrap();
    }
    // The iteration at the start time follows no crossing: its relations are as written.
    writeln!(out, "        if !evaluate_event(&mut v, &mut ints, &mut bools, t, initial) {{ return Err(unsettled(t)); }}").unwrap();
    writeln!(out, "        let reinit = react(&mut v, &mut ints, &mut bools, t, x, &mut update)?;").unwrap();
    writeln!(out, "        if update.terminate {{ settled = true; break; }}").unwrap();
    writeln!(out, "        if !reinit && !pre_differs(&mut v, &mut ints, &mut bools) {{").unwrap();
    writeln!(out, "            let mut active = false;").unwrap();
    for sample in &model.samples {
        let (start, interval) = (rust(&sample.start, &var), rust(&sample.interval, &var));
        let (a, c) = (names.vrs[sample.active], names.vrs[sample.count]);
        writeln!(out, "            if bools[{a}] {{ active = true; let (start, interval) = ({start}, {interval});").unwrap();
        writeln!(out, "              v[{c}] = (v[{c}] + 1.0).max(((t - start) / interval).floor() + 1.0);").unwrap();
        writeln!(out, "              while start + v[{c}] * interval <= t + tolerance {{ v[{c}] += 1.0; }} }}").unwrap();
    }
    writeln!(out, "            if !active {{ settled = true; break; }}").unwrap();
    writeln!(out, "        }}").unwrap();
    writeln!(out, "        copy_pre(&mut v, &mut ints, &mut bools);").unwrap();
    writeln!(out, "    }}").unwrap();
    writeln!(out, "    if !settled {{ return Err(format!(\"the event iteration at t = {{t}} s did not settle in {{MAX_EVENT_ROUNDS}} rounds: the discrete variables keep changing\")); }}").unwrap();
    writeln!(out, "    s.reals.copy_from_slice(&v); s.integers.copy_from_slice(&ints); s.booleans.copy_from_slice(&bools);").unwrap();
    writeln!(out, "    Ok(update)").unwrap();
    writeln!(out, "}}").unwrap();
    out
}

/// The `Model` methods of a hybrid model.
pub(super) fn methods(sorted: &SortedModel, names: &Names, n_reals: usize) -> String {
    let model = &sorted.model;
    let var = |i: usize| names.var(i);
    let mut out = String::new();
    writeln!(out, "    fn has_discrete_states(&self) -> bool {{ true }}").unwrap();
    writeln!(out, "    fn initial_update(&self, s: &mut Store, t: f64, x: &mut [f64]) -> Result<(), String> {{ events(s, t, x, true).map(|_| ()) }}").unwrap();
    writeln!(out, "    fn event_update(&self, s: &mut Store, t: f64, x: &mut [f64]) -> Result<EventUpdate, String> {{ events(s, t, x, false) }}").unwrap();
    if !model.indicators.is_empty() {
        writeln!(out, "    fn event_indicators(&self, s: &Store, t: f64, x: &[f64], z: &mut [f64]) {{").unwrap();
        writeln!(out, "        let mut v = [0.0f64; {n_reals}]; v.copy_from_slice(&s.reals); let (ints, bools) = (&s.integers, &s.booleans);").unwrap();
        writeln!(out, "        for (k, &i) in STATE_VRS.iter().enumerate() {{ v[i] = x[k]; }}").unwrap();
        writeln!(out, "        evaluate(&mut v, ints, bools, t);").unwrap();
        for (k, indicator) in model.indicators.iter().enumerate() {
            writeln!(out, "        z[{k}] = {};", rust(&indicator.z, &var)).unwrap();
        }
        writeln!(out, "    }}").unwrap();
    }
    if !model.samples.is_empty() {
        writeln!(out, "    fn next_time_event(&self, s: &Store, t: f64) -> Option<f64> {{").unwrap();
        writeln!(out, "        let (v, ints, bools) = (&s.reals, &s.integers, &s.booleans);").unwrap();
        writeln!(out, "        let mut next = f64::INFINITY;").unwrap();
        for sample in &model.samples {
            let (start, interval) = (rust(&sample.start, &var), rust(&sample.interval, &var));
            writeln!(out, "        {{ let at = {start} + v[{}] * {interval}; if at < next {{ next = at; }} }}", names.vrs[sample.count]).unwrap();
        }
        writeln!(out, "        next.is_finite().then_some(next)").unwrap();
        writeln!(out, "    }}").unwrap();
    }
    out
}

