//! The abstract syntax tree of the Modelica subset (docs/language.md): plain data, one type
//! per construct, every node with the [`Span`] of its source text. Nothing here is resolved:
//! names are as written, `extends` and modifications are not applied, and types are names.
//!
//! Conventions:
//! - A declaration of several names (`Real x, y(start = 1);`) becomes one [`ComponentDecl`]
//!   per name, each with the shared prefixes and type.
//! - A binding `= expr` is the `binding` of the component's (or argument's) [`Modification`]:
//!   `Real x = 1` has `modification: Some(Modification { arguments: [], binding: Some(1) })`.
//! - Several `equation` (or `algorithm`) sections of a class are concatenated into one list;
//!   each `algorithm` section stays a separate [`Algorithm`], as Modelica executes each one
//!   as a unit.
//! - Parentheses leave no node: `(a + b)` is the `Binary` node with its span widened to the
//!   parentheses.
//! - A reference with subscripts is an [`ExprKind::Indexed`] ([`ComponentRef`]); one without
//!   is an [`ExprKind::Ref`] of its [`Name`].
//! - `{e for i in r}` and the argument of a reduction `sum(e for i in r)` are both an
//!   [`ExprKind::Comprehension`] (the reduction's only argument).
//! - A declaration's dimensions are those after its name followed by those after its type:
//!   `Real[2] x[3]` is `x` of dimensions `[3, 2]`.
//! - Identifiers keep their spelling; a quoted identifier keeps its quotes (`'my var'`).

use std::fmt;

pub use super::source::Span;

/// An identifier as written, e.g. `x` or `'my var'`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ident {
    pub text: String,
    pub span: Span,
}

/// A dotted name: `Real`, `Modelica.Units.SI.Length`, a component reference `a.b.c`. A global
/// name `.A.B` (looked up from the top level) has an empty first part.
#[derive(Debug, Clone, PartialEq)]
pub struct Name {
    pub parts: Vec<Ident>,
    pub span: Span,
}

impl Name {
    /// The single identifier of an undotted name.
    pub fn as_ident(&self) -> Option<&Ident> {
        match self.parts.as_slice() {
            [only] => Some(only),
            _ => None,
        }
    }

    /// Whether the name is exactly the undotted `text`.
    pub fn is(&self, text: &str) -> bool {
        self.as_ident().is_some_and(|i| i.text == text)
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, part) in self.parts.iter().enumerate() {
            if i > 0 {
                f.write_str(".")?;
            }
            f.write_str(&part.text)?;
        }
        Ok(())
    }
}

/// One subscript of a reference or a dimension of a declaration.
#[derive(Debug, Clone, PartialEq)]
pub enum Subscript {
    /// `:` — the whole dimension (in a declaration: its size comes from the binding).
    Colon(Span),
    /// An index, or a range or vector of indices (a slice).
    Expr(Expr),
}

impl fmt::Display for Subscript {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Subscript::Colon(_) => f.write_str(":"),
            Subscript::Expr(e) => write!(f, "{e}"),
        }
    }
}

/// Writes `[s1, s2]` (nothing for no subscripts).
fn write_subscripts(f: &mut fmt::Formatter<'_>, subscripts: &[Subscript]) -> fmt::Result {
    if subscripts.is_empty() {
        return Ok(());
    }
    f.write_str("[")?;
    for (i, s) in subscripts.iter().enumerate() {
        if i > 0 {
            f.write_str(", ")?;
        }
        write!(f, "{s}")?;
    }
    f.write_str("]")
}

/// A component reference with subscripts, `a[1].b[i, :]`: `subscripts[k]` are those of
/// `name.parts[k]` (empty where it has none).
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentRef {
    pub name: Name,
    pub subscripts: Vec<Vec<Subscript>>,
    pub span: Span,
}

impl ComponentRef {
    /// The reference `name` without subscripts.
    pub fn plain(name: Name) -> ComponentRef {
        let span = name.span;
        ComponentRef { subscripts: vec![Vec::new(); name.parts.len()], name, span }
    }

    pub fn has_subscripts(&self) -> bool {
        self.subscripts.iter().any(|s| !s.is_empty())
    }
}

