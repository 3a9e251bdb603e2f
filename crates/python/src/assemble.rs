//! `hgpp.assemble`: the assembly search of `hgpp assemble`, without its
//! output folder, returning the ranking.

use std::path::PathBuf;

use evaluate::assembly::{Catalogue, PreparedTask, Shard, Task, rank};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyList;
use serde_json::{Value, json};

use crate::errors::{self, AssemblyError};

/// The ranking of an assembly search. Each record is a dict: the fields of
/// a line of `hgpp assemble`'s `assemblies.jsonl` (`id`, `modules`,
/// `links`, `cost`, `solved`, `queries`, `outcomes`, ...) and `success`.
#[pyclass(module = "hgpp", name = "Ranking", frozen)]
#[derive(Debug)]
pub(crate) struct Ranking {
    /// The Pareto front of (success, cost), best first.
    #[pyo3(get)]
    front: Py<PyList>,
    /// Every assembly in reach: the front, then the others by cost.
    #[pyo3(get)]
    ranking: Py<PyList>,
    /// Every assembly's record, by id (those out of reach included).
    #[pyo3(get)]
    records: Py<PyList>,
    /// The queries every assembly was tried on: dicts of `start`, `goal`.
    #[pyo3(get)]
    queries: Py<PyList>,
    /// The fraction of queries an assembly must solve.
    #[pyo3(get)]
    required_success: f64,
    /// The seed of the search.
    #[pyo3(get)]
    seed: u64,
}

#[pymethods]
impl Ranking {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Ranking({} assemblies, {} on the front)",
            self.records.bind(py).len(),
            self.front.bind(py).len()
        )
    }
}

/// JSON values as Python objects (through the `json` module: dicts, lists,
/// numbers, strings, None).
fn to_python(py: Python<'_>, values: &[Value]) -> PyResult<Py<PyList>> {
    let text = Value::Array(values.to_vec()).to_string();
    let loaded = py.import("json")?.call_method1("loads", (text,))?;
    Ok(loaded.cast_into::<PyList>()?.unbind())
}

/// Ranks the assemblies of the catalogue at `catalogue` for the task at
/// `task` (the files `hgpp assemble` reads). The same seed gives the same
/// ranking on any number of threads (`threads`: None for all cores). The
/// GIL is released meanwhile.
#[pyfunction]
#[pyo3(signature = (task, catalogue, seed=1, threads=None))]
pub(crate) fn assemble(
    py: Python<'_>,
    task: PathBuf,
    catalogue: PathBuf,
    seed: u64,
    threads: Option<usize>,
) -> PyResult<Ranking> {
    if threads == Some(0) {
        return Err(PyValueError::new_err(
            "threads must be at least 1 (or None)",
        ));
    }
    let task = Task::load(&task).map_err(|e| errors::input_error(py, e))?;
    let catalogue = Catalogue::load(&catalogue).map_err(|e| errors::input_error(py, e))?;
    let searched = py.detach(|| -> Result<_, String> {
        let prepared = PreparedTask::new(&task, &catalogue).map_err(|e| e.to_string())?;
        let pool = threads
            .map(|n| rayon::ThreadPoolBuilder::new().num_threads(n).build())
            .transpose()
            .map_err(|e| format!("cannot start the worker threads: {e}"))?;
        let records = prepared
            .search(
                Shard::ALL,
                seed,
                pool.as_ref(),
                Vec::new(),
                &mut |_| Ok(()),
                &mut |_| {},
            )
            .map_err(|e| e.to_string())?;
        Ok((prepared.queries.clone(), records))
    });
    let (queries, records) = searched.map_err(AssemblyError::new_err)?;
    let n = queries.len();
    let (front, rest) = rank(&records, n, task.required_success);
    let record = |id: usize| {
        let r = records
            .iter()
            .find(|r| r.assembly.id == id)
            .expect("ranked ids are records' ids");
        let mut v = r.to_json(n);
        v["success"] = r.success(n).into();
        v
    };
    let front_json: Vec<Value> = front.iter().map(|&id| record(id)).collect();
    let ranking_json: Vec<Value> = front.iter().chain(&rest).map(|&id| record(id)).collect();
    let records_json: Vec<Value> = records.iter().map(|r| record(r.assembly.id)).collect();
    let queries_json: Vec<Value> = queries
        .iter()
        .map(|q| json!({"start": [q.start.x, q.start.y], "goal": [q.goal.x, q.goal.y]}))
        .collect();
    Ok(Ranking {
        front: to_python(py, &front_json)?,
        ranking: to_python(py, &ranking_json)?,
        records: to_python(py, &records_json)?,
        queries: to_python(py, &queries_json)?,
        required_success: task.required_success,
        seed,
    })
}
