//! One failing example per validation rule.
//!
//! Each test takes the clean `spring_damper.xml` fixture (which validates
//! without error), breaks one rule, and checks that `validate` reports that
//! rule about the expected part of the description.
//! `every_rule_has_a_test` makes sure no rule is left out.

use modeldesc::*;

const CLEAN: &str = include_str!("fixtures/spring_damper.xml");

fn clean() -> ModelDescription {
    read(CLEAN).unwrap()
}

fn var<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut ScalarVariable {
    md.model_variables.iter_mut().find(|v| v.name == name).unwrap()
}

fn real<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut RealVariable {
    match &mut var(md, name).kind {
        VariableKind::Real(r) => r,
        other => panic!("{name} is {other:?}"),
    }
}

fn simple_type<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut SimpleType {
    md.type_definitions.iter_mut().find(|t| t.name == name).unwrap()
}

fn enumeration<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut EnumerationType {
    match &mut simple_type(md, name).kind {
        SimpleTypeKind::Enumeration(e) => e,
        other => panic!("{name} is {other:?}"),
    }
}

/// Breaks the clean fixture with `mutate` and checks that `rule` is
/// reported for a subject whose description contains `subject`.
fn expect(rule: Rule, subject: &str, mutate: impl FnOnce(&mut ModelDescription)) {
    let mut md = clean();
    mutate(&mut md);
    let errors = validate(&md).expect_err("the broken description should not validate");
    let all: Vec<String> = errors.iter().map(ToString::to_string).collect();
    let hit = errors
        .iter()
        .find(|e| e.rule == rule && e.subject.to_string().contains(subject));
    let Some(hit) = hit else {
        panic!("expected [{rule}] about {subject}, got:\n{}", all.join("\n"));
    };
    let text = hit.to_string();
    assert!(text.contains(subject) && text.ends_with(&format!("[{}]", rule.id())), "{text}");
    if let Subject::Variable { index, name } = &hit.subject {
        assert_eq!(md.variable(*index).map(|v| v.name.as_str()), Some(name.as_str()));
        assert_eq!(hit.variable(), Some((*index, name.as_str())));
    }
}

macro_rules! rule_tests {
    ($( $test:ident: $rule:ident at $subject:literal => |$md:ident| $body:block )*) => {
        $(
            #[test]
            fn $test() {
                expect(Rule::$rule, $subject, |$md: &mut ModelDescription| $body);
            }
        )*

        #[test]
        fn every_rule_has_a_test() {
            let tested = [$(Rule::$rule),*];
            for rule in Rule::ALL {
                assert!(tested.contains(rule), "no test for rule {rule}");
            }
        }
    };
}

#[test]
fn the_clean_fixture_passes() {
    assert_eq!(validate(&clean()), Ok(()));
}

#[test]
fn errors_read_as_sentences() {
    let mut md = clean();
    real(&mut md, "k").start = None;
    let errors = validate(&md).unwrap_err();
    assert_eq!(
        errors[0].to_string(),
        "variable 6 \"k\": has no start value, which causality=\"parameter\" requires [start-required]"
    );
    assert!(Rule::StartRequired.description().starts_with("A start value is required"));
}

