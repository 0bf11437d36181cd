//! The discrete-time and hybrid part of flattening (Modelica specification, chapter 8.3.5 and
//! section 3.7.5): when-equations, `reinit`, `terminate`, the event operators `pre`, `edge`,
//! `change`, `initial`, `terminal`, `sample`, `noEvent` and `smooth`, the equations of
//! Integers and Booleans, and the relations that generate events.
//!
//! Everything becomes flat variables and assignments the later stages treat like any other
//! (see [`crate::flat::Role`]):
//!
//! - a relation `a > b` (also `>=`, `<`, `<=`) of continuous-time values in an equation, outside
//!   `noEvent` and `smooth`, is a hidden Boolean `relation(a > b)` computed by the assignment
//!   `relation := a > b` at events and held between them, with the event indicator `a − b`
//!   (where the indicator is exactly zero at an event the relation takes the value other than
//!   the one it had before the event: the host located the crossing on that point);
//! - each condition of a when-equation is a hidden Boolean `condition(c)` assigned the
//!   condition; the clause fires on its rising edge, `condition ∧ ¬pre(condition)` (or that of
//!   any element of a vector condition), and during the initialization only if the condition
//!   uses `initial()` (section 8.6);
//! - `v = e` in a when-equation with branches `c₁ … cₙ` is `v := if fire₁ then e₁ elseif …
//!   else pre(v)`, so that `v` keeps its value unless a branch fires;
//! - `pre(v)` is a hidden variable the event iteration sets to the left limit of `v`, `edge(b)`
//!   is `b ∧ ¬pre(b)`, `change(v)` is `v ≠ pre(v)`; `sample` and `initial()` are hidden
//!   Booleans the event iteration sets.

use std::collections::BTreeSet;

use super::{err, origin, Flattener, Names, Scoped, Ty};
use crate::expr::{Expr, Relation};
use crate::flat::{Equation, Indicator, Reinit, Role, Sample, Termination, Type, Variability, Variable};
use crate::syntax::ast::{self, ExprKind};
use crate::syntax::Diagnostic;

/// Whether an expression depends on time, directly or through a variable that is not a
/// parameter or changes only at events.
fn continuous_time(e: &Expr, variables: &[Variable]) -> bool {
    matches!(e, Expr::Time) || matches!(e, Expr::Var(i) if !variables[*i].is_parameter() && !variables[*i].is_discrete()) || e.children().iter().any(|c| continuous_time(c, variables))
}

impl<'a> Flattener<'a> {
    fn hidden_variable(&mut self, name: String, ty: Type, role: Role, span: ast::Span) -> usize {
        self.variables.push(Variable::hidden(name, ty, role, origin(span)));
        self.variables.len() - 1
    }

    /// The hidden variable `pre(v)`, made once per variable.
    pub(super) fn pre_of(&mut self, v: usize, span: ast::Span) -> usize {
        if let Some(&p) = self.pre_variables.get(&v) {
            return p;
        }
        let (name, ty) = (format!("pre({})", self.variables[v].name), self.variables[v].ty);
        let p = self.hidden_variable(name, ty, Role::Pre(v), span);
        self.pre_variables.insert(v, p);
        p
    }

    fn initial_variable(&mut self, span: ast::Span) -> usize {
        match self.initial_variable {
            Some(i) => i,
            None => {
                let i = self.hidden_variable("initial()".into(), Type::Boolean, Role::Initial, span);
                self.initial_variable = Some(i);
                i
            }
        }
    }

    /// Runs `body` with relations generating events (`on`) or not, as `noEvent` asks.
    pub(super) fn with_events<T>(&mut self, on: bool, body: impl FnOnce(&mut Self) -> T) -> T {
        let saved = std::mem::replace(&mut self.event_relations, on);
        let result = body(self);
        self.event_relations = saved;
        result
    }

