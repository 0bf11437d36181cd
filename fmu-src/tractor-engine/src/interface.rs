//! The interface of TractorEngine.fmu: value references, the variable table, units.
//!
//! This table is the single definition of the FMU's interface: the runtime checks every call
//! against it, and the packager writes `modelDescription.xml` from it. Value references are
//! the indices of the Real (or Integer) store; `tests::value_references_are_dense` holds them
//! to that.

use fmu_runtime::{
    Causality::*, DefaultExperiment, Dependency, DependencyKind, DisplayUnit, Initial, ModelInfo, Start, Type, Unit,
    Variability::*, Variable,
};

/// Value references of the Real variables.
pub mod vr {
    // Inputs.
    pub const OMEGA: u32 = 0;
    pub const C_D: u32 = 1;
    pub const ALPHA_D: u32 = 2;
    pub const M_RES: u32 = 3;
    pub const Z1: u32 = 4;
    pub const Z2: u32 = 5;
    // Outputs.
    pub const Y1: u32 = 6;
    pub const Y2: u32 = 7;
    pub const PHI: u32 = 8;
    pub const Y_D: u32 = 9;
    pub const Y1_DOT: u32 = 10;
    pub const Y2_DOT: u32 = 11;
    pub const PHI_DOT: u32 = 12;
    pub const Y_D_DOT: u32 = 13;
    pub const F_D: u32 = 14;
    pub const F_U: u32 = 15;
    // States that are not outputs.
    pub const Y_C: u32 = 16;
    pub const Y_C_DOT: u32 = 17;
    pub const THETA: u32 = 18;
    // State derivatives.
    pub const DER_Y_C: u32 = 19;
    pub const DER_PHI: u32 = 20;
    pub const DER_Y_D: u32 = 21;
    pub const DER_Y_C_DOT: u32 = 22;
    pub const DER_PHI_DOT: u32 = 23;
    pub const DER_Y_D_DOT: u32 = 24;
    pub const DER_THETA: u32 = 25;
    // Parameters.
    pub const M_TR: u32 = 26;
    pub const M_D: u32 = 27;
    pub const L: u32 = 28;
    pub const H: u32 = 29;
    pub const D: u32 = 30;
    pub const M1: u32 = 31;
    pub const J0: u32 = 32;
    pub const C1: u32 = 33;
    pub const C2: u32 = 34;
    pub const ALPHA1: u32 = 35;
    pub const ALPHA2: u32 = 36;
    pub const U: u32 = 37;
    pub const C_D3: u32 = 38;
    pub const L_G: u32 = 39;
    pub const L_S: u32 = 40;
    pub const THETA_0: u32 = 41;
    // Calculated parameters.
    pub const M2: u32 = 42;
    pub const A: u32 = 43;
    pub const B: u32 = 44;
    pub const M_F: u32 = 45;
    // Outputs added later, after every earlier value reference (which hosts store).
    pub const DELTA: u32 = 46;
    /// Number of Real variables (their value references are `0..REAL_COUNT`).
    pub const REAL_COUNT: usize = DELTA as usize + 1;

    /// Value reference of the Integer parameter `k`, the harmonic order of the excitation.
    pub const K: u32 = 0;

    /// Value reference of the Boolean parameter `start_steady`: start at the periodic steady
    /// state instead of at rest.
    pub const START_STEADY: u32 = 0;
}

/// The continuous state vector: frame bounce and pitch, power-unit displacement, their
/// velocities, and the crank angle.
pub const STATES: [u32; 7] = [vr::Y_C, vr::PHI, vr::Y_D, vr::Y_C_DOT, vr::PHI_DOT, vr::Y_D_DOT, vr::THETA];

/// The smallest value of a quantity that must be positive (a mass, a length, a stiffness): the
/// smallest normal double. The declared `min` of such a variable, and the bound
/// [`crate::TractorEngine`]'s check applies, so that the two cannot disagree; denormal values
/// (below it) are rejected, as their reciprocals overflow.
pub const POSITIVE: f64 = f64::MIN_POSITIVE;

