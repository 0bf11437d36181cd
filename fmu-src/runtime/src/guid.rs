//! A model's GUID derived from its interface: the same [`ModelInfo`] gives the same GUID, and
//! any change of what `modelDescription.xml` carries gives another.
//!
//! FMI 2.0 asks that the `guid` of a model description change whenever the description does,
//! and `fmi2Instantiate` refuses a `fmuGUID` other than the binary's. A hand-written literal
//! does not change by itself, so a stale `modelDescription.xml` from an earlier build would be
//! accepted by a binary whose variables have moved. [`interface_guid`] hashes every field of a
//! [`ModelInfo`] that the packager turns into XML — identity, every variable (name, value
//! reference, description, causality, variability, initial, type with unit, display unit,
//! min, max, nominal and derivative, start value), the units with their display units, the
//! default experiment, the states, the dependencies and the number of event indicators — and
//! nothing else (not the `guid` field itself).
//!
//! It is a `const fn`, so a hand-written model computes its GUID at compile time from the very
//! table the runtime checks calls against and the packager writes:
//!
//! ```ignore
//! const INTERFACE: ModelInfo = ModelInfo { guid: "", /* … */ };
//! pub static INFO: ModelInfo = ModelInfo { guid: fmu_runtime::derived_guid!(INTERFACE), ..INTERFACE };
//! ```
//!
//! Algorithm: the fields are fed, in a fixed order, as bytes into two 64-bit FNV-1a hashes
//! (Fowler–Noll–Vo, variant 1a: `h = (h ⊕ byte)·0x100000001b3`) with different offset bases;
//! strings and slices are prefixed by their length and enum values and `Option`s by a tag
//! byte, so that no two different interfaces feed the same byte sequence. Reals are fed as
//! their IEEE-754 bits. The 128 bits are written as `{8-4-4-4-12}` lower-case hex digits, the
//! layout of [`crate::content_guid`].

use crate::variables::{
    Causality, Dependency, DependencyKind, Initial, ModelInfo, Start, Type, Unit, Variability, Variable,
};

/// Length of a GUID in text form: braces, 32 hex digits, four hyphens.
pub const GUID_LEN: usize = 38;

const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// The two FNV-1a states.
#[derive(Clone, Copy)]
struct Hasher {
    a: u64,
    b: u64,
}

impl Hasher {
    const fn new() -> Hasher {
        Hasher { a: 0xcbf2_9ce4_8422_2325, b: 0x6c62_272e_07bb_0142 }
    }

    const fn byte(mut self, x: u8) -> Hasher {
        self.a = (self.a ^ x as u64).wrapping_mul(FNV_PRIME);
        self.b = (self.b ^ x as u64).wrapping_mul(FNV_PRIME);
        self
    }

    const fn u64(mut self, x: u64) -> Hasher {
        let bytes = x.to_le_bytes();
        let mut i = 0;
        while i < bytes.len() {
            self = self.byte(bytes[i]);
            i += 1;
        }
        self
    }

    const fn f64(self, x: f64) -> Hasher {
        self.u64(x.to_bits())
    }

    const fn str(mut self, s: &str) -> Hasher {
        let bytes = s.as_bytes();
        self = self.u64(bytes.len() as u64);
        let mut i = 0;
        while i < bytes.len() {
            self = self.byte(bytes[i]);
            i += 1;
        }
        self
    }

    const fn opt_str(self, s: Option<&str>) -> Hasher {
        match s {
            Some(s) => self.byte(1).str(s),
            None => self.byte(0),
        }
    }

    const fn opt_f64(self, x: Option<f64>) -> Hasher {
        match x {
            Some(x) => self.byte(1).f64(x),
            None => self.byte(0),
        }
    }

    const fn opt_i32(self, x: Option<i32>) -> Hasher {
        match x {
            Some(x) => self.byte(1).u64(x as i64 as u64),
            None => self.byte(0),
        }
    }

    const fn opt_u32(self, x: Option<u32>) -> Hasher {
        match x {
            Some(x) => self.byte(1).u64(x as u64),
            None => self.byte(0),
        }
    }

    const fn u32s(mut self, xs: &[u32]) -> Hasher {
        self = self.u64(xs.len() as u64);
        let mut i = 0;
        while i < xs.len() {
            self = self.u64(xs[i] as u64);
            i += 1;
        }
        self
    }

    const fn variable(self, v: &Variable) -> Hasher {
        let mut h = self.str(v.name).u64(v.value_reference as u64).str(v.description);
        h = h.byte(causality_tag(v.causality)).byte(variability_tag(v.variability));
        h = match v.initial {
            Some(i) => h.byte(1).byte(initial_tag(i)),
            None => h.byte(0),
        };
        h = match v.ty {
            Type::Real { unit, display_unit, min, max, nominal, derivative_of } => h
                .byte(1)
                .opt_str(unit)
                .opt_str(display_unit)
                .opt_f64(min)
                .opt_f64(max)
                .opt_f64(nominal)
                .opt_u32(derivative_of),
            Type::Integer { min, max } => h.byte(2).opt_i32(min).opt_i32(max),
            Type::Boolean => h.byte(3),
        };
        match v.start {
            Start::None => h.byte(0),
            Start::Real(x) => h.byte(1).f64(x),
            Start::Integer(x) => h.byte(2).u64(x as i64 as u64),
            Start::Boolean(x) => h.byte(3).byte(x as u8),
        }
    }