impl fmt::Display for ComponentRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, part) in self.name.parts.iter().enumerate() {
            if i > 0 {
                f.write_str(".")?;
            }
            f.write_str(&part.text)?;
            write_subscripts(f, self.subscripts.get(i).map_or(&[], |s| s.as_slice()))?;
        }
        Ok(())
    }
}

/// `i in range` of a for-equation, an array constructor or a reduction.
#[derive(Debug, Clone, PartialEq)]
pub struct ForIndex {
    pub index: Ident,
    /// A range `a:b` or any vector expression; `None` for `for i loop`, whose range is the
    /// dimension the index subscripts.
    pub range: Option<Expr>,
}

impl fmt::Display for ForIndex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.range {
            Some(range) => write!(f, "{} in {range}", self.index.text),
            None => f.write_str(&self.index.text),
        }
    }
}

/// A whole `.mo` file.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredDefinition {
    /// `within Name;` (`within;` and no clause are both `None`).
    pub within: Option<Name>,
    /// At least one.
    pub classes: Vec<ClassDef>,
}

/// The kind of a class definition; the keyword `class` is read as `Model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ClassKind {
    Model,
    Block,
    Function,
    Record,
    Type,
    Package,
    Connector,
}

impl ClassKind {
    pub fn keyword(self) -> &'static str {
        match self {
            ClassKind::Model => "model",
            ClassKind::Block => "block",
            ClassKind::Function => "function",
            ClassKind::Record => "record",
            ClassKind::Type => "type",
            ClassKind::Package => "package",
            ClassKind::Connector => "connector",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Visibility {
    #[default]
    Public,
    Protected,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ClassDef {
    pub kind: ClassKind,
    pub name: Ident,
    pub partial: bool,
    pub encapsulated: bool,
    pub is_final: bool,
    /// `replaceable`: a modification may redeclare the class (`redeclare model M = N`).
    pub replaceable: bool,
    /// `constrainedby Name` of a replaceable class (its modification is not kept).
    pub constraint: Option<Name>,
    /// `expandable connector`: its elements are those connections add (section 9.1.3).
    pub expandable: bool,
    /// The section a nested class is defined in; `Public` for top-level classes.
    pub visibility: Visibility,
    /// The string after the name (long form) or after the modification (short form).
    pub description: Option<String>,
    pub body: ClassBody,
    /// From the first prefix to the end name (long form) or the end of the comment (short).
    pub span: Span,
}

impl ClassDef {
    /// The class annotation (`annotation(...)` in the body, or after a short definition).
    pub fn annotation(&self) -> Option<&Modification> {
        match &self.body {
            ClassBody::Long { annotation, .. } | ClassBody::Short { annotation, .. } | ClassBody::Enumeration { annotation, .. } => {
                annotation.as_ref()
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum ClassBody {
    /// `model Name "description" … end Name;`
    Long {
        elements: Vec<Element>,
        equations: Vec<Equation>,
        initial_equations: Vec<Equation>,
        algorithms: Vec<Algorithm>,
        initial_algorithms: Vec<Algorithm>,
        annotation: Option<Modification>,
    },
    /// `type Length = Real(unit = "m") "description" annotation(...);`, or with a causality,
    /// `connector RealInput = input Real;`.
    Short {
        causality: Option<Causality>,
        base: Name,
        /// `type Vector3 = Real[3]`: the dimensions of the base, outermost first.
        dimensions: Vec<Subscript>,
        /// A class modification only: its `binding` is always `None`.
        modification: Option<Modification>,
        annotation: Option<Modification>,
    },
    /// `type E = enumeration(one "first", two) "description";`
    Enumeration {
        /// The literals in order, each with its description.
        literals: Vec<(Ident, Option<String>)>,
        annotation: Option<Modification>,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// `extends Base(modification) annotation(...);`
    Extends {
        base: Name,
        /// A class modification only: its `binding` is always `None`.
        modification: Option<Modification>,
        annotation: Option<Modification>,
        visibility: Visibility,
        /// From `extends` to the end of the modification or annotation.
        span: Span,
    },
    Component(ComponentDecl),
    Class(ClassDef),
    /// `import A.B.C;` (alias `C`) or `import X = A.B.C;` (alias `X`): `alias` stands for the
    /// class or constant `name` in the class's lookup.
    Import {
        alias: Ident,
        name: Name,
        span: Span,
    },
}

/// `parameter` / `constant` / `discrete`; `None` in [`Prefixes`] is continuous.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Parameter,
    Discrete,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    Input,
    Output,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Prefixes {
    /// `flow`: a connector's through variable, summed to zero in a connection.
    pub flow: bool,
    pub variability: Option<Variability>,
    pub causality: Option<Causality>,
    pub is_final: bool,
    pub visibility: Visibility,
    /// `replaceable`: a modification may redeclare the component with another type.
    pub replaceable: bool,
}

/// One declared component: `parameter Real k(unit = "N/m") = 300e3 "stiffness";`.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentDecl {
    pub prefixes: Prefixes,
    pub type_name: Name,
    pub name: Ident,
    /// Array dimensions, outermost first (empty for a scalar).
    pub dimensions: Vec<Subscript>,
    /// `(arguments)`, `= binding` or both.
    pub modification: Option<Modification>,
    /// `if condition`: a conditional component, there only where the condition is true.
    pub condition: Option<Expr>,
    /// `constrainedby Name` of a replaceable component (its modification is not kept).
    pub constraint: Option<Name>,
    pub description: Option<String>,
    pub annotation: Option<Modification>,
    /// The declarator: from the name to the end of its description or annotation (the
    /// prefixes and type are shared by every name of the declaration).
    pub span: Span,
}

impl ComponentDecl {
    /// The binding equation `= expr`, if any.
    pub fn binding(&self) -> Option<&Expr> {
        self.modification.as_ref()?.binding.as_ref()
    }
}

/// A modification `(arguments) = binding`, with either part optional, or an annotation's
/// content `annotation(arguments)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Modification {
    pub arguments: Vec<Argument>,
    pub binding: Option<Expr>,
    /// From `(` (or `=` when there are no arguments; the keyword for an annotation) to the
    /// end of the binding or `)`.
    pub span: Span,
}

impl Modification {
    /// The last argument whose path is exactly `name` (undotted), e.g. `experiment`.
    pub fn argument(&self, name: &str) -> Option<&Argument> {
        self.arguments.iter().rev().find(|a| a.path.is(name))
    }
}

/// One argument of a modification: `final b(start = 2) = 3 "description"`.
#[derive(Debug, Clone, PartialEq)]
pub struct Argument {
    /// `each`: the value applies to every element of an array component.
    pub each: bool,
    /// `redeclare model M = N` or `redeclare Type c(…)`: the new class or component (its
    /// name is `path`; `modification` is then `None`).
    pub redeclared: Option<Box<Element>>,
    pub is_final: bool,
    /// The modified element, e.g. `start`, `b` or `b.c`.
    pub path: Name,
    pub modification: Option<Modification>,
    pub description: Option<String>,
    pub span: Span,
}

impl Argument {
    /// The value `= expr` of the argument, if any.
    pub fn binding(&self) -> Option<&Expr> {
        self.modification.as_ref()?.binding.as_ref()
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Equation {
    /// `lhs = rhs "description" annotation(...);` — the span covers `lhs = rhs`.
    Simple {
        lhs: Expr,
        rhs: Expr,
        description: Option<String>,
        annotation: Option<Modification>,
        span: Span,
    },
    /// `assert(condition, message, level);` — a function-call equation (the only one read);
    /// the span covers the call.
    Assert {
        /// The call, an [`ExprKind::Call`] of `assert`.
        call: Expr,
        span: Span,
    },
    /// `reinit(x, value);` (inside a when-equation); the span covers the call.
    Reinit {
        /// The call, an [`ExprKind::Call`] of `reinit`.
        call: Expr,
        span: Span,
    },
    /// `terminate(message);` (inside a when-equation); the span covers the call.
    Terminate {
        /// The call, an [`ExprKind::Call`] of `terminate`.
        call: Expr,
        span: Span,
    },
    /// `when c1 then … elsewhen c2 then … end when;` — the span runs from `when` to `end when`.
    When {
        branches: Vec<(Expr, Vec<Equation>)>,
        span: Span,
    },
    /// `connect(a, b);` of two connectors; the span covers the call.
    Connect {
        a: ComponentRef,
        b: ComponentRef,
        span: Span,
    },
    /// `for i in r, j in s loop … end for;` — the span runs from `for` to `end for`.
    For {
        indices: Vec<ForIndex>,
        body: Vec<Equation>,
        span: Span,
    },
    /// `if c1 then … elseif c2 then … else … end if;` — the span runs from `if` to `end if`.
    If {
        branches: Vec<(Expr, Vec<Equation>)>,
        otherwise: Vec<Equation>,
        description: Option<String>,
        annotation: Option<Modification>,
        span: Span,
    },
}

impl Equation {
    pub fn span(&self) -> Span {
        match self {
            Equation::Simple { span, .. }
            | Equation::If { span, .. }
            | Equation::Assert { span, .. }
            | Equation::Reinit { span, .. }
            | Equation::Terminate { span, .. }
            | Equation::Connect { span, .. }
            | Equation::For { span, .. }
            | Equation::When { span, .. } => *span,
        }
    }
}

/// One `algorithm` section; its span covers the keyword(s) and the statements.
#[derive(Debug, Clone, PartialEq)]
pub struct Algorithm {
    pub statements: Vec<Statement>,
    pub span: Span,
}

/// A statement of an algorithm section. Descriptions and annotations written after
/// statements are parsed and dropped.
#[derive(Debug, Clone, PartialEq)]
pub enum Statement {
    /// `target := value;`
    Assign {
        target: ComponentRef,
        value: Expr,
        span: Span,
    },
    /// `assert(condition, message, level);`; the span covers the call.
    Assert {
        /// The call, an [`ExprKind::Call`] of `assert`.
        call: Expr,
        span: Span,
    },
    If {
        branches: Vec<(Expr, Vec<Statement>)>,
        otherwise: Vec<Statement>,
        span: Span,
    },
    /// `for i in r, j in s loop … end for;`
    For {
        indices: Vec<ForIndex>,
        body: Vec<Statement>,
        span: Span,
    },
    While {
        condition: Expr,
        body: Vec<Statement>,
        span: Span,
    },
    Return {
        span: Span,
    },
    Break {
        span: Span,
    },
}

impl Statement {
    pub fn span(&self) -> Span {
        match self {
            Statement::Assign { span, .. }
            | Statement::Assert { span, .. }
            | Statement::If { span, .. }
            | Statement::For { span, .. }
            | Statement::While { span, .. }
            | Statement::Return { span }
            | Statement::Break { span } => *span,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// A literal with a fraction or an exponent: `1.5`, `1.`, `1e3`.
    Real(f64),
    /// A literal of digits only: `42`.
    Integer(i64),
    Boolean(bool),
    /// A string literal with its escapes resolved.
    String(String),
    /// A component reference `a.b.c` (not `time`).
    Ref(Name),
    /// `f(x, y = 2)`; `der(x)`, `initial()`, `sin(x)` are calls like any other.
    Call {
        function: Name,
        args: Vec<Expr>,
        named: Vec<(Ident, Expr)>,
    },
    Unary {
        op: UnaryOp,
        operand: Box<Expr>,
    },
    Binary {
        op: BinaryOp,
        lhs: Box<Expr>,
        rhs: Box<Expr>,
    },
    /// `if c1 then e1 elseif c2 then e2 else e3`.
    If {
        branches: Vec<(Expr, Expr)>,
        otherwise: Box<Expr>,
    },
    /// The built-in variable `time`.
    Time,
    /// `{a, b, c}`.
    Array(Vec<Expr>),
    /// `[a, b; c, d]`, row by row.
    Matrix(Vec<Vec<Expr>>),
    /// A reference with subscripts, `x[2]`, `m[i].s`, `A[:, 1]`.
    Indexed(ComponentRef),
    /// `start:stop` or `start:step:stop`.
    Range {
        start: Box<Expr>,
        step: Option<Box<Expr>>,
        stop: Box<Expr>,
    },
    /// `end` in a subscript: the size of the dimension it subscripts.
    End,
    /// `{body for i in r, j in s}`, also the argument of a reduction `sum(body for i in r)`.
    Comprehension {
        body: Box<Expr>,
        indices: Vec<ForIndex>,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum UnaryOp {
    /// `-x`
    Neg,
    /// `+x`
    Plus,
    /// `not x`
    Not,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    /// `^`
    Pow,
    Lt,
    Le,
    Gt,
    Ge,
    /// `==`
    Eq,
    /// `<>`
    Ne,
    And,
    Or,
    /// `.+`, `.-`, `.*`, `./`, `.^`: element-wise, a scalar operand applied to every element.
    ElemAdd,
    ElemSub,
    ElemMul,
    ElemDiv,
    ElemPow,
}

impl BinaryOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
            BinaryOp::Pow => "^",
            BinaryOp::Lt => "<",
            BinaryOp::Le => "<=",
            BinaryOp::Gt => ">",
            BinaryOp::Ge => ">=",
            BinaryOp::Eq => "==",
            BinaryOp::Ne => "<>",
            BinaryOp::And => "and",
            BinaryOp::Or => "or",
            BinaryOp::ElemAdd => ".+",
            BinaryOp::ElemSub => ".-",
            BinaryOp::ElemMul => ".*",
            BinaryOp::ElemDiv => "./",
            BinaryOp::ElemPow => ".^",
        }
    }

    /// The operator's level in Modelica's grammar, as in [`Precedence`].
    fn precedence(self) -> Precedence {
        match self {
            BinaryOp::Or => Precedence::Or,
            BinaryOp::And => Precedence::And,
            BinaryOp::Lt
            | BinaryOp::Le
            | BinaryOp::Gt
            | BinaryOp::Ge
            | BinaryOp::Eq
            | BinaryOp::Ne => Precedence::Relation,
            BinaryOp::Add | BinaryOp::Sub | BinaryOp::ElemAdd | BinaryOp::ElemSub => Precedence::Arithmetic,
            BinaryOp::Mul | BinaryOp::Div | BinaryOp::ElemMul | BinaryOp::ElemDiv => Precedence::Term,
            BinaryOp::Pow | BinaryOp::ElemPow => Precedence::Factor,
        }
    }
}

/// Grammar levels of Modelica expressions (§3.3, appendix A.2.7), lowest first: what may
/// appear where without parentheses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Precedence {
    If,
    /// `a:b:c`, whose operands are at `Or`.
    Range,
    Or,
    And,
    Not,
    Relation,
    /// `[+|-] term { (+|-) term }`
    Arithmetic,
    Term,
    Factor,
    Primary,
}

impl Expr {
    fn precedence(&self) -> Precedence {
        match &self.kind {
            ExprKind::If { .. } => Precedence::If,
            ExprKind::Range { .. } => Precedence::Range,
            ExprKind::Binary { op, .. } => op.precedence(),
            ExprKind::Unary {
                op: UnaryOp::Not, ..
            } => Precedence::Not,
            ExprKind::Unary { .. } => Precedence::Arithmetic,
            ExprKind::Integer(i) if *i < 0 => Precedence::If,
            ExprKind::Real(r) if r.is_sign_negative() => Precedence::If,
            _ => Precedence::Primary,
        }
    }

    /// Writes `self`, parenthesised unless it is at least at level `min`.
    fn write_at(&self, f: &mut fmt::Formatter<'_>, min: Precedence) -> fmt::Result {
        if self.precedence() < min {
            write!(f, "({self})")
        } else {
            write!(f, "{self}")
        }
    }
}

/// Modelica source for the expression, with the parentheses its structure needs (and no
/// others), so that parsing the text gives the same tree back.
impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            ExprKind::Real(r) => write!(f, "{r:?}"),
            ExprKind::Integer(i) => write!(f, "{i}"),
            ExprKind::Boolean(b) => write!(f, "{b}"),
            ExprKind::String(s) => {
                f.write_str("\"")?;
                for c in s.chars() {
                    match c {
                        '"' => f.write_str("\\\"")?,
                        '\\' => f.write_str("\\\\")?,
                        '\n' => f.write_str("\\n")?,
                        c => write!(f, "{c}")?,
                    }
                }
                f.write_str("\"")
            }
            ExprKind::Ref(name) => write!(f, "{name}"),
            ExprKind::Indexed(reference) => write!(f, "{reference}"),
            ExprKind::Range { start, step, stop } => {
                start.write_at(f, Precedence::Or)?;
                if let Some(step) = step {
                    f.write_str(":")?;
                    step.write_at(f, Precedence::Or)?;
                }
                f.write_str(":")?;
                stop.write_at(f, Precedence::Or)
            }
            ExprKind::Comprehension { body, indices } => {
                f.write_str("{")?;
                write_comprehension(f, body, indices)?;
                f.write_str("}")
            }
            ExprKind::Call { function, args, .. } if matches!(args.as_slice(), [Expr { kind: ExprKind::Comprehension { .. }, .. }]) => {
                let ExprKind::Comprehension { body, indices } = &args[0].kind else { unreachable!() };
                write!(f, "{function}(")?;
                write_comprehension(f, body, indices)?;
                f.write_str(")")
            }
            ExprKind::Time => f.write_str("time"),
            ExprKind::End => f.write_str("end"),
            ExprKind::Call {
                function,
                args,
                named,
            } => {
                write!(f, "{function}(")?;
                let mut first = true;
                for arg in args {
                    if !first {
                        f.write_str(", ")?;
                    }
                    first = false;
                    write!(f, "{arg}")?;
                }
                for (name, arg) in named {
                    if !first {
                        f.write_str(", ")?;
                    }
                    first = false;
                    write!(f, "{} = {arg}", name.text)?;
                }
                f.write_str(")")
            }
            ExprKind::Unary { op, operand } => {
                f.write_str(match op {
                    UnaryOp::Neg => "-",
                    UnaryOp::Plus => "+",
                    UnaryOp::Not => "not ",
                })?;
                let min = if *op == UnaryOp::Not {
                    Precedence::Relation
                } else {
                    Precedence::Term
                };
                operand.write_at(f, min)
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let level = op.precedence();
                let (left, right) = match level {
                    // Relations and `^` do not chain: both operands one level up.
                    Precedence::Relation | Precedence::Factor => {
                        (next_level(level), next_level(level))
                    }
                    // Left-associative: the left operand may be at the same level.
                    _ => (level, next_level(level)),
                };
                lhs.write_at(f, left)?;
                write!(f, " {} ", op.symbol())?;
                rhs.write_at(f, right)
            }
            ExprKind::If {
                branches,
                otherwise,
            } => {
                for (i, (condition, value)) in branches.iter().enumerate() {
                    f.write_str(if i == 0 { "if " } else { " elseif " })?;
                    condition.write_at(f, Precedence::Or)?;
                    f.write_str(" then ")?;
                    value.write_at(f, Precedence::Or)?;
                }
                write!(f, " else {otherwise}")
            }
            ExprKind::Array(items) => {
                f.write_str("{")?;
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{item}")?;
                }
                f.write_str("}")
            }
            ExprKind::Matrix(rows) => {
                f.write_str("[")?;
                for (i, row) in rows.iter().enumerate() {
                    if i > 0 {
                        f.write_str("; ")?;
                    }
                    for (j, item) in row.iter().enumerate() {
                        if j > 0 {
                            f.write_str(", ")?;
                        }
                        write!(f, "{item}")?;
                    }
                }
                f.write_str("]")
            }
        }
    }
}

/// `body for i in r, j in s`, the inside of a comprehension or a reduction's argument.
fn write_comprehension(f: &mut fmt::Formatter<'_>, body: &Expr, indices: &[ForIndex]) -> fmt::Result {
    write!(f, "{body} for ")?;
    for (i, index) in indices.iter().enumerate() {
        if i > 0 {
            f.write_str(", ")?;
        }
        write!(f, "{index}")?;
    }
    Ok(())
}

fn next_level(level: Precedence) -> Precedence {
    match level {
        Precedence::If => Precedence::Range,
        Precedence::Range => Precedence::Or,
        Precedence::Or => Precedence::And,
        Precedence::And => Precedence::Not,
        Precedence::Not => Precedence::Relation,
        Precedence::Relation => Precedence::Arithmetic,
        Precedence::Arithmetic => Precedence::Term,
        Precedence::Term => Precedence::Factor,
        Precedence::Factor | Precedence::Primary => Precedence::Primary,
    }
}
