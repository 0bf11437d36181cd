//! Algorithm sections of models and blocks (Modelica specification, chapter 11), flattened to
//! equations by symbolic execution: the statements run at compile time on expressions, each
//! assigned variable carrying its current value as an expression of the variables the
//! algorithm does not assign, and the section becomes one equation `v = value` per assigned
//! variable `v` with its value at the end (static single assignment, with `if` merging the
//! branches' values by if-expressions).
//!
//! - At the start an assigned variable has its start value, a discrete one its `pre` value
//!   (section 11.1.2).
//! - `if` runs every branch under its condition; a `for` loop is unrolled over its range, known
//!   at compile time; `break` makes the rest of the loop conditional; a `while` loop is unrolled
//!   as long as its condition is known at compile time.
//! - `assert` holds where it is reached: its condition at that point, or not reached.
//! - Relations in algorithm sections do not generate events (they are evaluated as written).

use std::collections::{BTreeSet, HashMap};

use super::{err, Flattener, Names, Scoped};
use crate::expr::Expr;
use crate::flat::{Equation, Variability};
use crate::syntax::ast;
use crate::syntax::Diagnostic;

/// Most rounds a `while` loop is unrolled.
const MAX_WHILE_ROUNDS: usize = 100_000;

/// The state of the symbolic execution.
struct Run {
    /// The current value of each variable assigned so far.
    current: HashMap<usize, Expr>,
    /// The variables the section assigns (known from a first run), with their values at the
    /// start; `None` in the first run.
    initial: Option<HashMap<usize, Expr>>,
    /// Whether execution reaches the current statement inside each enclosing loop (`break`
    /// clears it), outermost first.
    active: Vec<Expr>,
    assertions: Vec<crate::flat::Assertion>,
}

fn and(a: Expr, b: Expr) -> Expr {
    match (a.constant(), b.constant()) {
        (Some(x), _) if x != 0.0 => b,
        (_, Some(y)) if y != 0.0 => a,
        (Some(_), _) | (_, Some(_)) => Expr::Const(0.0),
        _ => Expr::And(Box::new(a), Box::new(b)),
    }
}

fn not(a: Expr) -> Expr {
    match a.constant() {
        Some(x) => Expr::Const(if x == 0.0 { 1.0 } else { 0.0 }),
        None => Expr::Not(Box::new(a)),
    }
}

impl Run {
    /// `e` with each assigned variable replaced by its current value.
    fn now(&self, e: &Expr) -> Expr {
        e.substitute(&|i| self.current.get(&i).cloned().or_else(|| self.initial.as_ref().and_then(|m| m.get(&i).cloned())))
    }

    /// The guard `g` with the loops' activity.
    fn reached(&self, g: &Expr) -> Expr {
        self.active.iter().fold(g.clone(), |acc, a| and(acc, a.clone()))
    }
}

impl<'a> Flattener<'a> {
    /// The equations of one algorithm section written in `scope`, instance `prefix`.
    pub(super) fn algorithm(&mut self, algorithm: &'a ast::Algorithm, prefix: &str, scope: &Scoped<'a>, out: &mut Vec<Equation>) -> Result<(), Diagnostic> {
        let outer = self.written_in.replace(scope.clone());
        let result = self.with_events(false, |this| this.algorithm_in_scope(algorithm, prefix, scope, out));
        self.written_in = outer;
        result
    }

    fn algorithm_in_scope(&mut self, algorithm: &'a ast::Algorithm, prefix: &str, scope: &Scoped<'a>, out: &mut Vec<Equation>) -> Result<(), Diagnostic> {
        // A first run finds the assigned variables; the second starts them from their start or
        // pre values.
        let mut first = Run { current: HashMap::new(), initial: None, active: Vec::new(), assertions: Vec::new() };
        self.statements(&algorithm.statements, &Expr::Const(1.0), prefix, scope, &mut first)?;
        let assigned: BTreeSet<usize> = first.current.keys().copied().collect();
        let mut initial = HashMap::new();
        for &v in &assigned {
            let var = &self.variables[v];
            let start = if var.is_discrete() {
                Expr::Var(self.pre_of(v, algorithm.span))
            } else {
                var.start.clone().unwrap_or(Expr::Const(0.0))
            };
            initial.insert(v, start);
        }
        let mut run = Run { current: HashMap::new(), initial: Some(initial.clone()), active: Vec::new(), assertions: Vec::new() };
        self.statements(&algorithm.statements, &Expr::Const(1.0), prefix, scope, &mut run)?;
        for &v in &assigned {
            let value = run.current.get(&v).cloned().unwrap_or_else(|| initial[&v].clone());
            let ty = self.ty_of(v);
            out.push(self.simple_equation((Expr::Var(v), ty), (value, ty), algorithm.span)?);
        }
        self.assertions.append(&mut run.assertions);
        Ok(())
    }

    /// A for-loop's body once per value of its indices, the first outermost; a `break` leaves
    /// the whole loop.
    fn for_statement(&mut self, indices: &'a [ast::ForIndex], body: &'a [ast::Statement], guard: &Expr, prefix: &str, scope: &Scoped<'a>, run: &mut Run) -> Result<(), Diagnostic> {
        let Some((first, rest)) = indices.split_first() else {
            return self.statements(body, guard, prefix, scope, run);
        };
        let (values, ty) = self.loop_values(first, super::arrays::Body::Statements(body), &Names::Instance(prefix), scope)?;
        for v in values {
            self.for_scope.push((first.index.text.clone(), v, ty));
            let result = self.for_statement(rest, body, guard, prefix, scope, run);
            self.for_scope.pop();
            result?;
        }
        Ok(())
    }

