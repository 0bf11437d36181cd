//! The runtime sources moc carries (`build.rs`, `moc::build::cache`) are the files on the
//! disk: every file of the embedded crates but their `tests/` is embedded, with its bytes, so
//! that a file added to the runtime in a folder the build script does not read fails here
//! rather than in an installed moc.

use std::path::{Path, PathBuf};

use moc::build::cache::{CRATES, FILES, LOCK};

fn files_below(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files_below(&path, out);
        } else {
            out.push(path);
        }
    }
}

#[test]
fn every_file_of_the_runtime_crates_but_their_tests_is_embedded_as_it_is() {
    let root = fmu_build::workspace_root();
    let mut on_disk = Vec::new();
    for krate in CRATES {
        let mut files = Vec::new();
        files_below(&root.join(krate), &mut files);
        let tests = root.join(krate).join("tests");
        on_disk.extend(files.into_iter().filter(|f| !f.starts_with(&tests)).map(|f| f.strip_prefix(&root).unwrap().to_str().unwrap().to_owned()));
    }
    on_disk.sort();
    let mut embedded: Vec<String> = FILES.iter().map(|(path, _)| path.to_string()).collect();
    embedded.sort();
    assert_eq!(embedded, on_disk, "the files moc embeds (tools/moc/build.rs) and those of {CRATES:?}");
    for (path, bytes) in FILES {
        assert!(std::fs::read(root.join(path)).unwrap() == *bytes, "{path} differs from its embedded copy");
    }
    assert_eq!(LOCK, std::fs::read_to_string(root.join("Cargo.lock")).unwrap());
}

#[test]
fn the_fmu_runtime_depends_on_the_embedded_crates_only_in_this_workspace() {
    // `cargo tree -p fmu-runtime` in short: its path dependencies are the embedded crates.
    let root = fmu_build::workspace_root();
    let manifest = std::fs::read_to_string(root.join("fmu-src/runtime/Cargo.toml")).unwrap();
    let dependencies = manifest.split("[dependencies]").nth(1).unwrap().split("\n[").next().unwrap();
    for line in dependencies.lines().filter(|l| l.contains("path =")) {
        let name = line.split('=').next().unwrap().trim();
        assert!(CRATES.iter().any(|c| c.ends_with(name)), "the runtime depends on {name}, which moc does not embed");
    }
}
