//! Symbolic work on flat expressions: differentiation, and solving an equation for an unknown
//! in which it is linear.
//!
//! Differentiation applies the usual rules; functions that are piecewise constant (`sign`,
//! `floor`, `ceil`, `div`, relations) have derivative zero where they are smooth. A user
//! function has no symbolic derivative here: callers fall back to finite differences.

use crate::expr::{Builtin, Expr};

/// An expression has no symbolic derivative (it calls a user function of the unknown).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NotDifferentiable;

fn one() -> Expr {
    Expr::Const(1.0)
}

fn zero() -> Expr {
    Expr::Const(0.0)
}

/// `∂e/∂v`.
pub fn differentiate(e: &Expr, v: usize) -> Result<Expr, NotDifferentiable> {
    use Expr as E;
    if !e.contains(v) {
        return Ok(zero());
    }
    let d = |x: &Expr| differentiate(x, v);
    Ok(match e {
        E::Const(_) | E::Time => zero(),
        E::Var(i) => {
            if *i == v {
                one()
            } else {
                zero()
            }
        }
        E::Neg(a) => Expr::neg(d(a)?),
        E::Add(a, b) => Expr::add(d(a)?, d(b)?),
        E::Sub(a, b) => Expr::sub(d(a)?, d(b)?),
        E::Mul(a, b) => Expr::add(Expr::mul(d(a)?, (**b).clone()), Expr::mul((**a).clone(), d(b)?)),
        E::Div(a, b) => {
            let (a, b) = (&**a, &**b);
            if !b.contains(v) {
                Expr::div(d(a)?, b.clone())
            } else {
                Expr::div(
                    Expr::sub(Expr::mul(d(a)?, b.clone()), Expr::mul(a.clone(), d(b)?)),
                    Expr::pow(b.clone(), Expr::Const(2.0)),
                )
            }
        }
        E::Pow(a, b) => {
            let (a, b) = (&**a, &**b);
            if !b.contains(v) {
                // d(a^b) = b·a^(b−1)·a'
                Expr::mul(Expr::mul(b.clone(), Expr::pow(a.clone(), Expr::sub(b.clone(), one()))), d(a)?)
            } else {
                // d(a^b) = a^b·(b'·ln a + b·a'/a)
                Expr::mul(
                    e.clone(),
                    Expr::add(
                        Expr::mul(d(b)?, Expr::call(Builtin::Log, vec![a.clone()])),
                        Expr::div(Expr::mul(b.clone(), d(a)?), a.clone()),
                    ),
                )
            }
        }
        E::Call(f, args) => builtin_derivative(*f, args, v)?,
        E::Function(..) => return Err(NotDifferentiable),
        E::Compare(..) | E::And(..) | E::Or(..) | E::Not(..) => zero(),
        E::If(c, a, b) => Expr::if_then_else((**c).clone(), d(a)?, d(b)?),
    })
}

fn builtin_derivative(f: Builtin, args: &[Expr], v: usize) -> Result<Expr, NotDifferentiable> {
    use Builtin::*;
    let a = args[0].clone();
    let da = differentiate(&a, v)?;
    let call = |g: Builtin, x: Expr| Expr::call(g, vec![x]);
    let square = |x: Expr| Expr::pow(x, Expr::Const(2.0));
    Ok(match f {
        Sin => Expr::mul(call(Cos, a), da),
        Cos => Expr::neg(Expr::mul(call(Sin, a), da)),
        Tan => Expr::div(da, square(call(Cos, a))),
        Asin => Expr::div(da, call(Sqrt, Expr::sub(one(), square(a)))),
        Acos => Expr::neg(Expr::div(da, call(Sqrt, Expr::sub(one(), square(a))))),
        Atan => Expr::div(da, Expr::add(one(), square(a))),
        Atan2 => {
            let b = args[1].clone();
            let db = differentiate(&b, v)?;
            Expr::div(
                Expr::sub(Expr::mul(b.clone(), da), Expr::mul(a.clone(), db)),
                Expr::add(square(a), square(b)),
            )
        }
        Sinh => Expr::mul(call(Cosh, a), da),
        Cosh => Expr::mul(call(Sinh, a), da),
        Tanh => Expr::mul(Expr::sub(one(), square(call(Tanh, a))), da),
        Exp => Expr::mul(call(Exp, a), da),
        Log => Expr::div(da, a),
        Log10 => Expr::div(da, Expr::mul(a, Expr::Const(std::f64::consts::LN_10))),
        Sqrt => Expr::div(da, Expr::mul(Expr::Const(2.0), call(Sqrt, a))),
        Abs => Expr::mul(call(Sign, a), da),
        Sign | Floor | Ceil | Div => zero(),
        Min | Max => {
            let b = args[1].clone();
            let db = differentiate(&b, v)?;
            let relation = if f == Min { crate::expr::Relation::Less } else { crate::expr::Relation::Greater };
            Expr::if_then_else(Expr::Compare(relation, Box::new(a), Box::new(b)), da, db)
        }
        Mod | Rem => {
            let b = args[1].clone();
            let db = differentiate(&b, v)?;
            let quotient = if f == Mod { Floor } else { Div };
            let q = if quotient == Floor { call(Floor, Expr::div(a, b)) } else { Expr::call(Div, vec![a, b]) };
            Expr::sub(da, Expr::mul(q, db))
        }
    })
}

