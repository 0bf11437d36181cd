//! From the flat model to a sorted, solvable one: the states, the unknowns, the blocks in
//! evaluation order (see [`crate::blt`]), each solved symbolically where it can be:
//!
//! - one equation linear in its unknown: an explicit assignment (`v := −r(0)/(∂r/∂v)`);
//! - several equations linear in their unknowns: a dense linear system `A·u = b` with `A` and
//!   `b` symbolic, solved at run time;
//! - otherwise: Newton's method on the residuals with their symbolic Jacobian (finite
//!   differences where a user function blocks differentiation).
//!
//! Parameters bound to expressions of other parameters become calculated parameters, ordered
//! so that each is computed after those it uses.

use crate::blt::{self, StructuralError};
use crate::expr::Expr;
use crate::flat::{Causality, FlatModel, Origin, Role, Type, Variability};
use crate::symbolic::{differentiate, solve_linear};

/// How a block is solved.
#[derive(Debug, Clone, PartialEq)]
pub enum Solution {
    /// `variable := expression`.
    Explicit { variable: usize, value: Expr },
    /// `matrix · unknowns = rhs`.
    Linear { unknowns: Vec<usize>, matrix: Vec<Vec<Expr>>, rhs: Vec<Expr> },
    /// `residuals(unknowns) = 0` by Newton; `jacobian[i][j] = ∂residual_i/∂unknown_j` when
    /// symbolic derivatives exist.
    Nonlinear { unknowns: Vec<usize>, residuals: Vec<Expr>, jacobian: Option<Vec<Vec<Expr>>> },
}

/// The model ready for code generation.
#[derive(Debug, Clone, PartialEq)]
pub struct SortedModel {
    pub model: FlatModel,
    /// State variables and their derivative variables, in the same order.
    pub states: Vec<usize>,
    pub derivatives: Vec<usize>,
    /// Parameters computed from others, in dependency order.
    pub calculated_parameters: Vec<usize>,
    pub blocks: Vec<Solution>,
    /// Some algebraic loop runs through discrete variables, so that one evaluation at an event
    /// may not give consistent values: the evaluation repeats until they settle.
    pub torn: bool,
    /// Initial values of states given by `initial equation state = expression;`.
    pub initial_assignments: Vec<(usize, Expr)>,
    /// Per variable, the equations of the block that computes it (none for states, parameters
    /// and inputs), for messages.
    pub equation_origins: Vec<Vec<Origin>>,
    /// Per variable, where it is computed as the generated code names it
    /// (`file:line:column: equation`); filled by [`crate::compile`] from `equation_origins`.
    pub sites: Vec<Option<String>>,
    /// Per assertion of the model, where it is (`file:line:column`); filled by [`crate::compile`].
    pub assertion_sites: Vec<String>,
}

impl SortedModel {
    /// Counts for `moc check`: (states, algebraic unknowns, blocks, size of the largest loop).
    pub fn statistics(&self) -> (usize, usize, usize, usize) {
        let unknowns: usize = self.blocks.iter().map(|b| match b {
            Solution::Explicit { .. } => 1,
            Solution::Linear { unknowns, .. } | Solution::Nonlinear { unknowns, .. } => unknowns.len(),
        }).sum();
        let largest = self.blocks.iter().map(|b| match b {
            Solution::Explicit { .. } => 1,
            Solution::Linear { unknowns, .. } | Solution::Nonlinear { unknowns, .. } => unknowns.len(),
        }).max().unwrap_or(0);
        (self.states.len(), unknowns - self.derivatives.len(), self.blocks.len(), if largest > 1 { largest } else { 0 })
    }
}

/// Why a model cannot be sorted: a message and the source of what it is about.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisError {
    pub message: String,
    pub origins: Vec<Origin>,
    /// The equations may constrain states: an index reduction may help.
    pub(crate) index: bool,
}

fn error(message: String, origins: Vec<Origin>) -> AnalysisError {
    AnalysisError { message, origins, index: false }
}

/// Whether variable `i` is computed by the equations.
fn is_unknown(model: &FlatModel, i: usize, states: &[usize]) -> bool {
    let v = &model.variables[i];
    matches!(v.role, Role::Declared | Role::Relation | Role::Condition)
        && matches!(v.variability, Variability::Continuous | Variability::Discrete)
        && v.causality != Causality::Input
        && !states.contains(&i)
}

/// Sorts and solves the model; where its equations constrain its states (index above one), it
/// reduces the index first ([`crate::index`]) and sorts the reduced model.
pub fn analyse(model: FlatModel) -> Result<SortedModel, AnalysisError> {
    let backup = model.clone();
    match analyse_once(model) {
        Err(error) if error.index => {
            let mut reduced = backup;
            match crate::index::reduce(&mut reduced) {
                Ok(true) => analyse_once(reduced),
                Ok(false) => Err(error),
                Err(e) if e.singular => Err(AnalysisError { message: format!("{}; differentiating equations (index reduction) does not resolve it", error.message), ..error }),
                Err(e) => {
                    let origin = reduced.equations[e.equation].origin;
                    Err(AnalysisError { message: format!("{} (the index reduction differentiates it: {})", e.message, error.message), origins: vec![origin], index: false })
                }
            }
        }
        other => other,
    }
}

