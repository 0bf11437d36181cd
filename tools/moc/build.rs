//! Embeds the sources a generated FMU crate compiles against — the crates `fmu-runtime`
//! depends on in this workspace (`fmi2-sys`, `fmu-src/runtime`), the workspace's manifest
//! (for the settings they inherit) and its lock file — into moc, so that an installed moc needs
//! no checkout (`src/build/cache.rs` writes them out).
//!
//! Every file of a crate's `Cargo.toml`, `build.rs`, `src/` and `include/` is embedded: the
//! list is read from the disk at each build, and cargo reruns this script when anything in
//! those folders changes. A crate's `tests/` are left out (a dependency's tests are never
//! compiled); a test of moc (`tests/embedded.rs`) checks that nothing else was.

use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The crates embedded, as paths from the workspace root.
const CRATES: [&str; 2] = ["fmi2-sys", "fmu-src/runtime"];
/// What of each crate is embedded: files and folders (recursively).
const PARTS: [&str; 4] = ["Cargo.toml", "build.rs", "src", "include"];

fn files_below(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())).map(|e| e.unwrap().path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            files_below(&path, out);
        } else {
            out.push(path);
        }
    }
}

/// The workspace manifest as the cache's: the same settings, the embedded crates its only members.
fn cache_manifest(original: &str) -> String {
    let start = original.find("members = [").expect("the workspace manifest lists its members as `members = [...]`");
    let end = start + original[start..].find(']').expect("the members list ends with `]`") + 1;
    let members: Vec<String> = CRATES.iter().map(|c| format!("{c:?}")).collect();
    format!("{}members = [{}]{}", &original[..start], members.join(", "), &original[end..])
}

fn main() {
    let manifest_dir = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap());
    let workspace = manifest_dir.join("../..").canonicalize().expect("moc lives in tools/moc of the workspace");
    let mut listing = String::from("/// Every embedded file: its path from the workspace root and its bytes.\npub const FILES: &[(&str, &[u8])] = &[\n");
    for krate in CRATES {
        let root = workspace.join(krate);
        // A folder: cargo looks at every file below it, so a new file or part is noticed.
        println!("cargo:rerun-if-changed={}", root.display());
        let mut files = Vec::new();
        for part in PARTS {
            let path = root.join(part);
            if path.is_dir() {
                files_below(&path, &mut files);
            } else if path.is_file() {
                files.push(path);
            }
        }
        for file in files {
            let relative = file.strip_prefix(&workspace).unwrap().to_str().expect("UTF-8 file names");
            writeln!(listing, "    ({relative:?}, include_bytes!({:?})),", file.display().to_string()).unwrap();
        }
    }
    listing.push_str("];\n");
    let manifest_path = workspace.join("Cargo.toml");
    let lock_path = workspace.join("Cargo.lock");
    for path in [&manifest_path, &lock_path] {
        println!("cargo:rerun-if-changed={}", path.display());
    }
    let manifest = std::fs::read_to_string(&manifest_path).expect("the workspace manifest");
    writeln!(listing, "/// The crates, as paths from the workspace root.\npub const CRATES: &[&str] = &{CRATES:?};").unwrap();
    writeln!(listing, "/// The workspace manifest with the embedded crates as its members.\npub const WORKSPACE_MANIFEST: &str = {:?};", cache_manifest(&manifest)).unwrap();
    writeln!(listing, "/// The workspace's lock file: the versions of crates.io dependencies the runtime is tested with.\npub const LOCK: &str = include_str!({:?});", lock_path.display().to_string()).unwrap();
    let out = PathBuf::from(std::env::var_os("OUT_DIR").unwrap()).join("runtime_sources.rs");
    std::fs::write(&out, listing).unwrap();
}
