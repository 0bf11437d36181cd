//! The plain C host of `c/host.c`, compiled for the platform of an FMU binary and run as a
//! process of its own: natively for linux64, under wine for win64 (with the mingw-w64 compiler;
//! wine 8.0 also needs the stand-in `c/wine/bcryptprimitives.c` beside the host, see there).
//! [`windows_tools`] makes sure the Windows tools are installed, with Debian's packages where
//! they are missing; a machine that cannot have them fails the calling test.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, OnceLock};

use fmu_build::{Platform, Toolchain};

/// Debian's packages of the Windows tools: rustc and cargo with the standard library's sources
/// (to build it for the Windows target), the mingw-w64 C compiler and linker, and wine.
pub const WINDOWS_PACKAGES: &[&str] = &[
    "rustc-web",
    "cargo-web",
    "rust-web-src",
    "gcc-mingw-w64-x86-64",
    "wine",
    "wine64",
];

/// The mingw-w64 C compiler, which also links the Rust `cdylib`s for Windows.
const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|path| std::env::split_paths(&path).any(|dir| dir.join(program).is_file()))
}

/// What of the Windows tools this machine lacks (empty: nothing).
fn missing_windows_tools() -> Vec<String> {
    let mut missing = Vec::new();
    if let Err(e) = Toolchain::find(Platform::Win64) {
        missing.push(e.to_string());
    }
    for program in [MINGW_GCC, "wine"] {
        if !on_path(program) {
            missing.push(format!("{program} is not on PATH"));
        }
    }
    missing
}

/// Makes sure a Rust toolchain for win64, the mingw-w64 compiler and wine are installed:
/// installs [`WINDOWS_PACKAGES`] with `apt-get` (as root) when something is missing, and panics
/// with what is missing when that is not possible or not enough.
pub fn windows_tools() {
    static READY: OnceLock<Result<(), String>> = OnceLock::new();
    let ready = READY.get_or_init(|| {
        let missing = missing_windows_tools();
        if missing.is_empty() {
            return Ok(());
        }
        let root = Command::new("id")
            .arg("-u")
            .output()
            .is_ok_and(|o| o.stdout.starts_with(b"0\n"));
        if !on_path("apt-get") || !root {
            return Err(format!(
                "{}\n(no apt-get run as root here to install {})",
                missing.join("\n"),
                WINDOWS_PACKAGES.join(" ")
            ));
        }
        let apt = |args: &[&str]| {
            let status = Command::new("apt-get")
                .args(args)
                .env("DEBIAN_FRONTEND", "noninteractive")
                .status()
                .map_err(|e| format!("cannot run apt-get: {e}"))?;
            if status.success() {
                Ok(())
            } else {
                Err(format!("apt-get {} failed: {status}", args.join(" ")))
            }
        };
        apt(&["update", "-qq"])?;
        apt(&[&["install", "-y", "-qq"][..], WINDOWS_PACKAGES].concat())?;
        let still = missing_windows_tools();
        if still.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "after installing {}: {}",
                WINDOWS_PACKAGES.join(" "),
                still.join("\n")
            ))
        }
    });
    if let Err(why) = ready {
        panic!("the Windows tools are not available: {why}");
    }
}

fn sources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("c")
}

/// Runs a C compiler's command line and panics with its diagnostics if it fails.
fn compile(mut command: Command, what: &str) {
    let output = command
        .output()
        .unwrap_or_else(|e| panic!("cannot run the C compiler for {what}: {e}"));
    assert!(
        output.status.success(),
        "compiling {what} failed ({}): {command:?}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
}

/// `c/host.c` compiled for `platform`, once per test process, into a folder of its own under
/// the target directory; returns the executable. For win64 the folder also holds the wine
/// stand-in DLL.
pub fn compiled_host(platform: Platform) -> &'static Path {
    static LINUX: OnceLock<PathBuf> = OnceLock::new();
    static WINDOWS: OnceLock<PathBuf> = OnceLock::new();
    match platform {
        Platform::Linux64 => LINUX.get_or_init(|| compile_host(platform)),
        Platform::Win64 => WINDOWS.get_or_init(|| compile_host(platform)),
    }
}

