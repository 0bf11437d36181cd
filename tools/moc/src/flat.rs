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
            origin,
        }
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
    pub functions: Vec<Function>,
    pub experiment: Experiment,
}

impl FlatModel {
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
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
