//! Arrays (Modelica specification, chapter 10), flattened to scalars: every array variable is
//! its elements `x[1]`, `x[2]`, … (`A[1,2]` for a matrix, `m[2].s` for an array of
//! components), and every array expression is a [`Value`], its shape and its scalar elements
//! in row-major order. Nothing of an array is left for the later stages.
//!
//! - Dimensions of declarations and subscripts are evaluated at compile time (literals,
//!   constants, parameters with known values — such parameters become constants, since the
//!   model's structure depends on them), as are ranges and the indices of for-equations and
//!   comprehensions.
//! - Operators follow section 10.6: `+`, `-` of equal shapes; `*` of a scalar and an array,
//!   the scalar product of vectors, matrix–vector and matrix–matrix products; `/` of an array
//!   by a scalar; the element-wise `.+ .- .* ./ .^` of equal shapes or with a scalar; `and`,
//!   `or`, `not` element-wise. Built-in scalar functions apply element-wise to arrays.
//! - `{…}` and `[…; …]` construct arrays (section 10.4), `{e for i in r}` comprehensions; the
//!   reductions `sum`, `product`, `min`, `max` take an array or `e for i in r`; the built-ins
//!   `size`, `ndims`, `fill`, `zeros`, `ones`, `identity`, `linspace`, `transpose`, `cat`,
//!   `cross`, `scalar`, `vector`, `matrix`, `diagonal`, `outerProduct`, `skew` are evaluated here
//!   (section 10.3).

use super::{err, Flattener, Modifier, Names, Scoped, Ty};
use crate::expr::{Builtin, Expr};
use crate::syntax::ast::{self, BinaryOp, ExprKind, Name, Subscript};
use crate::syntax::Diagnostic;

/// Largest number of scalar elements one array may have: beyond this a model is not what
/// flattening to scalars is for.
pub(super) const MAX_ELEMENTS: usize = 100_000;

/// A flattened value: its shape (empty for a scalar) and its elements in row-major order.
#[derive(Debug, Clone)]
pub(super) struct Value {
    pub shape: Vec<usize>,
    pub elements: Vec<Expr>,
    pub ty: Ty,
}

/// Shows a shape as Modelica writes sizes, `[3, 2]`, or `a scalar`.
pub(super) fn shown(shape: &[usize]) -> String {
    if shape.is_empty() {
        return "a scalar".into();
    }
    format!("[{}]", shape.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", "))
}

/// The element names `[1]`, `[2]`, … (`[1,1]`, `[1,2]`, … for more dimensions) of an array of
/// `shape`, in row-major order.
pub(super) fn element_suffixes(shape: &[usize]) -> Vec<String> {
    let mut out = vec![String::new()];
    for &d in shape {
        out = out.iter().flat_map(|p| (1..=d).map(move |k| if p.is_empty() { k.to_string() } else { format!("{p},{k}") })).collect();
    }
    if shape.is_empty() {
        return out;
    }
    out.into_iter().map(|p| format!("[{p}]")).collect()
}

impl Value {
    pub fn scalar(e: Expr, ty: Ty) -> Value {
        Value { shape: Vec::new(), elements: vec![e], ty }
    }

    pub fn is_scalar(&self) -> bool {
        self.shape.is_empty()
    }

    /// The scalar this value is; an error at `span` for an array.
    pub fn into_scalar(mut self, span: ast::Span) -> Result<(Expr, Ty), Diagnostic> {
        if !self.is_scalar() {
            return Err(err(format!("this is an array of size {} where a scalar is expected", shown(&self.shape)), span));
        }
        Ok((self.elements.pop().expect("a scalar has one element"), self.ty))
    }

    /// The sub-array at index `k` (0-based) of the first dimension.
    fn row(&self, k: usize) -> Value {
        let n = self.elements.len() / self.shape[0].max(1);
        Value { shape: self.shape[1..].to_vec(), elements: self.elements[k * n..(k + 1) * n].to_vec(), ty: self.ty }
    }

    /// Stacks values of one shape along a new first dimension.
    fn stack(values: Vec<Value>, ty: Ty, inner: Vec<usize>) -> Value {
        let mut shape = vec![values.len()];
        shape.extend(inner);
        Value { shape, elements: values.into_iter().flat_map(|v| v.elements).collect(), ty }
    }

    /// The matrix `[rows, columns]` element `(i, j)`.
    fn at2(&self, i: usize, j: usize) -> &Expr {
        &self.elements[i * self.shape[1] + j]
    }
}

/// The index of a subscripted dimension: the indices taken (1-based) and whether the
/// dimension stays (a slice) or goes (a single index).
struct Selection {
    indices: Vec<usize>,
    keeps: bool,
}

/// Concatenates `values` along dimension `dim` (0-based); all have as many dimensions and equal
/// sizes except along `dim` (section 10.4.2).
fn concatenate(dim: usize, values: &[Value], span: ast::Span) -> Result<Value, Diagnostic> {
    let first = &values[0];
    let rank = first.shape.len();
    if dim >= rank {
        return Err(err(format!("cannot concatenate along dimension {}: the arrays have {rank} dimension(s)", dim + 1), span));
    }
    let mut ty = first.ty;
    for v in values {
        let same = v.shape.len() == rank && (0..rank).all(|k| k == dim || v.shape[k] == first.shape[k]);
        if !same {
            return Err(err(format!("cannot concatenate arrays of sizes {} and {} along dimension {}", shown(&first.shape), shown(&v.shape), dim + 1), span));
        }
        ty = ty.unite(v.ty).ok_or_else(|| err("cannot concatenate numbers and Booleans", span))?;
    }
    let outer: usize = first.shape[..dim].iter().product();
    let inner: usize = first.shape[dim + 1..].iter().product();
    let mut elements = Vec::new();
    for o in 0..outer {
        for v in values {
            let block = v.shape[dim] * inner;
            elements.extend_from_slice(&v.elements[o * block..(o + 1) * block]);
        }
    }
    let mut shape = first.shape.clone();
    shape[dim] = values.iter().map(|v| v.shape[dim]).sum();
    Ok(Value { shape, elements, ty })
}

