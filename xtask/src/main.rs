//! `cargo xtask`: the project's automation, in Rust (matklad's cargo-xtask).
//!
//! Run through the alias in `.cargo/config.toml` (`cargo xtask <task>`), which
//! builds this crate in release mode. With no task it lists the tasks.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use planner::Scene;

#[derive(Parser, Debug)]
#[command(name = "cargo xtask", about = "hgpp's automation tasks")]
struct Args {
    #[command(subcommand)]
    task: Option<Task>,
}

#[derive(Subcommand, Debug)]
enum Task {
    /// Write every scene in scenes/ as SVG into docs/scenes/.
    RenderScenes,
}

fn main() -> std::process::ExitCode {
    let args = Args::parse();
    let result = match args.task {
        None => {
            list_tasks();
            Ok(())
        }
        Some(Task::RenderScenes) => render_scenes(),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn list_tasks() {
    use clap::CommandFactory;
    println!("Tasks (run as `cargo xtask <task>`):");
    for sub in Args::command().get_subcommands() {
        let about = sub.get_about().map(|a| a.to_string()).unwrap_or_default();
        println!("  {:<16} {about}", sub.get_name());
    }
}

/// The workspace root (xtask lives one level below it).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask is inside the workspace")
        .to_path_buf()
}

/// Every scene file in scenes/, sorted by file name.
fn scene_files() -> Result<Vec<PathBuf>> {
    let dir = root().join("scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .with_context(|| format!("cannot list {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    Ok(files)
}

fn load(path: &Path) -> Result<Scene> {
    Scene::load(path).map_err(|e| anyhow::anyhow!("{e}"))
}

fn write(path: &Path, contents: &str) -> Result<()> {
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

fn render_scenes() -> Result<()> {
    for file in scene_files()? {
        let scene = load(&file)?;
        let out = root()
            .join("docs/scenes")
            .join(format!("{}.svg", scene.name));
        write(&out, &planner::svg::render_scene(&scene, None))?;
    }
    Ok(())
}
