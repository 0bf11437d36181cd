//! Connectors and `connect` (Modelica specification, chapter 9): the connection sets and the
//! equations they give.
//!
//! Each `connect(a, b)` joins two connector instances, each an *inside* element (a connector
//! of a component, `spring.flange_a`) or an *outside* one (a connector of the class the
//! equation is written in, `flange_a`), relative to that class. The elements joined directly or
//! through others form a connection set (union–find over the elements). Per set, for every
//! variable of the connectors (matched by name):
//!
//! - a potential variable is equal in all of them: `a.s = b.s`, `a.s = c.s`, …;
//! - a `flow` variable sums to zero, inside elements counted positive and outside ones
//!   negative: `a.f + b.f − c.f = 0`.
//!
//! A connector that no `connect` joins — one of a component as an inside element, one of the
//! compiled class as an outside element — forms a set of its own: its flow variables are zero
//! (section 9.2). Constants and parameters of connectors are not connected.

use std::collections::HashMap;

use super::{err, origin, Flattener, Ty};
use crate::expr::Expr;
use crate::flat::Equation;
use crate::syntax::ast::{self, Name};
use crate::syntax::Diagnostic;

/// One element of a connection set: a connector instance and whether it is inside.
type Element = (String, bool);

impl<'a> Flattener<'a> {
    /// The scalar variables of the connector instance `path`, by their names relative to it
    /// (`""` for a connector that is one scalar, such as `RealInput u`), sorted.
    fn connector_variables(&self, path: &str) -> Vec<(String, usize)> {
        if let Some(&i) = self.index.get(path) {
            return vec![(String::new(), i)];
        }
        let inner = format!("{path}.");
        let mut out: Vec<(String, usize)> = self.index.iter().filter_map(|(name, &i)| name.strip_prefix(&inner).map(|r| (r.to_owned(), i))).collect();
        out.sort();
        out
    }

    /// `connect(a, b)` written in an instance under `prefix`: checked, and kept for the sets.
    pub(super) fn connect(&mut self, a: &Name, b: &Name, span: ast::Span, prefix: &str) -> Result<(), Diagnostic> {
        let paths = [format!("{prefix}{a}"), format!("{prefix}{b}")];
        for (name, path) in [a, b].into_iter().zip(&paths) {
            if !self.connectors.contains(path) {
                let known = self.index.contains_key(path) || !self.connector_variables(path).is_empty();
                let why = if known { "is not a connector" } else { "is not a component" };
                return Err(err(format!("`{name}` {why}: connect() joins two connectors (Modelica specification, section 9.1)"), name.span));
            }
        }
        if paths[0] == paths[1] {
            return Err(err(format!("connect({a}, {b}) joins a connector to itself"), span));
        }
        let (va, vb) = (self.connector_variables(&paths[0]), self.connector_variables(&paths[1]));
        let shown = |r: &str, n: &Name| if r.is_empty() { n.to_string() } else { format!("{n}.{r}") };
        for (r, i) in &va {
            let Some((_, j)) = vb.iter().find(|(s, _)| s == r) else {
                return Err(err(format!("connect({a}, {b}): `{}` has no counterpart in `{b}`: connected connectors have the same variables (Modelica specification, section 9.3)", shown(r, a)), span));
            };
            let (x, y) = (&self.variables[*i], &self.variables[*j]);
            if x.ty != y.ty {
                return Err(err(format!("connect({a}, {b}): `{}` is a {:?} and `{}` a {:?} (Modelica specification, section 9.3)", shown(r, a), x.ty, shown(r, b), y.ty), span));
            }
            if self.flow_variables.contains(i) != self.flow_variables.contains(j) {
                let (flow, other) = if self.flow_variables.contains(i) { (shown(r, a), shown(r, b)) } else { (shown(r, b), shown(r, a)) };
                return Err(err(format!("connect({a}, {b}): `{flow}` is a flow variable and `{other}` is not (Modelica specification, section 9.3)"), span));
            }
        }
        if let Some((r, _)) = vb.iter().find(|(r, _)| !va.iter().any(|(s, _)| s == r)) {
            return Err(err(format!("connect({a}, {b}): `{}` has no counterpart in `{a}`: connected connectors have the same variables (Modelica specification, section 9.3)", shown(r, b)), span));
        }
        let [pa, pb] = paths;
        self.connections.push(((pa, a.parts.len() > 1), (pb, b.parts.len() > 1), span));
        Ok(())
    }

    /// The equations of all connection sets and of the unconnected inside connectors.
    pub(super) fn connection_equations(&mut self) -> Result<Vec<Equation>, Diagnostic> {
        // Union–find over the elements, in the order they first appear.
        let mut elements: Vec<Element> = Vec::new();
        let mut number: HashMap<Element, usize> = HashMap::new();
        let mut parent: Vec<usize> = Vec::new();
        fn root(parent: &mut [usize], mut k: usize) -> usize {
            while parent[k] != k {
                parent[k] = parent[parent[k]];
                k = parent[k];
            }
            k
        }
        let mut first_span: Vec<ast::Span> = Vec::new();
        for (a, b, span) in std::mem::take(&mut self.connections) {
            let mut id = |e: Element| {
                *number.entry(e.clone()).or_insert_with(|| {
                    elements.push(e);
                    parent.push(parent.len());
                    first_span.push(span);
                    parent.len() - 1
                })
            };
            let (i, j) = (id(a), id(b));
            let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
            if ri != rj {
                parent[rj] = ri;
            }
        }
        let mut sets: Vec<Vec<usize>> = Vec::new();
        let mut set_of: HashMap<usize, usize> = HashMap::new();
        for k in 0..elements.len() {
            let r = root(&mut parent, k);
            let s = *set_of.entry(r).or_insert_with(|| {
                sets.push(Vec::new());
                sets.len() - 1
            });
            sets[s].push(k);
        }
        let mut out = Vec::new();
        for set in &sets {
            let span = first_span[set[0]];
            let members: Vec<(Vec<(String, usize)>, bool)> = set.iter().map(|&k| (self.connector_variables(&elements[k].0), elements[k].1)).collect();
            for (n, (relative, first)) in members[0].0.iter().enumerate() {
                if self.variables[*first].is_parameter() {
                    continue; // constants and parameters of connectors are not connected
                }
                if self.flow_variables.contains(first) {
                    let sum = members.iter().fold(Expr::Const(0.0), |acc, (vars, inside)| {
                        let term = Expr::Var(vars[n].1);
                        if *inside { Expr::add(acc, term) } else { Expr::sub(acc, term) }
                    });
                    out.push(Equation::residual(sum, origin(span)));
                } else {
                    for (vars, _) in &members[1..] {
                        debug_assert_eq!(&vars[n].0, relative);
                        let ty = Ty::of(self.variables[*first].ty);
                        out.push(self.simple_equation((Expr::Var(*first), ty), (Expr::Var(vars[n].1), ty), span)?);
                    }
                }
            }
        }
        // Connectors that no connect joins (a component's as inside, the compiled class's own
        // as outside element): their flows are zero. A connector nested in another counts with
        // the outer one.
        let mut unconnected: Vec<&String> = self
            .connectors
            .iter()
            .filter(|p| !number.contains_key(&((*p).clone(), p.contains('.'))))
            .filter(|p| !self.connectors.iter().any(|q| p.starts_with(&format!("{q}."))))
            .collect();
        unconnected.sort();
        for path in unconnected {
            for (_, i) in self.connector_variables(path) {
                if self.flow_variables.contains(&i) {
                    out.push(Equation::residual(Expr::Var(i), self.variables[i].origin));
                }
            }
        }
        Ok(out)
    }
}