impl<'a> Flattener<'a> {
    /// The value of an expression, scalar or array, with its type.
    pub(super) fn value(&mut self, e: &'a ast::Expr, names: &Names, scope: &Scoped<'a>) -> Result<Value, Diagnostic> {
        match &e.kind {
            ExprKind::Array(items) => {
                let mut values = Vec::with_capacity(items.len());
                for item in items {
                    values.push(self.value(item, names, scope)?);
                }
                let Some(first) = values.first() else { return Ok(Value { shape: vec![0], elements: Vec::new(), ty: Ty::Real }) };
                let (inner, mut ty) = (first.shape.clone(), first.ty);
                for (v, item) in values.iter().zip(items) {
                    if v.shape != inner {
                        return Err(err(format!("the elements of an array constructor have different sizes, {} and {}", shown(&inner), shown(&v.shape)), item.span));
                    }
                    ty = ty.unite(v.ty).ok_or_else(|| err("an array has elements of one type: numbers or Booleans", item.span))?;
                }
                self.check_size(values.len() * inner.iter().product::<usize>(), e.span)?;
                Ok(Value::stack(values, ty, inner))
            }
            ExprKind::Matrix(rows) => {
                // Each row concatenated along the second dimension, the rows along the first
                // (section 10.4.2), scalars and vectors promoted to matrices.
                let mut stacked = Vec::with_capacity(rows.len());
                for row in rows {
                    let mut parts = Vec::with_capacity(row.len());
                    for item in row {
                        let mut v = self.value(item, names, scope)?;
                        while v.shape.len() < 2 {
                            v.shape.push(1);
                        }
                        parts.push(v);
                    }
                    if parts.is_empty() {
                        return Err(err("a matrix row has at least one element", e.span));
                    }
                    stacked.push(concatenate(1, &parts, e.span)?);
                }
                concatenate(0, &stacked, e.span)
            }
            ExprKind::Range { start, step: None, stop } if matches!(self.value(start, names, scope).map(|v| v.ty), Ok(Ty::Enumeration(_) | Ty::Boolean)) => {
                // `E.b : E.d`: the literals from one to the other; `false:true`.
                let (a, ta) = self.compile_time_value(start, names, scope)?;
                let (b, tb) = self.compile_time_value(stop, names, scope)?;
                if ta != tb {
                    return Err(err(format!("a range of enumeration values has bounds of one type, not {} and {}", ta.described(), tb.described()), e.span));
                }
                let elements: Vec<Expr> = (a as usize..=b as usize).map(|k| Expr::Const(k as f64)).collect();
                Ok(Value { shape: vec![elements.len()], elements, ty: ta })
            }
            ExprKind::Range { start, step, stop } => {
                let (a, ta) = self.compile_time_number(start, names, scope)?;
                let (h, th) = match step {
                    Some(s) => self.compile_time_number(s, names, scope)?,
                    None => (1.0, Ty::Integer),
                };
                let (b, tb) = self.compile_time_number(stop, names, scope)?;
                if h == 0.0 {
                    return Err(err("the step of a range must not be zero", e.span));
                }
                let n = ((b - a) / h + 1e-9).floor() + 1.0;
                let n = if n > 0.0 { n as usize } else { 0 };
                self.check_size(n, e.span)?;
                let ty = ta.join(th).join(tb);
                let elements = (0..n).map(|k| Expr::Const(a + k as f64 * h)).collect();
                Ok(Value { shape: vec![n], elements, ty })
            }
            ExprKind::Comprehension { body, indices } => self.comprehension(body, indices, names, scope),
            ExprKind::End => match self.end_sizes.last() {
                Some(&n) => Ok(Value::scalar(Expr::Const(n as f64), Ty::Integer)),
                None => Err(err("`end` stands for a dimension's size inside subscripts only", e.span)),
            },
            ExprKind::Indexed(r) => self.reference_value(&r.name, &r.subscripts, r.span, names, scope),
            ExprKind::Ref(name) if self.for_index(name).is_some() => {
                let (value, ty) = self.for_index(name).unwrap_or((0.0, Ty::Integer));
                Ok(Value::scalar(Expr::Const(value), ty))
            }
            ExprKind::Ref(name) if self.is_array_reference(name, names) => self.reference_value(name, &[], e.span, names, scope),
            ExprKind::Unary { op, operand } => {
                let v = self.value(operand, names, scope)?;
                let mut elements = Vec::with_capacity(v.elements.len());
                let mut ty = v.ty;
                for x in v.elements {
                    let (y, t) = self.unary_scalar(*op, (x, v.ty), operand.span)?;
                    ty = t;
                    elements.push(y);
                }
                Ok(Value { shape: v.shape, elements, ty })
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let (a, b) = (self.value(lhs, names, scope)?, self.value(rhs, names, scope)?);
                self.binary(*op, a, b, names, e.span, lhs.span, rhs.span)
            }
            ExprKind::If { branches, otherwise } => {
                let mut result = self.value(otherwise, names, scope)?;
                for (c, v) in branches.iter().rev() {
                    let (condition, c_ty) = self.value(c, names, scope)?.into_scalar(c.span)?;
                    c_ty.boolean("the condition of an if-expression", c.span)?;
                    let value = self.value(v, names, scope)?;
                    if value.shape != result.shape {
                        return Err(err(format!("the branches of an if-expression have different sizes, {} and {}", shown(&value.shape), shown(&result.shape)), e.span));
                    }
                    let ty = value.ty.unite(result.ty).ok_or_else(|| err(format!("the branches of an if-expression are {} and {}", value.ty.described(), result.ty.described()), e.span))?;
                    let elements = value.elements.into_iter().zip(result.elements).map(|(x, y)| Expr::if_then_else(condition.clone(), x, y)).collect();
                    result = Value { shape: result.shape, elements, ty };
                }
                Ok(result)
            }
            ExprKind::Call { function, args, named } => match self.array_call(e, function, args, named, names, scope)? {
                Some(v) => Ok(v),
                None => self.scalar_typed(e, names, scope).map(|(x, t)| Value::scalar(x, t)),
            },
            _ => self.scalar_typed(e, names, scope).map(|(x, t)| Value::scalar(x, t)),
        }
    }

    fn check_size(&self, n: usize, span: ast::Span) -> Result<(), Diagnostic> {
        if n > MAX_ELEMENTS {
            return Err(err(format!("this array has {n} elements, more than the {MAX_ELEMENTS} moc flattens"), span));
        }
        Ok(())
    }

    /// The value of a for-loop index in scope named `name`.
    pub(super) fn for_index(&self, name: &Name) -> Option<(f64, Ty)> {
        let ident = name.as_ident()?;
        self.for_scope.iter().rev().find(|(n, ..)| *n == ident.text).map(|(_, v, t)| (*v, *t))
    }

    /// Runs `body` once per value of `index` over its range (a vector known at compile time;
    /// for `for i loop`, the dimension `i` subscripts in `equations`).
    pub(super) fn for_each(&mut self, index: &'a ast::ForIndex, equations: &'a [ast::Equation], names: &Names, scope: &Scoped<'a>, mut body: impl FnMut(&mut Self) -> Result<(), Diagnostic>) -> Result<(), Diagnostic> {
        let (values, ty) = self.loop_values(index, Body::Equations(equations), names, scope)?;
        for v in values {
            self.for_scope.push((index.index.text.clone(), v, ty));
            let result = body(self);
            self.for_scope.pop();
            result?;
        }
        Ok(())
    }

