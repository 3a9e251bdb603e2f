//! The Python package `hgpp`: hgpp's scenes, planners, batch validity
//! checks and assembly search for Python, numpy in and out.
//!
//! A thin layer over the planner and the evaluation library, like the
//! command line: a [`scene::Scene`] holds a validated scene and, built on
//! its first plan, the planning context shared by every later plan;
//! [`plan::Plan`] is one planner's answer with its configurations unwrapped
//! (so that straight-line interpolation of them is the certified motion);
//! [`assemble::assemble`] is the assembly search without its output folder.
//! Every Rust error becomes a typed exception ([`errors`], all subclasses
//! of `hgpp.HgppError`), the GIL is released while planning, checking and
//! assembling, and the batch checks run on rayon across cores. The Python
//! side (`python/hgpp/`) re-exports this module and carries the type stubs.
//!
//! Depends on `planner` and `evaluate` (and so sits at the top of the
//! layers, beside the command line); nothing depends on it.

use pyo3::prelude::*;

mod arrays;
mod assemble;
mod errors;
mod plan;
mod scene;

/// The extension module `hgpp._hgpp`.
#[pymodule]
fn _hgpp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scene::Scene>()?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<plan::Certificate>()?;
    m.add_class::<assemble::Ranking>()?;
    m.add_function(wrap_pyfunction!(assemble::assemble, m)?)?;
    m.add_function(wrap_pyfunction!(scene::planners, m)?)?;
    errors::register(m)?;
    Ok(())
}
