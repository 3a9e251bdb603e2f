//! What an output folder holds, read back and checked before it is
//! trusted: the run file (which run the folder holds) and every record
//! against the catalogue and the task. A folder is a file like any other
//! input: edited, truncated, forged or left by another run.

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::error::AssemblyError;
use super::files::written_cost;
use super::inputs::{Catalogue, Task};
use super::search::{Assembly, AssemblyRecord, Shard, Stop};

/// The most shards of a run (as `--shard` allows).
pub const MAX_SHARDS: usize = 1_000_000;

/// A run file, `run.json`: the inputs (their paths, for merging, and
/// their contents' fingerprints), the seed and the shard.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RunFile {
    /// The task file's path as the run was given it.
    pub task: PathBuf,
    /// The catalogue file's path as the run was given it.
    pub catalogue: PathBuf,
    /// Fingerprints of the task, scene and catalogue files' bytes.
    pub fingerprint: [String; 3],
    /// The seed.
    pub seed: u64,
    /// The shard.
    pub shard: Shard,
}

impl RunFile {
    /// What part of the identity of two runs differs, if any: runs are
    /// the same when their inputs' contents, seed and shard are, however
    /// their files were named (`../`, a symlinked folder).
    pub fn differs(&self, other: &RunFile) -> Option<&'static str> {
        let names = ["task", "scene", "catalogue"];
        if let Some(k) = (0..3).find(|&k| self.fingerprint[k] != other.fingerprint[k]) {
            return Some(names[k]);
        }
        if self.seed != other.seed {
            return Some("seed");
        }
        (self.shard != other.shard).then_some("shard")
    }

    /// Reads the run file at `path`: `None` if there is none.
    pub fn read(path: &Path) -> Result<Option<RunFile>, AssemblyError> {
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(source) => {
                return Err(AssemblyError::Read {
                    path: path.to_path_buf(),
                    source,
                });
            }
        };
        RunFile::parse(&text)
            .map(Some)
            .map_err(|problem| AssemblyError::BadRunFile {
                path: path.to_path_buf(),
                problem,
            })
    }

    /// Parses run-file text, or says what is wrong with it.
    pub fn parse(text: &str) -> Result<RunFile, String> {
        if text.trim().is_empty() {
            return Err("the run file is empty (cut short when it was written?)".into());
        }
        let v: Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
        if !v.is_object() {
            return Err(format!(
                "not a run file: a JSON object was expected, found {v}"
            ));
        }
        let (task, catalogue) = (string_field(&v, "task")?, string_field(&v, "catalogue")?);
        let fingerprint = |input: &str| {
            v["fingerprint"][input]
                .as_str()
                .map(str::to_owned)
                .ok_or_else(|| format!("\"fingerprint\" must have the string \"{input}\""))
        };
        let seed = v["seed"]
            .as_u64()
            .ok_or("\"seed\" must be a whole number from 0 to 2^64 − 1")?;
        let shard_problem = || {
            format!(
                "\"shard\" must be [i, n] with 1 ≤ i ≤ n ≤ {MAX_SHARDS}, found {}",
                v["shard"]
            )
        };
        let shard = match v["shard"].as_array().map(Vec::as_slice) {
            Some([i, n]) => match (i.as_u64(), n.as_u64()) {
                (Some(i), Some(n)) if 1 <= i && i <= n && n <= MAX_SHARDS as u64 => Shard {
                    index: i as usize,
                    count: n as usize,
                },
                _ => return Err(shard_problem()),
            },
            _ => return Err(shard_problem()),
        };
        Ok(RunFile {
            task: task.into(),
            catalogue: catalogue.into(),
            fingerprint: [
                fingerprint("task")?,
                fingerprint("scene")?,
                fingerprint("catalogue")?,
            ],
            seed,
            shard,
        })
    }
}

/// The string `field` of the run file `v`, or what is wrong.
fn string_field(v: &Value, field: &str) -> Result<String, String> {
    v[field]
        .as_str()
        .map(str::to_owned)
        .ok_or_else(|| format!("\"{field}\" must be a string"))
}

/// The number of queries of `task`: those written out and the random ones.
pub(crate) fn query_count(task: &Task) -> usize {
    task.queries.len() + task.random_queries.map_or(0, |r| r.count)
}

