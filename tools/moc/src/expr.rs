//! Expressions of the flat model: the tree the symbolic stages work on.
//!
//! Variables are referred to by their index in the flat model; `der(x)` is a variable of its
//! own (the derivative of state `x`), so that the structural analysis sees it as an unknown.
//! Constructors fold constants as they build (`0 + e = e`, `1 * e = e`, `0 * e = 0`, numeric
//! sub-trees evaluated), which keeps derivatives and solved forms small.

use std::fmt;

/// Built-in functions of one or two arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Builtin {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Log,
    Log10,
    Sqrt,
    Abs,
    Sign,
    Min,
    Max,
    Floor,
    Ceil,
    Mod,
    Rem,
    Div,
}

impl Builtin {
    pub fn from_name(name: &str) -> Option<Builtin> {
        use Builtin::*;
        Some(match name {
            "sin" => Sin,
            "cos" => Cos,
            "tan" => Tan,
            "asin" => Asin,
            "acos" => Acos,
            "atan" => Atan,
            "atan2" => Atan2,
            "sinh" => Sinh,
            "cosh" => Cosh,
            "tanh" => Tanh,
            "exp" => Exp,
            "log" => Log,
            "log10" => Log10,
            "sqrt" => Sqrt,
            "abs" => Abs,
            "sign" => Sign,
            "min" => Min,
            "max" => Max,
            "floor" => Floor,
            "ceil" => Ceil,
            "mod" => Mod,
            "rem" => Rem,
            "div" => Div,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        use Builtin::*;
        match self {
            Sin => "sin",
            Cos => "cos",
            Tan => "tan",
            Asin => "asin",
            Acos => "acos",
            Atan => "atan",
            Atan2 => "atan2",
            Sinh => "sinh",
            Cosh => "cosh",
            Tanh => "tanh",
            Exp => "exp",
            Log => "log",
            Log10 => "log10",
            Sqrt => "sqrt",
            Abs => "abs",
            Sign => "sign",
            Min => "min",
            Max => "max",
            Floor => "floor",
            Ceil => "ceil",
            Mod => "mod",
            Rem => "rem",
            Div => "div",
        }
    }

    pub fn arity(self) -> usize {
        match self {
            Builtin::Atan2 | Builtin::Min | Builtin::Max | Builtin::Mod | Builtin::Rem | Builtin::Div => 2,
            _ => 1,
        }
    }

    /// Whether the function of Integer arguments is an Integer (abs, sign, min, max, mod, rem,
    /// div); the others are Real.
    pub fn integer_valued(self) -> bool {
        matches!(self, Builtin::Abs | Builtin::Sign | Builtin::Min | Builtin::Max | Builtin::Mod | Builtin::Rem | Builtin::Div)
    }

    /// Where the function is defined for arguments `(a, b)`, when it is not everywhere: the
    /// domain as text, and whether the arguments are in it. `None` for arguments in the domain.
    /// (`mod`, `rem`, `div` by zero are undefined too: Modelica 3.5, 3.7.2.)
    pub fn outside_domain(self, a: f64, b: f64) -> Option<&'static str> {
        use Builtin::*;
        let (inside, domain) = match self {
            Sqrt => (a >= 0.0, "x ≥ 0"),
            Log | Log10 => (a > 0.0, "x > 0"),
            Asin | Acos => ((-1.0..=1.0).contains(&a), "−1 ≤ x ≤ 1"),
            Mod | Rem | Div => (b != 0.0, "y ≠ 0"),
            _ => (true, ""),
        };
        (!inside).then_some(domain)
    }

    /// The value for numeric arguments (Modelica semantics: `mod(x, y) = x − floor(x/y)·y`,
    /// `rem(x, y) = x − div(x, y)·y`, `div` truncates toward zero).
    pub fn apply(self, a: f64, b: f64) -> f64 {
        use Builtin::*;
        match self {
            Sin => a.sin(),
            Cos => a.cos(),
            Tan => a.tan(),
            Asin => a.asin(),
            Acos => a.acos(),
            Atan => a.atan(),
            Atan2 => a.atan2(b),
            Sinh => a.sinh(),
            Cosh => a.cosh(),
            Tanh => a.tanh(),
            Exp => a.exp(),
            Log => a.ln(),
            Log10 => a.log10(),
            Sqrt => a.sqrt(),
            Abs => a.abs(),
            Sign => {
                if a > 0.0 {
                    1.0
                } else if a < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            Min => a.min(b),
            Max => a.max(b),
            Floor => a.floor(),
            Ceil => a.ceil(),
            Mod => a - (a / b).floor() * b,
            Rem => a - (a / b).trunc() * b,
            Div => (a / b).trunc(),
        }
    }
}

/// Relational operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Relation {
    Less,
    LessEqual,
    Greater,
    GreaterEqual,
    Equal,
    NotEqual,
}

impl Relation {
    pub fn symbol(self) -> &'static str {
        match self {
            Relation::Less => "<",
            Relation::LessEqual => "<=",
            Relation::Greater => ">",
            Relation::GreaterEqual => ">=",
            Relation::Equal => "==",
            Relation::NotEqual => "!=",
        }
    }

