//! A corpus of broken FMUs, made in the test: each gives its own error
//! variant with a message naming the file, entry, binary, symbol or GUID —
//! and never a panic.

mod common;

use std::path::Path;

use fmi_import::{Contents, Error, Fmu};

fn temp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn open_err(path: &Path) -> Error {
    match Fmu::open(path) {
        Ok(fmu) => panic!("{} opened: {fmu:?}", path.display()),
        Err(error) => error,
    }
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let dir = temp();
    let path = dir.path().join("Absent.fmu");
    let error = open_err(&path);
    assert!(matches!(&error, Error::Io { path: p, .. } if *p == path));
    assert!(error.to_string().contains("Absent.fmu"), "{error}");
}

#[test]
fn not_a_zip() {
    let dir = temp();
    let path = dir.path().join("Text.fmu");
    std::fs::write(&path, "this is not a zip archive").unwrap();
    let error = open_err(&path);
    assert!(matches!(error, Error::NotAZip { .. }), "{error:?}");
    assert!(error.to_string().starts_with(&format!("{} is not an FMU: not a readable zip archive", path.display())));
    assert!(matches!(Contents::read(&path), Err(Error::NotAZip { .. })));
}

#[test]
fn a_zip_without_model_description() {
    let dir = temp();
    let path = dir.path().join("Empty.fmu");
    common::write_zip(&path, &[("documentation/index.html", b"<html/>")]);
    let error = open_err(&path);
    assert!(matches!(&error, Error::NoModelDescription { path: p } if *p == path), "{error:?}");
    assert_eq!(error.to_string(), format!("{} is not an FMU: it has no modelDescription.xml at its root", path.display()));
    assert!(matches!(Contents::read(&path), Err(Error::NoModelDescription { .. })));
    // The same for an unpacked folder.
    let error = Fmu::open_dir(dir.path()).unwrap_err();
    assert!(matches!(error, Error::NoModelDescription { .. }), "{error:?}");
}

#[test]
fn malformed_xml() {
    let dir = temp();
    let path = dir.path().join("Malformed.fmu");
    common::write_zip(&path, &[("modelDescription.xml", b"<fmiModelDescription fmiVersion=\"2.0\"><Model")]);
    let error = open_err(&path);
    assert!(
        matches!(&error, Error::ModelDescription { path: p, source: fmi_import::modeldesc::Error::Syntax { .. } } if *p == path),
        "{error:?}"
    );
    assert!(error.to_string().starts_with(&format!("{}: modelDescription.xml: malformed XML", path.display())), "{error}");
}

#[test]
fn no_co_simulation_element() {
    let dir = temp();
    let path = dir.path().join("MeOnly.fmu");
    let xml = common::probe_description(common::PROBE_GUID).replace(
        r#"<CoSimulation modelIdentifier="Probe" canHandleVariableCommunicationStepSize="true"/>"#,
        r#"<ModelExchange modelIdentifier="Probe"/>"#,
    );
    common::write_zip(&path, &[("modelDescription.xml", xml.as_bytes())]);
    let error = open_err(&path);
    assert!(matches!(&error, Error::NoCoSimulation { model, .. } if model == "Probe"), "{error:?}");
    assert!(error.to_string().contains("not a Co-Simulation FMU"), "{error}");
}

#[test]
fn missing_binary() {
    let dir = temp();
    let path = dir.path().join("Sourceless.fmu");
    let xml = common::probe_description(common::PROBE_GUID);
    common::write_zip(&path, &[("modelDescription.xml", xml.as_bytes()), ("binaries/win64/Probe.dll", b"MZ")]);
    let error = open_err(&path);
    assert!(matches!(&error, Error::MissingBinary { binary, .. } if binary == Path::new("binaries/linux64/Probe.so")));
    assert_eq!(
        error.to_string(),
        format!("{} has no binary for this platform: binaries/linux64/Probe.so is missing", path.display())
    );
    // Describing it needs no binary.
    let contents = Contents::read(&path).unwrap();
    assert_eq!(contents.platforms, ["win64"]);
    assert_eq!(contents.model_description.model_name, "Probe");
}