/// What a record read back must agree with: the catalogue's assemblies,
/// the task's number of queries and the folder's shard.
pub(crate) struct RecordCheck<'c> {
    catalogue: &'c Catalogue,
    assemblies: Vec<Assembly>,
    queries: usize,
    shard: Shard,
}

impl<'c> RecordCheck<'c> {
    /// The check of the records of shard `shard` of a run of `catalogue`
    /// on a task of `queries` queries.
    pub fn new(catalogue: &'c Catalogue, queries: usize, shard: Shard) -> Self {
        RecordCheck {
            catalogue,
            assemblies: super::search::enumerate(catalogue),
            queries,
            shard,
        }
    }

    /// The same check for another shard.
    pub fn for_shard(&mut self, shard: Shard) {
        self.shard = shard;
    }

    /// The number of assemblies of the catalogue.
    pub fn assemblies(&self) -> usize {
        self.assemblies.len()
    }

    /// What is wrong with `r`, if anything: its id, modules, name, links
    /// and cost must be the catalogue's, in this shard; its outcomes at
    /// most the task's queries (all of them if it completed, none if out
    /// of reach), with finite, non-negative travel and times. Negative
    /// zeros are made positive.
    pub fn check(&self, r: &mut AssemblyRecord) -> Result<(), String> {
        let id = r.assembly.id;
        let total = self.assemblies.len();
        let Some(a) = self.assemblies.get(id) else {
            return Err(format!(
                "assembly {id}: the catalogue has {total} assemblies (ids 0 to {})",
                total.saturating_sub(1)
            ));
        };
        if !self.shard.holds(id) {
            return Err(format!(
                "assembly {id} is not in shard {}/{}, the folder's",
                self.shard.index, self.shard.count
            ));
        }
        let c = self.catalogue;
        if r.assembly.modules != a.modules {
            return Err(format!(
                "assembly {id}: module_indices {:?} are not its modules, {:?}",
                r.assembly.modules, a.modules
            ));
        }
        if r.name != a.name(c) {
            return Err(format!(
                "assembly {id}: the name {:?} is not its name, {:?}",
                r.name,
                a.name(c)
            ));
        }
        let links: Vec<f64> = a.modules.iter().map(|&m| c.modules[m].length).collect();
        if r.links != links {
            return Err(format!(
                "assembly {id}: the links {:?} are not its links, {links:?}",
                r.links
            ));
        }
        let cost = written_cost(a.cost(c));
        if r.cost.to_bits() != cost.to_bits() && r.cost.to_bits() != a.cost(c).to_bits() {
            return Err(format!(
                "assembly {id}: the cost {:?} is not its cost, {cost:?}",
                r.cost
            ));
        }
        let (tried, n) = (r.outcomes.len(), self.queries);
        if tried > n {
            return Err(format!(
                "assembly {id}: {tried} outcomes, but the task has {n} queries"
            ));
        }
        if r.stop == Stop::Completed && tried != n {
            return Err(format!(
                "assembly {id}: completed with {tried} outcomes, but the task has {n} queries"
            ));
        }
        if r.stop == Stop::OutOfReach && tried != 0 {
            return Err(format!("assembly {id}: out of reach, yet {tried} outcomes"));
        }
        for (k, o) in r.outcomes.iter_mut().enumerate() {
            for (field, value) in [
                ("joint_travel", &mut o.joint_travel),
                ("time_ms", &mut o.time_ms),
            ] {
                if !(value.is_finite() && *value >= 0.0) {
                    return Err(format!(
                        "assembly {id}: query {k}: {field} must be finite and not negative, found {value}"
                    ));
                }
                *value += 0.0;
            }
            if o.solved && !o.certified {
                return Err(format!(
                    "assembly {id}: query {k}: solved but not certified (the search only counts certified motions)"
                ));
            }
        }
        r.cost = cost;
        Ok(())
    }
}

impl RunFile {
    /// The run file's JSON, as `run.json` holds it.
    pub fn to_json(&self) -> Value {
        serde_json::json!({
            "task": self.task.display().to_string(),
            "catalogue": self.catalogue.display().to_string(),
            "fingerprint": {
                "task": self.fingerprint[0],
                "scene": self.fingerprint[1],
                "catalogue": self.fingerprint[2],
            },
            "seed": self.seed,
            "shard": [self.shard.index, self.shard.count],
        })
    }
}
