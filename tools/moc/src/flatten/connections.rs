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
//! Every connector is an inside element once, of the class its component is in (a connector of
//! the compiled class itself: of nothing); one that no `connect` joins as such forms a set of its
//! own, and its flow variables are zero (section 9.2). Constants and parameters of connectors
//! are not connected but must agree; a set has at most one signal source; a connector has as
//! many flow as potential variables.

use std::collections::HashMap;

use super::arrays::shown;
use super::{err, origin, Flattener, Names, Scoped, Ty};
use crate::expr::Expr;
use crate::flat::Equation;
use crate::syntax::ast::{self, Name};
use crate::syntax::Diagnostic;

/// One element of a connection set: a connector instance and whether it is inside.
pub(super) type Element = (String, bool);

impl<'a> Flattener<'a> {
    /// The scalar variables of the connector instance `path`, by their names relative to it
    /// (`""` for a connector that is one scalar, such as `RealInput u`), sorted.
    pub(super) fn connector_variables(&self, path: &str) -> Vec<(String, usize)> {
        if let Some(&i) = self.index.get(path) {
            return vec![(String::new(), i)];
        }
        let inner = format!("{path}.");
        let mut out: Vec<(String, usize)> = self.index.iter().filter_map(|(name, &i)| name.strip_prefix(&inner).map(|r| (r.to_owned(), i))).collect();
        out.sort();
        out
    }

    /// A component of a connector class, `name`: registered, and checked (section 9.3).
    pub(super) fn connector_component(&mut self, decl: &ast::ComponentDecl, name: &str) -> Result<(), Diagnostic> {
        if let Some(v) = decl.prefixes.variability.filter(|v| matches!(v, ast::Variability::Constant | ast::Variability::Parameter)) {
            let word = if v == ast::Variability::Constant { "constant" } else { "parameter" };
            return Err(err(format!("the connector `{}` is declared {word}: a connector component cannot be (Modelica specification, section 9.3)", decl.name.text), decl.name.span));
        }
        self.connectors.insert(name.to_owned());
        Ok(())
    }

    /// A connector with flow variables has as many potentials (section 9.3.1), counted without
    /// parameters, constants and causal variables.
    fn balanced(&self, path: &str, name: &Name) -> Result<(), Diagnostic> {
        let vars = self.connector_variables(path);
        let flows = vars.iter().filter(|(_, i)| self.flow_variables.contains(i)).count();
        let potentials = vars.iter().filter(|(_, i)| !self.flow_variables.contains(i) && !self.variables[*i].is_parameter() && !self.declared_causality.contains_key(i)).count();
        if flows > 0 && flows != potentials {
            return Err(err(format!("`{name}` has {potentials} potential and {flows} flow variables: a connector with flow variables has as many potential ones (Modelica specification, section 9.3.1)"), name.span));
        }
        Ok(())
    }

    /// Whether the first part of `name` (seen from `prefix`) is a connector: the element is
    /// outside; else it is a connector of a component, inside. More than one component before
    /// the connector is not a form `connect` takes (section 9.1).
    fn inside(&self, name: &Name, prefix: &str) -> Result<bool, Diagnostic> {
        let part = |k: usize| format!("{prefix}{}", name.parts[..k].iter().map(|p| p.text.as_str()).collect::<Vec<_>>().join("."));
        if self.connectors.contains(&part(1)) {
            return Ok(false);
        }
        if name.parts.len() >= 2 && self.connectors.contains(&part(2)) {
            return Ok(true);
        }
        Err(err(format!("connect() takes a connector `c` or a connector of a component `m.c`, not `{name}` (Modelica specification, section 9.1)"), name.span))
    }

