//! Index reduction: Pantelides' algorithm and dummy derivatives.
//!
//! A model whose equations constrain its states — two masses joined rigidly (`s1 = s2`), a
//! pendulum in Cartesian coordinates (`x² + y² = L²`) — is a DAE of index above one: no
//! matching gives every equation an unknown. This module turns it into one of index one:
//!
//! - **Pantelides' algorithm** (C. Pantelides, "The consistent initialization of
//!   differential-algebraic systems", SIAM J. Sci. Stat. Comput. 9 (1988) 213–231): for each
//!   equation in turn, an augmenting path to an unmatched *highest-derivative* variable (one
//!   whose derivative is not in the system) is sought; when none exists, every equation and
//!   variable the search visited is differentiated with respect to time (new variables
//!   `der(v)` where needed, the chain rule on each residual), the variables' derivatives take
//!   over the matches, and the search repeats with the derivative of the equation.
//! - **Dummy derivatives** (S. E. Mattsson, G. Söderlind, "Index reduction in
//!   differential-algebraic equations using dummy derivatives", SIAM J. Sci. Comput. 14 (1993)
//!   677–692): each differentiated equation costs the model one state. Level by level, from the
//!   most differentiated equations down, as many of the highest derivatives in them as there are
//!   equations are chosen by a matching and made algebraic — preferring, where there is a
//!   choice, derivatives of variables without a fixed start value (the modeller's independent
//!   initial conditions stay states), then those the algorithm created:
//!   `der(v)` of a dummy is computed by the equations, and `v` is no longer a state but an
//!   unknown of the undifferentiated constraints. The next level takes the equations one
//!   differentiation lower (those that are derivatives themselves) and the antiderivatives of
//!   the dummies chosen.
//!
//! The choice is structural and made once: it holds while the chosen constraints can be solved
//! for the dummies (a pendulum whose `y` is computed from `x` must not swing past the
//! horizontal). Integers, Booleans and discrete Reals are constant between events and have no
//! derivative; a user function in a differentiated equation stops the reduction with an error.

use std::collections::{HashMap, HashSet};

use crate::expr::Expr;
use crate::flat::{Causality, Equation, FlatModel, Role, Type, Variability, Variable};
use crate::symbolic::{differentiate, time_partial};

/// Differentiations allowed before the reduction gives up (a structurally singular model
/// would otherwise be differentiated forever).
const MAX_DIFFERENTIATIONS: usize = 200;

/// Why the reduction failed, and the equation it is about.
#[derive(Debug, Clone, PartialEq)]
pub struct IndexError {
    pub message: String,
    pub equation: usize,
    /// The model is structurally singular, not only of high index: the error of the sorting
    /// without the reduction says more.
    pub singular: bool,
}

struct Reduction<'m> {
    model: &'m mut FlatModel,
    /// `der` variable of each variable, where there is one.
    derivative: Vec<Option<usize>>,
    /// Per equation: the equation it is the derivative of, and its own derivative.
    integral_of: Vec<Option<usize>>,
    derivative_of_equation: Vec<Option<usize>>,
    /// Equations matched to variables (the highest-derivative ones).
    assign: HashMap<usize, usize>,
    /// The variables the algorithm created.
    created: HashSet<usize>,
    differentiations: usize,
}

/// Whether variable `v` is a continuous Real the equations determine (a state or not).
fn continuous_unknown(v: &Variable) -> bool {
    v.ty == Type::Real && v.variability == Variability::Continuous && v.causality != Causality::Input && v.role == Role::Declared
}