    fn iteration_values(&mut self, range: &'a ast::Expr, names: &Names, scope: &Scoped<'a>) -> Result<(Vec<f64>, Ty), Diagnostic> {
        if let ExprKind::Ref(name) = &range.kind {
            if self.for_index(name).is_none() {
                if let Some(values) = self.type_range(name, scope) {
                    return Ok(values);
                }
                if self.lookup.class(name, Some(scope)).is_some() {
                    return Err(err(format!("`{name}` is a class: a for-loop runs over a vector, Boolean or an enumeration type"), range.span));
                }
            }
        }
        let v = self.value(range, names, scope)?;
        if v.shape.len() != 1 {
            return Err(err(format!("a for-loop runs over a vector, not {}", if v.is_scalar() { "a scalar".to_owned() } else { format!("an array of size {}", shown(&v.shape)) }), range.span));
        }
        let values = v.elements.iter().map(|x| self.known(x).ok_or_else(|| err("the range of this loop is not known at compile time", range.span))).collect::<Result<_, _>>()?;
        Ok((values, if v.ty == Ty::Any { Ty::Integer } else { v.ty }))
    }

    /// The values of a loop's index and their type: its range, or for `for i loop` the
    /// dimension that `i` subscripts in the loop's `body`.
    pub(super) fn loop_values(&mut self, index: &'a ast::ForIndex, body: Body<'a>, names: &Names, scope: &Scoped<'a>) -> Result<(Vec<f64>, Ty), Diagnostic> {
        if let Some(range) = &index.range {
            return self.iteration_values(range, names, scope);
        }
        let name = &index.index.text;
        let found = match body {
            Body::Equations(equations) => equations.iter().find_map(|e| subscripted_in_equation(e, name)),
            Body::Statements(statements) => statements.iter().find_map(|s| subscripted_in_statement(s, name)),
            Body::Expression(e) => subscripted(e, name),
        };
        self.implicit_range(&index.index, found, names)
    }

    /// The range of `for i loop`: the values of the dimension that `found` (a reference, the
    /// part and the subscript where `i` is one) subscripts with `i` (section 8.3.2.1).
    fn implicit_range(&self, index: &ast::Ident, found: Option<(&ast::ComponentRef, usize, usize)>, names: &Names) -> Result<(Vec<f64>, Ty), Diagnostic> {
        let no_range = || Diagnostic::unsupported(&format!("a for-loop without a range where `{}` does not subscript an array of known size", index.text), index.span);
        let (Some((reference, part, position)), Names::Instance(prefix)) = (found, names) else { return Err(no_range()) };
        if reference.subscripts[..part].iter().any(|s| !s.is_empty()) {
            return Err(no_range());
        }
        let path = format!("{prefix}{}", reference.name.parts[..=part].iter().map(|p| p.text.as_str()).collect::<Vec<_>>().join("."));
        let size = *self.arrays.get(&path).and_then(|d| d.get(position)).ok_or_else(no_range)?;
        let ty = self.array_index_types.get(&path).and_then(|t| t.get(position)).copied().unwrap_or(Ty::Integer);
        let first = if ty == Ty::Boolean { 0 } else { 1 };
        Ok(((first..first + size).map(|k| k as f64).collect(), ty))
    }

    /// `{body for indices}`: the last index outermost (section 10.4.1.1).
    fn comprehension(&mut self, body: &'a ast::Expr, indices: &'a [ast::ForIndex], names: &Names, scope: &Scoped<'a>) -> Result<Value, Diagnostic> {
        let Some((last, rest)) = indices.split_last() else { return self.value(body, names, scope) };
        let (values, ty) = self.loop_values(last, Body::Expression(body), names, scope)?;
        let mut parts = Vec::with_capacity(values.len());
        for v in values {
            self.for_scope.push((last.index.text.clone(), v, ty));
            let part = self.comprehension(body, rest, names, scope);
            self.for_scope.pop();
            parts.push(part?);
        }
        let Some(first) = parts.first() else { return Ok(Value { shape: vec![0], elements: Vec::new(), ty: Ty::Real }) };
        let (inner, ty) = (first.shape.clone(), first.ty);
        if parts.iter().any(|p| p.shape != inner) {
            return Err(err("the elements of this array comprehension have different sizes", body.span));
        }
        self.check_size(parts.len() * inner.iter().product::<usize>().max(1), body.span)?;
        Ok(Value::stack(parts, ty, inner))
    }

    /// The number an expression has at compile time, and its type (a dimension, a subscript,
    /// a range's bound). Parameters it uses become constants.
    pub(super) fn compile_time_number(&mut self, e: &'a ast::Expr, names: &Names, scope: &Scoped<'a>) -> Result<(f64, Ty), Diagnostic> {
        let (value, t) = self.compile_time_value(e, names, scope)?;
        t.numeric("this value", e.span)?;
        Ok((value, t))
    }

    /// The scalar value, number or Boolean, an expression has at compile time.
    pub(super) fn compile_time_value(&mut self, e: &'a ast::Expr, names: &Names, scope: &Scoped<'a>) -> Result<(f64, Ty), Diagnostic> {
        let (x, t) = self.value(e, names, scope)?.into_scalar(e.span)?;
        let value = self.known(&x).ok_or_else(|| err(format!("`{e}` is not known at compile time: dimensions, subscripts, ranges and the conditions of components are literals, constants or parameters of known value"), e.span))?;
        Ok((value, t))
    }

    /// The value of `x` if it is known now; its parameters then become constants.
    fn known(&mut self, x: &Expr) -> Option<f64> {
        if let Some(c) = x.constant() {
            return Some(c);
        }
        for p in x.variables() {
            self.settle(p);
        }
        let value = self.parameter_value(x)?;
        for p in x.variables() {
            self.make_structural(p);
        }
        Some(value)
    }

