//! From generated source to an `.fmu`: the generated crate is written into moc's cache
//! ([`cache`]: `<cache>/<version>/models/<model>/`, a path dependency on the runtime's sources
//! that moc carries and writes out), compiled as a `cdylib` with cargo ([`cargo`]) into the
//! cache's one shared target folder, so the runtime and nalgebra are compiled once and later
//! builds are warm, once per platform (the toolchain of each found by
//! `fmu_package::Toolchain`), and packaged by `fmu-package` with the model description written
//! from the same [`Interface`] as the generated code.

pub mod cache;
pub mod cargo;

use std::path::{Path, PathBuf};

use fmu_package::platform::NoToolchain;
use fmu_package::{Binary, Interface, Platform, Toolchain};

pub use cache::Cache;
pub use cargo::Progress;

/// What can go wrong building an FMU from generated source.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    #[error("{}: {source}", .path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("no cache folder: set MOC_CACHE_DIR (or XDG_CACHE_HOME or HOME)")]
    NoCache,
    #[error("compiling the generated model failed (cargo {status}); the source is in {}\n{stderr}", .crate_dir.display())]
    Compile { status: std::process::ExitStatus, crate_dir: PathBuf, stderr: String },
    #[error(transparent)]
    Package(#[from] fmu_package::Error),
    #[error(transparent)]
    NoToolchain(#[from] NoToolchain),
    #[error("no platform to build for: this machine ({os}, {arch}) is none of the FMU platforms; name them with --platform")]
    NoPlatform { os: &'static str, arch: &'static str },
}

/// The platforms an FMU is built for when none are named: this machine's.
pub fn default_platforms() -> Vec<Platform> {
    Platform::host().into_iter().collect()
}

/// The FMU's GUID: a hash of the generated source.
pub fn guid_of(source: &str) -> String {
    fmu_runtime::content_guid(source.as_bytes())
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> BuildError + '_ {
    move |source| BuildError::Io { path: path.to_owned(), source }
}

/// The generated crate's `Cargo.toml`: a `cdylib` on the runtime at `runtime`.
fn manifest(package: &str, runtime: &Path) -> String {
    format!(
        "[package]\nname = \"{package}\"\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\n\n\
         [lib]\ncrate-type = [\"cdylib\"]\npath = \"lib.rs\"\n\n\
         [dependencies]\nfmu-runtime = {{ path = {:?} }}\n\n\
         [profile.release]\npanic = \"unwind\"\n\n[workspace]\n",
        runtime.join("fmu-src/runtime").display().to_string()
    )
}

/// Writes, compiles for each of `platforms` and packages; returns the path of
/// `<out_dir>/<modelIdentifier>.fmu`.
pub fn build(info: &Interface, source: &str, out_dir: &Path, cache: &Cache, platforms: &[Platform], progress: Progress) -> Result<PathBuf, BuildError> {
    if platforms.is_empty() {
        return Err(BuildError::NoPlatform { os: std::env::consts::OS, arch: std::env::consts::ARCH });
    }
    // Every toolchain first, so that a missing one fails before anything is compiled.
    let toolchains = platforms.iter().map(|&p| Toolchain::find(p)).collect::<Result<Vec<_>, _>>()?;
    let (runtime, fresh) = cache.runtime()?;
    // Held until the FMU is written: the crate folder and its library are this build's.
    let _crate_lock = cache.lock_crate(&info.model_identifier)?;
    let crate_dir = cache.crate_dir(&info.model_identifier);
    std::fs::create_dir_all(&crate_dir).map_err(io(&crate_dir))?;
    let package = format!("moc-{}", info.model_identifier.to_lowercase().replace('_', "-"));
    let write = |name: &str, text: &str| -> Result<(), BuildError> {
        let path = crate_dir.join(name);
        // Leave unchanged files alone, so that cargo's fingerprints stay valid.
        if std::fs::read_to_string(&path).ok().as_deref() != Some(text) {
            std::fs::write(&path, text).map_err(io(&path))?;
        }
        Ok(())
    };
    write("Cargo.toml", &manifest(&package, &runtime))?;
    write("lib.rs", source)?;
    // The workspace's lock file pins the runtime's dependencies to the versions it is tested
    // with; cargo trims it to what the crate uses, so it is written only once.
    if !crate_dir.join("Cargo.lock").exists() {
        write("Cargo.lock", cache::LOCK)?;
    }
    let target = cache.target();
    let mut libraries = Vec::new();
    for toolchain in &toolchains {
        let platform = toolchain.platform;
        let what = if toolchain.standard_library != fmu_package::platform::StandardLibrary::Host {
            format!("compiling {} for {}", info.model_name, toolchain.describe())
        } else if fresh || !cache.has_compiled_runtime() {
            format!("compiling the runtime and {} in {} (first build, about a minute)", info.model_name, cache.root().display())
        } else {
            format!("compiling {}", info.model_name)
        };
        cargo::build(&crate_dir, &target, toolchain, &what, progress)?;
        libraries.push((platform, toolchain.library_path(&target, true, &package)));
    }
    let binaries: Vec<Binary> = libraries.iter().map(|(platform, library)| Binary { platform: *platform, library }).collect();
    let introduction = format!(
        "<p>Compiled by moc from the Modelica model <code>{}</code>. Integrated inside <code>fmi2DoStep</code> by the project's runtime.</p>",
        info.model_name
    );
    let generation_tool = format!("moc {}", env!("CARGO_PKG_VERSION"));
    let contents =
        fmu_package::Contents { interface: info, binaries: &binaries, introduction: &introduction, resources: &[], generation_tool: &generation_tool };
    Ok(fmu_package::write_fmu(&contents, out_dir)?)
}