    /// The relation `a r b` as written, or, where relations generate events and it compares
    /// continuous-time numbers, its hidden relation variable.
    pub(super) fn relation(&mut self, r: Relation, a: Expr, b: Expr, span: ast::Span) -> Expr {
        let z = match r {
            Relation::Greater | Relation::GreaterEqual => Expr::sub(a.clone(), b.clone()),
            Relation::Less | Relation::LessEqual => Expr::sub(b.clone(), a.clone()),
            Relation::Equal | Relation::NotEqual => return Expr::Compare(r, Box::new(a), Box::new(b)),
        };
        if !self.event_relations || !(continuous_time(&a, &self.variables) || continuous_time(&b, &self.variables)) {
            return Expr::Compare(r, Box::new(a), Box::new(b));
        }
        if let Some(&(.., k)) = self.relations.iter().find(|(r2, a2, b2, _)| *r2 == r && *a2 == a && *b2 == b) {
            return Expr::Var(k);
        }
        let compare = Expr::Compare(r, Box::new(a.clone()), Box::new(b.clone()));
        let name = format!("relation{}", self.show(&compare));
        let left = self.hidden_variable(format!("left limit of {name}"), Type::Boolean, Role::Relation, span);
        let k = self.hidden_variable(name, Type::Boolean, Role::Relation, span);
        self.variables[left].role = Role::LeftLimit(k);
        self.event_equations.push(Equation::assignment(k, compare, origin(span)));
        self.indicators.push(Indicator { relation: k, left, z });
        self.relations.push((r, a, b, k));
        Expr::Var(k)
    }

    fn show(&self, e: &Expr) -> String {
        let names = |i: usize| self.variables[i].name.clone();
        let functions = |i: usize| self.functions[i].name.clone();
        crate::expr::Display { expr: e, names: &names, functions: &functions }.to_string()
    }

    /// The event operators and `noEvent`/`smooth`; `None` for any other function.
    pub(super) fn event_operator(&mut self, e: &'a ast::Expr, fname: &str, args: &'a [ast::Expr], names: &Names, scope: &Scoped<'a>) -> Option<Result<(Expr, Ty), Diagnostic>> {
        let in_function = matches!(names, Names::Function(_));
        let operator = matches!(fname, "pre" | "edge" | "change" | "initial" | "terminal" | "sample");
        if operator && in_function {
            return Some(Err(err(format!("{fname}() cannot be used in a function (Modelica specification, section 12.2)"), e.span)));
        }
        let variable = |this: &mut Self, what: &str| -> Result<usize, Diagnostic> {
            let [arg] = args else { return Err(err(format!("{what}() takes one argument"), e.span)) };
            match this.typed(arg, names, scope)?.0 {
                Expr::Var(i) => Ok(i),
                _ => Err(err(format!("the argument of {what}() must be a variable (Modelica specification, section 3.7.5)"), arg.span)),
            }
        };
        Some(match fname {
            "noEvent" => {
                let [arg] = args else { return Some(Err(err("noEvent() takes one argument", e.span))) };
                self.with_events(false, |this| this.typed(arg, names, scope))
            }
            "smooth" => {
                let [_, arg] = args else { return Some(Err(err("smooth() takes two arguments", e.span))) };
                self.with_events(false, |this| this.typed(arg, names, scope))
            }
            "pre" => variable(self, "pre").map(|v| {
                let ty = Ty::of(self.variables[v].ty);
                if self.variables[v].is_parameter() {
                    (Expr::Var(v), ty)
                } else {
                    if !self.in_when_body {
                        self.continuous_pre.push((v, e.span));
                    }
                    (Expr::Var(self.pre_of(v, e.span)), ty)
                }
            }),
            "edge" => variable(self, "edge").and_then(|b| {
                if self.variables[b].ty != Type::Boolean {
                    return Err(err(format!("edge() takes a Boolean, not the {:?} `{}`", self.variables[b].ty, self.variables[b].name), e.span));
                }
                let p = self.pre_of(b, e.span);
                Ok((Expr::And(Box::new(Expr::Var(b)), Box::new(Expr::Not(Box::new(Expr::Var(p))))), Ty::Boolean))
            }),
            "change" => variable(self, "change").map(|v| {
                let p = self.pre_of(v, e.span);
                (Expr::Compare(Relation::NotEqual, Box::new(Expr::Var(v)), Box::new(Expr::Var(p))), Ty::Boolean)
            }),
            "initial" | "terminal" if !args.is_empty() => Err(err(format!("{fname}() takes no arguments"), e.span)),
            "initial" => Ok((Expr::Var(self.initial_variable(e.span)), Ty::Boolean)),
            // The FMU ends by fmi2Terminate, after which nothing is evaluated.
            "terminal" => Ok((Expr::Const(0.0), Ty::Boolean)),
            "sample" => self.sample(e, args, names, scope),
            _ => return None,
        })
    }

