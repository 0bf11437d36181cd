//! Static description of a model's variables, and the store that holds their values.
//!
//! This module owns the data that both sides of the product read: the runtime checks every
//! `fmi2Set*`/`fmi2Get*` call against it, and the packager (in `tools/`) turns the very same
//! table into `modelDescription.xml`. There is no second, hand-kept copy of the interface.
//!
//! Value references are dense indices *per type*: Real variable `vr` lives at `Store::reals[vr]`,
//! Integer variable `vr` at `Store::integers[vr]`, and so on (FMI 2.0 allows the same value
//! reference for variables of different types).

/// `causality` of a variable (FMI 2.0, section 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// `variability` of a variable (FMI 2.0, section 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// `initial` of a variable (FMI 2.0, section 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The type of a variable with its type-specific attributes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Type {
    Real {
        /// Unit name, one of the model's [`Unit`]s.
        unit: Option<&'static str>,
        /// Display unit, one of the unit's display units.
        display_unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
        /// Typical magnitude; the integrators scale their absolute tolerance by it.
        nominal: Option<f64>,
        /// Value reference of the Real variable whose derivative this variable is.
        derivative_of: Option<u32>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean,
}

/// Start value of a variable, of its type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One scalar variable of the model interface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` where FMI 2.0 forbids the attribute (inputs, independent) or takes its default.
    pub initial: Option<Initial>,
    pub ty: Type,
    pub start: Start,
}

impl Variable {
    /// A Real variable with the given unit and no further attributes; refine with the
    /// `with_*` methods.
    pub const fn real(
        name: &'static str,
        value_reference: u32,
        causality: Causality,
        variability: Variability,
        unit: &'static str,
        description: &'static str,
    ) -> Variable {
        Variable {
            name,
            value_reference,
            description,
            causality,
            variability,
            initial: None,
            ty: Type::Real {
                unit: Some(unit),
                display_unit: None,
                min: None,
                max: None,
                nominal: None,
                derivative_of: None,
            },
            start: Start::None,
        }
    }

    /// An Integer variable.
    pub const fn integer(
        name: &'static str,
        value_reference: u32,
        causality: Causality,
        variability: Variability,
        description: &'static str,
    ) -> Variable {
        Variable {
            name,
            value_reference,
            description,
            causality,
            variability,
            initial: None,
            ty: Type::Integer { min: None, max: None },
            start: Start::None,
        }
    }

    pub const fn with_start(mut self, start: f64) -> Variable {
        self.start = Start::Real(start);
        self
    }

    pub const fn with_integer_start(mut self, start: i32) -> Variable {
        self.start = Start::Integer(start);
        self
    }

    pub const fn with_initial(mut self, initial: Initial) -> Variable {
        self.initial = Some(initial);
        self
    }

    pub const fn with_display_unit(mut self, display: &'static str) -> Variable {
        if let Type::Real { ref mut display_unit, .. } = self.ty {
            *display_unit = Some(display);
        }
        self
    }

    pub const fn with_min(mut self, value: f64) -> Variable {
        if let Type::Real { ref mut min, .. } = self.ty {
            *min = Some(value);
        }
        self
    }

    pub const fn with_max(mut self, value: f64) -> Variable {
        if let Type::Real { ref mut max, .. } = self.ty {
            *max = Some(value);
        }
        self
    }

    pub const fn with_nominal(mut self, value: f64) -> Variable {
        if let Type::Real { ref mut nominal, .. } = self.ty {
            *nominal = Some(value);
        }
        self
    }

    pub const fn with_integer_range(mut self, lo: i32, hi: i32) -> Variable {
        if let Type::Integer { ref mut min, ref mut max } = self.ty {
            *min = Some(lo);
            *max = Some(hi);
        }
        self
    }

    /// Marks this Real variable as the time derivative of the Real variable `state`.
    pub const fn derivative_of(mut self, state: u32) -> Variable {
        if let Type::Real { ref mut derivative_of, .. } = self.ty {
            *derivative_of = Some(state);
        }
        self
    }

    pub fn is_real(&self) -> bool {
        matches!(self.ty, Type::Real { .. })
    }

