//! Variables resolved once by name: [`Var<T>`] carries a value reference
//! with its type in the Rust type and the causality, variability and
//! `initial` that decide when it may be set, so a master looks names up
//! once and then gets and sets with no string work per step.
//!
//! The rule for setting follows the FMI 2.0 Co-Simulation state table
//! (section 4.2.4): before initialization, every non-constant variable with
//! `initial` exact or approx and every input; in initialization mode, those
//! with `initial` exact and inputs; while stepping, inputs and tunable
//! parameters; never after `fmi2Terminate`.

use std::fmt;
use std::marker::PhantomData;

use modeldesc::{Causality, Initial, ScalarVariable, Variability, VariableKind};

use crate::error::Error;

/// The four base types of the C API. Enumerations are accessed as Integer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
}

impl BaseType {
    pub fn of(kind: &VariableKind) -> BaseType {
        match kind {
            VariableKind::Real(_) => BaseType::Real,
            VariableKind::Integer(_) | VariableKind::Enumeration(_) => BaseType::Integer,
            VariableKind::Boolean(_) => BaseType::Boolean,
            VariableKind::String(_) => BaseType::String,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        }
    }
}

impl fmt::Display for BaseType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

pub(crate) mod sealed {
    use crate::{Error, Instance};

    /// The per-type calls behind [`super::Value`]; implemented in `instance.rs`.
    pub trait Sealed: Sized {
        fn get_one(instance: &mut Instance, value_reference: u32) -> Result<Self, Error>;
        fn set_one(instance: &mut Instance, value_reference: u32, value: Self) -> Result<(), Error>;
    }
}

/// A Rust type that holds values of one FMI base type: `f64` (Real), `i32`
/// (Integer and Enumeration), `bool` (Boolean), `String` (String).
pub trait Value: sealed::Sealed + Sized {
    const BASE_TYPE: BaseType;
}
impl Value for f64 {
    const BASE_TYPE: BaseType = BaseType::Real;
}
impl Value for i32 {
    const BASE_TYPE: BaseType = BaseType::Integer;
}
impl Value for bool {
    const BASE_TYPE: BaseType = BaseType::Boolean;
}
impl Value for String {
    const BASE_TYPE: BaseType = BaseType::String;
}

/// Where an instance is in the FMI 2.0 Co-Simulation state machine, as far
/// as the setting rules need it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// After `fmi2ExitInitializationMode`: stepping.
    Stepping,
    /// After `fmi2Terminate`.
    Terminated,
}

/// A variable of value type `T`, resolved with [`crate::Fmu::var`]. It
/// belongs to that FMU: use it only with instances of the same FMU.
pub struct Var<T> {
    value_reference: u32,
    index: usize,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    _type: PhantomData<fn() -> T>,
}

impl<T> Clone for Var<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Var<T> {}
impl<T> PartialEq for Var<T> {
    fn eq(&self, other: &Self) -> bool {
        self.index == other.index
    }
}
impl<T> Eq for Var<T> {}
impl<T> fmt::Debug for Var<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Var")
            .field("value_reference", &self.value_reference)
            .field("index", &self.index)
            .field("causality", &self.causality)
            .field("variability", &self.variability)
            .finish()
    }
}

impl<T: Value> Var<T> {
    /// Checks that `variable` (at 0-based `index` in `ModelVariables`) has
    /// `T`'s base type.
    pub(crate) fn new(index: usize, variable: &ScalarVariable) -> Result<Var<T>, Error> {
        if BaseType::of(&variable.kind) != T::BASE_TYPE {
            return Err(Error::WrongType {
                name: variable.name.clone(),
                expected: T::BASE_TYPE,
                found: variable.kind.type_name(),
            });
        }
        Ok(Var {
            value_reference: variable.value_reference,
            index,
            causality: variable.causality(),
            variability: variable.variability(),
            initial: variable.initial(),
            _type: PhantomData,
        })
    }
}

impl<T> Var<T> {
    pub fn value_reference(&self) -> u32 {
        self.value_reference
    }

    /// 0-based position in `ModelVariables` (`ModelStructure` indices are this plus one).
    pub fn index(&self) -> usize {
        self.index
    }

    pub fn causality(&self) -> Causality {
        self.causality
    }

    pub fn variability(&self) -> Variability {
        self.variability
    }

    /// `Err(what is settable in this phase)` when the variable may not be set in `phase`.
    pub(crate) fn check_settable(&self, phase: Phase) -> Result<(), &'static str> {
        settable(self.causality, self.variability, self.initial, phase)
    }
}

/// The FMI 2.0 Co-Simulation rule for `fmi2Set*` on a variable.
pub(crate) fn settable(
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    phase: Phase,
) -> Result<(), &'static str> {
    let input = causality == Causality::Input;
    let non_constant = variability != Variability::Constant;
    let allowed = match phase {
        Phase::Instantiated => input || (non_constant && matches!(initial, Some(Initial::Exact | Initial::Approx))),
        Phase::Initialization => input || (non_constant && initial == Some(Initial::Exact)),
        Phase::Stepping => {
            input || (causality == Causality::Parameter && variability == Variability::Tunable)
        }
        Phase::Terminated => false,
    };
    if allowed {
        return Ok(());
    }
    Err(match phase {
        Phase::Instantiated => {
            "before initialization only inputs and variables with initial=\"exact\" or \"approx\" can be set"
        }
        Phase::Initialization => "in initialization mode only inputs and variables with initial=\"exact\" can be set",
        Phase::Stepping => "while stepping only inputs and tunable parameters can be set",
        Phase::Terminated => "nothing can be set after fmi2Terminate",
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use Causality as C;
    use Variability as V;

    #[test]
    fn outputs_are_never_settable_when_calculated() {
        for phase in [Phase::Instantiated, Phase::Initialization, Phase::Stepping, Phase::Terminated] {
            assert!(settable(C::Output, V::Continuous, Some(Initial::Calculated), phase).is_err());
        }
    }

    #[test]
    fn fixed_parameters_only_before_stepping() {
        let exact = Some(Initial::Exact);
        assert!(settable(C::Parameter, V::Fixed, exact, Phase::Instantiated).is_ok());
        assert!(settable(C::Parameter, V::Fixed, exact, Phase::Initialization).is_ok());
        assert!(settable(C::Parameter, V::Fixed, exact, Phase::Stepping).is_err());
        assert!(settable(C::Parameter, V::Tunable, exact, Phase::Stepping).is_ok());
    }

    #[test]
    fn inputs_until_terminated_and_constants_never() {
        for phase in [Phase::Instantiated, Phase::Initialization, Phase::Stepping] {
            assert!(settable(C::Input, V::Continuous, None, phase).is_ok());
            assert!(settable(C::Output, V::Constant, Some(Initial::Exact), phase).is_err());
        }
        assert!(settable(C::Input, V::Continuous, None, Phase::Terminated).is_err());
        // A start value of a state (a local with initial="approx") only before initialization.
        assert!(settable(C::Local, V::Continuous, Some(Initial::Approx), Phase::Instantiated).is_ok());
        assert!(settable(C::Local, V::Continuous, Some(Initial::Approx), Phase::Initialization).is_err());
    }
}