    const fn unit(self, u: &Unit) -> Hasher {
        let mut h = self.str(u.name);
        let mut i = 0;
        while i < u.exponents.len() {
            h = h.u64(u.exponents[i] as i64 as u64);
            i += 1;
        }
        h = h.f64(u.factor).f64(u.offset).u64(u.display_units.len() as u64);
        let mut j = 0;
        while j < u.display_units.len() {
            let d = &u.display_units[j];
            h = h.str(d.name).f64(d.factor).f64(d.offset);
            j += 1;
        }
        h
    }

    const fn dependency(self, d: &Dependency) -> Hasher {
        let mut h = self.u64(d.unknown as u64).u32s(d.on).u64(d.kinds.len() as u64);
        let mut i = 0;
        while i < d.kinds.len() {
            h = h.byte(kind_tag(d.kinds[i]));
            i += 1;
        }
        h.u32s(d.integers).byte(d.initial as u8)
    }
}

const fn causality_tag(c: Causality) -> u8 {
    match c {
        Causality::Parameter => 0,
        Causality::CalculatedParameter => 1,
        Causality::Input => 2,
        Causality::Output => 3,
        Causality::Local => 4,
        Causality::Independent => 5,
    }
}

const fn variability_tag(v: Variability) -> u8 {
    match v {
        Variability::Constant => 0,
        Variability::Fixed => 1,
        Variability::Tunable => 2,
        Variability::Discrete => 3,
        Variability::Continuous => 4,
    }
}

const fn initial_tag(i: Initial) -> u8 {
    match i {
        Initial::Exact => 0,
        Initial::Approx => 1,
        Initial::Calculated => 2,
    }
}

const fn kind_tag(k: DependencyKind) -> u8 {
    match k {
        DependencyKind::Constant => 0,
        DependencyKind::Fixed => 1,
        DependencyKind::Tunable => 2,
        DependencyKind::Discrete => 3,
        DependencyKind::Dependent => 4,
    }
}

/// The GUID of `info`'s interface, as the ASCII bytes of `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`
/// (everything but `info.guid` enters it; see the module documentation).
pub const fn interface_guid(info: &ModelInfo) -> [u8; GUID_LEN] {
    let mut h = Hasher::new()
        .str(info.model_name)
        .str(info.model_identifier)
        .str(info.description)
        .str(info.author)
        .str(info.version);
    h = h.u64(info.variables.len() as u64);
    let mut i = 0;
    while i < info.variables.len() {
        h = h.variable(&info.variables[i]);
        i += 1;
    }
    h = h.u64(info.units.len() as u64);
    i = 0;
    while i < info.units.len() {
        h = h.unit(&info.units[i]);
        i += 1;
    }
    let e = info.default_experiment;
    h = h.f64(e.start_time).f64(e.stop_time).f64(e.tolerance).f64(e.step_size);
    h = h.u32s(info.states).u64(info.dependencies.len() as u64);
    i = 0;
    while i < info.dependencies.len() {
        h = h.dependency(&info.dependencies[i]);
        i += 1;
    }
    h = h.u64(info.event_indicators as u64);
    let (ir, ii, ib) = info.internal_slots;
    h = h.u64(ir as u64).u64(ii as u64).u64(ib as u64);
    guid_text(h.a, h.b)
}

/// `{8-4-4-4-12}` hex digits of the 128 bits `a·2⁶⁴ + b`, the first 32 bits of `a` first.
const fn guid_text(a: u64, b: u64) -> [u8; GUID_LEN] {
    const HEX: &[u8; 16] = b"0123456789abcdef";
    let mut out = [0u8; GUID_LEN];
    out[0] = b'{';
    out[GUID_LEN - 1] = b'}';
    // Digit positions after the opening brace, skipping the hyphens at 9, 14, 19 and 24.
    let mut digit = 0; // 0..32, most significant first
    let mut pos = 1;
    while digit < 32 {
        if pos == 9 || pos == 14 || pos == 19 || pos == 24 {
            out[pos] = b'-';
            pos += 1;
        }
        let word = if digit < 16 { a } else { b };
        let shift = 4 * (15 - (digit % 16));
        out[pos] = HEX[((word >> shift) & 0xf) as usize];
        pos += 1;
        digit += 1;
    }
    out
}

