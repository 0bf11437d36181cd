//! Files a run writes, written only when the whole run succeeded: each is first written to a
//! temporary file in the target's folder (so that a folder that cannot be written fails before
//! the run, and a failed run leaves nothing behind), and moved into place by [`commit`] once
//! every file is complete. `-` means standard output, written at commit time.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::Failure;

/// A file being written.
pub struct Pending {
    path: PathBuf,
    /// `None` for standard output.
    temporary: Option<tempfile::NamedTempFile>,
    /// What is written to standard output at commit.
    buffer: Vec<u8>,
}

impl Pending {
    /// A pending file for `path`, whose temporary file ends in `suffix` (`.png`: the image
    /// encoder goes by the extension); `what` names the file in messages.
    pub fn new(path: &Path, what: &str, suffix: &str) -> Result<Pending, Failure> {
        if path == Path::new("-") {
            return Ok(Pending { path: path.to_owned(), temporary: None, buffer: Vec::new() });
        }
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let mut builder = tempfile::Builder::new();
        builder.prefix(".fmu-").suffix(suffix);
        // A temporary file is private (0600); the result is an ordinary file.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o644));
        let temporary = builder
            .tempfile_in(folder)
            .map_err(|e| Failure(format!("{}: cannot write the {what}: {e}", path.display())))?;
        Ok(Pending { path: path.to_owned(), temporary: Some(temporary), buffer: Vec::new() })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Whether this is standard output.
    pub fn is_stdout(&self) -> bool {
        self.temporary.is_none()
    }

    /// Where to write now: the temporary file's path (`None` for standard output).
    pub fn temporary_path(&self) -> Option<&Path> {
        self.temporary.as_ref().map(|t| t.path())
    }

    /// Writes the content with `write`.
    pub fn write(&mut self, write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), Failure> {
        let outcome = match &mut self.temporary {
            Some(file) => {
                let mut out = std::io::BufWriter::new(file.as_file_mut());
                write(&mut out).and_then(|()| out.flush())
            }
            None => write(&mut self.buffer),
        };
        outcome.map_err(|e| Failure(format!("{}: cannot write: {e}", self.path.display())))
    }
}

/// Moves every pending file into place (standard output: prints it).
pub fn commit(files: Vec<Pending>) -> Result<(), Failure> {
    for file in files {
        match file.temporary {
            Some(temporary) => {
                temporary.persist(&file.path).map_err(|e| Failure(format!("{}: cannot write: {}", file.path.display(), e.error)))?;
            }
            None => {
                let mut out = std::io::stdout().lock();
                match out.write_all(&file.buffer).and_then(|()| out.flush()) {
                    // The reader stopped early (`| head`): not a failure.
                    Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
                    other => other.map_err(|e| Failure(format!("standard output: {e}")))?,
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_is_left_unless_committed() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.csv");
        let mut pending = Pending::new(&target, "results", ".csv").unwrap();
        pending.write(|out| out.write_all(b"a\n")).unwrap();
        drop(pending);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "a dropped file leaves nothing");
        let mut pending = Pending::new(&target, "results", ".csv").unwrap();
        pending.write(|out| out.write_all(b"a\n")).unwrap();
        commit(vec![pending]).unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "a\n");
        #[cfg(unix)]
        assert_eq!(std::os::unix::fs::PermissionsExt::mode(&std::fs::metadata(&target).unwrap().permissions()) & 0o777, 0o644);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        assert!(Pending::new(&dir.path().join("no/such/folder/out.csv"), "results", ".csv").is_err());
    }
}