impl Reduction<'_> {
    fn eligible(&self, v: usize) -> bool {
        continuous_unknown(&self.model.variables[v]) && self.derivative[v].is_none()
    }

    fn variables_of(&self, e: usize) -> Vec<usize> {
        self.model.equations[e].residual.variables()
    }

    fn augment(&mut self, e: usize, colored_e: &mut Vec<usize>, colored_v: &mut HashSet<usize>) -> bool {
        colored_e.push(e);
        let vars: Vec<usize> = self.variables_of(e).into_iter().filter(|&v| self.eligible(v)).collect();
        if let Some(&v) = vars.iter().find(|v| !self.assign.contains_key(v)) {
            self.assign.insert(v, e);
            return true;
        }
        for v in vars {
            if colored_v.insert(v) {
                let owner = self.assign[&v];
                if self.augment(owner, colored_e, colored_v) {
                    self.assign.insert(v, e);
                    return true;
                }
            }
        }
        false
    }

    /// The variable `der(v)`, made if the model has none.
    fn derivative_variable(&mut self, v: usize) -> usize {
        if let Some(d) = self.derivative[v] {
            return d;
        }
        let base = &self.model.variables[v];
        let mut d = Variable::new(format!("der({})", base.name), Type::Real, Variability::Continuous, Causality::Local, base.origin);
        d.derivative_of = Some(v);
        d.unit = base.unit.as_ref().map(|u| if u == "1" { "1/s".into() } else { format!("{u}/s") });
        if d.unit.as_deref().is_some_and(|u| crate::units::parse(u).is_none()) {
            d.unit = None;
        }
        self.model.variables.push(d);
        let i = self.model.variables.len() - 1;
        self.derivative.push(None);
        self.derivative[v] = Some(i);
        self.created.insert(i);
        i
    }

    /// The time derivative of equation `e` (the chain rule on its residual), as a new equation.
    fn differentiate_equation(&mut self, e: usize) -> Result<usize, IndexError> {
        if let Some(d) = self.derivative_of_equation[e] {
            return Ok(d);
        }
        self.differentiations += 1;
        let residual = self.model.equations[e].residual.clone();
        let fail = |message: String| IndexError { message, equation: e, singular: false };
        let mut total = time_partial(&residual).map_err(|_| fail("the equation calls a user function, which moc cannot differentiate for the index reduction".into()))?;
        for v in residual.variables() {
            if !continuous_unknown(&self.model.variables[v]) {
                continue; // parameters, inputs (held) and discrete values have no derivative
            }
            let partial = differentiate(&residual, v).map_err(|_| fail("the equation calls a user function, which moc cannot differentiate for the index reduction".into()))?;
            if partial.constant() == Some(0.0) {
                continue;
            }
            let d = self.derivative_variable(v);
            total = Expr::add(total, Expr::mul(partial, Expr::Var(d)));
        }
        let origin = self.model.equations[e].origin;
        self.model.equations.push(Equation::residual(total, origin));
        let d = self.model.equations.len() - 1;
        self.integral_of.push(Some(e));
        self.derivative_of_equation.push(None);
        self.derivative_of_equation[e] = Some(d);
        Ok(d)
    }

    /// Pantelides' algorithm over the residual equations (assignments of discrete variables
    /// take no part: they hold between events).
    fn pantelides(&mut self) -> Result<(), IndexError> {
        let original = self.model.equations.len();
        for k in 0..original {
            if self.model.equations[k].assigns.is_some() {
                continue;
            }
            let mut e = k;
            loop {
                let (mut colored_e, mut colored_v) = (Vec::new(), HashSet::new());
                if self.augment(e, &mut colored_e, &mut colored_v) {
                    break;
                }
                if self.differentiations > MAX_DIFFERENTIATIONS {
                    return Err(IndexError {
                        message: format!("the equations stay singular after {MAX_DIFFERENTIATIONS} differentiations: the model is structurally singular, not only of high index"),
                        equation: k,
                        singular: true,
                    });
                }
                let mut derivatives = Vec::new();
                for &ce in &colored_e {
                    derivatives.push((ce, self.differentiate_equation(ce)?));
                }
                for &v in &colored_v {
                    let dv = self.derivative_variable(v);
                    let owner = self.assign[&v];
                    self.assign.insert(dv, self.derivative_of_equation[owner].expect("the colored equations were differentiated"));
                }
                e = self.derivative_of_equation[e].expect("the colored equations were differentiated");
            }
        }
        Ok(())
    }

    /// Whether the variable `v` is a derivative (of a derivative …) of one with a fixed start
    /// value, which the modeller gave as an independent initial condition: such a chain stays a
    /// state where there is a choice.
    fn root_is_fixed(&self, mut v: usize) -> bool {
        while let Some(base) = self.model.variables[v].derivative_of {
            v = base;
        }
        self.model.variables[v].fixed == Some(true)
    }

    /// The dummy derivatives, level by level (see the module documentation).
    fn dummy_derivatives(&mut self) -> Result<Vec<usize>, IndexError> {
        let n = self.model.equations.len();
        let mut level: Vec<usize> = (0..n).filter(|&e| self.derivative_of_equation[e].is_none() && self.integral_of[e].is_some()).collect();
        let mut candidates: Option<HashSet<usize>> = None;
        let mut dummies = Vec::new();
        while !level.is_empty() {
            // The highest derivatives in these equations (at lower levels: among the
            // antiderivatives of the dummies chosen above), the created ones first.
            let mut z: Vec<usize> = Vec::new();
            for &e in &level {
                for v in self.variables_of(e) {
                    let fits = match &candidates {
                        None => self.eligible(v),
                        Some(c) => c.contains(&v),
                    };
                    if fits && !z.contains(&v) {
                        z.push(v);
                    }
                }
            }
            z.sort_by_key(|&v| (self.root_is_fixed(v), !self.created.contains(&v), v));
            let chosen = match_equations(&level, &z, |e| self.variables_of(e)).ok_or_else(|| IndexError {
                message: "the index reduction found no dummy derivatives for these differentiated equations: the model is structurally singular".into(),
                equation: level[0],
                singular: true,
            })?;
            dummies.extend(chosen.iter().copied());
            candidates = Some(chosen.iter().filter_map(|&d| self.model.variables[d].derivative_of).collect());
            level = level.iter().filter_map(|&e| self.integral_of[e]).filter(|&e| self.integral_of[e].is_some()).collect();
        }
        Ok(dummies)
    }
}