    /// `sample(start, interval)`: two parameter expressions, the interval positive.
    fn sample(&mut self, e: &'a ast::Expr, args: &'a [ast::Expr], names: &Names, scope: &Scoped<'a>) -> Result<(Expr, Ty), Diagnostic> {
        let [start, interval] = args else { return Err(err("sample() takes two arguments: sample(start, interval)", e.span)) };
        let mut values = Vec::new();
        for a in [start, interval] {
            let (x, t) = self.with_events(false, |this| this.typed(a, names, scope))?;
            t.numeric("an argument of sample()", a.span)?;
            if x.variables().iter().any(|&i| !self.variables[i].is_parameter()) || x.has_time() {
                return Err(err("the start and interval of sample() must be parameter expressions (Modelica specification, section 3.7.5)", a.span));
            }
            values.push(x);
        }
        if values[1].constant().is_some_and(|i| i.is_nan() || i <= 0.0) {
            return Err(err(format!("the interval of sample() must be positive, not {}", self.show(&values[1])), interval.span));
        }
        let text = format!("sample({}, {})", self.show(&values[0]), self.show(&values[1]));
        let active = self.hidden_variable(text.clone(), Type::Boolean, Role::Sample, e.span);
        let count = self.hidden_variable(format!("count of {text}"), Type::Real, Role::SampleCount, e.span);
        let interval = values.pop().expect("two values");
        let start = values.pop().expect("two values");
        self.samples.push(Sample { active, count, start, interval });
        Ok((Expr::Var(active), Ty::Boolean))
    }

    /// Whether the equations may compute variable `i`.
    fn computable(&self, i: usize) -> bool {
        let v = &self.variables[i];
        !v.is_parameter() && v.causality != crate::flat::Causality::Input && !v.is_hidden() && v.derivative_of.is_none()
    }

    /// `lhs = rhs` outside when-equations: a residual of numbers, or for Integers and Booleans
    /// an assignment to the variable alone on one side.
    pub(super) fn simple_equation(&self, (l, lt): (Expr, Ty), (r, rt): (Expr, Ty), span: ast::Span) -> Result<Equation, Diagnostic> {
        let ty = lt.unite(rt).ok_or_else(|| {
            err(format!("the two sides of the equation are {} and {} (Modelica specification, section 8.3.1: both sides of one type)", lt.described(), rt.described()), span)
        })?;
        if !matches!(ty, Ty::Integer | Ty::Boolean | Ty::Enumeration(_)) {
            // Modelica converts an Integer to Real, never back (section 10.6.13).
            for (side, other) in [(&l, rt), (&r, lt)] {
                if let (Expr::Var(i), Ty::Real) = (side, other) {
                    if self.variables[*i].ty == Type::Integer && self.computable(*i) {
                        return Err(err(format!("the Integer `{}` cannot be computed from a Real (Modelica converts an Integer to Real, never a Real to Integer: use integer() or round the value)", self.variables[*i].name), span));
                    }
                }
            }
            return Ok(Equation::residual(Expr::sub(l, r), origin(span)));
        }
        let (v, value) = match (&l, &r) {
            (Expr::Var(i), _) if self.computable(*i) => (*i, r),
            (_, Expr::Var(i)) if self.computable(*i) => (*i, l),
            _ => return Err(err(
                format!("an equation of {} values must have the variable it computes alone on one side (moc solves equations of Integers and Booleans only for such a variable)", ty.name()),
                span,
            )),
        };
        self.discrete_time(&value, v, span)?;
        Ok(Equation::assignment(v, value, origin(span)))
    }