/// The smallest distance of the power unit's centre of mass (`l_g`) and of its support
/// (`l_s`) from the rear hinge: one millimetre. At zero the lever ratio `λ = l_s/l_g` is
/// infinite (the power unit's mass on the hinge: rigidly carried by the frame) or zero (the
/// support on the hinge: no restoring force, the singular case `c_d = 0`), outside the
/// model; as a double, a length near the smallest normal one makes `λ²·c_d` overflow or
/// vanish. Declared as the `min` of both, and checked by [`crate::TractorEngine`].
pub const MIN_LEVER_ARM: f64 = 1e-3;

/// Imbalance of the power unit (kg·m) that reproduces the paper's 0.55 mm amplitude at
/// 200 rad/s with the default parameters (see docs/model.md, "Excitation").
pub const IMBALANCE: f64 = 0.2326;

const fn input(name: &'static str, vr: u32, unit: &'static str, start: f64, description: &'static str) -> Variable {
    Variable::real(name, vr, Input, Continuous, unit, description).with_start(start)
}

const fn output(name: &'static str, vr: u32, unit: &'static str, description: &'static str) -> Variable {
    Variable::real(name, vr, Output, Continuous, unit, description).with_initial(Initial::Calculated)
}

const fn local(name: &'static str, vr: u32, unit: &'static str, description: &'static str) -> Variable {
    Variable::real(name, vr, Local, Continuous, unit, description).with_initial(Initial::Calculated)
}

const fn derivative(name: &'static str, vr: u32, of: u32, unit: &'static str) -> Variable {
    local(name, vr, unit, "").derivative_of(of)
}

const fn parameter(name: &'static str, vr: u32, unit: &'static str, start: f64, description: &'static str) -> Variable {
    Variable::real(name, vr, Parameter, Fixed, unit, description).with_initial(Initial::Exact).with_start(start)
}

const fn calculated(name: &'static str, vr: u32, unit: &'static str, description: &'static str) -> Variable {
    Variable::real(name, vr, CalculatedParameter, Fixed, unit, description).with_initial(Initial::Calculated)
}