fn analyse_once(model: FlatModel) -> Result<SortedModel, AnalysisError> {
    let states = model.states();
    let derivatives: Vec<usize> = states.iter().map(|&x| model.derivative(x).expect("a state has a derivative")).collect();
    for &x in &states {
        let v = &model.variables[x];
        if v.ty == Type::Real && v.variability == Variability::Discrete {
            return Err(error(format!("der({}): \"{}\" is discrete (assigned in a when-equation or declared discrete) and has no derivative; a state changes at events by reinit({}, …) (Modelica specification, section 8.3.6)", v.name, v.name, v.name), vec![v.origin]));
        }
        if v.ty != Type::Real || v.variability != Variability::Continuous {
            return Err(error(format!("der({}): only continuous Real variables can be states", v.name), vec![v.origin]));
        }
    }
    for r in &model.reinits {
        if !states.contains(&r.state) {
            let v = &model.variables[r.state];
            return Err(error(format!("reinit({}, …): \"{}\" is not a state (its derivative is not used), and only states are re-initialized (Modelica specification, section 8.3.6)", v.name, v.name), vec![r.origin]));
        }
    }
    let unknowns: Vec<usize> = (0..model.variables.len()).filter(|&i| is_unknown(&model, i, &states)).collect();
    let position = |i: usize| unknowns.iter().position(|&u| u == i);
    let incidence: Vec<Vec<usize>> =
        model.equations.iter().map(|e| e.residual.variables().into_iter().filter_map(position).collect()).collect();
    // An assignment computes its variable; the other equations are solved for Reals that no
    // assignment computes.
    let assigned: Vec<usize> = model.equations.iter().filter_map(|e| e.assigns.as_ref().map(|(v, _)| *v)).collect();
    let candidates: Vec<Vec<usize>> = model
        .equations
        .iter()
        .zip(&incidence)
        .map(|(e, inc)| match &e.assigns {
            Some((v, _)) => position(*v).into_iter().collect(),
            None => inc.iter().copied().filter(|&u| model.variables[unknowns[u]].ty == Type::Real && !assigned.contains(&unknowns[u])).collect(),
        })
        .collect();
    for (k, e) in model.equations.iter().enumerate() {
        if incidence[k].is_empty() {
            if e.residual.variables().iter().any(|v| states.contains(v)) {
                let message = format!(
                    "the equation `0 = {}` constrains only states and known values: the model is of index above one (or over-determined)",
                    model.show(&e.residual)
                );
                return Err(AnalysisError { index: true, ..error(message, vec![e.origin]) });
            }
            let message = format!("the equation `0 = {}` contains no unknown: it over-determines the model", model.show(&e.residual));
            return Err(error(message, vec![e.origin]));
        }
    }
    let singular = |e: &StructuralError| matches!(e, StructuralError::Singular { .. });
    let blocks = blt::sort_with(&incidence, &candidates, unknowns.len()).map_err(|e| AnalysisError { index: singular(&e), ..match e {
        StructuralError::Count { equations, unknowns: n } => {
            let names: Vec<&str> = unknowns.iter().map(|&u| model.variables[u].name.as_str()).collect();
            error(
                format!(
                    "the model has {equations} equations but {n} unknowns ({}): it is {}",
                    names.join(", "),
                    if equations < n { "under-determined" } else { "over-determined" }
                ),
                model.equations.iter().map(|e| e.origin).collect(),
            )
        }
        StructuralError::Singular { equations, unknowns: left } => {
            let names: Vec<&str> = left.iter().map(|&u| model.variables[unknowns[u]].name.as_str()).collect();
            let shown: Vec<String> = equations.iter().map(|&e| format!("`0 = {}`", model.show(&model.equations[e].residual))).collect();
            error(
                format!(
                    "the model is structurally singular (or of index above one): no equation is left for {}, while {} determine(s) nothing new",
                    names.join(", "),
                    shown.join(", ")
                ),
                equations.iter().map(|&e| model.equations[e].origin).collect(),
            )
        }
    }})?;
    let mut solved = Vec::with_capacity(blocks.len());
    let mut equation_origins = vec![Vec::new(); model.variables.len()];
    let mut torn = false;
    for b in blocks {
        let vars: Vec<usize> = b.unknowns.iter().map(|&u| unknowns[u]).collect();
        for &v in &vars {
            equation_origins[v] = b.equations.iter().map(|&e| model.equations[e].origin).collect();
        }
        // A loop through assignments (of discrete variables) is torn: its other equations are
        // solved with the discrete values as known, then the assignments made, and the event
        // iteration repeats this until the discrete values settle.
        type Pairs = Vec<(usize, usize)>; // (equation, unknown)
        let (assignments, residuals): (Pairs, Pairs) =
            b.equations.iter().copied().zip(vars.iter().copied()).partition(|(e, _)| model.equations[*e].assigns.is_some());
        torn |= !assignments.is_empty() && b.equations.len() > 1;
        if !residuals.is_empty() {
            let (equations, vars): (Vec<usize>, Vec<usize>) = residuals.into_iter().unzip();
            solved.push(solve_block(vars, equations.iter().map(|&e| model.equations[e].residual.clone()).collect()));
        }
        for (e, _) in assignments {
            let (variable, value) = model.equations[e].assigns.clone().expect("an assignment");
            solved.push(Solution::Explicit { variable, value });
        }
    }
    let calculated_parameters = order_parameters(&model)?;
    let mut initial_assignments = Vec::new();
    for e in &model.initial_equations {
        let unsupported = || {
            error("unsupported: an initial equation that is not `state = expression of parameters`".into(), vec![e.origin])
        };
        let vars = e.residual.variables();
        let in_states: Vec<usize> = vars.iter().copied().filter(|v| states.contains(v)).collect();
        let [x] = in_states.as_slice() else { return Err(unsupported()) };
        if vars.iter().any(|&v| v != *x && !model.variables[v].is_parameter()) {
            return Err(unsupported());
        }
        if initial_assignments.iter().any(|(y, _)| y == x) {
            return Err(error(format!("two initial equations give the state \"{}\" a value", model.variables[*x].name), vec![e.origin]));
        }
        let value = solve_linear(&e.residual, *x).ok_or_else(unsupported)?;
        initial_assignments.push((*x, value));
    }
    Ok(SortedModel { model, states, derivatives, calculated_parameters, blocks: solved, torn, initial_assignments, equation_origins, sites: Vec::new(), assertion_sites: Vec::new() })
}

