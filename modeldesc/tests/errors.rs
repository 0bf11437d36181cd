//! What `read` and `write` report when they cannot do their job.

use modeldesc::*;

fn wrap(variables: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\">\n\
         <ModelVariables>\n{variables}\n</ModelVariables>\n\
         <ModelStructure/>\n\
         </fmiModelDescription>\n"
    )
}

#[test]
fn minimal_document_reads() {
    let md = read(&wrap("")).unwrap();
    assert_eq!(md, ModelDescription::new("m", "g"));
    // A byte order mark and a missing declaration are fine too.
    let md2 = read("\u{feff}<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\"/>").unwrap();
    assert_eq!(md2, md);
}

#[test]
fn malformed_xml_is_reported_with_its_position() {
    let xml = wrap("<ScalarVariable name=\"x\" valueReference=\"0\">\n  <Real/>\n</ScalarVariabel>");
    let error = read(&xml).unwrap_err();
    let Error::Syntax { line, message, .. } = &error else { panic!("{error:?}") };
    assert_eq!(*line, 6, "{error}");
    assert!(message.contains("ScalarVariabel"), "{error}");
    assert!(error.to_string().starts_with("malformed XML at line 6, column"), "{error}");

    let unclosed = read("<fmiModelDescription fmiVersion=\"2.0\">\n<ModelVariables>").unwrap_err();
    assert!(matches!(unclosed, Error::Syntax { line: 2, .. }), "{unclosed}");
    assert!(matches!(read("   "), Err(Error::Syntax { .. })));
}

#[test]
fn other_documents_are_refused() {
    assert_eq!(
        read("<html><body/></html>"),
        Err(Error::NotAModelDescription { found: "html".into() })
    );
    assert_eq!(
        read("<fmiModelDescription fmiVersion=\"3.0\" modelName=\"m\" instantiationToken=\"t\"/>"),
        Err(Error::UnsupportedVersion("3.0".into()))
    );
    assert_eq!(
        read("<fmiModelDescription fmiVersion=\"1.0\" modelName=\"m\" guid=\"g\"/>"),
        Err(Error::UnsupportedVersion("1.0".into()))
    );
}

#[test]
fn schema_violations_say_what_is_wrong_and_where() {
    let missing = read(&wrap("<ScalarVariable name=\"x\">\n  <Real/>\n</ScalarVariable>")).unwrap_err();
    let Error::Schema { line, message, .. } = &missing else { panic!("{missing:?}") };
    assert!(message.contains("missing attribute `valueReference`"), "{missing}");
    assert!((4..=7).contains(line), "{missing}");

    let bad_float = read(&wrap(
        "<ScalarVariable name=\"x\" valueReference=\"0\">\n  <Real start=\"fast\"/>\n</ScalarVariable>",
    ))
    .unwrap_err();
    assert!(bad_float.to_string().contains("\"fast\" is not a floating point number"), "{bad_float}");

    let bad_bool = read(&wrap(
        "<ScalarVariable name=\"x\" valueReference=\"0\">\n  <Boolean start=\"yes\"/>\n</ScalarVariable>",
    ))
    .unwrap_err();
    assert!(bad_bool.to_string().contains("\"yes\" is not a boolean"), "{bad_bool}");

    let bad_enum = read(&wrap(
        "<ScalarVariable name=\"x\" valueReference=\"0\" causality=\"sideways\">\n  <Real/>\n</ScalarVariable>",
    ))
    .unwrap_err();
    assert!(bad_enum.to_string().contains("sideways"), "{bad_enum}");

    let no_type = read(&wrap("<ScalarVariable name=\"x\" valueReference=\"0\"/>")).unwrap_err();
    assert!(matches!(no_type, Error::Schema { .. }), "{no_type}");

    let bad_list = read(
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\"><ModelVariables/>\
         <ModelStructure><Outputs><Unknown index=\"1\" dependencies=\"1 two\"/></Outputs></ModelStructure>\
         </fmiModelDescription>",
    )
    .unwrap_err();
    assert!(bad_list.to_string().contains("\"two\""), "{bad_list}");
}

#[test]
fn positions_account_for_rewritten_annotations() {
    // The vendor annotation before the error is rewritten internally; the
    // reported line must still be the one in the original text.
    let xml = "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\">\n\
               <VendorAnnotations><Tool name=\"t\">\n<a/>\n<b/>\n</Tool></VendorAnnotations>\n\
               <ModelVariables>\n\
               <ScalarVariable name=\"x\" valueReference=\"zero\"><Real/></ScalarVariable>\n\
               </ModelVariables>\n\
               </fmiModelDescription>";
    let error = read(xml).unwrap_err();
    let Error::Schema { line, .. } = error else { panic!("{error:?}") };
    assert!((7..=8).contains(&line), "line {line}");
}

#[test]
fn unwritable_annotations_are_refused() {
    let mut md = ModelDescription::new("m", "g");
    md.vendor_annotations.push(Tool::new("t", "<open>"));
    let error = write(&md).unwrap_err();
    assert!(matches!(&error, Error::InvalidAnnotation { tool, .. } if tool == "t"), "{error}");

    md.vendor_annotations[0].content = "a < b".into();
    assert!(matches!(write(&md), Err(Error::InvalidAnnotation { .. })));
    md.vendor_annotations[0].content = "</Tool><Tool name=\"injected\">".into();
    assert!(matches!(write(&md), Err(Error::InvalidAnnotation { .. })));
}

#[test]
fn unrepresentable_characters_are_refused() {
    let mut md = ModelDescription::new("m\u{7}", "g");
    let error = write(&md).unwrap_err();
    assert_eq!(
        error,
        Error::UnrepresentableCharacter {
            element: "fmiModelDescription".into(),
            code: 7
        }
    );
    // Line breaks and tabs are fine: they are written as character references.
    md.model_name = "two\nlines\tand\r\n".into();
    let xml = write(&md).unwrap();
    assert!(xml.contains("modelName=\"two&#10;lines&#9;and&#13;&#10;\""), "{xml}");
    assert_eq!(read(&xml).unwrap(), md);
}

#[test]
fn placeholder_lookalikes_in_strings_do_not_confuse_writing() {
    let mut md = ModelDescription::new("modeldesc-raw-0-0-", "modeldesc-raw-1-0-");
    md.vendor_annotations.push(Tool::new("t", "<kept/>"));
    md.description = Some("modeldesc-raw-2-".into());
    let xml = write(&md).unwrap();
    assert_eq!(read(&xml).unwrap(), md);
}