    /// Whether the standard lets a host set this variable before `fmi2ExitInitializationMode`.
    pub fn settable_during_initialization(&self) -> bool {
        match self.causality {
            Causality::Input | Causality::Parameter => self.variability != Variability::Constant,
            _ => matches!(self.initial, Some(Initial::Exact) | Some(Initial::Approx))
                && self.variability != Variability::Constant,
        }
    }

    /// Whether the standard lets a host set this variable between communication steps.
    pub fn settable_while_stepping(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }
}

/// A unit: its name, SI base-unit exponents with factor and offset, and display units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
    pub display_units: &'static [DisplayUnit],
}

/// A display unit: `value_display = factor * value + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

/// A log category the FMU declares and `fmi2SetDebugLogging` may switch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// Default experiment of the model description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub step_size: f64,
}

/// How a known enters an unknown (FMI 2.0's `dependenciesKind`, section 2.2.8): what the
/// partial derivative `∂unknown/∂known` is a function of. Ordered from the most to the least
/// specific, so that the kind of a sum or product of partials is the larger of theirs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum DependencyKind {
    /// The partial derivative is a constant number (`y = 2·x + …`).
    Constant,
    /// It is a function of fixed parameters only: constant after initialization.
    Fixed,
    /// It is a function of fixed and tunable parameters: constant between parameter changes.
    Tunable,
    /// It changes only at events (a function of discrete variables and parameters).
    Discrete,
    /// No particular structure: it may change with states, inputs or time.
    Dependent,
}

/// What an output, a state derivative or an initial unknown depends on (FMI 2.0's
/// `ModelStructure` `dependencies` and `dependenciesKind`).
///
/// Outside initialization (`initial: false`, an entry of `Outputs` or `Derivatives`) the
/// knowns are the Real inputs and the continuous states. In initialization mode
/// (`initial: true`, an entry of `InitialUnknowns`) they are the inputs and the variables with
/// `initial="exact"` (parameters, and states with exact start values), of any type; there only
/// the kinds `Dependent` and `Constant` are allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dependency {
    /// Real value reference of the unknown.
    pub unknown: u32,
    /// Value references of the knowns it depends on (Real ones, except in initialization,
    /// where an exact Integer parameter may be listed with `integers`).
    pub on: &'static [u32],
    /// One kind per entry of `on`; empty: not stated (each may be `Dependent`).
    pub kinds: &'static [DependencyKind],
    /// Integer value references of the exact Integer parameters an initial unknown depends on
    /// (always `Dependent`); empty outside initialization.
    pub integers: &'static [u32],
    /// Whether this is the unknown's dependency at initialization (`InitialUnknowns`).
    pub initial: bool,
}

/// Everything static about a model: identity, interface and defaults.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    pub model_name: &'static str,
    /// `modelIdentifier`: the name of the shared library and the prefix-free symbol set.
    pub model_identifier: &'static str,
    pub guid: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub variables: &'static [Variable],
    pub units: &'static [Unit],
    pub default_experiment: DefaultExperiment,
    /// Value references of the continuous states, in the order of the state vector.
    pub states: &'static [u32],
    /// Dependencies of outputs and derivatives (`initial: false`) and of the initial unknowns
    /// (`initial: true`); an unknown not listed depends on all knowns (so an empty slice
    /// states nothing).
    pub dependencies: &'static [Dependency],
    /// Number of event indicators ([`crate::Model::event_indicators`]); 0 for a model without
    /// state events.
    pub event_indicators: usize,
    /// Store slots (Real, Integer, Boolean) the model keeps for itself after those of its
    /// variables: the left limits (`pre`) and relation values of a compiled hybrid model, say.
    /// They are part of the instance's state (FMU states save them) but have no value
    /// reference a host could use.
    pub internal_slots: (usize, usize, usize),
}