    /// An Integer or Boolean `v` outside when-equations changes at events only, so its value
    /// must be a discrete-time expression (section 3.8.3): continuous-time values enter it only
    /// through relations, which generate events.
    fn discrete_time(&self, value: &Expr, v: usize, span: ast::Span) -> Result<(), Diagnostic> {
        use crate::expr::Builtin;
        fn find<'e>(e: &'e Expr, variables: &[Variable]) -> Option<&'e Expr> {
            match e {
                Expr::Call(Builtin::Floor | Builtin::Ceil | Builtin::Div | Builtin::Mod | Builtin::Rem, _) | Expr::Function(..) | Expr::Compare(..)
                    if continuous_time(e, variables) =>
                {
                    Some(e)
                }
                Expr::Time => Some(e),
                Expr::Var(i) if !variables[*i].is_parameter() && !variables[*i].is_discrete() => Some(e),
                other => other.children().into_iter().find_map(|c| find(c, variables)),
            }
        }
        let Some(culprit) = find(value, &self.variables) else { return Ok(()) };
        let name = &self.variables[v].name;
        let (ty, text) = (format!("{:?}", self.variables[v].ty), self.show(culprit));
        Err(match culprit {
            Expr::Call(..) => Diagnostic::unsupported(&format!("events of integer(), floor(), ceil(), div(), mod() and rem() of continuous-time arguments (`{text}` computing the {ty} `{name}`)"), span),
            _ => err(format!("the {ty} `{name}` changes only at events, but `{text}` is a continuous-time expression (Modelica specification, section 3.8.3); relations outside noEvent() generate events"), span),
        })
    }

    /// A when-equation: its conditions, assignments, `reinit` and `terminate` (section 8.3.5).
    pub(super) fn when_equation(&mut self, branches: &'a [(ast::Expr, Vec<ast::Equation>)], span: ast::Span, prefix: &str, scope: &Scoped<'a>, out: &mut Vec<Equation>) -> Result<(), Diagnostic> {
        let initial = self.initial_variable(span);
        let mut fires: Vec<Expr> = Vec::new();
        let mut assigned: Vec<Vec<(usize, Expr, ast::Span)>> = Vec::new();
        for (condition, body) in branches {
            let elements: Vec<&'a ast::Expr> = match &condition.kind {
                ExprKind::Array(items) => items.iter().collect(),
                _ => vec![condition],
            };
            let mut fire: Option<Expr> = None;
            for c in elements {
                let (x, t) = self.with_events(true, |this| this.typed_expression(c, prefix, scope))?;
                t.boolean("the condition of a when-equation", c.span)?;
                let name = format!("condition({})", self.show(&x));
                let k = self.hidden_variable(name, Type::Boolean, Role::Condition, c.span);
                self.event_equations.push(Equation::assignment(k, x.clone(), origin(c.span)));
                let p = self.pre_of(k, c.span);
                let mut edge = Expr::And(Box::new(Expr::Var(k)), Box::new(Expr::Not(Box::new(Expr::Var(p)))));
                if !x.contains(initial) {
                    edge = Expr::And(Box::new(edge), Box::new(Expr::Not(Box::new(Expr::Var(initial)))));
                }
                fire = Some(match fire {
                    None => edge,
                    Some(f) => Expr::Or(Box::new(f), Box::new(edge)),
                });
            }
            let fire = fire.ok_or_else(|| err("a when-equation needs a condition", condition.span))?;
            // This branch fires and no earlier one does (elsewhen).
            let exclusive = fires.iter().fold(fire.clone(), |acc, f| Expr::And(Box::new(acc), Box::new(Expr::Not(Box::new(f.clone())))));
            let mut list = Vec::new();
            self.in_when_body = true;
            let done: Result<(), Diagnostic> = body.iter().try_for_each(|eq| self.when_body(eq, &exclusive, prefix, scope, &mut list));
            self.in_when_body = false;
            done?;
            fires.push(fire);
            assigned.push(list);
        }
        // Every branch assigns the same variables (section 8.3.5.2).
        let sets: Vec<BTreeSet<usize>> = assigned.iter().map(|l| l.iter().map(|(v, ..)| *v).collect()).collect();
        for (k, list) in assigned.iter().enumerate() {
            if sets[k].len() != list.len() {
                let twice = list.iter().enumerate().find(|(j, (v, ..))| list[..*j].iter().any(|(w, ..)| w == v)).expect("a duplicate").1;
                return Err(err(format!("`{}` is assigned twice in one branch of the when-equation", self.variables[twice.0].name), twice.2));
            }
            if sets[k] != sets[0] {
                return Err(err("every branch of a when-equation must assign the same variables (Modelica specification, section 8.3.5.2)", branches[k].0.span));
            }
        }
        let Some(first) = assigned.first() else { return Ok(()) };
        for (v, _, at) in first.clone() {
            if !self.when_assigned.insert(v) {
                return Err(err(format!("`{}` is assigned in two when-equations: a variable has one defining equation (Modelica specification, section 8.3.5.1)", self.variables[v].name), at));
            }
            let p = self.pre_of(v, at);
            let mut value = Expr::Var(p);
            for (k, list) in assigned.iter().enumerate().rev() {
                let e = list.iter().find(|(w, ..)| *w == v).expect("the same variables in every branch").1.clone();
                value = Expr::if_then_else(fires[k].clone(), e, value);
            }
            if self.variables[v].ty == Type::Real {
                self.variables[v].variability = Variability::Discrete;
            }
            let mut equation = Equation::assignment(v, value, origin(span));
            equation.in_when = true;
            out.push(equation);
        }
        Ok(())
    }

    /// One equation inside a when-clause that fires when `fire` is true.
    fn when_body(&mut self, eq: &'a ast::Equation, fire: &Expr, prefix: &str, scope: &Scoped<'a>, list: &mut Vec<(usize, Expr, ast::Span)>) -> Result<(), Diagnostic> {
        match eq {
            ast::Equation::Simple { lhs, rhs, span, .. } => {
                let ExprKind::Ref(name) = &lhs.kind else {
                    return Err(err("the left side of an equation in a when-equation must be a variable, which the equation assigns (Modelica specification, section 8.3.5.1)", lhs.span));
                };
                let Expr::Var(v) = self.reference(name, &Names::Instance(prefix))? else {
                    return Err(err(format!("`{name}` is a constant and cannot be assigned"), lhs.span));
                };
                if name.parts.len() > 1 {
                    let kind = self.component_kind(scope, &name.parts[0].text, 0);
                    if matches!(kind, Some(ast::ClassKind::Model | ast::ClassKind::Block)) {
                        return Err(err(format!("`{name}` is a variable of the {} component `{}`: a when-equation assigns the variables of its own class, a model or block computes its own (Modelica specification, sections 4.7 and 8.3.5.1)", kind.map_or("", |k| k.keyword()), name.parts[0].text), lhs.span));
                    }
                }
                if !self.computable(v) {
                    return Err(err(format!("`{name}` cannot be assigned in a when-equation: it is a parameter, an input or a state (a state changes by reinit)"), lhs.span));
                }
                let (value, t) = self.typed_expression(rhs, prefix, scope)?;
                let declared = self.variables[v].ty;
                let fits = matches!((declared, t), (_, Ty::Any) | (Type::Real, Ty::Real | Ty::Integer) | (Type::Integer, Ty::Integer) | (Type::Boolean, Ty::Boolean));
                if !fits {
                    return Err(err(format!("the {} `{name}` cannot be assigned a {}", Ty::of(declared).name(), t.name()), rhs.span));
                }
                list.push((v, value, *span));
            }
            ast::Equation::Reinit { call, span } => {
                let ExprKind::Call { args, .. } = &call.kind else { unreachable!("the parser makes a reinit equation of a call") };
                let [state, value] = args.as_slice() else { return Err(err("reinit() takes two arguments: reinit(state, value)", *span)) };
                let ExprKind::Ref(name) = &state.kind else { return Err(err("the first argument of reinit() must be a state", state.span)) };
                let Expr::Var(x) = self.reference(name, &Names::Instance(prefix))? else { return Err(err("the first argument of reinit() must be a state", state.span)) };
                let (value, t) = self.typed_expression(value, prefix, scope)?;
                t.numeric("the value of reinit()", *span)?;
                self.reinits.push(Reinit { state: x, value, fire: fire.clone(), origin: origin(*span) });
            }
            ast::Equation::Terminate { call, span } => {
                let ExprKind::Call { args, .. } = &call.kind else { unreachable!("the parser makes a terminate equation of a call") };
                let [message] = args.as_slice() else { return Err(err("terminate() takes one argument, the message", *span)) };
                let ExprKind::String(text) = &message.kind else { return Err(Diagnostic::unsupported("a terminate message that is not a string literal", message.span)) };
                self.terminations.push(Termination { fire: fire.clone(), message: text.clone(), origin: origin(*span) });
            }
            ast::Equation::When { span, .. } => return Err(err("a when-equation cannot contain another (Modelica specification, section 8.3.5)", *span)),
            ast::Equation::Assert { span, .. } => return Err(Diagnostic::unsupported("assert inside a when-equation", *span)),
            ast::Equation::If { span, .. } => return Err(Diagnostic::unsupported("an if-equation inside a when-equation", *span)),
            ast::Equation::Connect { span, .. } => return Err(err("connect() cannot be used in a when-equation (Modelica specification, section 8.3.5)", *span)),
            ast::Equation::For { span, .. } => return Err(Diagnostic::unsupported("a for-equation inside a when-equation", *span)),
        }
        Ok(())
    }
}

/// `pre(v)` of a continuous-time `v` outside a when-equation (section 3.7.5): an error once the
/// variables' variabilities are known.
pub(super) fn check_pre(variables: &[Variable], uses: &[(usize, ast::Span)]) -> Result<(), Diagnostic> {
    for &(v, span) in uses {
        if variables[v].ty == Type::Real && variables[v].variability == Variability::Continuous {
            return Err(err(format!("pre({}): `{}` is a continuous-time variable, whose pre() can be used inside a when-equation only (Modelica specification, section 3.7.5)", variables[v].name, variables[v].name), span));
        }
    }
    Ok(())
}