fn compile_host(platform: Platform) -> PathBuf {
    let out = fmu_build::target_dir()
        .join("fmu-tests")
        .join(format!("c-host-{platform}-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let host_triple = format!("{}-unknown-linux-gnu", std::env::consts::ARCH);
    let (triple, exe, libraries): (&str, _, &[&str]) = match platform {
        Platform::Linux64 => (&host_triple, out.join("host"), &["-ldl", "-lm"]),
        Platform::Win64 => (platform.rust_target(), out.join("host.exe"), &[]),
    };
    let compiler = cc::Build::new()
        .cargo_metadata(false)
        .target(triple)
        .host(&host_triple)
        .opt_level(2)
        .debug(false)
        .warnings(true)
        .extra_warnings(true)
        .std("c11")
        .include(sources())
        .include(fmi2_sys::C_INCLUDE_DIR)
        .try_get_compiler()
        .unwrap_or_else(|e| panic!("no C compiler for {triple}: {e}"));
    let mut command = compiler.to_command();
    command
        .arg(sources().join("host.c"))
        .arg("-o")
        .arg(&exe)
        .args(libraries);
    compile(command, "c/host.c");
    if platform == Platform::Win64 {
        let mut command = Command::new(MINGW_GCC);
        command
            .args(["-O2", "-Wall", "-Wextra", "-shared", "-o"])
            .arg(out.join("bcryptprimitives.dll"))
            .arg(sources().join("wine/bcryptprimitives.c"))
            .arg("-lbcrypt");
        compile(command, "c/wine/bcryptprimitives.c");
    }
    exe
}

/// A path as the Windows side of wine sees it: drive `Z:` is the root of the Unix file system.
pub fn wine_path(path: &Path) -> String {
    format!("Z:{}", path.display()).replace('/', "\\")
}

/// A `file://` URI of an absolute path on `platform` (for win64, of its [`wine_path`]),
/// percent-encoding every byte outside the unreserved set.
pub fn file_uri(path: &Path, platform: Platform) -> String {
    let mut uri = String::from(match platform {
        Platform::Linux64 => "file://",
        Platform::Win64 => "file:///Z:",
    });
    for &byte in path.as_os_str().as_encoded_bytes() {
        match byte {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                uri.push(byte as char)
            }
            _ => uri.push_str(&format!("%{byte:02X}")),
        }
    }
    uri
}

/// What the C host printed.
#[derive(Debug)]
pub struct HostRun {
    /// The largest |y_d| of the run's last 5 s, m.
    pub amplitude: f64,
    pub stdout: String,
    pub stderr: String,
}

/// The FMU's inputs to the host's scenario (see `c/host.c`).
pub struct Scenario<'a> {
    pub guid: &'a str,
    /// The unpacked FMU's `resources` folder, if it has one.
    pub resources: Option<&'a Path>,
    pub omega: u32,
    pub y_d: u32,
}

/// One wine session at a time: the first creates the prefix.
static WINE: Mutex<()> = Mutex::new(());

/// `wine`, with the test's own prefix (in the target folder) and no debug output.
fn wine() -> Command {
    let mut command = Command::new("wine");
    command
        .env("WINEPREFIX", fmu_build::target_dir().join("fmu-tests/wine-prefix"))
        .env("WINEDEBUG", "-all")
        // No Mono or Gecko installer dialogs while the prefix is created.
        .env("WINEDLLOVERRIDES", "mscoree=;mshtml=");
    command
}

/// Creates the wine prefix on a thread of its own (`wineboot --init`, several seconds on a new
/// prefix, most of them waiting), so that it is ready when the first Windows host runs: call it
/// before a long build. A host run waits for it; should it fail, that run fails with wine's
/// own message.
pub fn prepare_wine() {
    std::thread::spawn(|| {
        let _one = WINE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let _ = wine().args(["wineboot", "--init"]).output();
    });
}

/// Runs `host` (from [`compiled_host`] for `platform`) on `library` and panics unless it
/// succeeds and prints the amplitude.
pub fn run_host(host: &Path, platform: Platform, library: &Path, scenario: &Scenario) -> HostRun {
    let resources = scenario
        .resources
        .map(|dir| file_uri(dir, platform))
        .unwrap_or_default();
    let args = [
        scenario.guid.to_owned(),
        resources,
        scenario.omega.to_string(),
        scenario.y_d.to_string(),
    ];
    let output = match platform {
        Platform::Linux64 => Command::new(host).arg(library).args(&args).output(),
        Platform::Win64 => {
            let _one = WINE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
            wine().arg(host).arg(wine_path(library)).args(&args).output()
        }
    }
    .unwrap_or_else(|e| panic!("cannot run {}: {e}", host.display()));
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(
        output.status.success(),
        "the {platform} C host failed ({})\nstdout:\n{stdout}\nstderr:\n{stderr}",
        output.status
    );
    let amplitude = stdout
        .lines()
        .find_map(|line| line.strip_prefix("amplitude_y_d="))
        .unwrap_or_else(|| {
            panic!("no amplitude_y_d= line in the {platform} host's output:\n{stdout}")
        })
        .trim()
        .parse()
        .expect("amplitude_y_d is a number");
    HostRun {
        amplitude,
        stdout,
        stderr,
    }
}
