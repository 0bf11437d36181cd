//! The platforms an FMU carries binaries for (FMI 2.0, section 2.1: the folders of `binaries/`)
//! and the Rust toolchain that builds a `cdylib` for each.
//!
//! The machine's own platform needs nothing but cargo. For another one, [`Toolchain::find`]
//! looks, in this order, for
//! 1. a Rust installation whose sysroot holds the target's prebuilt standard library (what
//!    `rustup target add x86_64-pc-windows-gnu` installs), and
//! 2. one whose sysroot holds the standard library's sources (rustup's `rust-src` component, or
//!    Debian's `rust-web-src` under `/usr/lib/rustlib/src`), from which cargo compiles the
//!    standard library for the target (`-Zbuild-std`, allowed on a stable compiler by
//!    `RUSTC_BOOTSTRAP=1`),
//!
//! among the `rustc` cargo would use (`$RUSTC`, else the one on `PATH`) and Debian's
//! `/usr/bin/rustc`, each with the cargo beside it. Windows targets on a non-Windows machine
//! also need the mingw-w64 linker (`x86_64-w64-mingw32-gcc`). Nothing is guessed: what a
//! toolchain has is read off its sysroot, and a platform with no toolchain is an error that
//! says what to install.

use std::ffi::OsString;
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::str::FromStr;

/// A platform of FMI 2.0's `binaries/` folder that the project builds for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Platform {
    /// `binaries/linux64/<modelIdentifier>.so`: x86-64 Linux.
    Linux64,
    /// `binaries/win64/<modelIdentifier>.dll`: x86-64 Windows.
    Win64,
}

impl Platform {
    pub const ALL: [Platform; 2] = [Platform::Linux64, Platform::Win64];

    /// The folder name under `binaries/`.
    pub fn name(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
        }
    }

    /// The platform this program runs on, if it is one of [`Platform::ALL`].
    pub fn host() -> Option<Platform> {
        match (std::env::consts::OS, std::env::consts::ARCH) {
            ("linux", "x86_64") => Some(Platform::Linux64),
            ("windows", "x86_64") => Some(Platform::Win64),
            _ => None,
        }
    }

    /// The Rust target that builds this platform's binary when it is not the host.
    pub fn rust_target(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-unknown-linux-gnu",
            Platform::Win64 => "x86_64-pc-windows-gnu",
        }
    }

    /// The binary's file name in the FMU: `<modelIdentifier>.so`, `<modelIdentifier>.dll`.
    pub fn binary_name(self, model_identifier: &str) -> String {
        match self {
            Platform::Linux64 => format!("{model_identifier}.so"),
            Platform::Win64 => format!("{model_identifier}.dll"),
        }
    }

    /// The file cargo writes for the `cdylib` of crate `package` (a package name; dashes
    /// become underscores).
    pub fn cargo_library_name(self, package: &str) -> String {
        let name = package.replace('-', "_");
        match self {
            Platform::Linux64 => format!("lib{name}.so"),
            Platform::Win64 => format!("{name}.dll"),
        }
    }
}

impl fmt::Display for Platform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Platform {
    type Err = String;

    fn from_str(text: &str) -> Result<Platform, String> {
        Platform::ALL.into_iter().find(|p| p.name() == text).ok_or_else(|| {
            let known: Vec<_> = Platform::ALL.iter().map(|p| p.name()).collect();
            format!("unknown platform \"{text}\" (known: {})", known.join(", "))
        })
    }
}

/// No toolchain builds for a platform on this machine.
#[derive(Debug, thiserror::Error)]
#[error("no Rust toolchain here builds {platform} binaries ({found}).\n{advice}")]
pub struct NoToolchain {
    pub platform: Platform,
    /// What was looked at and what it lacked.
    pub found: String,
    /// How to install one.
    pub advice: &'static str,
}

const WINDOWS_ADVICE: &str = "To build win64 binaries on Linux, install either\n  \
    - with rustup: `rustup target add x86_64-pc-windows-gnu` and the mingw-w64 linker \
    (Debian/Ubuntu: `apt-get install gcc-mingw-w64-x86-64`), or\n  \
    - Debian's cross toolchain: `apt-get install rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64` \
    (the standard library is then compiled from source for the target, about two minutes once).";

