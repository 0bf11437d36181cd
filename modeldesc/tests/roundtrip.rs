//! `read(write(x)) == x` for generated model descriptions.
//!
//! The generators cover every field of every type, with awkward strings
//! (markup characters, quotes, line breaks, non-ASCII), floats of every
//! magnitude including subnormals, empty versus absent dependency lists,
//! and annotation content with leading/trailing whitespace, comments and
//! nested elements. The descriptions need not be valid FMI: round-tripping
//! is about the data, not the rules.

use modeldesc::*;
use proptest::collection::vec;
use proptest::option;
use proptest::prelude::*;

fn text() -> impl Strategy<Value = String> {
    prop_oneof![
        "[a-zA-Z0-9_.]{0,8}",
        "[ -~]{0,12}",
        "[ a<>&\"'=/\n\t\rÄé€😀]{0,10}",
    ]
}

fn opt_text() -> impl Strategy<Value = Option<String>> {
    option::of(text())
}

fn float() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        prop::sample::select(vec![0.0, -0.0, 0.1, 1.0 / 3.0, 1e-7, 1e16, 5e-324, f64::MAX, -273.15]),
        -1e6..1e6f64,
    ]
}

fn opt_float() -> impl Strategy<Value = Option<f64>> {
    option::of(float())
}

fn opt_bool() -> impl Strategy<Value = Option<bool>> {
    option::of(any::<bool>())
}

/// A well-formed XML fragment, as annotation content.
fn fragment() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        "[ a-z\n\t]{0,6}",
        Just("&amp;&lt;&#x263A;".to_owned()),
        Just("<!-- note -->".to_owned()),
        Just("<![CDATA[ <raw> & ]]>".to_owned()),
        "[a-z]{1,4}".prop_map(|n| format!("<{n} k=\"v &quot;q&quot;\" j='1'/>")),
    ];
    leaf.prop_recursive(3, 12, 3, |inner| {
        ("[a-z]{1,4}", vec(inner, 0..3), "[ \n]{0,3}")
            .prop_map(|(name, children, ws)| format!("{ws}<{name}>{}</{name} >{ws}", children.concat()))
    })
}

fn tool() -> impl Strategy<Value = Tool> {
    (text(), fragment()).prop_map(|(name, content)| Tool { name, content })
}

fn model_exchange() -> impl Strategy<Value = ModelExchange> {
    (
        text(),
        (opt_bool(), opt_bool(), opt_bool(), opt_bool(), opt_bool(), opt_bool(), opt_bool()),
        vec(text().prop_map(SourceFile::new), 0..3),
    )
        .prop_map(|(model_identifier, flags, source_files)| ModelExchange {
            model_identifier,
            needs_execution_tool: flags.0,
            completed_integrator_step_not_needed: flags.1,
            can_be_instantiated_only_once_per_process: flags.2,
            can_not_use_memory_management_functions: flags.3,
            can_get_and_set_fmu_state: flags.4,
            can_serialize_fmu_state: flags.5,
            provides_directional_derivative: flags.6,
            source_files,
        })
}

fn co_simulation() -> impl Strategy<Value = CoSimulation> {
    (
        text(),
        (opt_bool(), opt_bool(), opt_bool(), option::of(any::<u32>()), opt_bool()),
        (opt_bool(), opt_bool(), opt_bool(), opt_bool(), opt_bool()),
        vec(text().prop_map(SourceFile::new), 0..3),
    )
        .prop_map(|(model_identifier, a, b, source_files)| CoSimulation {
            model_identifier,
            needs_execution_tool: a.0,
            can_handle_variable_communication_step_size: a.1,
            can_interpolate_inputs: a.2,
            max_output_derivative_order: a.3,
            can_run_asynchronuously: a.4,
            can_be_instantiated_only_once_per_process: b.0,
            can_not_use_memory_management_functions: b.1,
            can_get_and_set_fmu_state: b.2,
            can_serialize_fmu_state: b.3,
            provides_directional_derivative: b.4,
            source_files,
        })
}

