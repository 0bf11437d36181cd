//! The flat model: every variable of the instance hierarchy under its dotted name, and every
//! equation as a residual `lhs − rhs = 0` over those variables. `der(x)` is a variable of its
//! own, linked to its state. This is the output of flattening and the input of the
//! structural analysis.

use crate::expr::Expr;

/// Byte range of the source a flat element came from, for diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Origin {
    pub start: u32,
    pub end: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Parameter,
    Discrete,
    Continuous,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Input,
    Output,
    Local,
}

/// What a variable is: declared in the model, or made by moc for the model's events. The
/// variables moc makes are not in the FMU's interface; they live in the store's internal slots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Declared,
    /// `pre(v)`: the left limit of variable `v` at an event, `v` itself between events; set by
    /// the event iteration, a known of the equations.
    Pre(usize),
    /// The value of a relation that generates events (a Boolean unknown computed at events and
    /// held between them); its event indicator is in [`FlatModel::indicators`].
    Relation,
    /// The value relation `r` had when the current event began, before its rounds: where the
    /// relation's indicator is exactly zero at an event, the relation takes the other value
    /// (the host located the crossing on that point).
    LeftLimit(usize),
    /// The value of one condition of a when-equation (a Boolean unknown computed at events).
    Condition,
    /// `sample(start, interval)`: true during the event iteration at a sample instant; set by
    /// the event iteration, see [`FlatModel::samples`].
    Sample,
    /// The number of the next instant of a `sample` (a Real, so that it cannot overflow).
    SampleCount,
    /// `initial()`: true during the initialization.
    Initial,
}

/// One scalar variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Dotted name (`mount.c`), or `der(x)` for a derivative.
    pub name: String,
    pub ty: Type,
    pub variability: Variability,
    pub causality: Causality,
    /// Binding equation of a parameter or constant (`parameter Real k = 2·m`).
    pub binding: Option<Expr>,
    pub start: Option<Expr>,
    pub fixed: Option<bool>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub quantity: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub description: String,
    /// For `der(x)`: the index of `x`.
    pub derivative_of: Option<usize>,
    pub role: Role,
    pub origin: Origin,
}

impl Variable {
    pub fn new(name: impl Into<String>, ty: Type, variability: Variability, causality: Causality, origin: Origin) -> Variable {
        Variable {
            name: name.into(),
            ty,
            variability,
            causality,
            binding: None,
            start: None,
            fixed: None,
            unit: None,
            display_unit: None,
            quantity: None,
            min: None,
            max: None,
            nominal: None,
            description: String::new(),
            derivative_of: None,
            role: Role::Declared,
            origin,
        }
    }

    /// A variable moc makes for the events ([`Role`]), not in the FMU's interface.
    pub fn hidden(name: impl Into<String>, ty: Type, role: Role, origin: Origin) -> Variable {
        Variable { role, ..Variable::new(name, ty, Variability::Discrete, Causality::Local, origin) }
    }

    pub fn is_hidden(&self) -> bool {
        self.role != Role::Declared
    }

    /// Whether the variable changes only at events: Integers, Booleans, discrete Reals and
    /// what moc makes for the events.
    pub fn is_discrete(&self) -> bool {
        self.variability == Variability::Discrete || self.ty != Type::Real || self.is_hidden()
    }

    pub fn is_parameter(&self) -> bool {
        matches!(self.variability, Variability::Parameter | Variability::Constant)
    }
}

/// `residual = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Equation {
    pub residual: Expr,
    pub origin: Origin,
    /// `Some((v, value))` for an equation that computes `v := value` and nothing else: the
    /// equations of Integers and Booleans, of when-equations (`value` then keeps `pre(v)` unless
    /// the clause fires) and of the relations and conditions moc makes. `residual` is then
    /// `v − value`.
    pub assigns: Option<(usize, Expr)>,
    /// The equation comes from a when-equation.
    pub in_when: bool,
}

impl Equation {
    pub fn residual(residual: Expr, origin: Origin) -> Equation {
        Equation { residual, origin, assigns: None, in_when: false }
    }

    pub fn assignment(v: usize, value: Expr, origin: Origin) -> Equation {
        Equation { residual: Expr::sub(Expr::Var(v), value.clone()), origin, assigns: Some((v, value)), in_when: false }
    }
}