    pub fn apply(self, a: f64, b: f64) -> bool {
        match self {
            Relation::Less => a < b,
            Relation::LessEqual => a <= b,
            Relation::Greater => a > b,
            Relation::GreaterEqual => a >= b,
            Relation::Equal => a == b,
            Relation::NotEqual => a != b,
        }
    }
}

/// A flat expression. Booleans are 1.0 and 0.0 where a number is needed.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Const(f64),
    /// Variable `i` of the flat model (a state's derivative is a variable too).
    Var(usize),
    Time,
    Neg(Box<Expr>),
    Add(Box<Expr>, Box<Expr>),
    Sub(Box<Expr>, Box<Expr>),
    Mul(Box<Expr>, Box<Expr>),
    Div(Box<Expr>, Box<Expr>),
    Pow(Box<Expr>, Box<Expr>),
    Call(Builtin, Vec<Expr>),
    /// A user function with one output, by index in the flat model's functions.
    Function(usize, Vec<Expr>),
    Compare(Relation, Box<Expr>, Box<Expr>),
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
    Not(Box<Expr>),
    If(Box<Expr>, Box<Expr>, Box<Expr>),
}

use Expr::*;

// The constructors take their operands by value and fold constants; they are not the operator
// traits, and a guard on each folded constant reads more plainly than float patterns.
#[allow(clippy::should_implement_trait, clippy::redundant_guards)]
impl Expr {
    pub fn constant(&self) -> Option<f64> {
        match self {
            Const(c) => Some(*c),
            _ => None,
        }
    }

    pub fn neg(e: Expr) -> Expr {
        match e {
            Const(c) => Const(-c),
            Neg(inner) => *inner,
            other => Neg(Box::new(other)),
        }
    }

    pub fn add(a: Expr, b: Expr) -> Expr {
        match (a.constant(), b.constant()) {
            (Some(x), Some(y)) => Const(x + y),
            (Some(x), _) if x == 0.0 => b,
            (_, Some(y)) if y == 0.0 => a,
            _ => match b {
                Neg(inner) => Sub(Box::new(a), inner),
                b => Add(Box::new(a), Box::new(b)),
            },
        }
    }

    pub fn sub(a: Expr, b: Expr) -> Expr {
        match (a.constant(), b.constant()) {
            (Some(x), Some(y)) => Const(x - y),
            (Some(x), _) if x == 0.0 => Expr::neg(b),
            (_, Some(y)) if y == 0.0 => a,
            _ => Sub(Box::new(a), Box::new(b)),
        }
    }

    pub fn mul(a: Expr, b: Expr) -> Expr {
        match (a.constant(), b.constant()) {
            (Some(x), Some(y)) => Const(x * y),
            (Some(x), _) | (_, Some(x)) if x == 0.0 => Const(0.0),
            (Some(x), _) if x == 1.0 => b,
            (_, Some(y)) if y == 1.0 => a,
            (Some(x), _) if x == -1.0 => Expr::neg(b),
            (_, Some(y)) if y == -1.0 => Expr::neg(a),
            _ => Mul(Box::new(a), Box::new(b)),
        }
    }