/// Every variable of the FMU, in model-description order.
pub static VARIABLES: [Variable; 49] = [
    input("omega", vr::OMEGA, "rad/s", 200.0, "Crankshaft angular speed").with_display_unit("rpm").with_min(0.0),
    input("c_d", vr::C_D, "N/m", 300e3, "Stiffness of the power-unit support").with_display_unit("kN/m").with_min(POSITIVE),
    input("alpha_d", vr::ALPHA_D, "N.s/m", 3000.0, "Damping coefficient of the power-unit support").with_min(0.0),
    input("M_res", vr::M_RES, "N.m", 0.0, "External resistance moment from the load, acting on the frame in pitch (positive nose-up)"),
    input("z1", vr::Z1, "m", 0.0, "Ground displacement under the front wheels (upward)").with_display_unit("mm"),
    input("z2", vr::Z2, "m", 0.0, "Ground displacement under the rear wheels (upward)").with_display_unit("mm"),
    output("y1", vr::Y1, "m", "Vertical displacement of the tractor at the front axle").with_display_unit("mm").with_nominal(1e-3),
    output("y2", vr::Y2, "m", "Vertical displacement of the tractor at the rear axle").with_display_unit("mm").with_nominal(1e-3),
    output("phi", vr::PHI, "rad", "Pitch angle of the frame about the centre of mass (positive nose-up)").with_display_unit("deg").with_nominal(1e-3),
    output("y_d", vr::Y_D, "m", "Vertical displacement of the power unit's centre of mass").with_display_unit("mm").with_nominal(1e-3),
    output("y1_dot", vr::Y1_DOT, "m/s", "Vertical velocity of the tractor at the front axle").with_nominal(1e-2),
    output("y2_dot", vr::Y2_DOT, "m/s", "Vertical velocity of the tractor at the rear axle").with_nominal(1e-2),
    output("phi_dot", vr::PHI_DOT, "rad/s", "Pitch rate of the frame").with_nominal(1e-2),
    output("y_d_dot", vr::Y_D_DOT, "m/s", "Vertical velocity of the power unit's centre of mass").with_nominal(1e-1),
    output("F_d", vr::F_D, "N", "Force of the power-unit support on the frame (dynamic part, positive upward)").with_nominal(1e3),
    output("F_u", vr::F_U, "N", "Imbalance force on the power unit, U*(k*omega)^2*sin(k*theta)").with_nominal(1e3),
    local("y_c", vr::Y_C, "m", "Vertical displacement of the frame at the tractor's centre of mass").with_display_unit("mm").with_nominal(1e-3),
    local("y_c_dot", vr::Y_C_DOT, "m/s", "Vertical velocity of the frame at the tractor's centre of mass").with_nominal(1e-2),
    local("theta", vr::THETA, "rad", "Crank angle, integrated from omega").with_nominal(1e2),
    derivative("der(y_c)", vr::DER_Y_C, vr::Y_C, "m/s"),
    derivative("der(phi)", vr::DER_PHI, vr::PHI, "rad/s"),
    derivative("der(y_d)", vr::DER_Y_D, vr::Y_D, "m/s"),
    derivative("der(y_c_dot)", vr::DER_Y_C_DOT, vr::Y_C_DOT, "m/s2"),
    derivative("der(phi_dot)", vr::DER_PHI_DOT, vr::PHI_DOT, "rad/s2"),
    derivative("der(y_d_dot)", vr::DER_Y_D_DOT, vr::Y_D_DOT, "m/s2"),
    derivative("der(theta)", vr::DER_THETA, vr::THETA, "rad/s"),
    parameter("m_tr", vr::M_TR, "kg", 3900.0, "Mass of the tractor, power unit included").with_min(POSITIVE),
    parameter("m_d", vr::M_D, "kg", 430.0, "Mass of the power unit").with_min(POSITIVE),
    parameter("L", vr::L, "m", 2.45, "Wheelbase (tractor base)").with_display_unit("mm").with_min(POSITIVE),
    parameter("h", vr::H, "m", 1.2, "Height of the tractor's centre of mass above the ground (enters no equation of the planar vertical model)").with_display_unit("mm").with_min(0.0),
    parameter("d", vr::D, "m", 1.0, "Distance from the tractor's centre of mass forward to the power unit's centre of mass").with_display_unit("mm"),
    parameter("m1", vr::M1, "kg", 1560.0, "Static load on the front axle, as a mass").with_min(POSITIVE),
    parameter("J0", vr::J0, "kg.m2", 3500.0, "Pitch moment of inertia of the frame (tractor without power unit) about the tractor's centre of mass").with_min(POSITIVE),
    parameter("c1", vr::C1, "N/m", 400e3, "Vertical stiffness of the front tyres (both wheels)").with_display_unit("kN/m").with_min(POSITIVE),
    parameter("c2", vr::C2, "N/m", 800e3, "Vertical stiffness of the rear tyres (both wheels)").with_display_unit("kN/m").with_min(POSITIVE),
    parameter("alpha1", vr::ALPHA1, "N.s/m", 3000.0, "Vertical damping coefficient of the front tyres (both wheels)").with_min(0.0),
    parameter("alpha2", vr::ALPHA2, "N.s/m", 5000.0, "Vertical damping coefficient of the rear tyres (both wheels)").with_min(0.0),
    parameter("U", vr::U, "kg.m", IMBALANCE, "Rotating imbalance of the power unit (mass times eccentricity)").with_min(0.0),
    parameter("c_d3", vr::C_D3, "N/m3", 0.0, "Cubic coefficient of the support characteristic F = c_d*x + c_d3*x^3 (0: linear, the paper's case)").with_min(0.0),
    parameter("l_g", vr::L_G, "m", 0.45, "Distance from the rear hinge forward to the power unit's centre of mass").with_display_unit("mm").with_min(MIN_LEVER_ARM),
    parameter("l_s", vr::L_S, "m", 0.45, "Distance from the rear hinge forward to the elastic-damping support (l_s = l_g: the paper's lumped scheme)").with_display_unit("mm").with_min(MIN_LEVER_ARM),
    parameter("theta_0", vr::THETA_0, "rad", 0.0, "Crank angle at the start time"),
    calculated("m2", vr::M2, "kg", "Static load on the rear axle, as a mass: m_tr - m1"),
    calculated("a", vr::A, "m", "Distance from the centre of mass back to the rear axle: L*m1/m_tr").with_display_unit("mm"),
    calculated("b", vr::B, "m", "Distance from the centre of mass forward to the front axle: L - a").with_display_unit("mm"),
    calculated("m_f", vr::M_F, "kg", "Mass of the frame (tractor without power unit): m_tr - m_d"),
    // After the others: the table is in value-reference order (`tests::value_references_are_dense`).
    output("delta", vr::DELTA, "m", "Support stroke: extension of the power-unit support from its static length, l_s*beta = (l_s/l_g)*(y_d - y_c - d*phi), its power-unit end minus its frame end (positive: extended); F_d = c_d*delta + alpha_d*der(delta) + c_d3*delta^3")
        .with_display_unit("mm")
        .with_nominal(1e-3),
    Variable::integer("k", vr::K, Parameter, Fixed, "Harmonic order of the excitation: force U*(k*omega)^2*sin(k*theta)")
        .with_initial(Initial::Exact)
        .with_integer_start(1)
        .with_integer_range(1, 12),
    Variable {
        name: "start_steady",
        value_reference: vr::START_STEADY,
        description: "Start at the periodic steady state of the initial inputs (linear support only) instead of at rest in the static equilibrium",
        causality: Parameter,
        variability: Fixed,
        initial: Some(Initial::Exact),
        ty: Type::Boolean,
        start: Start::Boolean(false),
    },
];