#[test]
fn a_binary_that_is_not_a_library() {
    let dir = temp();
    let path = dir.path().join("Garbage.fmu");
    let xml = common::probe_description(common::PROBE_GUID);
    common::write_zip(&path, &[("modelDescription.xml", xml.as_bytes()), ("binaries/linux64/Probe.so", b"\x7fELF garbage")]);
    let error = open_err(&path);
    assert!(matches!(error, Error::LoadLibrary { .. }), "{error:?}");
    assert!(error.to_string().contains("cannot load binaries/linux64/Probe.so"), "{error}");
}

#[test]
fn a_binary_missing_a_symbol() {
    let dir = temp();
    let path = common::probe_fmu(dir.path(), common::PROBE_GUID, &["PROBE_OMIT_DO_STEP"]);
    let error = open_err(&path);
    assert!(matches!(&error, Error::MissingSymbol { symbol: "fmi2DoStep", library, .. }
        if library == Path::new("binaries/linux64/Probe.so")), "{error:?}");
    assert_eq!(error.to_string(), format!("{}: binaries/linux64/Probe.so does not export fmi2DoStep", path.display()));
}

#[test]
fn a_binary_of_another_types_platform() {
    let dir = temp();
    let path = common::probe_fmu(dir.path(), common::PROBE_GUID, &["PROBE_TYPES_PLATFORM=\"other\""]);
    let error = open_err(&path);
    assert!(matches!(error, Error::Incompatible { .. }), "{error:?}");
    assert!(error.to_string().contains("fmi2GetTypesPlatform returned \"other\""), "{error}");
}

#[test]
fn a_wrong_guid_is_refused_at_instantiation_with_the_fmus_message() {
    let dir = temp();
    // The project's FMU with the GUID of its model description changed.
    let path = dir.path().join("TractorEngine.fmu");
    let entries: Vec<(String, Vec<u8>)> = common::read_zip(common::tractor_engine())
        .into_iter()
        .map(|(name, bytes)| {
            if name == "modelDescription.xml" {
                let xml = String::from_utf8(bytes).unwrap();
                let start = xml.find("guid=\"").unwrap() + 6;
                let end = start + xml[start..].find('"').unwrap();
                let changed = format!("{}{{00000000-0000-0000-0000-000000000000}}{}", &xml[..start], &xml[end..]);
                (name, changed.into_bytes())
            } else {
                (name, bytes)
            }
        })
        .collect();
    let borrowed: Vec<(&str, &[u8])> = entries.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
    common::write_zip(&path, &borrowed);
    let fmu = Fmu::open(&path).unwrap();
    let error = fmu.instantiate("stranger", false).unwrap_err();
    let Error::Instantiation { instance, model, messages } = &error else { panic!("{error:?}") };
    assert_eq!((instance.as_str(), model.as_str()), ("stranger", "TractorEngine"));
    assert!(messages.iter().any(|m| m.text.contains("{00000000-0000-0000-0000-000000000000}")), "{messages:?}");
    assert!(error.to_string().starts_with("fmi2Instantiate refused instance \"stranger\" of TractorEngine: "), "{error}");

    // The C FMU formats its message's arguments through the logger shim.
    let probe = common::probe_fmu(dir.path(), "{another}", &[]);
    let error = Fmu::open(&probe).unwrap().instantiate("p", false).unwrap_err();
    assert_eq!(error.messages()[0].text, "wrong GUID {another} (type 1), this is Probe {probe-0001}");
}

#[test]
fn unsafe_entry_names_are_refused() {
    let dir = temp();
    let path = dir.path().join("Slip.fmu");
    let xml = common::probe_description(common::PROBE_GUID);
    common::write_zip(&path, &[("modelDescription.xml", xml.as_bytes()), ("../../escaped.txt", b"x")]);
    let error = open_err(&path);
    assert!(matches!(error, Error::NotAZip { .. }), "{error:?}");
    assert!(!dir.path().parent().unwrap().join("escaped.txt").exists());
}

#[test]
fn a_model_identifier_that_is_a_path_is_refused() {
    let dir = temp();
    let path = dir.path().join("Escape.fmu");
    let xml = common::probe_description(common::PROBE_GUID)
        .replace(r#"modelIdentifier="Probe""#, r#"modelIdentifier="../../lib/Probe""#);
    common::write_zip(&path, &[("modelDescription.xml", xml.as_bytes())]);
    let error = open_err(&path);
    assert!(matches!(&error, Error::InvalidModelIdentifier { identifier, .. } if identifier == "../../lib/Probe"), "{error:?}");
}
