//! moc's cache folder: the runtime's sources, embedded in moc at its build (`build.rs` of the
//! crate), written out once per version, the generated crates, and one cargo target folder
//! that all of them share, so that the runtime and nalgebra are compiled once:
//!
//! ```text
//! <cache>/target/                          the shared target folder
//! <cache>/<version>/runtime/Cargo.toml     the workspace manifest, members fmi2-sys and the runtime
//! <cache>/<version>/runtime/fmi2-sys/…     the embedded crates
//! <cache>/<version>/runtime/fmu-src/runtime/…
//! <cache>/<version>/models/<modelIdentifier>/   a generated crate (Cargo.toml, lib.rs, Cargo.lock)
//! <cache>/<version>/models/<modelIdentifier>.lock   held by the build using that crate
//! ```
//!
//! `<version>` is a hash of everything embedded, so a moc with other runtime sources writes
//! them beside the old ones and never mixes the two. The cache is `$MOC_CACHE_DIR`, else
//! `$XDG_CACHE_HOME/moc`, else `~/.cache/moc`; `$MOC_TARGET_DIR` names another target folder.
//! Within this repository `.cargo/config.toml` sets `MOC_CACHE_DIR` to `target/moc-cache` and
//! `MOC_TARGET_DIR` to the workspace's own `target` for what cargo runs (tests, `cargo run -p
//! moc`), so that test builds stay in the checkout and share the compiled nalgebra and
//! standard libraries (host and cross) with the workspace's own FMU builds.

use std::path::{Path, PathBuf};

use super::BuildError;

mod embedded {
    include!(concat!(env!("OUT_DIR"), "/runtime_sources.rs"));
}
pub use embedded::{CRATES, FILES, LOCK};

/// The environment variable naming the cache folder.
pub const CACHE_VARIABLE: &str = "MOC_CACHE_DIR";

/// The environment variable naming another target folder than `<cache>/target`.
pub const TARGET_VARIABLE: &str = "MOC_TARGET_DIR";

/// A cache folder (see the module documentation).
#[derive(Debug, Clone)]
pub struct Cache {
    root: PathBuf,
    target: PathBuf,
}

/// A hash of the embedded sources, manifest and lock file: 16 hexadecimal digits.
pub fn version() -> &'static str {
    static VERSION: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    VERSION.get_or_init(hash)
}

fn hash() -> String {
    let mut all = Vec::new();
    for (path, bytes) in FILES {
        all.extend_from_slice(path.as_bytes());
        all.push(0);
        all.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
        all.extend_from_slice(bytes);
    }
    all.extend_from_slice(embedded::WORKSPACE_MANIFEST.as_bytes());
    all.extend_from_slice(LOCK.as_bytes());
    let guid = fmu_runtime::content_guid(&all);
    guid.chars().filter(char::is_ascii_hexdigit).take(16).collect()
}