/// How the standard library for the target is had.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StandardLibrary {
    /// The host build: cargo with no `--target`.
    Host,
    /// The sysroot has it for the target (an installed rustup target).
    Prebuilt,
    /// Compiled from the sysroot's sources (`-Zbuild-std`).
    FromSource,
}

/// A cargo and rustc that build `cdylib`s for one platform.
#[derive(Debug, Clone)]
pub struct Toolchain {
    pub platform: Platform,
    pub cargo: PathBuf,
    /// The compiler cargo is told to use (`RUSTC`); `None` leaves cargo's own choice.
    pub rustc: Option<PathBuf>,
    pub standard_library: StandardLibrary,
    /// The linker for the target (`CARGO_TARGET_<TRIPLE>_LINKER`), where one is needed.
    pub linker: Option<PathBuf>,
}

/// A `rustc` that can be asked for its sysroot, and the cargo that goes with it.
struct Candidate {
    rustc: PathBuf,
    /// Whether `rustc` is cargo's default, so that `RUSTC` need not be set.
    default: bool,
    cargo: PathBuf,
    sysroot: PathBuf,
}

impl Toolchain {
    /// The toolchain for `platform` on this machine (see the module documentation).
    pub fn find(platform: Platform) -> Result<Toolchain, NoToolchain> {
        let default_cargo = std::env::var_os("CARGO").map(PathBuf::from).unwrap_or_else(|| "cargo".into());
        if Platform::host() == Some(platform) {
            return Ok(Toolchain { platform, cargo: default_cargo, rustc: None, standard_library: StandardLibrary::Host, linker: None });
        }
        let advice = match platform {
            Platform::Win64 => WINDOWS_ADVICE,
            Platform::Linux64 => "Linux binaries are built on Linux.",
        };
        if platform != Platform::Win64 || Platform::host() != Some(Platform::Linux64) {
            let found = format!("building {platform} binaries on {} is not supported", std::env::consts::OS);
            return Err(NoToolchain { platform, found, advice });
        }
        let target = platform.rust_target();
        let candidates = candidates(default_cargo);
        let has_std = |c: &Candidate| has_prebuilt_std(&c.sysroot, target);
        let has_sources = |c: &Candidate| c.sysroot.join("lib/rustlib/src/rust/library/std").is_dir();
        let chosen = candidates
            .iter()
            .find(|c| has_std(c))
            .map(|c| (c, StandardLibrary::Prebuilt))
            .or_else(|| candidates.iter().find(|c| has_sources(c)).map(|c| (c, StandardLibrary::FromSource)));
        let Some((candidate, standard_library)) = chosen else {
            let looked: Vec<String> = candidates
                .iter()
                .map(|c| format!("{} (sysroot {}) has neither the {target} standard library nor its sources", c.rustc.display(), c.sysroot.display()))
                .collect();
            let found = if looked.is_empty() { "no rustc answered `--print sysroot`".to_owned() } else { looked.join("; ") };
            return Err(NoToolchain { platform, found, advice });
        };
        let linker = match std::env::var_os(linker_variable(target)) {
            Some(linker) => PathBuf::from(linker),
            None => find_on_path("x86_64-w64-mingw32-gcc").ok_or_else(|| NoToolchain {
                platform,
                found: format!("{} can build for {target}, but the linker x86_64-w64-mingw32-gcc is not on PATH", candidate.rustc.display()),
                advice,
            })?,
        };
        Ok(Toolchain {
            platform,
            cargo: candidate.cargo.clone(),
            rustc: (!candidate.default).then(|| candidate.rustc.clone()),
            standard_library,
            linker: Some(linker),
        })
    }

    /// The target folder of this toolchain's builds for the target folder `target_dir`: that
    /// folder for the host build, its `cross` subfolder for another platform's. A cross build
    /// (its own compiler, perhaps its own standard library) shares no compiled crate with the
    /// host build; in a folder of its own, neither waits for cargo's lock on the other's.
    pub fn target_dir(&self, target_dir: &Path) -> PathBuf {
        match self.standard_library {
            StandardLibrary::Host => target_dir.to_owned(),
            _ => target_dir.join("cross"),
        }
    }

