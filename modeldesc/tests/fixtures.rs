//! The two handwritten fixtures: what reading them yields, that they write
//! back without loss, and that they are valid.
//!
//! `spring_damper.xml` is a clean description using every part of the
//! schema; `exporter_style.xml` imitates the layout of files from other
//! exporters (namespace declaration, comments, odd whitespace, 0/1
//! booleans, vendor annotations).

use std::collections::BTreeSet;

use modeldesc::*;
use quick_xml::events::Event;

const SPRING_DAMPER: &str = include_str!("fixtures/spring_damper.xml");
const EXPORTER_STYLE: &str = include_str!("fixtures/exporter_style.xml");

#[test]
fn spring_damper_reads_as_written_by_hand() {
    let md = read(SPRING_DAMPER).unwrap();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "Examples.SpringDamper");
    assert_eq!(md.variable_naming_convention, Some(VariableNamingConvention::Structured));
    assert_eq!(md.number_of_event_indicators, Some(0));

    let me = md.model_exchange.as_ref().unwrap();
    assert_eq!(me.model_identifier, "SpringDamper");
    assert_eq!(me.completed_integrator_step_not_needed, Some(true));
    assert_eq!(me.source_files, vec![SourceFile::new("spring_damper.c"), SourceFile::new("solver/euler.c")]);
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.can_run_asynchronuously, Some(false));
    assert_eq!(cs.max_output_derivative_order, Some(0));
    assert!(cs.source_files.is_empty());

    assert_eq!(md.unit_definitions.len(), 10);
    let rad_s = md.unit("rad/s").unwrap();
    assert_eq!(rad_s.base_unit.as_ref().unwrap().exponents(), [0, 0, -1, 0, 0, 0, 0, 1]);
    assert_eq!(rad_s.display_unit("rpm").unwrap().factor, Some(9.549296585513721));
    assert_eq!(rad_s.display_unit("deg/s").unwrap().offset, None);

    let mode = md.simple_type("DampingMode").unwrap();
    let SimpleTypeKind::Enumeration(items) = &mode.kind else { panic!("{mode:?}") };
    assert_eq!(items.item(2).unwrap().name, "quadratic");
    assert_eq!(md.simple_type("Flag").unwrap().kind, SimpleTypeKind::Boolean);

    assert_eq!(md.log_categories[1], Category { name: "logStatusWarning".into(), description: None });
    let experiment = md.default_experiment.as_ref().unwrap();
    assert_eq!(experiment.tolerance, Some(1e-6));
    assert_eq!(
        md.vendor_annotations,
        vec![Tool::new("modeldesc-fixture", r#"<Layout><Icon file="icon.png" size="64"/></Layout>"#)]
    );

    assert_eq!(md.model_variables.len(), 17);
    let time = md.variable(1).unwrap();
    assert_eq!(time.causality, Some(Causality::Independent));
    assert_eq!(time.initial(), None);
    let v = md.variable(3).unwrap();
    assert_eq!(v.variability, None);
    assert_eq!(v.variability(), Variability::Continuous);
    assert_eq!(v.as_real().unwrap().declared_type.as_deref(), Some("Velocity"));
    assert_eq!(md.variable(5).unwrap().as_real().unwrap().derivative, Some(3));
    let k = md.variable(6).unwrap();
    assert_eq!(k.initial(), Some(Initial::Exact));
    assert_eq!(k.annotations, vec![Tool::new("Editor", r#"<Dialog tab="Parameters" group="Spring"/>"#)]);
    assert!(!md.variable(9).unwrap().can_handle_multiple_set_per_time_instant());
    let VariableKind::String(label) = &md.variable(15).unwrap().kind else { panic!() };
    assert_eq!(label.start.as_deref(), Some("spring & damper"));
    assert_eq!(md.index_of("g"), Some(17));

    let structure = &md.model_structure;
    assert_eq!(structure.outputs.len(), 5);
    assert_eq!(structure.outputs[3], Unknown::with_dependencies(13, vec![]));
    assert_eq!(
        structure.derivatives[1].dependencies_kind,
        Some(vec![DependencyKind::Fixed, DependencyKind::Tunable, DependencyKind::Fixed])
    );
    assert_eq!(structure.initial_unknowns[2], Unknown::new(10));
    assert!(structure.initial_unknowns[2].depends_on_all());
    assert_eq!(md.number_of_continuous_states(), 2);
}

#[test]
fn exporter_style_reads_despite_its_layout() {
    let md = read(EXPORTER_STYLE).unwrap();
    assert_eq!(md.model_name, "Plant.Heater");
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.can_not_use_memory_management_functions, Some(true), "1 is true");
    assert_eq!(cs.can_get_and_set_fmu_state, Some(false), "0 is false");
    assert_eq!(cs.can_interpolate_inputs, None);
    assert_eq!(cs.source_files, vec![SourceFile::new("Plant_Heater.c")]);
    assert!(md.model_exchange.is_none());
    assert_eq!(md.unit("J/K").unwrap().base_unit.as_ref().unwrap().k, Some(-1));
    assert_eq!(md.unit("K").unwrap().display_units[0].offset, Some(-273.15));
    assert_eq!(md.default_experiment.as_ref().unwrap().tolerance, Some(1e-4));

    // Annotation content is kept byte for byte, comments and whitespace included.
    let tool = &md.vendor_annotations[0];
    assert_eq!(tool.name, "SomeTool");
    assert_eq!(
        tool.content,
        "\n      <Settings>\n        <Setting key=\"solver\" value=\"dassl\"/>\n        \
         <!-- kept verbatim -->\n      </Settings>\n    "
    );
    assert_eq!(md.vendor_annotations[1], Tool::new("Empty", ""));
    let on = md.variable(4).unwrap();
    assert_eq!(on.kind, VariableKind::Boolean(BooleanVariable::default()));
    assert_eq!(on.annotations[0].content, "\n          <Plot color=\"red\"/>\n        ");

    let room_c = md.variable(5).unwrap();
    assert_eq!(room_c.as_real().unwrap().start, Some(1e5));
    assert_eq!(md.model_structure.outputs[0].dependencies_kind, Some(vec![DependencyKind::Constant]));
}

#[test]
fn fixtures_are_valid() {
    for (name, xml) in [("spring_damper", SPRING_DAMPER), ("exporter_style", EXPORTER_STYLE)] {
        let md = read(xml).unwrap();
        if let Err(errors) = validate(&md) {
            let listed: Vec<String> = errors.iter().map(ToString::to_string).collect();
            panic!("{name} should be valid:\n{}", listed.join("\n"));
        }
    }
}

#[test]
fn fixtures_round_trip() {
    for xml in [SPRING_DAMPER, EXPORTER_STYLE] {
        let md = read(xml).unwrap();
        let written = write(&md).unwrap();
        assert!(written.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription "));
        assert_eq!(read(&written).unwrap(), md);
        assert_eq!(write(&read(&written).unwrap()).unwrap(), written, "writing is stable");
    }
}

/// (element path, attribute name) of every attribute, ignoring namespace
/// declarations.
fn attribute_names(xml: &str) -> BTreeSet<(String, String)> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut path: Vec<String> = Vec::new();
    let mut found = BTreeSet::new();
    let text = |bytes: &[u8]| String::from_utf8(bytes.to_vec()).unwrap();
    loop {
        let event = reader.read_event().unwrap();
        match &event {
            Event::Start(e) | Event::Empty(e) => {
                let here = format!("{}/{}", path.join("/"), text(e.name().as_ref()));
                for a in e.attributes() {
                    let key = text(a.unwrap().key.as_ref());
                    if !key.starts_with("xmlns") {
                        found.insert((here.clone(), key));
                    }
                }
                if matches!(event, Event::Start(_)) {
                    path.push(text(e.name().as_ref()));
                }
            }
            Event::End(_) => {
                path.pop();
            }
            Event::Eof => return found,
            _ => {}
        }
    }
}

#[test]
fn writing_adds_and_drops_no_attributes() {
    for xml in [SPRING_DAMPER, EXPORTER_STYLE] {
        let written = write(&read(xml).unwrap()).unwrap();
        assert_eq!(attribute_names(&written), attribute_names(xml));
    }
}

#[test]
fn a_description_built_in_code_writes_and_validates() {
    let mut md = ModelDescription::new("Gain", "{00000000-0000-0000-0000-000000000001}");
    md.co_simulation = Some(CoSimulation::new("Gain"));
    md.unit_definitions.push(Unit::new("V"));
    md.model_variables = vec![
        ScalarVariable::new("k", 0, RealVariable::with_start(2.0))
            .with_causality(Causality::Parameter)
            .with_variability(Variability::Fixed),
        ScalarVariable::new("u", 1, RealVariable { unit: Some("V".into()), start: Some(0.0), ..Default::default() })
            .with_causality(Causality::Input),
        ScalarVariable::new("y", 2, RealVariable { unit: Some("V".into()), ..Default::default() })
            .with_causality(Causality::Output),
    ];
    md.model_structure.outputs = vec![Unknown::with_dependencies(3, vec![2])];
    md.model_structure.initial_unknowns = vec![Unknown::with_dependencies(3, vec![1, 2])];
    validate(&md).unwrap();
    let xml = write(&md).unwrap();
    assert!(xml.contains(r#"<ScalarVariable name="y" valueReference="2" causality="output">"#), "{xml}");
    assert!(xml.contains(r#"<Unknown index="3" dependencies="2"/>"#), "{xml}");
    assert_eq!(read(&xml).unwrap(), md);
}
