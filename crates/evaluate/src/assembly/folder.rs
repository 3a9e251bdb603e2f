//! The output folder's safety: one run at a time (a lock that a crashed
//! run does not leave held), writes that never follow a link planted in
//! the folder, and outputs never written over the run's inputs.

use std::fs::{File, OpenOptions};
use std::io::{Read as _, Write as _};
use std::path::{Path, PathBuf};

use super::error::AssemblyError;
use super::files::{LOCK, RECORDS, RUN};

/// The files an output folder's run writes: the fixed names and the best
/// assembly's motions, `best-query-K.svg` and `.html`.
pub(crate) fn is_output_name(name: &str) -> bool {
    [RUN, RECORDS, LOCK, "summary.json", "front.csv", "front.svg"].contains(&name)
        || is_best_query_name(name)
}

/// Whether `name` is one of the best assembly's motions, `best-query-K.svg`
/// or `.html`.
pub(crate) fn is_best_query_name(name: &str) -> bool {
    name.strip_prefix("best-query-")
        .and_then(|rest| {
            rest.strip_suffix(".svg")
                .or_else(|| rest.strip_suffix(".html"))
        })
        .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()))
}

/// The output folder `dir` while this process holds its lock (released
/// when dropped, or by the kernel when the process dies).
#[derive(Debug)]
pub(crate) struct FolderLock {
    _file: File,
}

/// Locks `dir` for this run: an error if another process (or another run
/// in this one) holds it.
pub(crate) fn lock(dir: &Path) -> Result<FolderLock, AssemblyError> {
    let path = dir.join(LOCK);
    refuse_link(&path)?;
    let failed = |source| AssemblyError::Write {
        path: path.clone(),
        source,
    };
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(failed)?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let mut holder = String::new();
            let _ = file.read_to_string(&mut holder);
            return Err(AssemblyError::Busy {
                dir: dir.to_path_buf(),
                holder: holder.trim().parse().ok(),
            });
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(failed(e)),
    }
    file.set_len(0)
        .and_then(|()| writeln!(file, "{}", std::process::id()))
        .map_err(failed)?;
    Ok(FolderLock { _file: file })
}

/// An error if `path` is a symbolic link: an output is never written
/// through one (its target could be any file).
pub(crate) fn refuse_link(path: &Path) -> Result<(), AssemblyError> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => Err(AssemblyError::Link {
            path: path.to_path_buf(),
        }),
        _ => Ok(()),
    }
}

/// An error if an output file of `dir` is a symbolic link.
pub(crate) fn refuse_links(dir: &Path) -> Result<(), AssemblyError> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        if entry.file_name().to_str().is_some_and(is_output_name) {
            refuse_link(&entry.path())?;
        }
    }
    Ok(())
}

/// An error if an output of `dir` would be written over one of `inputs`
/// (`assemble front.csv --catalogue summary.json --out .`): a usage error.
pub(crate) fn refuse_outputs_over_inputs(
    dir: &Path,
    inputs: &[&Path],
) -> Result<(), AssemblyError> {
    let Ok(dir_canonical) = dir.canonicalize() else {
        return Ok(());
    };
    for input in inputs {
        let Ok(canonical) = input.canonicalize() else {
            continue;
        };
        let in_dir = canonical.parent() == Some(dir_canonical.as_path());
        let name = canonical.file_name().and_then(|n| n.to_str());
        if canonical == dir_canonical || (in_dir && name.is_some_and(is_output_name)) {
            return Err(AssemblyError::OutputIsInput {
                dir: dir.to_path_buf(),
                input: input.to_path_buf(),
            });
        }
    }
    Ok(())
}

/// Writes `contents` to `path` without following a link there: into a new
/// file beside it, then renamed over it (which replaces a link, never its
/// target, and never leaves a file half written).
pub(crate) fn write_file(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let temporary: PathBuf = path.with_file_name(format!(".{name}.{}.partial", std::process::id()));
    let _ = std::fs::remove_file(&temporary);
    let written = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temporary)
        .and_then(|mut f| f.write_all(contents))
        .and_then(|()| std::fs::rename(&temporary, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    written
}

/// Removes the best assembly's motions an earlier run left in `dir`, so
/// that only this run's are there.
pub(crate) fn remove_best_queries(dir: &Path) -> Result<(), AssemblyError> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        if entry.file_name().to_str().is_some_and(is_best_query_name) {
            let path = entry.path();
            std::fs::remove_file(&path).map_err(|source| AssemblyError::Write { path, source })?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_names_are_the_run_files_and_the_best_motions() {
        for name in [
            "run.json",
            "front.csv",
            "best-query-0.svg",
            "best-query-12.html",
        ] {
            assert!(is_output_name(name), "{name}");
        }
        for name in [
            "task.ron",
            "best-query-.svg",
            "best-query-x.svg",
            "front.csv.bak",
        ] {
            assert!(!is_output_name(name), "{name}");
        }
    }
}
