//! The error corpus of the stages after parsing (tests/semantic/*.mo): each broken model with
//! the first line of its message and its location in `*.expected`. Every case must fail with
//! exactly that message at exactly that place — never a panic, never an FMU.

#[test]
fn every_broken_model_gets_its_message_at_its_place() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/semantic");
    let mut cases: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "mo")).collect();
    cases.sort();
    assert!(cases.len() >= 20, "{} cases", cases.len());
    let mut failures = Vec::new();
    for path in &cases {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(path).unwrap();
        let expected = std::fs::read_to_string(path.with_extension("expected")).unwrap();
        let mut lines = expected.lines();
        let (message, location) = (lines.next().unwrap(), lines.next().unwrap());
        let file = moc::syntax::SourceFile::new(name.clone(), text);
        match std::panic::catch_unwind(|| moc::compile(&file, None).map(|_| ())) {
            Ok(Ok(())) => failures.push(format!("{name}: compiled, but should fail with {message}")),
            Ok(Err(d)) => {
                let rendered = d.render(&file);
                let first = rendered.lines().next().unwrap_or("");
                if first != message || !rendered.contains(location) {
                    failures.push(format!("{name}:\n  expected {message}\n           {location}\n  got\n{rendered}"));
                }
            }
            Err(_) => failures.push(format!("{name}: panicked")),
        }
    }
    assert!(failures.is_empty(), "{} of {} cases wrong:\n{}", failures.len(), cases.len(), failures.join("\n"));
}