    pub fn div(a: Expr, b: Expr) -> Expr {
        match (a.constant(), b.constant()) {
            (Some(x), Some(y)) if y != 0.0 => Const(x / y),
            (Some(x), _) if x == 0.0 => Const(0.0),
            (_, Some(y)) if y == 1.0 => a,
            _ => Div(Box::new(a), Box::new(b)),
        }
    }

    pub fn pow(a: Expr, b: Expr) -> Expr {
        match (a.constant(), b.constant()) {
            (Some(x), Some(y)) => Const(x.powf(y)),
            (_, Some(y)) if y == 1.0 => a,
            (_, Some(y)) if y == 0.0 => Const(1.0),
            _ => Pow(Box::new(a), Box::new(b)),
        }
    }

    pub fn call(f: Builtin, args: Vec<Expr>) -> Expr {
        let values: Option<Vec<f64>> = args.iter().map(Expr::constant).collect();
        match values {
            Some(v) => Const(f.apply(v[0], v.get(1).copied().unwrap_or(0.0))),
            None => Call(f, args),
        }
    }

    pub fn if_then_else(c: Expr, a: Expr, b: Expr) -> Expr {
        match c.constant() {
            Some(v) if v != 0.0 => a,
            Some(_) => b,
            None if a == b => a,
            None => If(Box::new(c), Box::new(a), Box::new(b)),
        }
    }

    /// Calls `f` on every direct sub-expression.
    pub fn children(&self) -> Vec<&Expr> {
        match self {
            Const(_) | Var(_) | Time => vec![],
            Neg(a) | Not(a) => vec![a],
            Add(a, b) | Sub(a, b) | Mul(a, b) | Div(a, b) | Pow(a, b) | Compare(_, a, b) | And(a, b) | Or(a, b) => vec![a, b],
            Call(_, args) | Function(_, args) => args.iter().collect(),
            If(c, a, b) => vec![c, a, b],
        }
    }

    /// Whether variable `v` occurs in the expression.
    pub fn contains(&self, v: usize) -> bool {
        match self {
            Var(i) => *i == v,
            other => other.children().iter().any(|c| c.contains(v)),
        }
    }

    /// Whether `time` occurs.
    pub fn has_time(&self) -> bool {
        matches!(self, Time) || self.children().iter().any(|c| c.has_time())
    }

    /// The variables that occur, each once, in order of first occurrence.
    pub fn variables(&self) -> Vec<usize> {
        let mut out = Vec::new();
        self.collect_variables(&mut out);
        out
    }

    fn collect_variables(&self, out: &mut Vec<usize>) {
        match self {
            Var(i) => {
                if !out.contains(i) {
                    out.push(*i)
                }
            }
            other => other.children().iter().for_each(|c| c.collect_variables(out)),
        }
    }

    /// The expression with variables replaced by `f(index)` where it returns `Some`.
    pub fn substitute(&self, f: &dyn Fn(usize) -> Option<Expr>) -> Expr {
        let s = |e: &Expr| e.substitute(f);
        match self {
            Var(i) => f(*i).unwrap_or(Var(*i)),
            Const(_) | Time => self.clone(),
            Neg(a) => Expr::neg(s(a)),
            Not(a) => match s(a) {
                Const(x) => Const(if x == 0.0 { 1.0 } else { 0.0 }),
                x => Not(Box::new(x)),
            },
            Add(a, b) => Expr::add(s(a), s(b)),
            Sub(a, b) => Expr::sub(s(a), s(b)),
            Mul(a, b) => Expr::mul(s(a), s(b)),
            Div(a, b) => Expr::div(s(a), s(b)),
            Pow(a, b) => Expr::pow(s(a), s(b)),
            // Comparisons and logic of constants fold, as the arithmetic does.
            Compare(r, a, b) => match (s(a), s(b)) {
                (Const(x), Const(y)) => Const(if r.apply(x, y) { 1.0 } else { 0.0 }),
                (x, y) => Compare(*r, Box::new(x), Box::new(y)),
            },
            And(a, b) => match (s(a), s(b)) {
                (Const(x), Const(y)) => Const(if x != 0.0 && y != 0.0 { 1.0 } else { 0.0 }),
                (x, y) => And(Box::new(x), Box::new(y)),
            },
            Or(a, b) => match (s(a), s(b)) {
                (Const(x), Const(y)) => Const(if x != 0.0 || y != 0.0 { 1.0 } else { 0.0 }),
                (x, y) => Or(Box::new(x), Box::new(y)),
            },
            Call(g, args) => Expr::call(*g, args.iter().map(s).collect()),
            Function(g, args) => Function(*g, args.iter().map(s).collect()),
            If(c, a, b) => Expr::if_then_else(s(c), s(a), s(b)),
        }
    }