/// `∂e/∂time`: the derivative through the explicit `time` only (its variables held).
pub fn time_partial(e: &Expr) -> Result<Expr, NotDifferentiable> {
    // `time` as a variable no model has, differentiated, and put back.
    const TIME: usize = usize::MAX;
    fn with_time_as_variable(e: &Expr) -> Expr {
        use Expr as E;
        let f = |x: &Expr| Box::new(with_time_as_variable(x));
        match e {
            E::Time => E::Var(TIME),
            E::Const(_) | E::Var(_) => e.clone(),
            E::Neg(a) => E::Neg(f(a)),
            E::Not(a) => E::Not(f(a)),
            E::Add(a, b) => E::Add(f(a), f(b)),
            E::Sub(a, b) => E::Sub(f(a), f(b)),
            E::Mul(a, b) => E::Mul(f(a), f(b)),
            E::Div(a, b) => E::Div(f(a), f(b)),
            E::Pow(a, b) => E::Pow(f(a), f(b)),
            E::Compare(r, a, b) => E::Compare(*r, f(a), f(b)),
            E::And(a, b) => E::And(f(a), f(b)),
            E::Or(a, b) => E::Or(f(a), f(b)),
            E::If(c, a, b) => E::If(f(c), f(a), f(b)),
            E::Call(g, args) => E::Call(*g, args.iter().map(with_time_as_variable).collect()),
            E::Function(g, args) => E::Function(*g, args.iter().map(with_time_as_variable).collect()),
        }
    }
    let d = differentiate(&with_time_as_variable(e), TIME)?;
    Ok(d.substitute(&|i| (i == TIME).then_some(Expr::Time)))
}

/// Solves `residual = 0` for `v` when the residual is linear in `v`: `v = −r(v = 0) / (∂r/∂v)`.
/// `None` when `v` enters non-linearly (or not at all, or only through a user function).
pub fn solve_linear(residual: &Expr, v: usize) -> Option<Expr> {
    let slope = differentiate(residual, v).ok()?;
    if slope.contains(v) || slope.constant() == Some(0.0) {
        return None;
    }
    let offset = residual.substitute(&|i| (i == v).then_some(Expr::Const(0.0)));
    Some(Expr::div(Expr::neg(offset), slope))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Expr::*;

    fn x() -> Expr {
        Var(0)
    }
    fn y() -> Expr {
        Var(1)
    }

    fn value(e: &Expr, x: f64, y: f64) -> f64 {
        e.eval(&|i| if i == 0 { x } else { y }, 0.0, &|_, _| f64::NAN)
    }

    /// Each rule against a central difference at a few points.
    #[test]
    fn derivatives_match_finite_differences() {
        use Builtin::*;
        let c = |f: Builtin, args: Vec<Expr>| Expr::call(f, args);
        let cases = vec![
            Expr::mul(x(), y()),
            Expr::div(Expr::add(x(), Const(1.0)), Expr::mul(y(), x())),
            Expr::pow(x(), Const(3.0)),
            Expr::pow(x(), y()),
            c(Sin, vec![Expr::mul(Const(2.0), x())]),
            c(Cos, vec![x()]),
            c(Tan, vec![x()]),
            c(Asin, vec![Expr::mul(Const(0.3), x())]),
            c(Acos, vec![Expr::mul(Const(0.3), x())]),
            c(Atan, vec![x()]),
            c(Atan2, vec![y(), x()]),
            c(Sinh, vec![x()]),
            c(Cosh, vec![x()]),
            c(Tanh, vec![x()]),
            c(Exp, vec![Expr::neg(x())]),
            c(Log, vec![x()]),
            c(Log10, vec![x()]),
            c(Sqrt, vec![x()]),
            c(Abs, vec![Expr::sub(x(), Const(2.0))]),
            c(Min, vec![x(), y()]),
            c(Max, vec![x(), Expr::mul(y(), Const(0.5))]),
            c(Mod, vec![Expr::mul(x(), Const(3.0)), Const(0.7)]),
            c(Rem, vec![Expr::mul(x(), Const(3.0)), Const(0.7)]),
            Expr::if_then_else(Expr::Compare(crate::expr::Relation::Less, Box::new(x()), Box::new(Const(1.0))), Expr::mul(x(), x()), x()),
        ];
        for e in &cases {
            let d = differentiate(e, 0).unwrap();
            for &(px, py) in &[(0.4, 1.3), (1.7, 0.9), (2.9, 2.2)] {
                let h = 1e-6;
                let numeric = (value(e, px + h, py) - value(e, px - h, py)) / (2.0 * h);
                let symbolic = value(&d, px, py);
                assert!((numeric - symbolic).abs() < 1e-5 * symbolic.abs().max(1.0), "{e:?} at {px}: {symbolic} vs {numeric}");
            }
        }
    }

    #[test]
    fn solves_linear_occurrences_and_refuses_non_linear_ones() {
        // 3·x + y·x − 4 = 0  →  x = 4 / (3 + y)
        let r = Expr::sub(Expr::add(Expr::mul(Const(3.0), x()), Expr::mul(y(), x())), Const(4.0));
        let s = solve_linear(&r, 0).unwrap();
        assert!((value(&s, 0.0, 1.0) - 1.0).abs() < 1e-15);
        assert!(solve_linear(&Expr::sub(Expr::mul(x(), x()), Const(4.0)), 0).is_none());
        assert!(solve_linear(&Expr::sub(Expr::call(Builtin::Sin, vec![x()]), y()), 0).is_none());
        assert!(solve_linear(&Expr::sub(y(), Const(1.0)), 0).is_none(), "x does not occur");
        assert!(solve_linear(&Expr::Function(0, vec![x()]), 0).is_none());
    }

    #[test]
    fn constants_fold() {
        assert_eq!(Expr::add(Const(2.0), Const(3.0)), Const(5.0));
        assert_eq!(Expr::mul(Const(0.0), x()), Const(0.0));
        assert_eq!(Expr::mul(Const(1.0), x()), x());
        assert_eq!(differentiate(&Expr::mul(Const(5.0), y()), 0).unwrap(), Const(0.0));
    }
}