    /// The dimensions of the component `decl` declared in `scope` of the instance `prefix`,
    /// with its modifiers `mods`: each a non-negative Integer known at compile time, or `:`,
    /// the size of the binding in that dimension (section 10.1).
    pub(super) fn dimensions(&mut self, decl: &'a ast::ComponentDecl, prefix: &str, scope: &Scoped<'a>, mods: &[Modifier<'a>]) -> Result<Vec<(usize, Ty)>, Diagnostic> {
        let mut out = Vec::with_capacity(decl.dimensions.len());
        let mut bound: Option<Vec<usize>> = None;
        // The declaration's dimensions, then those of its type (`type Vector3 = Real[3]`).
        let mut all: Vec<&'a Subscript> = decl.dimensions.iter().collect();
        all.extend(self.type_dimensions(&decl.type_name, scope));
        for (k, d) in all.into_iter().enumerate() {
            let e = match d {
                Subscript::Expr(e) => e,
                Subscript::Colon(span) => {
                    let shape = match &bound {
                        Some(shape) => shape.clone(),
                        None => {
                            let Some((m, e)) = mods.iter().find_map(|m| m.modification.binding.as_ref().map(|e| (m, e))) else {
                                return Err(err(format!("`{}` has a dimension `:` and no binding to take its size from (Modelica specification, section 10.1)", decl.name.text), *span));
                            };
                            let written = m.written.clone().unwrap_or_else(|| scope.clone());
                            let v = self.with_events(false, |this| this.value(e, &Names::Instance(&m.scope), &written))?;
                            let shape = Flattener::select(v, &m.select, e.span)?.shape;
                            bound = Some(shape.clone());
                            shape
                        }
                    };
                    let n = *shape.get(k).ok_or_else(|| err(format!("the binding of `{}` has {} dimension(s), fewer than its declaration", decl.name.text, shape.len()), *span))?;
                    out.push((n, Ty::Integer));
                    continue;
                }
            };
            if let ExprKind::Ref(name) = &e.kind {
                if let Some((values, ty)) = self.type_range(name, scope) {
                    out.push((values.len(), ty));
                    continue;
                }
            }
            out.push((self.dimension(e, prefix, scope)?, Ty::Integer));
        }
        Ok(out)
    }

    /// The dimensions a chain of short classes gives its components (`type M = Real[2, 2]`).
    fn type_dimensions(&self, name: &Name, scope: &Scoped<'a>) -> Vec<&'a Subscript> {
        let mut out = Vec::new();
        let mut current = self.lookup.class(name, Some(scope));
        for _ in 0..super::MAX_INSTANCE_DEPTH {
            let Some(class) = current else { break };
            let ast::ClassBody::Short { base, dimensions, .. } = &class.class.body else { break };
            out.extend(dimensions.iter());
            current = self.lookup.class(base, Some(&class));
        }
        out
    }

    /// A non-negative Integer known at compile time: an array dimension.
    fn dimension(&mut self, e: &'a ast::Expr, prefix: &str, scope: &Scoped<'a>) -> Result<usize, Diagnostic> {
        let (n, t) = self.compile_time_number(e, &Names::Instance(prefix), scope)?;
        if t != Ty::Integer {
            return Err(err(format!("the dimension `{e}` is a {}; an array dimension is an Integer", t.name()), e.span));
        }
        if n < 0.0 {
            return Err(err(format!("an array dimension is a non-negative Integer, not {n}"), e.span));
        }
        self.check_size(n as usize, e.span)?;
        Ok(n as usize)
    }

    /// Whether `name` (not subscripted) names an array or reaches into an array of components.
    fn is_array_reference(&self, name: &Name, names: &Names) -> bool {
        let Names::Instance(prefix) = names else { return false };
        let mut path = prefix.to_string();
        for (k, part) in name.parts.iter().enumerate() {
            if k > 0 {
                path.push('.');
            }
            path.push_str(&part.text);
            if self.arrays.contains_key(&path) {
                return true;
            }
        }
        false
    }

    /// The flat names that `name` with `subscripts` (those of each part, or none) selects, and
    /// the shape of the selection.
    pub(super) fn selected_paths(&mut self, name: &Name, subscripts: &'a [Vec<Subscript>], span: ast::Span, names: &Names, scope: &Scoped<'a>) -> Result<(Vec<String>, Vec<usize>), Diagnostic> {
        let Names::Instance(prefix) = names else {
            return Err(Diagnostic::unsupported("arrays in functions", span));
        };
        self.not_conditional(name, prefix)?;
        let mut paths = vec![prefix.to_string()];
        let mut shape = Vec::new();
        for (k, part) in name.parts.iter().enumerate() {
            let subscripts: &'a [Subscript] = subscripts.get(k).map_or(&[], |s| s.as_slice());
            let bases: Vec<String> = paths.iter().map(|p| if k == 0 { format!("{p}{}", part.text) } else { format!("{p}.{}", part.text) }).collect();
            let dims = bases.first().and_then(|b| self.arrays.get(b)).cloned();
            let Some(dims) = dims else {
                if let Some(s) = subscripts.first() {
                    let span = match s {
                        Subscript::Colon(s) => *s,
                        Subscript::Expr(e) => e.span,
                    };
                    return Err(err(format!("`{}` is not an array and has no subscripts", part.text), span));
                }
                paths = bases;
                continue;
            };
            if subscripts.len() > dims.len() {
                return Err(err(format!("`{}` has {} dimension(s), not {} subscripts", part.text, dims.len(), subscripts.len()), span));
            }
            let mut selections = Vec::with_capacity(dims.len());
            let types = bases.first().and_then(|b| self.array_index_types.get(b)).cloned().unwrap_or_default();
            for (d, &size) in dims.iter().enumerate() {
                let index_type = types.get(d).copied().unwrap_or(Ty::Integer);
                selections.push(match subscripts.get(d) {
                    None | Some(Subscript::Colon(_)) => Selection { indices: (1..=size).collect(), keeps: true },
                    Some(Subscript::Expr(e)) => self.selection(e, size, index_type, &part.text, names, scope)?,
                });
            }
            let mut suffixes = vec![String::new()];
            for s in &selections {
                suffixes = suffixes.iter().flat_map(|p| s.indices.iter().map(move |i| if p.is_empty() { i.to_string() } else { format!("{p},{i}") })).collect();
                if s.keeps {
                    shape.push(s.indices.len());
                }
            }
            paths = bases.iter().flat_map(|b| suffixes.iter().map(move |s| format!("{b}[{s}]"))).collect();
        }
        Ok((paths, shape))
    }

    /// The indices one subscript takes of a dimension of `size`.
    fn selection(&mut self, e: &'a ast::Expr, size: usize, index_type: Ty, array: &str, names: &Names, scope: &Scoped<'a>) -> Result<Selection, Diagnostic> {
        if let Some(&(_, k)) = self.forced_subscripts.iter().find(|(at, _)| *at == e.span) {
            return Ok(Selection { indices: vec![k], keeps: false });
        }
        self.end_sizes.push(size);
        let v = self.value(e, names, scope);
        self.end_sizes.pop();
        let v = v?;
        if v.shape.len() > 1 {
            return Err(err("a subscript is an index or a vector of indices", e.span));
        }
        // A dimension `[Boolean]` or `[E]` takes subscripts of its type (section 10.5); false
        // is the first element, true the second.
        if v.ty == Ty::Real {
            return Err(err(format!("a subscript is an Integer, not a Real (`{e}`)"), e.span));
        }
        if v.ty != index_type && !(v.ty == Ty::Any && index_type == Ty::Integer) {
            let wanted = match index_type {
                Ty::Enumeration(_) => "its enumeration type",
                t => t.name(),
            };
            return Err(err(format!("the dimension of `{array}` takes subscripts of {wanted}, not {}", v.ty.described()), e.span));
        }
        let offset = if v.ty == Ty::Boolean { 1.0 } else { 0.0 };
        let keeps = !v.is_scalar();
        let mut indices = Vec::with_capacity(v.elements.len());
        for x in &v.elements {
            let Some(i) = self.known(x).map(|i| i + offset) else {
                if !keeps {
                    self.dynamic_subscript = Some((e.span, Expr::add(x.clone(), Expr::Const(offset)), size));
                }
                return Err(Diagnostic::unsupported("a vector of subscripts computed at run time, or such a subscript in a connect() or on the left of an assignment", e.span));
            };
            if i < 1.0 || i > size as f64 {
                return Err(err(format!("the subscript {i} is out of the range 1…{size} of the dimension of `{array}`"), e.span));
            }
            indices.push(i as usize);
        }
        Ok(Selection { indices, keeps })
    }

    /// The value of a reference into arrays: its selected elements.
    pub(super) fn reference_value(&mut self, name: &Name, subscripts: &'a [Vec<Subscript>], span: ast::Span, names: &Names, scope: &Scoped<'a>) -> Result<Value, Diagnostic> {
        self.dynamic_subscript = None;
        let (paths, shape) = match self.selected_paths(name, subscripts, span, names, scope) {
            Ok(selected) => selected,
            Err(d) => match self.dynamic_subscript.take() {
                // A subscript computed at run time: the element it selects, by an if-expression
                // over the dimension, and an assertion that it is in the dimension.
                Some((at, index, size)) => {
                    let mut values = Vec::with_capacity(size);
                    for k in 1..=size {
                        self.forced_subscripts.push((at, k));
                        let v = self.reference_value(name, subscripts, span, names, scope);
                        self.forced_subscripts.pop();
                        values.push(v?);
                    }
                    let inside = Expr::And(
                        Box::new(Expr::Compare(crate::expr::Relation::GreaterEqual, Box::new(index.clone()), Box::new(Expr::Const(1.0)))),
                        Box::new(Expr::Compare(crate::expr::Relation::LessEqual, Box::new(index.clone()), Box::new(Expr::Const(size as f64)))),
                    );
                    self.assertions.push(crate::flat::Assertion { condition: inside, message: format!("the subscript of `{name}` is out of its range 1…{size}"), warning: false, origin: super::origin(at) });
                    let mut result = values.pop().ok_or(d)?;
                    for (k, v) in values.into_iter().enumerate().rev() {
                        let is_k = Expr::Compare(crate::expr::Relation::Equal, Box::new(index.clone()), Box::new(Expr::Const((k + 1) as f64)));
                        let elements = v.elements.into_iter().zip(result.elements).map(|(a, b)| Expr::if_then_else(is_k.clone(), a, b)).collect();
                        result = Value { elements, ..result };
                    }
                    return Ok(result);
                }
                None => return Err(d),
            },
        };
        let mut elements = Vec::with_capacity(paths.len());
        let mut ty = Ty::Any;
        for path in &paths {
            let Some(&i) = self.index.get(path) else {
                let relative = path.strip_prefix(match names {
                    Names::Instance(p) => *p,
                    Names::Function(_) => "",
                }).unwrap_or(path);
                return Err(err(format!("unknown variable `{relative}`"), span));
            };
            elements.push(match self.constants.get(&i) {
                Some(&c) => Expr::Const(c),
                None => Expr::Var(i),
            });
            ty = self.ty_of(i);
        }
        if let Some(written) = self.written_in.clone() {
            let first = &name.parts[0];
            if !self.declares(&written, &first.text, 0) {
                return Err(err(format!("`{}` is not declared in `{}`, where this equation is written, nor in its base classes (Modelica specification, section 5.3)", first.text, written.class.name.text), first.span));
            }
        }
        if ty == Ty::Any {
            ty = Ty::Real;
        }
        Ok(Value { shape, elements, ty })
    }

    /// A binary operator on values (section 10.6).
    #[allow(clippy::too_many_arguments)]
    fn binary(&mut self, op: BinaryOp, a: Value, b: Value, names: &Names, span: ast::Span, lhs: ast::Span, rhs: ast::Span) -> Result<Value, Diagnostic> {
        let instance = matches!(names, Names::Instance(_));
        use BinaryOp as B;
        let mismatch = |what: &str| err(format!("{what} of arrays of different sizes, {} and {}", shown(&a.shape), shown(&b.shape)), span);
        if a.is_scalar() && b.is_scalar() {
            let (x, y) = (a.elements[0].clone(), b.elements[0].clone());
            let (r, t) = self.binary_scalar(op, (x, a.ty), (y, b.ty), instance, span, lhs, rhs)?;
            return Ok(Value::scalar(r, t));
        }
        let elementwise = |this: &mut Self, a: &Value, b: &Value| -> Result<Value, Diagnostic> {
            let shape = if a.is_scalar() { b.shape.clone() } else { a.shape.clone() };
            let n = shape.iter().product::<usize>();
            let mut elements = Vec::with_capacity(n);
            let mut ty = a.ty.join(b.ty);
            for k in 0..n {
                let x = a.elements[if a.is_scalar() { 0 } else { k }].clone();
                let y = b.elements[if b.is_scalar() { 0 } else { k }].clone();
                let (r, t) = this.binary_scalar(op, (x, a.ty), (y, b.ty), instance, span, lhs, rhs)?;
                ty = t;
                elements.push(r);
            }
            if n == 0 {
                // Type-check the operands once, without elements.
                let (_, t) = this.binary_scalar(op, (Expr::Const(1.0), a.ty), (Expr::Const(1.0), b.ty), false, span, lhs, rhs)?;
                ty = t;
            }
            Ok(Value { shape, elements, ty })
        };
        match op {
            B::Add | B::Sub | B::And | B::Or => {
                if a.is_scalar() || b.is_scalar() {
                    let (array, elementwise) = (if a.is_scalar() { &b } else { &a }, if matches!(op, B::Add | B::Sub) { format!("; `.{}` applies a scalar to every element", op.symbol()) } else { String::new() });
                    return Err(err(format!("`{}` takes two arrays of one size, not an array of size {} and a scalar{elementwise}", op.symbol(), shown(&array.shape)), span));
                }
                if a.shape != b.shape {
                    return Err(mismatch(&format!("`{}`", op.symbol())));
                }
                elementwise(self, &a, &b)
            }
            B::ElemAdd | B::ElemSub | B::ElemMul | B::ElemDiv | B::ElemPow => {
                if !a.is_scalar() && !b.is_scalar() && a.shape != b.shape {
                    return Err(mismatch(&format!("`{}`", op.symbol())));
                }
                elementwise(self, &a, &b)
            }
            B::Mul if a.is_scalar() || b.is_scalar() => elementwise(self, &a, &b),
            B::Mul => self.product(a, b, span, lhs, rhs),
            B::Div if b.is_scalar() => elementwise(self, &a, &b),
            B::Div => Err(err(format!("`/` divides by a scalar, not by an array of size {}; `./` divides element by element", shown(&b.shape)), span)),
            B::Pow => Err(Diagnostic::unsupported("`^` of a matrix (matrix powers)", span)),
            B::Lt | B::Le | B::Gt | B::Ge | B::Eq | B::Ne => Err(err(format!("`{}` compares scalars, not arrays of sizes {} and {}", op.symbol(), shown(&a.shape), shown(&b.shape)), span)),
        }
    }

    /// `a * b` of two arrays: the scalar product of vectors, or a matrix product with a
    /// vector or matrix on either side (section 10.6.4).
    fn product(&mut self, a: Value, b: Value, span: ast::Span, lhs: ast::Span, rhs: ast::Span) -> Result<Value, Diagnostic> {
        for (v, s) in [(&a, lhs), (&b, rhs)] {
            v.ty.numeric("an operand of `*`", s)?;
        }
        let ty = a.ty.join(b.ty);
        let dot = |x: &[Expr], y: &[Expr]| x.iter().zip(y).fold(Expr::Const(0.0), |acc, (p, q)| Expr::add(acc, Expr::mul(p.clone(), q.clone())));
        let column = |m: &Value, j: usize| -> Vec<Expr> { (0..m.shape[0]).map(|i| m.at2(i, j).clone()).collect() };
        let bad = || err(format!("`*` of arrays of sizes {} and {}: the inner dimensions must agree (vector·vector, matrix·vector, vector·matrix, matrix·matrix)", shown(&a.shape), shown(&b.shape)), span);
        match (a.shape.as_slice(), b.shape.as_slice()) {
            ([n], [m]) if n == m => Ok(Value::scalar(dot(&a.elements, &b.elements), ty)),
            ([_, m], [k]) if m == k => {
                let rows = (0..a.shape[0]).map(|i| dot(&a.elements[i * m..(i + 1) * m], &b.elements)).collect();
                Ok(Value { shape: vec![a.shape[0]], elements: rows, ty })
            }
            ([k], [n, _]) if k == n => {
                let elements = (0..b.shape[1]).map(|j| dot(&a.elements, &column(&b, j))).collect();
                Ok(Value { shape: vec![b.shape[1]], elements, ty })
            }
            ([_, m], [k, _]) if m == k => {
                let (rows, cols) = (a.shape[0], b.shape[1]);
                let mut elements = Vec::with_capacity(rows * cols);
                for i in 0..rows {
                    for j in 0..cols {
                        elements.push(dot(&a.elements[i * m..(i + 1) * m], &column(&b, j)));
                    }
                }
                Ok(Value { shape: vec![rows, cols], elements, ty })
            }
            _ => Err(bad()),
        }
    }

    /// The array built-ins, reductions, `der` and element-wise built-in functions; `None` for a
    /// call that is none of these (a scalar call, flattened as such).
    fn array_call(&mut self, e: &'a ast::Expr, function: &Name, args: &'a [ast::Expr], named: &'a [(ast::Ident, ast::Expr)], names: &Names, scope: &Scoped<'a>) -> Result<Option<Value>, Diagnostic> {
        let fname = function.to_string();
        let span = e.span;
        let count = |n: std::ops::RangeInclusive<usize>| -> Result<(), Diagnostic> {
            if !named.is_empty() {
                return Err(err(format!("{fname}() takes no named arguments"), span));
            }
            if !n.contains(&args.len()) {
                let (lo, hi) = (*n.start(), *n.end());
                let wanted = if lo == hi { lo.to_string() } else if hi == usize::MAX { format!("at least {lo}") } else { format!("{lo} to {hi}") };
                return Err(err(format!("{fname}() takes {wanted} argument(s), not {}", args.len()), span));
            }
            Ok(())
        };
        let integer = |this: &mut Self, a: &'a ast::Expr| -> Result<usize, Diagnostic> {
            let (n, t) = this.compile_time_number(a, names, scope)?;
            if t != Ty::Integer || n < 0.0 {
                return Err(err(format!("this argument of {fname}() is a non-negative Integer"), a.span));
            }
            this.check_size(n as usize, a.span)?;
            Ok(n as usize)
        };
        let int_value = |shape: Vec<usize>, elements: Vec<f64>| Value { shape, elements: elements.into_iter().map(Expr::Const).collect(), ty: Ty::Integer };
        let v = match fname.as_str() {
            "der" => {
                let Names::Instance(_) = names else { return Err(err("`der` cannot be used in a function", span)) };
                count(1..=1)?;
                let x = self.value(&args[0], names, scope)?;
                let mut elements = Vec::with_capacity(x.elements.len());
                // der() of a constant or parameter expression is not defined (section 3.7.4).
                if x.elements.iter().all(|e| e.variables().iter().all(|&v| self.variables[v].is_parameter()) && !e.has_time()) {
                    return Err(err(format!("der({}) of a constant or parameter expression: der() is of a continuous-time expression", args[0]), args[0].span));
                }
                for element in &x.elements {
                    elements.push(match element {
                        Expr::Var(i) => Expr::Var(self.derivative_variable(*i, args[0].span)),
                        e => self.time_derivative(e, args[0].span)?,
                    });
                }
                Value { shape: x.shape, elements, ty: Ty::Real }
            }
            "size" => {
                count(1..=2)?;
                let a = self.value(&args[0], names, scope)?;
                match args.get(1) {
                    None => int_value(vec![a.shape.len()], a.shape.iter().map(|&d| d as f64).collect()),
                    Some(k) => {
                        let k = integer(self, k)?;
                        if k < 1 || k > a.shape.len() {
                            return Err(err(format!("size({}, {k}): the dimension is 1 to {}, the number of dimensions of the array", args[0], a.shape.len()), span));
                        }
                        int_value(Vec::new(), vec![a.shape[k - 1] as f64])
                    }
                }
            }
            "ndims" => {
                count(1..=1)?;
                let a = self.value(&args[0], names, scope)?;
                int_value(Vec::new(), vec![a.shape.len() as f64])
            }
            "sum" | "product" => {
                count(1..=1)?;
                let a = self.value(&args[0], names, scope)?;
                a.ty.numeric(&format!("the argument of {fname}()"), args[0].span)?;
                let result = if fname == "sum" {
                    a.elements.into_iter().fold(Expr::Const(0.0), Expr::add)
                } else {
                    a.elements.into_iter().fold(Expr::Const(1.0), Expr::mul)
                };
                Value::scalar(result, a.ty)
            }
            "min" | "max" if args.len() == 1 && named.is_empty() => {
                let a = self.value(&args[0], names, scope)?;
                a.ty.numeric(&format!("the argument of {fname}()"), args[0].span)?;
                let b = if fname == "min" { Builtin::Min } else { Builtin::Max };
                let mut elements = a.elements.into_iter();
                let first = elements.next().ok_or_else(|| err(format!("{fname}() of an empty array"), span))?;
                Value::scalar(elements.fold(first, |acc, x| Expr::call(b, vec![acc, x])), a.ty)
            }
            "fill" => {
                count(2..=usize::MAX)?;
                let s = self.value(&args[0], names, scope)?;
                let mut shape = Vec::new();
                for a in &args[1..] {
                    shape.push(integer(self, a)?);
                }
                let n: usize = shape.iter().product();
                self.check_size(n * s.elements.len(), span)?;
                shape.extend(s.shape.iter().copied());
                let elements = (0..n).flat_map(|_| s.elements.iter().cloned()).collect();
                Value { shape, elements, ty: s.ty }
            }
            "zeros" | "ones" => {
                count(1..=usize::MAX)?;
                let mut shape = Vec::new();
                for a in args {
                    shape.push(integer(self, a)?);
                }
                let n: usize = shape.iter().product();
                self.check_size(n, span)?;
                int_value(shape, vec![if fname == "ones" { 1.0 } else { 0.0 }; n])
            }
            "identity" => {
                count(1..=1)?;
                let n = integer(self, &args[0])?;
                self.check_size(n * n, span)?;
                int_value(vec![n, n], (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect())
            }
            "diagonal" => {
                count(1..=1)?;
                let v = self.value(&args[0], names, scope)?;
                let [n] = v.shape[..] else { return Err(err("diagonal() takes a vector", args[0].span)) };
                self.check_size(n * n, span)?;
                let elements = (0..n * n).map(|k| if k / n == k % n { v.elements[k / n].clone() } else { Expr::Const(0.0) }).collect();
                Value { shape: vec![n, n], elements, ty: v.ty }
            }
            "linspace" => {
                count(3..=3)?;
                let (x1, t1) = self.value(&args[0], names, scope)?.into_scalar(args[0].span)?;
                let (x2, t2) = self.value(&args[1], names, scope)?.into_scalar(args[1].span)?;
                t1.numeric("the start of linspace()", args[0].span)?;
                t2.numeric("the end of linspace()", args[1].span)?;
                let n = integer(self, &args[2])?;
                if n < 2 {
                    return Err(err("linspace(x1, x2, n) needs n ≥ 2 (Modelica specification, section 10.3.3)", args[2].span));
                }
                let elements = (0..n).map(|k| Expr::add(x1.clone(), Expr::mul(Expr::sub(x2.clone(), x1.clone()), Expr::Const(k as f64 / (n - 1) as f64)))).collect();
                Value { shape: vec![n], elements, ty: Ty::Real }
            }
            "transpose" => {
                count(1..=1)?;
                let m = self.value(&args[0], names, scope)?;
                if m.shape.len() < 2 {
                    return Err(err(format!("transpose() takes a matrix, not an array of size {}", shown(&m.shape)), args[0].span));
                }
                let (r, c) = (m.shape[0], m.shape[1]);
                let inner: usize = m.shape[2..].iter().product();
                let mut elements = Vec::with_capacity(m.elements.len());
                for j in 0..c {
                    for i in 0..r {
                        let at = (i * c + j) * inner;
                        elements.extend_from_slice(&m.elements[at..at + inner]);
                    }
                }
                let mut shape = m.shape.clone();
                shape.swap(0, 1);
                Value { shape, elements, ty: m.ty }
            }
            "cat" => {
                count(2..=usize::MAX)?;
                let k = integer(self, &args[0])?;
                let mut values = Vec::new();
                for a in &args[1..] {
                    values.push(self.value(a, names, scope)?);
                }
                if k < 1 {
                    return Err(err("cat(k, …) concatenates along a dimension k ≥ 1", args[0].span));
                }
                concatenate(k - 1, &values, span)?
            }
            "cross" | "outerProduct" => {
                count(2..=2)?;
                let (x, y) = (self.value(&args[0], names, scope)?, self.value(&args[1], names, scope)?);
                x.ty.numeric(&format!("the first argument of {fname}()"), args[0].span)?;
                y.ty.numeric(&format!("the second argument of {fname}()"), args[1].span)?;
                let ty = x.ty.join(y.ty);
                if fname == "cross" {
                    if x.shape != [3] || y.shape != [3] {
                        return Err(err(format!("cross() takes two vectors of size 3, not {} and {}", shown(&x.shape), shown(&y.shape)), span));
                    }
                    let (a, b) = (&x.elements, &y.elements);
                    let c = |i: usize, j: usize| Expr::sub(Expr::mul(a[i].clone(), b[j].clone()), Expr::mul(a[j].clone(), b[i].clone()));
                    Value { shape: vec![3], elements: vec![c(1, 2), c(2, 0), c(0, 1)], ty }
                } else {
                    let ([n], [m]) = (&x.shape[..], &y.shape[..]) else { return Err(err("outerProduct() takes two vectors", span)) };
                    self.check_size(n * m, span)?;
                    let elements = x.elements.iter().flat_map(|p| y.elements.iter().map(move |q| Expr::mul(p.clone(), q.clone()))).collect();
                    Value { shape: vec![*n, *m], elements, ty }
                }
            }
            "skew" => {
                count(1..=1)?;
                let x = self.value(&args[0], names, scope)?;
                if x.shape != [3] {
                    return Err(err("skew() takes a vector of size 3", args[0].span));
                }
                let a = |i: usize| x.elements[i].clone();
                let z = || Expr::Const(0.0);
                let elements = vec![z(), Expr::neg(a(2)), a(1), a(2), z(), Expr::neg(a(0)), Expr::neg(a(1)), a(0), z()];
                Value { shape: vec![3, 3], elements, ty: x.ty }
            }
            "scalar" | "vector" | "matrix" => {
                count(1..=1)?;
                let mut a = self.value(&args[0], names, scope)?;
                let big: Vec<usize> = a.shape.iter().copied().filter(|&d| d != 1).collect();
                match fname.as_str() {
                    "scalar" if a.elements.len() == 1 => a.shape.clear(),
                    "vector" if big.len() <= 1 => a.shape = vec![a.elements.len()],
                    "matrix" if a.shape.len() <= 2 || a.shape[2..].iter().all(|&d| d == 1) => {
                        while a.shape.len() < 2 {
                            a.shape.push(1);
                        }
                        a.shape.truncate(2);
                    }
                    _ => return Err(err(format!("{fname}() of an array of size {}", shown(&a.shape)), args[0].span)),
                }
                a
            }
            _ => {
                // A built-in function of scalars applied to an array, element by element.
                let Some(b) = Builtin::from_name(&fname) else { return Ok(None) };
                if !named.is_empty() || args.len() != b.arity() {
                    return Ok(None);
                }
                let mut values = Vec::with_capacity(args.len());
                for a in args {
                    values.push(self.value(a, names, scope)?);
                }
                let Some(array) = values.iter().find(|v| !v.is_scalar()).cloned() else {
                    // Scalars: the arguments are flattened already (flattening them again in
                    // the scalar call would double the work at each level of nesting).
                    let scalars = values.into_iter().zip(args).map(|(v, a)| v.into_scalar(a.span)).collect::<Result<Vec<_>, _>>()?;
                    let (x, ty) = super::builtin_of_scalars(b, e, args, scalars)?;
                    return Ok(Some(Value::scalar(x, ty)));
                };
                if values.iter().any(|v| !v.is_scalar() && v.shape != array.shape) {
                    return Err(err(format!("the array arguments of {fname}() have different sizes"), span));
                }
                let mut all_integer = true;
                for (v, a) in values.iter().zip(args) {
                    all_integer &= v.ty.numeric(&format!("an argument of {fname}()"), a.span)? == Ty::Integer;
                }
                let elements = (0..array.elements.len())
                    .map(|k| Expr::call(b, values.iter().map(|v| v.elements[if v.is_scalar() { 0 } else { k }].clone()).collect()))
                    .collect();
                let ty = if all_integer && b.integer_valued() { Ty::Integer } else { Ty::Real };
                Value { shape: array.shape, elements, ty }
            }
        };
        Ok(Some(v))
    }

    /// `der(e)` of an expression: `∂e/∂t + Σ ∂e/∂v · der(v)` over its continuous-time Real
    /// variables `v` (parameters and discrete values are constant between events).
    fn time_derivative(&mut self, e: &Expr, span: ast::Span) -> Result<Expr, Diagnostic> {
        let not_differentiable = |_| err("der() of this expression: moc differentiates arithmetic and the built-in functions, not user functions, relations or if-expressions of continuous values", span);
        let mut result = crate::symbolic::time_partial(e).map_err(not_differentiable)?;
        for v in e.variables() {
            let var = &self.variables[v];
            if var.is_parameter() || var.is_discrete() {
                continue;
            }
            let partial = crate::symbolic::differentiate(e, v).map_err(not_differentiable)?;
            let d = self.derivative_variable(v, span);
            result = Expr::add(result, Expr::mul(partial, Expr::Var(d)));
        }
        Ok(result)
    }

    /// Splits `value` into the scalar at `select` (0-based indices into its leading
    /// dimensions, whose sizes must be `sizes`): the part of an array modification that one
    /// element of an array component gets.
    pub(super) fn select(value: Value, select: &[(usize, usize)], span: ast::Span) -> Result<Value, Diagnostic> {
        if select.is_empty() {
            return Ok(value);
        }
        let sizes: Vec<usize> = select.iter().map(|&(_, n)| n).collect();
        if value.shape.len() < sizes.len() || value.shape[..sizes.len()] != sizes[..] {
            let what = if value.is_scalar() { "this value is a scalar".to_owned() } else { format!("this value has size {}", shown(&value.shape)) };
            let hint = if value.is_scalar() { " (`each` gives every element the same value)" } else { "" };
            return Err(err(format!("{what} where the array component needs one of size {}{hint} (Modelica specification, section 7.2.5)", shown(&sizes)), span));
        }
        let mut v = value;
        for &(k, _) in select {
            v = v.row(k);
        }
        Ok(v)
    }
}

/// The first reference in `e` that `index` subscripts directly: the reference, the part and the
/// position of the subscript.
fn subscripted<'e>(e: &'e ast::Expr, index: &str) -> Option<(&'e ast::ComponentRef, usize, usize)> {
    let is_index = |s: &ast::Subscript| matches!(s, Subscript::Expr(ast::Expr { kind: ExprKind::Ref(n), .. }) if n.is(index));
    match &e.kind {
        ExprKind::Indexed(r) => r.subscripts.iter().enumerate().find_map(|(p, subs)| subs.iter().position(is_index).map(|k| (r, p, k))),
        ExprKind::Unary { operand, .. } => subscripted(operand, index),
        ExprKind::Binary { lhs, rhs, .. } => subscripted(lhs, index).or_else(|| subscripted(rhs, index)),
        ExprKind::If { branches, otherwise } => branches.iter().find_map(|(c, v)| subscripted(c, index).or_else(|| subscripted(v, index))).or_else(|| subscripted(otherwise, index)),
        ExprKind::Call { args, named, .. } => args.iter().chain(named.iter().map(|(_, a)| a)).find_map(|a| subscripted(a, index)),
        ExprKind::Array(items) => items.iter().find_map(|a| subscripted(a, index)),
        ExprKind::Matrix(rows) => rows.iter().flatten().find_map(|a| subscripted(a, index)),
        ExprKind::Comprehension { body, .. } => subscripted(body, index),
        _ => None,
    }
}

/// Where the loop whose index's range is implicit looks for the index's subscripts.
pub(super) enum Body<'a> {
    Equations(&'a [ast::Equation]),
    Statements(&'a [ast::Statement]),
    Expression(&'a ast::Expr),
}

/// [`subscripted`] in a statement.
fn subscripted_in_statement<'e>(s: &'e ast::Statement, index: &str) -> Option<(&'e ast::ComponentRef, usize, usize)> {
    let is_index = |s: &ast::Subscript| matches!(s, Subscript::Expr(ast::Expr { kind: ExprKind::Ref(n), .. }) if n.is(index));
    match s {
        ast::Statement::Assign { target, value, .. } => target.subscripts.iter().enumerate().find_map(|(p, subs)| subs.iter().position(is_index).map(|k| (target, p, k))).or_else(|| subscripted(value, index)),
        ast::Statement::If { branches, otherwise, .. } => branches.iter().find_map(|(c, b)| subscripted(c, index).or_else(|| b.iter().find_map(|s| subscripted_in_statement(s, index)))).or_else(|| otherwise.iter().find_map(|s| subscripted_in_statement(s, index))),
        ast::Statement::For { body, .. } | ast::Statement::While { body, .. } => body.iter().find_map(|s| subscripted_in_statement(s, index)),
        _ => None,
    }
}

/// [`subscripted`] in an equation.
fn subscripted_in_equation<'e>(e: &'e ast::Equation, index: &str) -> Option<(&'e ast::ComponentRef, usize, usize)> {
    match e {
        ast::Equation::Simple { lhs, rhs, .. } => subscripted(lhs, index).or_else(|| subscripted(rhs, index)),
        ast::Equation::For { body, .. } => body.iter().find_map(|e| subscripted_in_equation(e, index)),
        ast::Equation::If { branches, otherwise, .. } => branches.iter().flat_map(|(_, b)| b).chain(otherwise).find_map(|e| subscripted_in_equation(e, index)),
        _ => None,
    }
}

