//! Checking a model description against the rules of the FMI 2.0 standard
//! that the XML schema alone does not express.
//!
//! The rules are those fmpy's validator checks for FMI 2.0 (unique names,
//! variable naming conventions, causality/variability/initial combinations,
//! required and forbidden start values, units, the completeness of
//! `ModelStructure`), plus further rules stated in the standard's text
//! (aliases, declared types, min/max, derivatives, dependencies, ...).
//! [`Rule`] lists every one of them.
//!
//! This file owns the entry point, the error type and the facts about a
//! description that several rules share ([`Facts`]); the rules themselves
//! are grouped in the submodules.

mod aliases;
mod header;
mod names;
mod structure;
mod variables;

use std::collections::{BTreeSet, HashMap};
use std::fmt;

use crate::model::ModelDescription;
use crate::types::{SimpleType, SimpleTypeKind};
use crate::units::Unit;
use crate::variables::{ScalarVariable, VariableKind};

pub use names::is_structured_name;

/// Checks `md` against the FMI 2.0 rules; `Ok(())` if none is broken,
/// otherwise every problem found, in document order within each group of
/// rules.
pub fn validate(md: &ModelDescription) -> Result<(), Vec<ValidationError>> {
    let facts = Facts::new(md);
    let mut report = Report::default();
    header::check(md, &mut report);
    variables::check(md, &facts, &mut report);
    aliases::check(md, &facts, &mut report);
    structure::check(md, &facts, &mut report);
    if report.errors.is_empty() {
        Ok(())
    } else {
        Err(report.errors)
    }
}

/// One broken rule: which rule, what it is about, and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ValidationError {
    pub rule: Rule,
    pub subject: Subject,
    /// The specific problem in plain words.
    pub message: String,
}

impl ValidationError {
    /// The variable the problem concerns, as (1-based index, name), if any.
    pub fn variable(&self) -> Option<(usize, &str)> {
        match &self.subject {
            Subject::Variable { index, name } => Some((*index, name)),
            Subject::Unknown {
                variable: Some((index, name)),
                ..
            } => Some((*index, name)),
            _ => None,
        }
    }
}

impl fmt::Display for ValidationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {} [{}]", self.subject, self.message, self.rule.id())
    }
}

impl std::error::Error for ValidationError {}

/// What part of the description a [`ValidationError`] is about.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Subject {
    /// The root element's attributes, or the description as a whole.
    Model,
    ModelExchange,
    CoSimulation,
    Unit { name: String },
    SimpleType { name: String },
    Category { name: String },
    DefaultExperiment,
    VendorAnnotation { tool: String },
    /// A `ScalarVariable`, by 1-based index and name.
    Variable { index: usize, name: String },
    /// An `Unknown` of `ModelStructure`, by list and 1-based position in it,
    /// with the variable it refers to when its index is valid.
    Unknown {
        list: UnknownList,
        position: usize,
        variable: Option<(usize, String)>,
    },
}

impl fmt::Display for Subject {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Subject::Model => f.write_str("model description"),
            Subject::ModelExchange => f.write_str("ModelExchange"),
            Subject::CoSimulation => f.write_str("CoSimulation"),
            Subject::Unit { name } => write!(f, "unit {name:?}"),
            Subject::SimpleType { name } => write!(f, "type definition {name:?}"),
            Subject::Category { name } => write!(f, "log category {name:?}"),
            Subject::DefaultExperiment => f.write_str("DefaultExperiment"),
            Subject::VendorAnnotation { tool } => write!(f, "vendor annotation {tool:?}"),
            Subject::Variable { index, name } => write!(f, "variable {index} {name:?}"),
            Subject::Unknown {
                list,
                position,
                variable,
            } => {
                write!(f, "ModelStructure/{} entry {position}", list.element_name())?;
                if let Some((index, name)) = variable {
                    write!(f, " (variable {index} {name:?})")?;
                }
                Ok(())
            }
        }
    }
}

/// The three lists of `ModelStructure`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum UnknownList {
    Outputs,
    Derivatives,
    InitialUnknowns,
}

impl UnknownList {
    pub fn element_name(&self) -> &'static str {
        match self {
            UnknownList::Outputs => "Outputs",
            UnknownList::Derivatives => "Derivatives",
            UnknownList::InitialUnknowns => "InitialUnknowns",
        }
    }
}