fn unit() -> impl Strategy<Value = Unit> {
    let exponent = || option::of(any::<i32>());
    let base = (
        (exponent(), exponent(), exponent(), exponent()),
        (exponent(), exponent(), exponent(), exponent()),
        opt_float(),
        opt_float(),
    )
        .prop_map(|((kg, m, s, a), (k, mol, cd, rad), factor, offset)| BaseUnit {
            kg, m, s, a, k, mol, cd, rad, factor, offset,
        });
    let display = (text(), opt_float(), opt_float())
        .prop_map(|(name, factor, offset)| DisplayUnit { name, factor, offset });
    (text(), option::of(base), vec(display, 0..3))
        .prop_map(|(name, base_unit, display_units)| Unit { name, base_unit, display_units })
}

fn real_type() -> impl Strategy<Value = RealType> {
    (
        (opt_text(), opt_text(), opt_text(), opt_bool()),
        (opt_float(), opt_float(), opt_float(), opt_bool()),
    )
        .prop_map(|((quantity, unit, display_unit, relative_quantity), (min, max, nominal, unbounded))| {
            RealType { quantity, unit, display_unit, relative_quantity, min, max, nominal, unbounded }
        })
}

fn simple_type() -> impl Strategy<Value = SimpleType> {
    let item = (text(), any::<i32>(), opt_text())
        .prop_map(|(name, value, description)| Item { name, value, description });
    let kind = prop_oneof![
        real_type().prop_map(SimpleTypeKind::Real),
        (opt_text(), option::of(any::<i32>()), option::of(any::<i32>()))
            .prop_map(|(quantity, min, max)| SimpleTypeKind::Integer(IntegerType { quantity, min, max })),
        Just(SimpleTypeKind::Boolean),
        Just(SimpleTypeKind::String),
        (opt_text(), vec(item, 0..4))
            .prop_map(|(quantity, items)| SimpleTypeKind::Enumeration(EnumerationType { quantity, items })),
    ];
    (text(), opt_text(), kind).prop_map(|(name, description, kind)| SimpleType { name, description, kind })
}

fn variable_kind() -> impl Strategy<Value = VariableKind> {
    let int = || option::of(any::<i32>());
    let real = (
        (opt_text(), opt_text(), opt_text(), opt_text(), opt_bool()),
        (opt_float(), opt_float(), opt_float(), opt_bool(), opt_float()),
        (option::of(any::<u32>().prop_map(|i| i as usize)), opt_bool()),
    )
        .prop_map(
            |((declared_type, quantity, unit, display_unit, relative_quantity),
              (min, max, nominal, unbounded, start),
              (derivative, reinit))| {
                VariableKind::Real(RealVariable {
                    declared_type, quantity, unit, display_unit, relative_quantity,
                    min, max, nominal, unbounded, start, derivative, reinit,
                })
            },
        );
    prop_oneof![
        real,
        (opt_text(), opt_text(), int(), int(), int()).prop_map(|(declared_type, quantity, min, max, start)| {
            VariableKind::Integer(IntegerVariable { declared_type, quantity, min, max, start })
        }),
        (opt_text(), opt_bool())
            .prop_map(|(declared_type, start)| VariableKind::Boolean(BooleanVariable { declared_type, start })),
        (opt_text(), opt_text())
            .prop_map(|(declared_type, start)| VariableKind::String(StringVariable { declared_type, start })),
        (opt_text(), opt_text(), int(), int(), int()).prop_map(|(declared_type, quantity, min, max, start)| {
            VariableKind::Enumeration(EnumerationVariable { declared_type, quantity, min, max, start })
        }),
    ]
}