    /// `cargo build --lib` for this platform into [`Toolchain::target_dir`] of `target_dir`,
    /// with the target, flags and environment it needs; the caller adds the package, folder
    /// and output options.
    pub fn cargo_build(&self, release: bool, target_dir: &Path) -> Command {
        let mut command = Command::new(&self.cargo);
        command.args(["build", "--lib"]).env("CARGO_TARGET_DIR", self.target_dir(target_dir));
        if release {
            command.arg("--release");
        }
        if self.standard_library != StandardLibrary::Host {
            let target = self.platform.rust_target();
            command.args(["--target", target]);
            if let Some(linker) = &self.linker {
                command.env(linker_variable(target), linker);
            }
        }
        if let Some(rustc) = &self.rustc {
            command.env("RUSTC", rustc);
        }
        if self.standard_library == StandardLibrary::FromSource {
            // The release profile unwinds (no panic may cross the C boundary, so the runtime
            // catches them); std is built with both panic runtimes as in a normal sysroot.
            command.args(["-Zbuild-std=std,panic_abort"]).env("RUSTC_BOOTSTRAP", "1");
        }
        command
    }

    /// The folder cargo writes the library into, for the target folder `target_dir`.
    pub fn output_dir(&self, target_dir: &Path, release: bool) -> PathBuf {
        let profile = if release { "release" } else { "debug" };
        let target_dir = self.target_dir(target_dir);
        match self.standard_library {
            StandardLibrary::Host => target_dir.join(profile),
            _ => target_dir.join(self.platform.rust_target()).join(profile),
        }
    }

    /// The compiled library of `package` built by [`Toolchain::cargo_build`].
    pub fn library_path(&self, target_dir: &Path, release: bool, package: &str) -> PathBuf {
        self.output_dir(target_dir, release).join(self.platform.cargo_library_name(package))
    }

    /// One line for the user: what builds this platform's binaries.
    pub fn describe(&self) -> String {
        let compiler = self.rustc.as_ref().map(|r| r.display().to_string()).unwrap_or_else(|| "rustc".into());
        match self.standard_library {
            StandardLibrary::Host => format!("{}: {} for this machine", self.platform, self.cargo.display()),
            StandardLibrary::Prebuilt => format!("{}: {compiler} for {}", self.platform, self.platform.rust_target()),
            StandardLibrary::FromSource => {
                format!("{}: {compiler} for {}, its standard library compiled from source", self.platform, self.platform.rust_target())
            }
        }
    }
}

/// `CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER` for `x86_64-pc-windows-gnu`.
fn linker_variable(target: &str) -> String {
    format!("CARGO_TARGET_{}_LINKER", target.to_uppercase().replace('-', "_"))
}

/// Whether `sysroot` holds the standard library compiled for `target`.
fn has_prebuilt_std(sysroot: &Path, target: &str) -> bool {
    let Ok(entries) = std::fs::read_dir(sysroot.join("lib/rustlib").join(target).join("lib")) else {
        return false;
    };
    entries.filter_map(Result::ok).any(|e| {
        let name = e.file_name();
        let name = name.to_string_lossy();
        name.starts_with("libstd-") && name.ends_with(".rlib")
    })
}

/// The compilers to consider: cargo's default (`$RUSTC` or `rustc`) with the default cargo,
/// and Debian's `/usr/bin/rustc` with `/usr/bin/cargo`; each once, by sysroot.
fn candidates(default_cargo: PathBuf) -> Vec<Candidate> {
    let default_rustc = std::env::var_os("RUSTC").map(PathBuf::from).unwrap_or_else(|| "rustc".into());
    let mut out: Vec<Candidate> = Vec::new();
    let system = (PathBuf::from("/usr/bin/rustc"), PathBuf::from("/usr/bin/cargo"));
    for (rustc, cargo, default) in [(default_rustc, default_cargo, true), (system.0, system.1, false)] {
        // cargo's own choice is asked wherever it lives; Debian's only where it is installed.
        let installed = rustc.is_file() && cargo.is_file();
        if !default && !installed {
            continue;
        }
        let Some(sysroot) = sysroot(&rustc) else { continue };
        if out.iter().any(|c| c.sysroot == sysroot) {
            continue;
        }
        out.push(Candidate { rustc, default, cargo, sysroot });
    }
    out
}

