//! The interface of BouncingMass.fmu: value references and the variable table, the single
//! definition from which the runtime checks calls and the packager writes
//! `modelDescription.xml`.

use fmu_runtime::{
    Causality::*, DefaultExperiment, Initial, ModelInfo, Start, Type, Unit, Variability::*, Variable,
};

/// Value references of the Real variables.
pub mod vr {
    pub const H: u32 = 0;
    pub const V: u32 = 1;
    pub const DER_H: u32 = 2;
    pub const DER_V: u32 = 3;
    pub const H0: u32 = 4;
    pub const E: u32 = 5;
    pub const G: u32 = 6;
    pub const V_REST: u32 = 7;
    pub const T_IMPACT: u32 = 8;
    /// Integer: the number of impacts so far.
    pub const IMPACTS: u32 = 0;
    /// Boolean: the mass has come to rest on the floor.
    pub const RESTING: u32 = 0;
}

/// The continuous state: height and velocity.
pub const STATES: [u32; 2] = [vr::H, vr::V];

const fn output(name: &'static str, vr: u32, unit: &'static str, description: &'static str) -> Variable {
    Variable::real(name, vr, Output, Continuous, unit, description).with_initial(Initial::Calculated)
}

const fn parameter(name: &'static str, vr: u32, unit: &'static str, start: f64, description: &'static str) -> Variable {
    Variable::real(name, vr, Parameter, Fixed, unit, description).with_initial(Initial::Exact).with_start(start).with_min(0.0)
}

pub static VARIABLES: [Variable; 11] = [
    output("h", vr::H, "m", "Height of the mass above the floor").with_nominal(1.0),
    output("v", vr::V, "m/s", "Vertical velocity of the mass (positive upward)").with_nominal(1.0),
    Variable::real("der(h)", vr::DER_H, Local, Continuous, "m/s", "").with_initial(Initial::Calculated).derivative_of(vr::H),
    Variable::real("der(v)", vr::DER_V, Local, Continuous, "m/s2", "").with_initial(Initial::Calculated).derivative_of(vr::V),
    // The declared ranges are those of the model's check: h0 and g positive (from the
    // smallest normal double), e in [0, 1].
    parameter("h0", vr::H0, "m", 1.0, "Height from which the mass is dropped at rest (positive)").with_min(f64::MIN_POSITIVE),
    parameter("e", vr::E, "1", 0.5, "Coefficient of restitution: rebound speed over impact speed, in [0, 1]").with_max(1.0),
    parameter("g", vr::G, "m/s2", 9.81, "Acceleration of gravity (positive)").with_min(f64::MIN_POSITIVE),
    parameter("v_rest", vr::V_REST, "m/s", 0.01, "Rebound speed below which the mass stays on the floor (0: it bounces for ever)"),
    Variable::real("t_impact", vr::T_IMPACT, Output, Discrete, "s", "Time of the last impact (0 before the first)")
        .with_initial(Initial::Calculated),
    Variable::integer("impacts", vr::IMPACTS, Output, Discrete, "Number of impacts on the floor so far").with_initial(Initial::Calculated),
    Variable {
        name: "resting",
        value_reference: vr::RESTING,
        description: "The mass has come to rest on the floor",
        causality: Output,
        variability: Discrete,
        initial: Some(Initial::Calculated),
        ty: Type::Boolean,
        start: Start::None,
    },
];

const fn unit(name: &'static str, exponents: [i32; 8]) -> Unit {
    Unit { name, exponents, factor: 1.0, offset: 0.0, display_units: &[] }
}

pub static UNITS: [Unit; 5] = [
    unit("m", [0, 1, 0, 0, 0, 0, 0, 0]),
    unit("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
    unit("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
    unit("s", [0, 0, 1, 0, 0, 0, 0, 0]),
    unit("1", [0; 8]),
];

/// The model's interface; [`INFO`] adds the GUID derived from it.
const INTERFACE: ModelInfo = ModelInfo {
    model_name: "BouncingMass",
    model_identifier: "BouncingMass",
    guid: "",
    description: "A mass dropped onto a rigid floor, rebounding with a coefficient of restitution until it rests",
    author: "fmu-runtime project",
    version: "1.0",
    variables: &VARIABLES,
    units: &UNITS,
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 2.0, tolerance: 1e-8, step_size: 1e-3 },
    states: &STATES,
    dependencies: &[],
    event_indicators: 1,
    internal_slots: (0, 0, 0),
};

/// The static description of the model, with the GUID derived from everything else in it
/// ([`fmu_runtime::guid`]): a changed interface gets a new GUID, so a model description of
/// an earlier build is refused by `fmi2Instantiate`.
pub static INFO: ModelInfo = ModelInfo { guid: fmu_runtime::derived_guid!(INTERFACE), ..INTERFACE };