fn scalar_variable() -> impl Strategy<Value = ScalarVariable> {
    let causality = prop::sample::select(vec![
        Causality::Parameter,
        Causality::CalculatedParameter,
        Causality::Input,
        Causality::Output,
        Causality::Local,
        Causality::Independent,
    ]);
    let variability = prop::sample::select(vec![
        Variability::Constant,
        Variability::Fixed,
        Variability::Tunable,
        Variability::Discrete,
        Variability::Continuous,
    ]);
    let initial = prop::sample::select(vec![Initial::Exact, Initial::Approx, Initial::Calculated]);
    (
        (text(), any::<u32>(), opt_text()),
        (option::of(causality), option::of(variability), option::of(initial), opt_bool()),
        variable_kind(),
        vec(tool(), 0..2),
    )
        .prop_map(
            |((name, value_reference, description),
              (causality, variability, initial, can_handle_multiple_set_per_time_instant),
              kind,
              annotations)| ScalarVariable {
                name, value_reference, description, causality, variability, initial,
                can_handle_multiple_set_per_time_instant, kind, annotations,
            },
        )
}

fn unknown() -> impl Strategy<Value = Unknown> {
    let kind = prop::sample::select(vec![
        DependencyKind::Dependent,
        DependencyKind::Constant,
        DependencyKind::Fixed,
        DependencyKind::Tunable,
        DependencyKind::Discrete,
    ]);
    let index = || 0..100_000usize;
    (index(), option::of(vec(index(), 0..4)), option::of(vec(kind, 0..4)))
        .prop_map(|(index, dependencies, dependencies_kind)| Unknown { index, dependencies, dependencies_kind })
}

fn model_description() -> impl Strategy<Value = ModelDescription> {
    let naming = option::of(prop::sample::select(vec![
        VariableNamingConvention::Flat,
        VariableNamingConvention::Structured,
    ]));
    let header = (
        (text(), text(), text(), opt_text(), opt_text(), opt_text()),
        (opt_text(), opt_text(), opt_text(), opt_text(), naming, option::of(any::<u32>())),
    );
    let experiment = (opt_float(), opt_float(), opt_float(), opt_float()).prop_map(
        |(start_time, stop_time, tolerance, step_size)| DefaultExperiment { start_time, stop_time, tolerance, step_size },
    );
    let category = (text(), opt_text()).prop_map(|(name, description)| Category { name, description });
    let structure = (vec(unknown(), 0..3), vec(unknown(), 0..3), vec(unknown(), 0..3)).prop_map(
        |(outputs, derivatives, initial_unknowns)| ModelStructure { outputs, derivatives, initial_unknowns },
    );
    (
        header,
        (option::of(model_exchange()), option::of(co_simulation())),
        (vec(unit(), 0..3), vec(simple_type(), 0..3), vec(category, 0..3)),
        (option::of(experiment), vec(tool(), 0..3)),
        (vec(scalar_variable(), 0..6), structure),
    )
        .prop_map(
            |(
                ((fmi_version, model_name, guid, description, author, version),
                 (copyright, license, generation_tool, generation_date_and_time, variable_naming_convention, number_of_event_indicators)),
                (model_exchange, co_simulation),
                (unit_definitions, type_definitions, log_categories),
                (default_experiment, vendor_annotations),
                (model_variables, model_structure),
            )| ModelDescription {
                // Reading refuses other FMI versions outright.
                fmi_version: format!("2.{fmi_version}"),
                model_name, guid, description, author, version, copyright, license,
                generation_tool, generation_date_and_time, variable_naming_convention,
                number_of_event_indicators, model_exchange, co_simulation,
                unit_definitions, type_definitions, log_categories, default_experiment,
                vendor_annotations, model_variables, model_structure,
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn read_of_write_is_identity(md in model_description()) {
        let xml = write(&md).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let back = read(&xml).map_err(|e| TestCaseError::fail(format!("{e}\n{xml}")))?;
        prop_assert_eq!(&back, &md, "{}", xml);
        // Floats come back bit for bit (PartialEq alone would let -0.0 pass for 0.0).
        prop_assert_eq!(write(&back).unwrap(), xml);
    }
}
