//! The exceptions of `hgpp`, one per kind of Rust error, all subclasses of
//! `hgpp.HgppError`. Those of files carry where: `file`, `line` and
//! `column` of the first problem, and `problems`, a list of
//! `(line, column, message)` (line and column `None` where unknown).

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    hgpp,
    HgppError,
    PyException,
    "The base class of every error hgpp raises."
);
create_exception!(
    hgpp,
    SceneError,
    HgppError,
    "An invalid scene (a file, a text or the constructor's values): every problem found, with the file, line and column."
);
create_exception!(
    hgpp,
    InputError,
    HgppError,
    "An invalid task or catalogue file of the assembly search, with the file, line and column."
);
create_exception!(
    hgpp,
    QueryError,
    HgppError,
    "A query the planner refuses (a point not free or out of reach, a start configuration that collides, ...)."
);
create_exception!(
    hgpp,
    PlannerError,
    HgppError,
    "An unknown planner name, or a global planner that cannot be built."
);
create_exception!(
    hgpp,
    ConfigurationError,
    HgppError,
    "Configurations of the wrong shape for the arm (e.g. 5 angles for a 6-link arm)."
);
create_exception!(
    hgpp,
    AssemblyError,
    HgppError,
    "An assembly search that cannot run (no assembly, no random query found, no worker threads)."
);

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("HgppError", py.get_type::<HgppError>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("QueryError", py.get_type::<QueryError>())?;
    m.add("PlannerError", py.get_type::<PlannerError>())?;
    m.add("ConfigurationError", py.get_type::<ConfigurationError>())?;
    m.add("AssemblyError", py.get_type::<AssemblyError>())?;
    Ok(())
}

/// A file's error as an exception: the rendered message, `file`, and the
/// problems with their positions (the first one's as `line` and `column`).
fn located(
    py: Python<'_>,
    err: PyErr,
    file: Option<String>,
    problems: Vec<(Option<(usize, usize)>, String)>,
) -> PyErr {
    let value = err.value(py);
    let first = problems.first().and_then(|(at, _)| *at);
    let listed: Vec<(Option<usize>, Option<usize>, String)> = problems
        .into_iter()
        .map(|(at, m)| (at.map(|p| p.0), at.map(|p| p.1), m))
        .collect();
    let set = || -> PyResult<()> {
        value.setattr("file", file)?;
        value.setattr("line", first.map(|p| p.0))?;
        value.setattr("column", first.map(|p| p.1))?;
        value.setattr("problems", listed)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// A [`planner::SceneError`] as `hgpp.SceneError`.
pub(crate) fn scene_error(py: Python<'_>, e: planner::SceneError) -> PyErr {
    let problems = e
        .problems
        .iter()
        .map(|p| (p.position.map(|at| (at.line, at.col)), p.message.clone()))
        .collect();
    located(
        py,
        SceneError::new_err(e.to_string()),
        e.file.as_ref().map(|f| f.display().to_string()),
        problems,
    )
}

/// An [`evaluate::assembly::InputError`] as `hgpp.InputError`.
pub(crate) fn input_error(py: Python<'_>, e: evaluate::assembly::InputError) -> PyErr {
    let problems = e
        .problems
        .iter()
        .map(|(at, m)| (at.map(|at| (at.line, at.col)), m.clone()))
        .collect();
    located(
        py,
        InputError::new_err(e.to_string()),
        Some(e.file.display().to_string()),
        problems,
    )
}

/// A planner's refusal as `hgpp.QueryError`.
pub(crate) fn query_error(e: planner::QueryError) -> PyErr {
    QueryError::new_err(e.to_string())
}