impl ModelInfo {
    fn find(&self, is_type: fn(&Type) -> bool, vr: u32) -> Option<&'static Variable> {
        self.variables.iter().find(|v| is_type(&v.ty) && v.value_reference == vr)
    }

    pub fn real(&self, vr: u32) -> Option<&'static Variable> {
        self.find(|t| matches!(t, Type::Real { .. }), vr)
    }

    pub fn integer(&self, vr: u32) -> Option<&'static Variable> {
        self.find(|t| matches!(t, Type::Integer { .. }), vr)
    }

    pub fn boolean(&self, vr: u32) -> Option<&'static Variable> {
        self.find(|t| matches!(t, Type::Boolean), vr)
    }

    pub fn by_name(&self, name: &str) -> Option<&'static Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Number of value slots needed for each type: (reals, integers, booleans), the variables'
    /// and then the [internal](ModelInfo::internal_slots) ones.
    pub fn store_sizes(&self) -> (usize, usize, usize) {
        let (r, i, b) = self.variable_slots();
        let (ir, ii, ib) = self.internal_slots;
        (r + ir, i + ii, b + ib)
    }

    /// The slots the variables' value references need: (reals, integers, booleans).
    pub fn variable_slots(&self) -> (usize, usize, usize) {
        let mut sizes = (0, 0, 0);
        for v in self.variables {
            let n = v.value_reference as usize + 1;
            match v.ty {
                Type::Real { .. } => sizes.0 = sizes.0.max(n),
                Type::Integer { .. } => sizes.1 = sizes.1.max(n),
                Type::Boolean => sizes.2 = sizes.2.max(n),
            }
        }
        sizes
    }

    /// Nominal magnitude of each continuous state (1 where none is declared).
    pub fn state_nominals(&self) -> Vec<f64> {
        self.states
            .iter()
            .map(|&vr| match self.real(vr).map(|v| v.ty) {
                Some(Type::Real { nominal: Some(n), .. }) => n,
                _ => 1.0,
            })
            .collect()
    }
}

/// The values of all variables of one instance, indexed by value reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Store {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
    /// The last sine and cosine evaluated through [`Store::sin_cos`].
    pub trig: SinCosMemo,
}

/// `(sin x, cos x)` of the last argument asked for, so that a phase used by the exact stepper
/// at the start of a step and by the model's `calculate_values` at the end of the step before
/// (a crank angle, the same value in both) is evaluated once. A memo of a pure function: the
/// values are those of `f64::sin_cos` for the argument's exact bits, whatever was asked
/// before; it is not part of an instance's state (copies start from it, comparisons ignore it).
#[derive(Debug, Clone, Default)]
pub struct SinCosMemo(std::cell::Cell<Option<(u64, f64, f64)>>);

impl SinCosMemo {
    pub fn sin_cos(&self, x: f64) -> (f64, f64) {
        match self.0.get() {
            Some((bits, s, c)) if bits == x.to_bits() => (s, c),
            _ => {
                let (s, c) = x.sin_cos();
                self.0.set(Some((x.to_bits(), s, c)));
                (s, c)
            }
        }
    }
}

impl PartialEq for SinCosMemo {
    fn eq(&self, _: &SinCosMemo) -> bool {
        true
    }
}

impl Store {
    /// A store holding the start values of `info` (zero where a variable has none).
    pub fn with_start_values(info: &ModelInfo) -> Store {
        let (nr, ni, nb) = info.store_sizes();
        let mut store = Store { reals: vec![0.0; nr], integers: vec![0; ni], booleans: vec![false; nb], trig: SinCosMemo::default() };
        for v in info.variables {
            let i = v.value_reference as usize;
            match v.start {
                Start::Real(x) => store.reals[i] = x,
                Start::Integer(x) => store.integers[i] = x,
                Start::Boolean(x) => store.booleans[i] = x,
                Start::None => {}
            }
        }
        store
    }

    /// `(sin x, cos x)` through the store's memo ([`SinCosMemo`]).
    pub fn sin_cos(&self, x: f64) -> (f64, f64) {
        self.trig.sin_cos(x)
    }
}

/// A GUID for an FMU whose identity is its content (generated code, a table): two 64-bit
/// FNV-1a hashes of `bytes` with different offset bases, laid out as `{8-4-4-4-12}` hex digits.
/// The same content always gives the same GUID, and a model description is refused by a
/// binary built from other content.
pub fn content_guid(bytes: &[u8]) -> String {
    let fnv1a = |basis: u64| bytes.iter().fold(basis, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3));
    let (a, b) = (fnv1a(0xcbf2_9ce4_8422_2325), fnv1a(0x6c62_272e_07bb_0142));
    format!("{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}", a >> 32, (a >> 16) & 0xffff, a & 0xffff, b >> 48, b & 0xffff_ffff_ffff)
}