macro_rules! rules {
    ($( $(#[$doc:meta])* $variant:ident = $id:literal, $description:literal; )*) => {
        /// The rules [`validate`] checks. [`Rule::id`] is a short stable name,
        /// [`Rule::description`] states the rule.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Rule {
            $( $(#[$doc])* #[doc = $description] $variant, )*
        }

        impl Rule {
            /// Every rule, in the order they are listed here.
            pub const ALL: &'static [Rule] = &[$(Rule::$variant),*];

            /// A short kebab-case name, e.g. `start-required`.
            pub fn id(&self) -> &'static str {
                match self { $(Rule::$variant => $id),* }
            }

            /// The rule in plain words.
            pub fn description(&self) -> &'static str {
                match self { $(Rule::$variant => $description),* }
            }
        }
    };
}

rules! {
    // The model description as a whole.
    FmiVersion = "fmi-version", "fmiVersion must be \"2.0\".";
    NoInterface = "no-interface", "At least one of ModelExchange and CoSimulation must be present.";
    ModelIdentifier = "model-identifier", "modelIdentifier must be a non-empty C identifier (letters, digits, underscores; not starting with a digit).";
    FmuStateFlags = "fmu-state-flags", "canSerializeFMUstate=\"true\" requires canGetAndSetFMUstate=\"true\".";
    NonFiniteNumber = "non-finite-number", "Numbers in the description must be finite (no NaN or INF).";
    ExperimentInterval = "experiment-interval", "DefaultExperiment stopTime must be greater than startTime.";
    ExperimentTolerance = "experiment-tolerance", "DefaultExperiment tolerance must be greater than zero.";
    ExperimentStepSize = "experiment-step-size", "DefaultExperiment stepSize must be greater than zero.";
    DuplicateUnit = "duplicate-unit", "Unit names must be unique within UnitDefinitions.";
    DuplicateDisplayUnit = "duplicate-display-unit", "DisplayUnit names must be unique within their Unit.";
    DuplicateType = "duplicate-type", "SimpleType names must be unique within TypeDefinitions.";
    TypeNameClash = "type-name-clash", "A SimpleType must not have the name of a variable.";
    EmptyEnumeration = "empty-enumeration", "An Enumeration type must have at least one Item.";
    DuplicateItem = "duplicate-item", "Item names and values must be unique within an Enumeration.";
    DuplicateCategory = "duplicate-category", "Category names must be unique within LogCategories.";
    DuplicateTool = "duplicate-tool", "Tool names must be unique within VendorAnnotations.";
    UndefinedUnit = "undefined-unit", "A unit that is referenced must be defined in UnitDefinitions.";
    UndefinedDisplayUnit = "undefined-display-unit", "A displayUnit must be one of the DisplayUnits of the unit in use.";
    DisplayUnitWithoutUnit = "display-unit-without-unit", "A displayUnit may only be given where there is a unit.";
    MinAboveMax = "min-above-max", "min must not be greater than max.";

    // Variables.
    EmptyName = "empty-name", "Variable names must not be empty.";
    DuplicateName = "duplicate-name", "Variable names must be unique.";
    FlatName = "flat-name", "With variableNamingConvention=\"flat\" names must not contain carriage return, line feed or tab.";
    StructuredName = "structured-name", "With variableNamingConvention=\"structured\" names must follow the standard's grammar (`a.b[1].c`, `'quoted name'`, `der(x)`, `der(x,2)`).";
    ContinuousNonReal = "continuous-non-real", "Only Real variables can be continuous (the default variability), so other types need an explicit variability.";
    CausalityVariability = "causality-variability", "The combination of causality and variability must be one the standard allows.";
    IllegalInitial = "illegal-initial", "initial must be one of the values allowed for the variable's causality and variability; inputs and the independent variable have none.";
    StartRequired = "start-required", "A start value is required when initial is exact or approx, for inputs and parameters, and for constants.";
    StartForbidden = "start-forbidden", "A start value is not allowed when initial is calculated, nor for the independent variable.";
    MultipleIndependent = "multiple-independent", "At most one variable may have causality=\"independent\".";
    IndependentNotReal = "independent-not-real", "The independent variable must be a Real.";
    UndefinedDeclaredType = "undefined-declared-type", "A declaredType must name a SimpleType of TypeDefinitions.";
    DeclaredTypeMismatch = "declared-type-mismatch", "A declaredType must be a SimpleType of the same kind (Real, Integer, ...) as the variable.";
    EnumerationWithoutType = "enumeration-without-type", "An Enumeration variable must have a declaredType.";
    StartOutOfRange = "start-out-of-range", "The start value must lie within min and max.";
    DerivativeIndex = "derivative-index", "The derivative attribute must be the index of an existing variable.";
    DerivativeTarget = "derivative-target", "The derivative attribute must refer to a Real variable other than the variable itself.";
    Reinit = "reinit", "reinit may only be given on a continuous-time state, and only in a Model Exchange FMU.";
    MultipleSetFlag = "multiple-set-flag", "canHandleMultipleSetPerTimeInstant may only be given on inputs, and only in a Model Exchange FMU.";
    StateCausality = "state-causality", "A continuous-time state must have causality local or output.";

    // Aliases: variables of the same base type sharing a value reference.
    AliasSettable = "alias-settable", "Two variables that can both be set, or a settable and the independent variable, must not share a value reference.";
    AliasStart = "alias-start", "At most one non-constant variable of an alias set may have a start value.";
    AliasConstant = "alias-constant", "A constant may only be aliased to constants, all with the same start value.";
    AliasUnit = "alias-unit", "All variables of an alias set must have the same unit, or none.";

    // ModelStructure.
    UnknownIndex = "unknown-index", "index and dependencies of an Unknown must be indices of existing variables.";
    Outputs = "outputs", "ModelStructure/Outputs must list every variable with causality=\"output\" exactly once, and nothing else.";
    Derivatives = "derivatives", "ModelStructure/Derivatives must list distinct continuous Real variables that have the derivative attribute.";
    InitialUnknowns = "initial-unknowns", "ModelStructure/InitialUnknowns must list exactly: outputs with initial approx or calculated, calculated parameters, and states and state derivatives with initial approx or calculated.";
    InitialUnknownsOrder = "initial-unknowns-order", "ModelStructure/InitialUnknowns must be in ascending index order without repetition.";
    DependenciesOrder = "dependencies-order", "dependencies must be in ascending order without repetition.";
    DependenciesKind = "dependencies-kind", "dependenciesKind requires dependencies, with the same number of entries.";
    DependencyKindValue = "dependency-kind-value", "InitialUnknowns allow only dependent and constant kinds, and only Real unknowns may use kinds other than dependent.";
    DependencyNotKnown = "dependency-not-known", "dependencies may only name knowns: inputs, continuous states and the independent variable (in InitialUnknowns: inputs, variables with initial exact and the independent variable).";
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

/// Collects errors.
#[derive(Default)]
pub(crate) struct Report {
    errors: Vec<ValidationError>,
}

impl Report {
    fn add(&mut self, rule: Rule, subject: Subject, message: impl Into<String>) {
        self.errors.push(ValidationError {
            rule,
            subject,
            message: message.into(),
        });
    }

    fn variable(&mut self, rule: Rule, index: usize, variable: &ScalarVariable, message: impl Into<String>) {
        let subject = Subject::Variable {
            index,
            name: variable.name.clone(),
        };
        self.add(rule, subject, message);
    }
}

/// Facts about a description that several rules need.
pub(crate) struct Facts<'a> {
    units: HashMap<&'a str, &'a Unit>,
    types: HashMap<&'a str, &'a SimpleType>,
    /// 1-based indices of the continuous-time states: the variables that the
    /// `derivative` attributes of the `Derivatives` entries point at.
    states: BTreeSet<usize>,
}

impl<'a> Facts<'a> {
    fn new(md: &'a ModelDescription) -> Self {
        let mut units = HashMap::new();
        for unit in &md.unit_definitions {
            units.entry(unit.name.as_str()).or_insert(unit);
        }
        let mut types = HashMap::new();
        for t in &md.type_definitions {
            types.entry(t.name.as_str()).or_insert(t);
        }
        let states = md
            .model_structure
            .derivatives
            .iter()
            .filter_map(|u| md.variable(u.index))
            .filter_map(|v| v.as_real().and_then(|r| r.derivative))
            .filter(|&i| md.variable(i).is_some())
            .collect();
        Facts {
            units,
            types,
            states,
        }
    }

    fn unit(&self, name: &str) -> Option<&'a Unit> {
        self.units.get(name).copied()
    }

    /// The declared type of a variable, if it names a defined type.
    fn declared_type(&self, variable: &ScalarVariable) -> Option<&'a SimpleType> {
        variable
            .declared_type()
            .and_then(|name| self.types.get(name).copied())
    }

    /// The unit of a Real variable: its own, or else its declared type's.
    fn unit_of<'r>(&'r self, variable: &'r ScalarVariable) -> Option<&'r str> {
        let real = variable.as_real()?;
        real.unit.as_deref().or_else(|| match self.declared_type(variable).map(|t| &t.kind) {
            Some(SimpleTypeKind::Real(t)) => t.unit.as_deref(),
            _ => None,
        })
    }

    fn is_state(&self, index: usize) -> bool {
        self.states.contains(&index)
    }
}

/// Whether the variable has the given kind of type element.
fn is_real(variable: &ScalarVariable) -> bool {
    matches!(variable.kind, VariableKind::Real(_))
}
