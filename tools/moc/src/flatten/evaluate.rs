//! Evaluating constant expressions that call the model's functions, when flattening: the
//! binding of a `constant` (Modelica specification, section 3.8.1) may call a function, whose
//! algorithm runs here on numbers — the same statements the generated code runs.

use crate::expr::Expr;
use crate::flat::{Function, Statement};

/// Statements a function may run on a constant before the evaluation gives up (a loop that
/// does not end).
const MAX_STATEMENTS: usize = 1_000_000;

/// The value of `e` when it has no variables (functions of `functions` evaluated), if finite.
pub(super) fn constant_value(e: &Expr, functions: &[Function]) -> Option<f64> {
    if !e.variables().is_empty() || e.has_time() {
        return None;
    }
    let budget = std::cell::Cell::new(MAX_STATEMENTS);
    let failed = std::cell::Cell::new(false);
    let call = |f: usize, args: &[f64]| match run(&functions[f], args, functions, &budget) {
        Some(v) => v,
        None => {
            failed.set(true);
            f64::NAN
        }
    };
    let value = e.eval(&|_| f64::NAN, 0.0, &call);
    (!failed.get() && value.is_finite()).then_some(value)
}


/// Runs function `f` on `args`: its output, or `None` when a statement cannot be run.
fn run(f: &Function, args: &[f64], functions: &[Function], budget: &std::cell::Cell<usize>) -> Option<f64> {
    let n = f.inputs.len();
    if args.len() != n {
        return None;
    }
    let mut locals = vec![0.0; n + 1 + f.locals.len()];
    locals[..n].copy_from_slice(args);
    let nested = |g: usize, a: &[f64]| run(&functions[g], a, functions, budget).unwrap_or(f64::NAN);
    for (i, e) in &f.defaults {
        let value = e.eval(&|k| locals[k], 0.0, &nested);
        locals[*i] = value;
    }
    match block(&f.body, &mut locals, functions, budget)? {
        Flow::Next | Flow::Return => {}
        Flow::Break => return None,
    }
    Some(locals[n])
}

enum Flow {
    Next,
    Break,
    Return,
}

fn block(body: &[Statement], locals: &mut Vec<f64>, functions: &[Function], budget: &std::cell::Cell<usize>) -> Option<Flow> {
    for s in body {
        let left = budget.get().checked_sub(1)?;
        budget.set(left);
        let eval = |e: &Expr, locals: &[f64]| e.eval(&|k| locals[k], 0.0, &|g, a| run(&functions[g], a, functions, budget).unwrap_or(f64::NAN));
        match s {
            Statement::Assign(i, e) => {
                let value = eval(e, locals);
                *locals.get_mut(*i)? = value;
            }
            Statement::If(branches, otherwise) => {
                let chosen = branches.iter().find(|(c, _)| eval(c, locals) != 0.0).map(|(_, b)| b).unwrap_or(otherwise);
                match block(chosen, locals, functions, budget)? {
                    Flow::Next => {}
                    other => return Some(other),
                }
            }
            Statement::For { index, from, step, to, body } => {
                let (from, step, to) = (eval(from, locals), eval(step, locals), eval(to, locals));
                if step == 0.0 || !from.is_finite() || !step.is_finite() || !to.is_finite() {
                    return None;
                }
                let mut k = 0.0;
                loop {
                    let value = from + k * step;
                    if (step > 0.0 && value > to) || (step < 0.0 && value < to) {
                        break;
                    }
                    *locals.get_mut(*index)? = value;
                    match block(body, locals, functions, budget)? {
                        Flow::Next => {}
                        Flow::Break => break,
                        Flow::Return => return Some(Flow::Return),
                    }
                    k += 1.0;
                }
            }
            Statement::While(c, body) => {
                while eval(c, locals) != 0.0 {
                    match block(body, locals, functions, budget)? {
                        Flow::Next => {}
                        Flow::Break => break,
                        Flow::Return => return Some(Flow::Return),
                    }
                    let left = budget.get().checked_sub(1)?;
                    budget.set(left);
                }
            }
            Statement::Return => return Some(Flow::Return),
            Statement::Break => return Some(Flow::Break),
        }
    }
    Some(Flow::Next)
}