    /// `connect(a, b)` of references that may have subscripts or be arrays of connectors: one
    /// connection per pair of the connectors they select (section 9.1).
    pub(super) fn connect_references(&mut self, a: &'a ast::ComponentRef, b: &'a ast::ComponentRef, span: ast::Span, prefix: &str, scope: &Scoped<'a>) -> Result<(), Diagnostic> {
        // A connection to a conditional component that is not there is not there either
        // (section 4.4.5).
        for r in [a, b] {
            if (1..=r.name.parts.len()).any(|k| self.removed.contains(&format!("{prefix}{}", r.name.parts[..k].iter().map(|p| p.text.as_str()).collect::<Vec<_>>().join(".")))) {
                return Ok(());
            }
        }
        let names = Names::Instance(prefix);
        // Expandable connectors: two are joined once all their elements are known; an element
        // that a connection names is added (expandable.rs).
        let (fa, fb) = (format!("{prefix}{}", a.name), format!("{prefix}{}", b.name));
        match (self.expandables.contains(&fa), self.expandables.contains(&fb)) {
            (true, true) => {
                if !self.joined.contains(&(fa.clone(), fb.clone())) {
                    self.expandable_links.push((fa, fb, span));
                }
                return Ok(());
            }
            (true, false) | (false, true) => {
                return Err(err(format!("connect({a}, {b}) joins an expandable connector to one that is not: an expandable connector is connected to another, or its element to a connector (Modelica specification, section 9.1.3)"), span));
            }
            (false, false) => {}
        }
        self.augment_from(a, b, span, prefix, scope)?;
        let (pa, sa) = self.selected_paths(&a.name, &a.subscripts, a.span, &names, scope)?;
        let (pb, sb) = self.selected_paths(&b.name, &b.subscripts, b.span, &names, scope)?;
        if sa != sb {
            return Err(err(format!("connect({a}, {b}) joins arrays of connectors of different sizes, {} and {} (Modelica specification, section 9.3)", shown(&sa), shown(&sb)), span));
        }
        // Each selected connector as a name relative to the instance (`m[2].flange`).
        let relative = |path: &str, r: &ast::ComponentRef| Name {
            parts: path[prefix.len()..].split('.').map(|p| ast::Ident { text: p.to_owned(), span: r.span }).collect(),
            span: r.span,
        };
        for (x, y) in pa.iter().zip(&pb) {
            self.connect(&relative(x, a), &relative(y, b), span, prefix)?;
        }
        Ok(())
    }

