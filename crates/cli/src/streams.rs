//! Errors that name what failed: the standard output a command prints to,
//! and the folders its files go into. A bare `No space left on device`
//! says nothing of where; these say "cannot write standard output" or
//! "cannot create folder X: a file of that name is in the way".

use std::io::{self, Write};
use std::path::Path;

/// A stream whose write errors name it, keeping their kind (so that a
/// closed pipe is still recognised as one).
pub(crate) struct Named<'a> {
    inner: &'a mut dyn Write,
    name: &'static str,
}

impl<'a> Named<'a> {
    /// `inner`, its errors saying "cannot write `name`".
    pub(crate) fn new(inner: &'a mut dyn Write, name: &'static str) -> Self {
        Named { inner, name }
    }

    fn named(&self, e: io::Error) -> io::Error {
        io::Error::new(e.kind(), format!("cannot write {}: {e}", self.name))
    }
}

impl Write for Named<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.inner.write(buf).map_err(|e| self.named(e))
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush().map_err(|e| self.named(e))
    }
}

/// Creates the folder `dir` and its parents; the error names the folder,
/// and says so when a file (or device) is in the way, where the system
/// says only "File exists" or "Not a directory".
pub(crate) fn create_folder(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| {
        let blocker = dir
            .ancestors()
            .find(|a| !a.as_os_str().is_empty() && a.exists() && !a.is_dir());
        match blocker {
            Some(file) => anyhow::anyhow!(
                "cannot create folder {}: {} exists and is not a folder",
                dir.display(),
                file.display()
            ),
            None => {
                anyhow::Error::new(e).context(format!("cannot create folder {}", dir.display()))
            }
        }
    })
}