/// An event indicator: the relation variable it belongs to and `z`, positive exactly where the
/// relation is true (`a − b` for `a > b` and `a >= b`, `b − a` for `a < b` and `a <= b`).
#[derive(Debug, Clone, PartialEq)]
pub struct Indicator {
    pub relation: usize,
    /// The relation's value when the event began ([`Role::LeftLimit`]).
    pub left: usize,
    pub z: Expr,
}

/// `sample(start, interval)`: the Boolean `active` is true at `start + k·interval`, `k` from
/// `count`, whose instants are time events.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub active: usize,
    pub count: usize,
    pub start: Expr,
    pub interval: Expr,
}

/// `reinit(state, value)` in a when-clause that fires when `fire` is true.
#[derive(Debug, Clone, PartialEq)]
pub struct Reinit {
    pub state: usize,
    pub value: Expr,
    pub fire: Expr,
    pub origin: Origin,
}

/// `terminate(message)` in a when-clause that fires when `fire` is true.
#[derive(Debug, Clone, PartialEq)]
pub struct Termination {
    pub fire: Expr,
    pub message: String,
    pub origin: Origin,
}

/// An `assert(condition, message, level)` equation.
#[derive(Debug, Clone, PartialEq)]
pub struct Assertion {
    pub condition: Expr,
    pub message: String,
    /// `level = AssertionLevel.warning`: a violation is logged, the simulation goes on.
    pub warning: bool,
    pub origin: Origin,
}

/// A statement of a user function's algorithm.
#[derive(Debug, Clone, PartialEq)]
pub enum Statement {
    /// `local := value` (locals are numbered: inputs, then outputs, then protected).
    Assign(usize, Expr),
    If(Vec<(Expr, Vec<Statement>)>, Vec<Statement>),
    /// `for local in from:step:to loop body end for`.
    For { index: usize, from: Expr, step: Expr, to: Expr, body: Vec<Statement> },
    While(Expr, Vec<Statement>),
    Return,
    Break,
}

/// A user function with Real inputs and one Real output. In its body `Expr::Var(i)` is local
/// `i`: its inputs first, then its output, then its protected variables.
#[derive(Debug, Clone, PartialEq)]
pub struct Function {
    pub name: String,
    pub inputs: Vec<String>,
    pub output: String,
    pub locals: Vec<String>,
    /// Default values of the output and protected variables, evaluated before the body.
    pub defaults: Vec<(usize, Expr)>,
    pub body: Vec<Statement>,
}

/// `annotation(experiment(...))`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Experiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub interval: Option<f64>,
}

/// A flattened model.
#[derive(Debug, Clone, PartialEq)]
pub struct FlatModel {
    pub name: String,
    pub description: String,
    pub variables: Vec<Variable>,
    pub equations: Vec<Equation>,
    pub initial_equations: Vec<Equation>,
    /// `assert(…)` equations: checked after the variables are computed, at initialization
    /// and after every step.
    pub assertions: Vec<Assertion>,
    /// Event indicators of the relations that generate events.
    pub indicators: Vec<Indicator>,
    pub samples: Vec<Sample>,
    pub reinits: Vec<Reinit>,
    pub terminations: Vec<Termination>,
    pub functions: Vec<Function>,
    pub experiment: Experiment,
}

impl FlatModel {
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }

    /// Whether the model has events or discrete variables: anything for the event iteration.
    pub fn is_hybrid(&self) -> bool {
        self.variables.iter().any(|v| v.is_hidden() || (v.is_discrete() && !v.is_parameter() && v.causality != Causality::Input))
    }

    /// The states: the variables some `der()` refers to, in order of their derivatives.
    pub fn states(&self) -> Vec<usize> {
        self.variables.iter().filter_map(|v| v.derivative_of).collect()
    }

    /// The derivative variable of state `x`.
    pub fn derivative(&self, x: usize) -> Option<usize> {
        self.variables.iter().position(|v| v.derivative_of == Some(x))
    }

    /// Renders an expression with this model's names.
    pub fn show(&self, e: &Expr) -> String {
        let names = |i: usize| self.variables[i].name.clone();
        let functions = |i: usize| self.functions[i].name.clone();
        crate::expr::Display { expr: e, names: &names, functions: &functions }.to_string()
    }
}
