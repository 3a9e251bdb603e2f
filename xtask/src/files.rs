//! The files of the workspace that the tasks read and write: where the root
//! is, the bundled scenes, and writing an output (creating its folder and
//! saying so).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use planner::Scene;

/// The workspace root (xtask lives one level below it).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask is inside the workspace")
        .to_path_buf()
}

/// Every scene file in scenes/, sorted by file name.
pub fn scene_files() -> Result<Vec<PathBuf>> {
    let dir = root().join("scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .with_context(|| format!("cannot list {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    Ok(files)
}

/// Loads a scene.
pub fn load(path: &Path) -> Result<Scene> {
    Ok(Scene::load(path)?)
}

/// Writes a file, creating its directory, and says so.
pub fn write(path: &Path, contents: &str) -> Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    std::fs::write(path, contents).with_context(|| format!("cannot write {}", path.display()))?;
    println!(
        "wrote {}",
        path.strip_prefix(root()).unwrap_or(path).display()
    );
    Ok(())
}