    /// Numeric value with variables from `value` (user functions through `function`).
    pub fn eval(&self, value: &dyn Fn(usize) -> f64, time: f64, function: &dyn Fn(usize, &[f64]) -> f64) -> f64 {
        let e = |x: &Expr| x.eval(value, time, function);
        let truth = |b: bool| if b { 1.0 } else { 0.0 };
        match self {
            Const(c) => *c,
            Var(i) => value(*i),
            Time => time,
            Neg(a) => -e(a),
            Add(a, b) => e(a) + e(b),
            Sub(a, b) => e(a) - e(b),
            Mul(a, b) => e(a) * e(b),
            Div(a, b) => e(a) / e(b),
            Pow(a, b) => e(a).powf(e(b)),
            Call(f, args) => f.apply(e(&args[0]), args.get(1).map(e).unwrap_or(0.0)),
            Function(f, args) => {
                let values: Vec<f64> = args.iter().map(e).collect();
                function(*f, &values)
            }
            Compare(r, a, b) => truth(r.apply(e(a), e(b))),
            And(a, b) => truth(e(a) != 0.0 && e(b) != 0.0),
            Or(a, b) => truth(e(a) != 0.0 || e(b) != 0.0),
            Not(a) => truth(e(a) == 0.0),
            If(c, a, b) => {
                if e(c) != 0.0 {
                    e(a)
                } else {
                    e(b)
                }
            }
        }
    }
}

/// Shows an expression with variable names from `names`.
pub struct Display<'a> {
    pub expr: &'a Expr,
    pub names: &'a dyn Fn(usize) -> String,
    pub functions: &'a dyn Fn(usize) -> String,
}

impl fmt::Display for Display<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sub = |e: &'_ Expr| Display { expr: e, names: self.names, functions: self.functions }.to_string();
        match self.expr {
            Const(c) => write!(f, "{c}"),
            Var(i) => write!(f, "{}", (self.names)(*i)),
            Time => write!(f, "time"),
            Neg(a) => write!(f, "(-{})", sub(a)),
            Add(a, b) => write!(f, "({} + {})", sub(a), sub(b)),
            Sub(a, b) => write!(f, "({} - {})", sub(a), sub(b)),
            Mul(a, b) => write!(f, "({} * {})", sub(a), sub(b)),
            Div(a, b) => write!(f, "({} / {})", sub(a), sub(b)),
            Pow(a, b) => write!(f, "({} ^ {})", sub(a), sub(b)),
            Call(g, args) => write!(f, "{}({})", g.name(), args.iter().map(sub).collect::<Vec<_>>().join(", ")),
            Function(g, args) => write!(f, "{}({})", (self.functions)(*g), args.iter().map(sub).collect::<Vec<_>>().join(", ")),
            Compare(r, a, b) => write!(f, "({} {} {})", sub(a), r.symbol(), sub(b)),
            And(a, b) => write!(f, "({} and {})", sub(a), sub(b)),
            Or(a, b) => write!(f, "({} or {})", sub(a), sub(b)),
            Not(a) => write!(f, "(not {})", sub(a)),
            If(c, a, b) => write!(f, "(if {} then {} else {})", sub(c), sub(a), sub(b)),
        }
    }
}
