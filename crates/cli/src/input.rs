//! Reading the command's input files: a scene by its path, or from
//! standard input when the path is `-`.

use std::io::Read;
use std::path::Path;

use planner::{MAX_SCENE_BYTES, Scene, SceneError, SceneFormat, SceneProblem};

/// The name standard input goes by in messages.
pub(crate) const STDIN_NAME: &str = "<stdin>";

/// Whether `path` means standard input.
pub(crate) fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// All of standard input as UTF-8 text, at most [`MAX_SCENE_BYTES`],
/// without a leading byte-order mark.
pub(crate) fn read_stdin() -> Result<String, String> {
    let mut bytes = Vec::new();
    std::io::stdin()
        .lock()
        .take(MAX_SCENE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read standard input: {e}"))?;
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        return Err(format!(
            "standard input is longer than {} MiB, the most an input may be",
            MAX_SCENE_BYTES >> 20
        ));
    }
    // A byte-order mark is dropped, as from a file.
    String::from_utf8(bytes)
        .map(planner::scene::without_bom)
        .map_err(|e| {
            format!(
                "standard input is not UTF-8 text (byte {} is invalid)",
                e.utf8_error().valid_up_to()
            )
        })
}

/// The scene at `path`, or on standard input for `-`: JSON if it starts
/// with `{`, RON otherwise (there is no file name to go by).
pub(crate) fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    if !is_stdin(path) {
        return Scene::load(path);
    }
    let text = read_stdin().map_err(|message| SceneError {
        file: Some(STDIN_NAME.into()),
        problems: vec![SceneProblem {
            position: None,
            message,
        }],
    })?;
    let format = SceneFormat::sniff(&text);
    let why = match format {
        SceneFormat::Json => "read as JSON: standard input starts with `{`",
        SceneFormat::Ron => "read as RON: standard input does not start with `{`",
    };
    Scene::parse_format(&text, STDIN_NAME, format, why)
}