const fn unit(name: &'static str, exponents: [i32; 8], display_units: &'static [DisplayUnit]) -> Unit {
    Unit { name, exponents, factor: 1.0, offset: 0.0, display_units }
}

const fn display(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit { name, factor, offset: 0.0 }
}

/// Units, with SI base-unit exponents in the order kg, m, s, A, K, mol, cd, rad.
pub static UNITS: [Unit; 14] = [
    unit("m", [0, 1, 0, 0, 0, 0, 0, 0], &[display("mm", 1000.0)]),
    unit("m/s", [0, 1, -1, 0, 0, 0, 0, 0], &[]),
    unit("m/s2", [0, 1, -2, 0, 0, 0, 0, 0], &[]),
    unit("rad", [0, 0, 0, 0, 0, 0, 0, 1], &[display("deg", 180.0 / std::f64::consts::PI)]),
    unit("rad/s", [0, 0, -1, 0, 0, 0, 0, 1], &[display("rpm", 30.0 / std::f64::consts::PI)]),
    unit("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1], &[]),
    unit("N", [1, 1, -2, 0, 0, 0, 0, 0], &[display("kN", 1e-3)]),
    unit("N/m", [1, 0, -2, 0, 0, 0, 0, 0], &[display("kN/m", 1e-3)]),
    unit("N/m3", [1, -2, -2, 0, 0, 0, 0, 0], &[]),
    unit("N.s/m", [1, 0, -1, 0, 0, 0, 0, 0], &[]),
    unit("N.m", [1, 2, -2, 0, 0, 0, 0, 0], &[]),
    unit("kg", [1, 0, 0, 0, 0, 0, 0, 0], &[]),
    unit("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0], &[]),
    unit("kg.m", [1, 1, 0, 0, 0, 0, 0, 0], &[]),
];

const C: DependencyKind = DependencyKind::Constant;
const F: DependencyKind = DependencyKind::Fixed;
const D: DependencyKind = DependencyKind::Dependent;

const fn step(unknown: u32, on: &'static [u32], kinds: &'static [DependencyKind]) -> Dependency {
    Dependency { unknown, on, kinds, integers: &[], initial: false }
}

const fn init(unknown: u32, on: &'static [u32], kinds: &'static [DependencyKind], integers: &'static [u32]) -> Dependency {
    Dependency { unknown, on, kinds, integers, initial: true }
}

/// Knowns of the accelerations of the frame, `(ÿ_c, φ̈)`: the mass matrix is block-diagonal
/// (the power unit's mass is not coupled), so the imbalance (ω, θ) reaches only `ÿ_d`, and the
/// frame's loads (z1, z2, M_res) only the frame.
const FRAME_ACCELERATION: [u32; 11] = [
    vr::C_D, vr::ALPHA_D, vr::M_RES, vr::Z1, vr::Z2,
    vr::Y_C, vr::PHI, vr::Y_D, vr::Y_C_DOT, vr::PHI_DOT, vr::Y_D_DOT,
];
const FRAME_ACCELERATION_KINDS: [DependencyKind; 11] = [D, D, F, F, F, D, D, D, D, D, D];
const SUPPORT_FORCE: [u32; 8] = [vr::C_D, vr::ALPHA_D, vr::Y_C, vr::PHI, vr::Y_D, vr::Y_C_DOT, vr::PHI_DOT, vr::Y_D_DOT];

/// The model structure, from the equations in [`crate::mechanics`]: outputs and derivatives
/// on the states and inputs (kinds: `constant` for identities, `fixed` for factors of
/// parameters, `dependent` where an input or the state multiplies), and the initial unknowns
/// that do not depend on where the state starts (see below). Without `start_steady` the
/// state starts in the static equilibrium (docs/model.md): the support undeflected, the frame
/// on its tyres, at rest; with it, on the periodic steady state, which every input and
/// parameter moves.
pub static DEPENDENCIES: [Dependency; 25] = [
    step(vr::Y1, &[vr::Y_C, vr::PHI], &[C, F]),
    step(vr::Y2, &[vr::Y_C, vr::PHI], &[C, F]),
    step(vr::PHI, &[vr::PHI], &[C]),
    step(vr::Y_D, &[vr::Y_D], &[C]),
    step(vr::Y1_DOT, &[vr::Y_C_DOT, vr::PHI_DOT], &[C, F]),
    step(vr::Y2_DOT, &[vr::Y_C_DOT, vr::PHI_DOT], &[C, F]),
    step(vr::PHI_DOT, &[vr::PHI_DOT], &[C]),
    step(vr::Y_D_DOT, &[vr::Y_D_DOT], &[C]),
    step(vr::F_D, &SUPPORT_FORCE, &[D; 8]),
    step(vr::F_U, &[vr::OMEGA, vr::THETA], &[D, D]),
    // δ = λ·(y_d − y_c − d·φ): every factor a parameter.
    step(vr::DELTA, &[vr::Y_C, vr::PHI, vr::Y_D], &[F, F, F]),
    step(vr::DER_Y_C, &[vr::Y_C_DOT], &[C]),
    step(vr::DER_PHI, &[vr::PHI_DOT], &[C]),
    step(vr::DER_Y_D, &[vr::Y_D_DOT], &[C]),
    step(vr::DER_Y_C_DOT, &FRAME_ACCELERATION, &FRAME_ACCELERATION_KINDS),
    step(vr::DER_PHI_DOT, &FRAME_ACCELERATION, &FRAME_ACCELERATION_KINDS),
    step(vr::DER_Y_D_DOT, &[vr::OMEGA, vr::C_D, vr::ALPHA_D, vr::Y_C, vr::PHI, vr::Y_D, vr::Y_C_DOT, vr::PHI_DOT, vr::Y_D_DOT, vr::THETA], &[D; 10]),
    step(vr::DER_THETA, &[vr::OMEGA], &[C]),
    // Initialization. With `start_steady` the states start on the periodic steady state, a
    // function of every input and parameter; so the states, the outputs and the derivatives
    // at initialization are left undeclared ("depends on all knowns"), except those the
    // steady start does not change: the crank angle, its rate and the imbalance force.
    init(vr::F_U, &[vr::OMEGA, vr::U, vr::THETA_0], &[D, D, D], &[vr::K]),
    init(vr::THETA, &[vr::THETA_0], &[C], &[]),
    init(vr::DER_THETA, &[vr::OMEGA], &[C], &[]),
    init(vr::M2, &[vr::M_TR, vr::M1], &[C, C], &[]),
    init(vr::A, &[vr::M_TR, vr::L, vr::M1], &[D, D, D], &[]),
    init(vr::B, &[vr::M_TR, vr::L, vr::M1], &[D, D, D], &[]),
    init(vr::M_F, &[vr::M_TR, vr::M_D], &[C, C], &[]),
];

/// The model's interface; [`INFO`] adds the GUID derived from it.
const INTERFACE: ModelInfo = ModelInfo {
    model_name: "TractorEngine",
    model_identifier: "TractorEngine",
    guid: "",
    description: "Vertical vibration of an MTZ-82 tractor with a D-243 engine on adaptive elastic-damping supports",
    author: "TractorEngine FMU project",
    version: env!("CARGO_PKG_VERSION"),
    variables: &VARIABLES,
    units: &UNITS,
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, tolerance: 1e-8, step_size: 1e-3 },
    states: &STATES,
    dependencies: &DEPENDENCIES,
    event_indicators: 0,
    internal_slots: (0, 0, 0),
};

/// The static description of the model, with the GUID derived from everything else in it
/// ([`fmu_runtime::guid`]): a changed interface gets a new GUID, so a model description of
/// an earlier build is refused by `fmi2Instantiate`.
pub static INFO: ModelInfo = ModelInfo { guid: fmu_runtime::derived_guid!(INTERFACE), ..INTERFACE };

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_runtime::Type;

    #[test]
    fn value_references_are_dense() {
        let reals: Vec<u32> = VARIABLES.iter().filter(|v| v.is_real()).map(|v| v.value_reference).collect();
        assert_eq!(reals, (0..reals.len() as u32).collect::<Vec<_>>());
        assert_eq!(reals.len(), vr::REAL_COUNT);
        let integers: Vec<u32> =
            VARIABLES.iter().filter(|v| matches!(v.ty, Type::Integer { .. })).map(|v| v.value_reference).collect();
        assert_eq!(integers, vec![vr::K]);
    }

    #[test]
    fn the_guid_is_derived_from_the_interface() {
        assert_eq!(INFO.guid, fmu_runtime::guid::as_str(&fmu_runtime::guid::interface_guid(&INFO)));
        let mut changed = VARIABLES;
        changed[vr::C_D as usize] = changed[vr::C_D as usize].with_start(250e3);
        let other = ModelInfo { variables: Box::leak(Box::new(changed)), ..INFO };
        assert_ne!(fmu_runtime::guid::interface_guid(&other), fmu_runtime::guid::interface_guid(&INFO));
    }

    #[test]
    fn every_unit_used_is_defined() {
        for v in &VARIABLES {
            if let Type::Real { unit: Some(u), display_unit, .. } = v.ty {
                let unit = UNITS.iter().find(|x| x.name == u).unwrap_or_else(|| panic!("{}: unit {u}", v.name));
                if let Some(d) = display_unit {
                    assert!(unit.display_units.iter().any(|x| x.name == d), "{}: display unit {d}", v.name);
                }
            }
        }
    }
}