/// `rustc --print sysroot`, or `None` where it cannot be run.
fn sysroot(rustc: &Path) -> Option<PathBuf> {
    let output = Command::new(rustc).args(["--print", "sysroot"]).output().ok()?;
    if !output.status.success() {
        return None;
    }
    let text = String::from_utf8(output.stdout).ok()?;
    Some(PathBuf::from(text.trim()))
}

/// The first `name` among the folders of `PATH` that is a file.
fn find_on_path(name: &str) -> Option<PathBuf> {
    let path: OsString = std::env::var_os("PATH")?;
    std::env::split_paths(&path).map(|dir| dir.join(name)).find(|p| p.is_file())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn platform_names_round_trip_and_name_their_files() {
        for platform in Platform::ALL {
            assert_eq!(platform.name().parse::<Platform>(), Ok(platform));
        }
        assert!("win32".parse::<Platform>().unwrap_err().contains("known: linux64, win64"));
        assert_eq!(Platform::Win64.binary_name("TractorEngine"), "TractorEngine.dll");
        assert_eq!(Platform::Linux64.cargo_library_name("tractor-engine-fmu"), "libtractor_engine_fmu.so");
        assert_eq!(Platform::Win64.cargo_library_name("tractor-engine-fmu"), "tractor_engine_fmu.dll");
        assert_eq!(linker_variable("x86_64-pc-windows-gnu"), "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER");
    }

    #[test]
    fn the_host_platform_needs_only_cargo() {
        let Some(host) = Platform::host() else { return };
        let toolchain = Toolchain::find(host).unwrap();
        assert_eq!(toolchain.standard_library, StandardLibrary::Host);
        let target = Path::new("/t");
        assert_eq!(toolchain.library_path(target, true, "a-b"), Path::new("/t/release").join(host.cargo_library_name("a-b")));
        let command = toolchain.cargo_build(true, target);
        let args: Vec<_> = command.get_args().map(|a| a.to_string_lossy().into_owned()).collect();
        assert_eq!(args, ["build", "--lib", "--release"]);
        assert!(command.get_envs().any(|(k, v)| k == "CARGO_TARGET_DIR" && v == Some(target.as_os_str())));
    }

    #[test]
    fn a_cross_build_from_source_sets_target_linker_and_build_std() {
        let toolchain = Toolchain {
            platform: Platform::Win64,
            cargo: "/usr/bin/cargo".into(),
            rustc: Some("/usr/bin/rustc".into()),
            standard_library: StandardLibrary::FromSource,
            linker: Some("/usr/bin/x86_64-w64-mingw32-gcc".into()),
        };
        let command = toolchain.cargo_build(false, Path::new("/t"));
        let args: Vec<_> = command.get_args().map(|a| a.to_string_lossy().into_owned()).collect();
        assert_eq!(args, ["build", "--lib", "--target", "x86_64-pc-windows-gnu", "-Zbuild-std=std,panic_abort"]);
        let env: Vec<_> =
            command.get_envs().map(|(k, v)| (k.to_string_lossy().into_owned(), v.map(|v| v.to_string_lossy().into_owned()))).collect();
        assert!(env.contains(&("RUSTC".into(), Some("/usr/bin/rustc".into()))));
        assert!(env.contains(&("RUSTC_BOOTSTRAP".into(), Some("1".into()))));
        assert!(env.contains(&("CARGO_TARGET_DIR".into(), Some("/t/cross".into()))));
        assert!(env.contains(&("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER".into(), Some("/usr/bin/x86_64-w64-mingw32-gcc".into()))));
        assert_eq!(
            toolchain.library_path(Path::new("/t"), false, "moc-x"),
            Path::new("/t/cross/x86_64-pc-windows-gnu/debug/moc_x.dll")
        );
    }
}