/// `&str` of the bytes [`interface_guid`] wrote (always ASCII); for `derived_guid!`.
pub const fn as_str(bytes: &[u8; GUID_LEN]) -> &str {
    match core::str::from_utf8(bytes) {
        Ok(s) => s,
        Err(_) => panic!("a GUID is ASCII"),
    }
}

/// The GUID of a `ModelInfo` constant's interface, as a `&'static str` computed at compile
/// time: `guid: fmu_runtime::derived_guid!(INTERFACE)` (see [`crate::guid`]).
#[macro_export]
macro_rules! derived_guid {
    ($info:expr) => {{
        const GUID: [u8; $crate::guid::GUID_LEN] = $crate::guid::interface_guid(&$info);
        $crate::guid::as_str(&GUID)
    }};
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{DefaultExperiment, DisplayUnit, Variable};
    use crate::Causality::*;
    use crate::Variability::*;

    static UNITS: [Unit; 1] =
        [Unit { name: "m", exponents: [0, 1, 0, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display_units: &[DisplayUnit { name: "mm", factor: 1000.0, offset: 0.0 }] }];
    static VARIABLES: [Variable; 2] = [
        Variable::real("x", 0, Output, Continuous, "m", "position").with_initial(Initial::Calculated),
        Variable::real("k", 1, Parameter, Fixed, "m", "gain").with_initial(Initial::Exact).with_start(2.0),
    ];
    const BASE: ModelInfo = ModelInfo {
        model_name: "M",
        model_identifier: "M",
        guid: "",
        description: "",
        author: "",
        version: "1",
        variables: &VARIABLES,
        units: &UNITS,
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-6, step_size: 1e-3 },
        states: &[],
        dependencies: &[],
        event_indicators: 0,
        internal_slots: (0, 0, 0),
    };
    static DERIVED: ModelInfo = ModelInfo { guid: derived_guid!(BASE), ..BASE };

    fn guid(info: &ModelInfo) -> String {
        as_str(&interface_guid(info)).to_owned()
    }

    #[test]
    fn the_compile_time_guid_is_the_run_time_one_and_ignores_the_guid_field() {
        assert_eq!(DERIVED.guid, guid(&BASE));
        assert_eq!(guid(&DERIVED), guid(&BASE));
        let g = DERIVED.guid.as_bytes();
        assert_eq!((g.len(), g[0], g[9], g[14], g[19], g[24], g[37]), (38, b'{', b'-', b'-', b'-', b'-', b'}'));
        assert!(DERIVED.guid[1..37].chars().all(|c| c == '-' || c.is_ascii_hexdigit() && !c.is_ascii_uppercase()));
    }

    #[test]
    fn the_layout_is_that_of_content_guid() {
        // The same two FNV-1a bases over no bytes at all give the offset bases themselves.
        assert_eq!(as_str(&guid_text(0xcbf2_9ce4_8422_2325, 0x6c62_272e_07bb_0142)), crate::content_guid(b""));
    }

    #[test]
    fn every_described_field_changes_the_guid() {
        let base = guid(&BASE);
        static START: [Variable; 2] = [VARIABLES[0], VARIABLES[1].with_start(2.5)];
        static NAME: [Variable; 2] = [VARIABLES[0], Variable { name: "kk", ..VARIABLES[1] }];
        static VR: [Variable; 2] = [VARIABLES[0], Variable { value_reference: 2, ..VARIABLES[1] }];
        static CAUSALITY: [Variable; 2] = [Variable { causality: Local, ..VARIABLES[0] }, VARIABLES[1]];
        static MIN: [Variable; 2] = [VARIABLES[0], VARIABLES[1].with_min(0.0)];
        static DISPLAY: [Variable; 2] = [VARIABLES[0].with_display_unit("mm"), VARIABLES[1]];
        static ONE: [Variable; 1] = [VARIABLES[0]];
        static SCALE: [Unit; 1] = [Unit { factor: 2.0, ..UNITS[0] }];
        let variants = [
            ModelInfo { variables: &START, ..BASE },
            ModelInfo { variables: &NAME, ..BASE },
            ModelInfo { variables: &VR, ..BASE },
            ModelInfo { variables: &CAUSALITY, ..BASE },
            ModelInfo { variables: &MIN, ..BASE },
            ModelInfo { variables: &DISPLAY, ..BASE },
            ModelInfo { variables: &ONE, ..BASE },
            ModelInfo { units: &SCALE, ..BASE },
            ModelInfo { version: "2", ..BASE },
            ModelInfo { states: &[0], ..BASE },
            ModelInfo { event_indicators: 1, ..BASE },
            ModelInfo { default_experiment: DefaultExperiment { stop_time: 2.0, ..BASE.default_experiment }, ..BASE },
        ];
        let mut seen = vec![base];
        for (i, v) in variants.iter().enumerate() {
            let g = guid(v);
            assert!(!seen.contains(&g), "variant {i} gives a GUID seen before: {g}");
            seen.push(g);
        }
    }
}