impl Cache {
    /// The cache named by the environment (see the module documentation).
    pub fn locate() -> Result<Cache, BuildError> {
        let nonempty = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty()).map(PathBuf::from);
        nonempty(CACHE_VARIABLE)
            .or_else(|| nonempty("XDG_CACHE_HOME").map(|d| d.join("moc")))
            .or_else(|| nonempty("HOME").map(|d| d.join(".cache/moc")))
            .map(Cache::at)
            .map(|cache| match nonempty(TARGET_VARIABLE) {
                Some(target) => cache.with_target(target),
                None => cache,
            })
            .ok_or(BuildError::NoCache)
    }

    /// The cache at `root`, compiling into `root/target`.
    pub fn at(root: impl Into<PathBuf>) -> Cache {
        let root = root.into();
        Cache { target: root.join("target"), root }
    }

    /// This cache compiling into `target` instead: a cargo target folder that may be shared
    /// with other workspaces (cargo keeps each crate's artifacts apart by a hash of its
    /// source, features, profile and compiler, and reuses those that agree).
    pub fn with_target(self, target: impl Into<PathBuf>) -> Cache {
        Cache { target: target.into(), ..self }
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The target folder every generated crate is compiled into.
    pub fn target(&self) -> PathBuf {
        self.target.clone()
    }

    /// The folder of the generated crate of model `model_identifier`.
    pub fn crate_dir(&self, model_identifier: &str) -> PathBuf {
        self.root.join(version()).join("models").join(model_identifier)
    }

    /// Exclusive use of the generated crate of `model_identifier` for as long as the returned
    /// file stays open: a lock on `models/<modelIdentifier>.lock`, beside the crate's folder.
    /// Two builds of different models with the same identifier (two moc processes, or threads
    /// of one) would otherwise write, compile and package each other's source; the second waits
    /// here until the first has packaged its FMU.
    pub fn lock_crate(&self, model_identifier: &str) -> Result<std::fs::File, BuildError> {
        let crate_dir = self.crate_dir(model_identifier);
        let models = crate_dir.parent().expect("a crate folder is in the models folder");
        std::fs::create_dir_all(models).map_err(|source| BuildError::Io { path: models.to_owned(), source })?;
        let path = models.join(format!("{model_identifier}.lock"));
        let io = |source| BuildError::Io { path: path.clone(), source };
        let file = std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(&path).map_err(io)?;
        match file.lock() {
            // A file system without locks: builds of one identifier must then not overlap.
            Err(e) if e.kind() == std::io::ErrorKind::Unsupported => Ok(file),
            Err(e) => Err(io(e)),
            Ok(()) => Ok(file),
        }
    }

    /// The folder of the embedded crates of this moc, written out if it is not yet there;
    /// and whether it was written now (the runtime is then still to be compiled).
    pub fn runtime(&self) -> Result<(PathBuf, bool), BuildError> {
        let version_dir = self.root.join(version());
        let runtime = version_dir.join("runtime");
        if runtime.join("Cargo.toml").is_file() {
            return Ok((runtime, false));
        }
        // Written beside and renamed, so that a folder that is there is complete, also when
        // two moc processes start at once.
        // One partial folder per writer, also for threads of one process.
        static WRITERS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let writer = WRITERS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let partial = self.root.join(format!(".runtime-{}.partial-{}-{writer}", version(), std::process::id()));
        let io = |path: &Path| {
            let path = path.to_owned();
            move |source| BuildError::Io { path, source }
        };
        let mut files: Vec<(&str, &[u8])> = FILES.to_vec();
        files.push(("Cargo.toml", embedded::WORKSPACE_MANIFEST.as_bytes()));
        files.push(("Cargo.lock", LOCK.as_bytes()));
        for (path, bytes) in files {
            let file = partial.join(path);
            std::fs::create_dir_all(file.parent().expect("a file is in a folder")).map_err(io(&file))?;
            std::fs::write(&file, bytes).map_err(io(&file))?;
        }
        std::fs::create_dir_all(&version_dir).map_err(io(&version_dir))?;
        if std::fs::rename(&partial, &runtime).is_err() && runtime.join("Cargo.toml").is_file() {
            // Another moc was quicker; its copy is the same.
            let _ = std::fs::remove_dir_all(&partial);
            return Ok((runtime, false));
        }
        if !runtime.join("Cargo.toml").is_file() {
            return Err(BuildError::Io { path: runtime, source: std::io::Error::other("the runtime's sources could not be written") });
        }
        Ok((runtime, true))
    }

    /// Whether the shared target folder holds a compiled runtime (of any version).
    pub fn has_compiled_runtime(&self) -> bool {
        let fingerprints = self.target().join("release/.fingerprint");
        std::fs::read_dir(fingerprints)
            .map(|entries| entries.flatten().any(|e| e.file_name().to_string_lossy().starts_with("fmu-runtime-")))
            .unwrap_or(false)
    }
}