fn solve_block(unknowns: Vec<usize>, residuals: Vec<Expr>) -> Solution {
    if unknowns.len() == 1 {
        if let Some(value) = solve_linear(&residuals[0], unknowns[0]) {
            return Solution::Explicit { variable: unknowns[0], value };
        }
    }
    let jacobian: Option<Vec<Vec<Expr>>> = residuals
        .iter()
        .map(|r| unknowns.iter().map(|&u| differentiate(r, u).ok()).collect::<Option<Vec<_>>>())
        .collect();
    let linear = jacobian.as_ref().is_some_and(|j| j.iter().flatten().all(|d| unknowns.iter().all(|&u| !d.contains(u))));
    if linear {
        let matrix = jacobian.expect("checked above");
        let zero = |i: usize| unknowns.contains(&i).then_some(Expr::Const(0.0));
        let rhs = residuals.iter().map(|r| Expr::neg(r.substitute(&zero))).collect();
        Solution::Linear { unknowns, matrix, rhs }
    } else {
        Solution::Nonlinear { unknowns, residuals, jacobian }
    }
}

/// Calculated parameters in dependency order; a cycle is an error naming them.
fn order_parameters(model: &FlatModel) -> Result<Vec<usize>, AnalysisError> {
    let calculated: Vec<usize> = (0..model.variables.len())
        .filter(|&i| {
            let v = &model.variables[i];
            v.is_parameter() && v.binding.as_ref().is_some_and(|b| b.constant().is_none())
        })
        .collect();
    let mut order = Vec::new();
    let mut state = vec![0u8; model.variables.len()]; // 0 new, 1 visiting, 2 done
    fn visit(i: usize, model: &FlatModel, calculated: &[usize], state: &mut [u8], order: &mut Vec<usize>) -> Result<(), AnalysisError> {
        match state[i] {
            2 => return Ok(()),
            1 => {
                return Err(error(
                    format!("the binding of parameter \"{}\" depends on itself", model.variables[i].name),
                    vec![model.variables[i].origin],
                ))
            }
            _ => {}
        }
        state[i] = 1;
        let v = &model.variables[i];
        for dep in v.binding.as_ref().map(|b| b.variables()).unwrap_or_default() {
            let d = &model.variables[dep];
            if !d.is_parameter() {
                return Err(error(
                    format!("parameter \"{}\" is bound to an expression of \"{}\", which is not a parameter", v.name, d.name),
                    vec![v.origin],
                ));
            }
            if calculated.contains(&dep) {
                visit(dep, model, calculated, state, order)?;
            }
        }
        state[i] = 2;
        order.push(i);
        Ok(())
    }
    for &i in &calculated {
        visit(i, model, &calculated, &mut state, &mut order)?;
    }
    Ok(order)
}