rule_tests! {
    // The model description as a whole.
    fmi_version: FmiVersion at "model description" => |md| { md.fmi_version = "2.1".into(); }
    no_interface: NoInterface at "model description" => |md| {
        md.model_exchange = None;
        md.co_simulation = None;
    }
    model_identifier: ModelIdentifier at "CoSimulation" => |md| {
        md.co_simulation.as_mut().unwrap().model_identifier = "Spring-Damper".into();
    }
    fmu_state_flags: FmuStateFlags at "ModelExchange" => |md| {
        md.model_exchange.as_mut().unwrap().can_get_and_set_fmu_state = Some(false);
    }
    non_finite_number: NonFiniteNumber at "variable 7 \"d\"" => |md| {
        real(md, "d").nominal = Some(f64::NAN);
    }
    experiment_interval: ExperimentInterval at "DefaultExperiment" => |md| {
        md.default_experiment.as_mut().unwrap().stop_time = Some(-1.0);
    }
    experiment_tolerance: ExperimentTolerance at "DefaultExperiment" => |md| {
        md.default_experiment.as_mut().unwrap().tolerance = Some(0.0);
    }
    experiment_step_size: ExperimentStepSize at "DefaultExperiment" => |md| {
        md.default_experiment.as_mut().unwrap().step_size = Some(-0.1);
    }
    duplicate_unit: DuplicateUnit at "unit \"m\"" => |md| {
        let m = md.unit("m").unwrap().clone();
        md.unit_definitions.push(m);
    }
    duplicate_display_unit: DuplicateDisplayUnit at "unit \"rad/s\"" => |md| {
        let unit = md.unit_definitions.iter_mut().find(|u| u.name == "rad/s").unwrap();
        unit.display_units.push(DisplayUnit::new("rpm", 1.0, 0.0));
    }
    duplicate_type: DuplicateType at "type definition \"Velocity\"" => |md| {
        let t = md.simple_type("Velocity").unwrap().clone();
        md.type_definitions.push(t);
    }
    type_name_clash: TypeNameClash at "type definition \"energy\"" => |md| {
        md.type_definitions.push(SimpleType::new("energy", SimpleTypeKind::Real(RealType::default())));
    }
    empty_enumeration: EmptyEnumeration at "type definition \"DampingMode\"" => |md| {
        enumeration(md, "DampingMode").items.clear();
    }
    duplicate_item: DuplicateItem at "type definition \"DampingMode\"" => |md| {
        enumeration(md, "DampingMode").items[1].value = 1;
    }
    duplicate_category: DuplicateCategory at "log category \"logEvents\"" => |md| {
        md.log_categories.push(Category { name: "logEvents".into(), description: None });
    }
    duplicate_tool: DuplicateTool at "vendor annotation \"modeldesc-fixture\"" => |md| {
        md.vendor_annotations.push(Tool::new("modeldesc-fixture", ""));
    }
    undefined_unit: UndefinedUnit at "variable 10 \"energy\"" => |md| {
        real(md, "energy").unit = Some("kJ".into());
    }
    undefined_display_unit: UndefinedDisplayUnit at "variable 2 \"x\"" => |md| {
        real(md, "x").display_unit = Some("inch".into());
    }
    display_unit_without_unit: DisplayUnitWithoutUnit at "variable 5 \"der(v)\"" => |md| {
        let r = real(md, "der(v)");
        r.unit = None;
        r.display_unit = Some("mm".into());
    }
    min_above_max: MinAboveMax at "variable 7 \"d\"" => |md| {
        real(md, "d").min = Some(2000.0);
    }

    // Variables.
    empty_name: EmptyName at "variable 15 \"\"" => |md| { var(md, "label").name = String::new(); }
    duplicate_name: DuplicateName at "variable 15 \"k\"" => |md| { var(md, "label").name = "k".into(); }
    flat_name: FlatName at "variable 15" => |md| {
        md.variable_naming_convention = None;
        var(md, "label").name = "label\twith tab".into();
    }
    structured_name: StructuredName at "variable 15 \"a label\"" => |md| {
        var(md, "label").name = "a label".into();
    }
    continuous_non_real: ContinuousNonReal at "variable 13 \"bounces\"" => |md| {
        var(md, "bounces").variability = None;
    }
    causality_variability: CausalityVariability at "variable 6 \"k\"" => |md| {
        var(md, "k").variability = Some(Variability::Continuous);
    }
    illegal_initial: IllegalInitial at "variable 9 \"F_ext\"" => |md| {
        var(md, "F_ext").initial = Some(Initial::Exact);
    }
    start_required: StartRequired at "variable 6 \"k\"" => |md| { real(md, "k").start = None; }
    start_forbidden: StartForbidden at "variable 10 \"energy\"" => |md| {
        real(md, "energy").start = Some(1.0);
    }
    multiple_independent: MultipleIndependent at "variable 18 \"time2\"" => |md| {
        let mut second = md.variable(1).unwrap().clone();
        second.name = "time2".into();
        second.value_reference = 99;
        md.model_variables.push(second);
    }
    independent_not_real: IndependentNotReal at "variable 1 \"time\"" => |md| {
        var(md, "time").kind = VariableKind::Integer(IntegerVariable::default());
    }
    undefined_declared_type: UndefinedDeclaredType at "variable 3 \"v\"" => |md| {
        real(md, "v").declared_type = Some("Speed".into());
    }
    declared_type_mismatch: DeclaredTypeMismatch at "variable 13 \"bounces\"" => |md| {
        var(md, "bounces").kind = VariableKind::Integer(IntegerVariable {
            declared_type: Some("Flag".into()),
            ..Default::default()
        });
    }
    enumeration_without_type: EnumerationWithoutType at "variable 12 \"mode\"" => |md| {
        var(md, "mode").kind = VariableKind::Enumeration(EnumerationVariable {
            start: Some(1),
            ..Default::default()
        });
    }
    start_out_of_range: StartOutOfRange at "variable 7 \"d\"" => |md| { real(md, "d").start = Some(-1.0); }
    derivative_index: DerivativeIndex at "variable 5 \"der(v)\"" => |md| {
        real(md, "der(v)").derivative = Some(99);
    }
    derivative_target: DerivativeTarget at "variable 5 \"der(v)\"" => |md| {
        real(md, "der(v)").derivative = Some(13);
    }
    reinit: Reinit at "variable 10 \"energy\"" => |md| { real(md, "energy").reinit = Some(true); }
    multiple_set_flag: MultipleSetFlag at "variable 6 \"k\"" => |md| {
        var(md, "k").can_handle_multiple_set_per_time_instant = Some(false);
    }
    state_causality: StateCausality at "variable 3 \"v\"" => |md| {
        let v = var(md, "v");
        v.causality = Some(Causality::Input);
        v.initial = None;
    }

    // Aliases.
    alias_settable: AliasSettable at "variable 7 \"d\"" => |md| { var(md, "d").value_reference = 5; }
    alias_start: AliasStart at "variable 16 \"position\"" => |md| {
        let position = var(md, "position");
        position.initial = Some(Initial::Approx);
        real(md, "position").start = Some(0.1);
    }
    alias_constant: AliasConstant at "variable 17 \"g\"" => |md| { var(md, "g").value_reference = 1; }
    alias_unit: AliasUnit at "variable 16 \"position\"" => |md| {
        real(md, "position").unit = Some("m/s".into());
    }

    // ModelStructure.
    unknown_index: UnknownIndex at "ModelStructure/Outputs entry 1" => |md| {
        md.model_structure.outputs[0].index = 99;
    }
    outputs: Outputs at "variable 10 \"energy\"" => |md| { md.model_structure.outputs.remove(2); }
    derivatives: Derivatives at "ModelStructure/Derivatives entry 3 (variable 10 \"energy\")" => |md| {
        md.model_structure.derivatives.push(Unknown::new(10));
    }
    initial_unknowns: InitialUnknowns at "variable 11 \"omega0\"" => |md| {
        md.model_structure.initial_unknowns.remove(3);
    }
    initial_unknowns_order: InitialUnknownsOrder at "ModelStructure/InitialUnknowns entry 2" => |md| {
        md.model_structure.initial_unknowns.swap(0, 1);
    }
    dependencies_order: DependenciesOrder at "ModelStructure/Outputs entry 3 (variable 10 \"energy\")" => |md| {
        md.model_structure.outputs[2].dependencies = Some(vec![3, 2]);
    }
    dependencies_kind: DependenciesKind at "ModelStructure/Outputs entry 5 (variable 14 \"saturated\")" => |md| {
        md.model_structure.outputs[4].dependencies = None;
    }
    dependency_kind_value: DependencyKindValue at "ModelStructure/InitialUnknowns entry 1" => |md| {
        md.model_structure.initial_unknowns[0].dependencies_kind = Some(vec![DependencyKind::Fixed]);
    }
    dependency_not_known: DependencyNotKnown at "ModelStructure/Derivatives entry 2 (variable 5 \"der(v)\")" => |md| {
        let unknown = &mut md.model_structure.derivatives[1];
        unknown.dependencies = Some(vec![2, 3, 6, 9]);
        unknown.dependencies_kind = None;
    }
}