    fn statements(&mut self, statements: &'a [ast::Statement], guard: &Expr, prefix: &str, scope: &Scoped<'a>, run: &mut Run) -> Result<(), Diagnostic> {
        statements.iter().try_for_each(|s| self.statement_in_model(s, guard, prefix, scope, run))
    }

    fn statement_in_model(&mut self, s: &'a ast::Statement, guard: &Expr, prefix: &str, scope: &Scoped<'a>, run: &mut Run) -> Result<(), Diagnostic> {
        let names = Names::Instance(prefix);
        match s {
            ast::Statement::Assign { target, value, span } => {
                // The target's subscripts are known at compile time (no element chosen at run time).
                self.selected_paths(&target.name, &target.subscripts, target.span, &names, scope)?;
                let t = self.reference_value(&target.name, &target.subscripts, target.span, &names, scope)?;
                let v = self.value(value, &names, scope)?;
                if t.shape != v.shape {
                    return Err(err(format!("`{target}` has size {} and its value {}", super::arrays::shown(&t.shape), super::arrays::shown(&v.shape)), *span));
                }
                let reached = run.reached(guard);
                for (x, e) in t.elements.iter().zip(&v.elements) {
                    let Expr::Var(i) = *x else {
                        return Err(err(format!("`{target}` is a constant and cannot be assigned"), target.span));
                    };
                    let var = &self.variables[i];
                    if var.is_parameter() || var.causality == crate::flat::Causality::Input || var.derivative_of.is_some() {
                        return Err(err(format!("`{}` is a parameter, constant or input and cannot be assigned in an algorithm", var.name), target.span));
                    }
                    if var.variability == Variability::Continuous && self.variables.iter().any(|w| w.derivative_of == Some(i)) {
                        return Err(err(format!("`{}` is a state and cannot be assigned in an algorithm (a state changes by reinit)", var.name), target.span));
                    }
                    let new = run.now(e);
                    let old = run.now(&Expr::Var(i));
                    run.current.insert(i, Expr::if_then_else(reached.clone(), new, old));
                }
            }
            ast::Statement::Assert { call, span } => {
                let outer = self.if_branches;
                self.if_branches += usize::from(guard.constant().is_none() || !run.active.is_empty());
                let assertion = self.assertion(call, prefix, scope, *span);
                self.if_branches = outer;
                let mut assertion = assertion?;
                let reached = run.reached(guard);
                let condition = run.now(&assertion.condition);
                assertion.condition = match reached.constant() {
                    Some(x) if x != 0.0 => condition,
                    _ => Expr::Or(Box::new(not(reached)), Box::new(condition)),
                };
                run.assertions.push(assertion);
            }
            ast::Statement::If { branches, otherwise, .. } => {
                let mut earlier = Expr::Const(0.0);
                for (c, body) in branches {
                    let (c_expr, c_ty) = self.typed(c, &names, scope)?;
                    c_ty.boolean("the condition of an if-statement", c.span)?;
                    let c_now = run.now(&c_expr);
                    let taken = and(guard.clone(), and(c_now.clone(), not(earlier.clone())));
                    self.statements(body, &taken, prefix, scope, run)?;
                    earlier = match earlier.constant() {
                        Some(0.0) => c_now,
                        _ => Expr::Or(Box::new(earlier), Box::new(c_now)),
                    };
                }
                let taken = and(guard.clone(), not(earlier));
                self.statements(otherwise, &taken, prefix, scope, run)?;
            }
            ast::Statement::For { indices, body, .. } => {
                run.active.push(Expr::Const(1.0));
                let result = self.for_statement(indices, body, guard, prefix, scope, run);
                run.active.pop();
                result?;
            }
            ast::Statement::While { condition, body, span } => {
                run.active.push(Expr::Const(1.0));
                for round in 0.. {
                    if round == MAX_WHILE_ROUNDS {
                        return Err(err(format!("this while-loop runs more than {MAX_WHILE_ROUNDS} times at compile time"), *span));
                    }
                    let (c_expr, c_ty) = self.typed(condition, &names, scope)?;
                    c_ty.boolean("the condition of a while-loop", condition.span)?;
                    let go = and(run.reached(guard), run.now(&c_expr));
                    match go.constant() {
                        Some(0.0) => break,
                        Some(_) => self.statements(body, guard, prefix, scope, run)?,
                        None => return Err(Diagnostic::unsupported("a while-loop in a model's algorithm whose condition is not known at compile time", condition.span)),
                    }
                }
                run.active.pop();
            }
            ast::Statement::Break { span } => {
                let reached = run.reached(guard);
                let Some(active) = run.active.last_mut() else {
                    return Err(err("break is for loops only", *span));
                };
                *active = and(active.clone(), not(reached));
            }
            ast::Statement::Return { span } => return Err(err("return is for functions only, not for a model's algorithm (Modelica specification, section 11.2.3)", *span)),
        }
        Ok(())
    }
}