/// A matching of every equation of `equations` to a distinct variable of `z`, the matched
/// set the best in the order of `z`: variables are taken in that order and kept when the
/// equations can still be matched to all kept ones (the greedy algorithm is optimal here, the
/// matchable sets being a transversal matroid). The matched variables, or `None`.
fn match_equations(equations: &[usize], z: &[usize], vars: impl Fn(usize) -> Vec<usize>) -> Option<Vec<usize>> {
    let incident: Vec<Vec<usize>> = z.iter().map(|&v| (0..equations.len()).filter(|&i| vars(equations[i]).contains(&v)).collect()).collect();
    let mut owner = vec![usize::MAX; equations.len()]; // equation → index into z
    fn augment(j: usize, incident: &[Vec<usize>], owner: &mut [usize], seen: &mut [bool]) -> bool {
        for &i in &incident[j] {
            if !seen[i] {
                seen[i] = true;
                if owner[i] == usize::MAX || augment(owner[i], incident, owner, seen) {
                    owner[i] = j;
                    return true;
                }
            }
        }
        false
    }
    let mut matched = 0;
    for j in 0..z.len() {
        if matched == equations.len() {
            break;
        }
        let mut seen = vec![false; equations.len()];
        if augment(j, &incident, &mut owner, &mut seen) {
            matched += 1;
        }
    }
    (matched == equations.len()).then(|| {
        let mut chosen: Vec<usize> = owner.iter().map(|&j| z[j]).collect();
        chosen.sort_by_key(|v| z.iter().position(|w| w == v));
        chosen
    })
}

/// Reduces the index of `model` where its equations constrain its states; `Ok(false)` when it
/// needs no reduction. Afterwards the states are the variables whose derivative is not a dummy.
pub fn reduce(model: &mut FlatModel) -> Result<bool, IndexError> {
    let mut derivative = vec![None; model.variables.len()];
    for (i, v) in model.variables.iter().enumerate() {
        if let Some(x) = v.derivative_of {
            derivative[x] = Some(i);
        }
    }
    let n = model.equations.len();
    let mut r = Reduction {
        model,
        derivative,
        integral_of: vec![None; n],
        derivative_of_equation: vec![None; n],
        assign: HashMap::new(),
        created: HashSet::new(),
        differentiations: 0,
    };
    r.pantelides()?;
    if r.differentiations == 0 {
        return Ok(false);
    }
    let dummies = r.dummy_derivatives()?;
    for d in dummies {
        // der(v) is computed by the equations; v is no longer a state.
        r.model.variables[d].derivative_of = None;
    }
    Ok(true)
}