#[test]
fn dependency_kinds_other_than_dependent_need_a_real_unknown() {
    expect(Rule::DependencyKindValue, "variable 14 \"saturated\"", |md| {
        md.model_structure.outputs[4].dependencies_kind = Some(vec![DependencyKind::Constant]);
    });
}

#[test]
fn calculated_parameters_may_not_be_exact() {
    expect(Rule::IllegalInitial, "variable 11 \"omega0\"", |md| {
        var(md, "omega0").initial = Some(Initial::Exact);
    });
}

#[test]
fn outputs_lists_only_outputs() {
    expect(Rule::Outputs, "ModelStructure/Outputs entry 6 (variable 6 \"k\")", |md| {
        md.model_structure.outputs.push(Unknown::new(6));
    });
}

#[test]
fn initial_unknowns_lists_nothing_else() {
    expect(Rule::InitialUnknowns, "ModelStructure/InitialUnknowns entry 6 (variable 17 \"g\")", |md| {
        md.model_structure.initial_unknowns.push(Unknown::new(17));
    });
}

#[test]
fn constant_aliases_need_equal_start_values() {
    expect(Rule::AliasConstant, "variable 18 \"g2\"", |md| {
        let mut g2 = md.variable(17).unwrap().clone();
        g2.name = "g2".into();
        md.model_variables.push(g2);
        real(md, "g2").start = Some(9.80665);
    });
}

#[test]
fn enumerations_share_value_references_with_integers() {
    // In the clean fixture Real, Integer/Enumeration, Boolean and String
    // variables with value reference 0 coexist; they are not aliases. An
    // Integer and an Enumeration with the same reference are.
    expect(Rule::AliasSettable, "variable 13 \"bounces\"", |md| {
        let bounces = var(md, "bounces");
        bounces.value_reference = 0;
        bounces.initial = Some(Initial::Exact);
        bounces.kind = VariableKind::Integer(IntegerVariable { start: Some(0), ..Default::default() });
    });
}