    /// The element of an expandable connector that `connect(a, b)` names, added if it is not
    /// there yet (expandable.rs).
    pub(super) fn augment_from(&mut self, a: &'a ast::ComponentRef, b: &'a ast::ComponentRef, span: ast::Span, prefix: &str, scope: &Scoped<'a>) -> Result<(), Diagnostic> {
        let names = Names::Instance(prefix);
        for (this, other) in [(a, b), (b, a)] {
            let full = format!("{prefix}{}", this.name);
            if self.expandable_of(&full).is_none() || self.connectors.contains(&full) || self.index.contains_key(&full) {
                continue;
            }
            let (po, so) = self.selected_paths(&other.name, &other.subscripts, other.span, &names, scope)?;
            if this.has_subscripts() {
                // `bus.x[2]`: the element is an array with (at least) that element.
                let last = this.subscripts.len() - 1;
                if this.subscripts[..last].iter().any(|s| !s.is_empty()) || !so.is_empty() {
                    return Err(Diagnostic::unsupported("an element of an expandable connector added with subscripts other than constant indices of its last part", this.span));
                }
                let mut indices = Vec::new();
                for s in &this.subscripts[last] {
                    let ast::Subscript::Expr(e) = s else {
                        return Err(Diagnostic::unsupported("an element of an expandable connector added with `:`", this.span));
                    };
                    let (i, t) = self.compile_time_number(e, &names, scope)?;
                    if t != Ty::Integer || i < 1.0 {
                        return Err(err(format!("a subscript of an expandable connector's element is a positive Integer, not {i}"), e.span));
                    }
                    indices.push(i as usize);
                }
                let element = format!("{full}[{}]", indices.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(","));
                self.augment(&element, &po[0], span)?;
                let dims = match self.arrays.get(&full) {
                    Some(d) if d.len() == indices.len() => d.iter().zip(&indices).map(|(a, b)| *a.max(b)).collect(),
                    _ => indices,
                };
                self.arrays.insert(full, dims);
                continue;
            }
            if so.is_empty() {
                self.augment(&full, &po[0], span)?;
            } else {
                for (suffix, p) in super::arrays::element_suffixes(&so).into_iter().zip(&po) {
                    self.augment(&format!("{full}{suffix}"), p, span)?;
                }
                self.arrays.insert(full.clone(), so);
            }
            // An element added only from inputs has no value (section 9.1.3): checked once all
            // connections are known.
            if po.iter().all(|p| self.connector_variables(p).iter().all(|(_, i)| self.declared_causality.get(i) == Some(&ast::Causality::Input))) && other.name.parts.len() > 1 {
                self.needs_source.push((full.clone(), span));
            }
        }
        Ok(())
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
        let (inside_a, inside_b) = (self.inside(a, prefix)?, self.inside(b, prefix)?);
        self.balanced(&paths[0], a)?;
        self.balanced(&paths[1], b)?;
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
            if x.is_parameter() || y.is_parameter() {
                // Constants and parameters are not connected, but must agree (section 9.3).
                let (p, q) = (self.parameter_value(&Expr::Var(*i)), self.parameter_value(&Expr::Var(*j)));
                if x.variability != y.variability || p.is_none() || p != q {
                    return Err(err(format!("connect({a}, {b}): `{}` and `{}` are constants or parameters that differ (in variability or value) (Modelica specification, section 9.3)", shown(r, a), shown(r, b)), span));
                }
                continue;
            }
            let (ci, cj) = (self.declared_causality.get(i), self.declared_causality.get(j));
            // An element of an expandable connector takes the causality of what it connects.
            if ci.is_some() != cj.is_some() && !self.augmented.contains(i) && !self.augmented.contains(j) {
                let (causal, other) = if ci.is_some() { (shown(r, a), shown(r, b)) } else { (shown(r, b), shown(r, a)) };
                return Err(err(format!("connect({a}, {b}): `{causal}` is an input or output and `{other}` is neither (Modelica specification, section 9.3)"), span));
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
        self.connections.push(((pa, inside_a), (pb, inside_b), span));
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
        // Every connector is balanced, connected or not.
        let mut outer: Vec<&String> = self.connectors.iter().filter(|p| !self.connectors.iter().any(|q| p.starts_with(&format!("{q}.")))).collect();
        outer.sort();
        for path in outer {
            let at = self.connector_variables(path).first().map(|&(_, i)| self.variables[i].origin).unwrap_or_default();
            let name = Name { parts: vec![ast::Ident { text: path.clone(), span: super::span_of(at) }], span: super::span_of(at) };
            self.balanced(path, &name)?;
        }
        let mut out = Vec::new();
        for set in &sets {
            let span = first_span[set[0]];
            let members: Vec<(Vec<(String, usize)>, bool)> = set.iter().map(|&k| (self.connector_variables(&elements[k].0), elements[k].1)).collect();
            for (n, (relative, first)) in members[0].0.iter().enumerate() {
                if self.variables[*first].is_parameter() {
                    continue; // constants and parameters of connectors are not connected
                }
                // One signal source per set: an inside output or an outside input (section 9.3).
                let sources: Vec<usize> = members
                    .iter()
                    .map(|(vars, inside)| (vars[n].1, *inside))
                    .filter(|&(i, inside)| !self.augmented.contains(&i) && matches!((self.declared_causality.get(&i), inside), (Some(ast::Causality::Output), true) | (Some(ast::Causality::Input), false)))
                    .map(|(i, _)| i)
                    .collect();
                if sources.len() > 1 {
                    let names: Vec<&str> = sources.iter().map(|&i| self.variables[i].name.as_str()).collect();
                    return Err(err(format!("one connection set has {} signal sources, {}: a set has at most one (an inside output or an outside input) (Modelica specification, section 9.3)", sources.len(), names.join(" and ")), span));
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
            .filter(|p| !number.contains_key(&((*p).clone(), true)))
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
