//! The planners by name: the one list the command line (`hgpp plan
//! --planner`), the xtask (`--planners`) and the evaluation runners read.
//! Adding a planner is one file and one line here.

use crate::planners::PlannerEntry;

/// Every planner, the default first.
pub const REGISTRY: &[PlannerEntry] = &[
    crate::hgpp::ENTRY,
    crate::paper::ENTRY,
    crate::rrt_connect::ENTRY,
];

/// Every planner, the default first.
pub fn registry() -> &'static [PlannerEntry] {
    REGISTRY
}

/// The planner called `name`.
pub fn planner_entry(name: &str) -> Option<&'static PlannerEntry> {
    REGISTRY.iter().find(|e| e.name == name)
}

/// A planner name that is not in the registry.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("no planner is called `{name}`; the planners are {}", REGISTRY.iter().map(|e| e.name).collect::<Vec<_>>().join(", "))]
pub struct UnknownPlanner {
    /// The name given.
    pub name: String,
}

/// The registry entry named `name`, or an error that lists the names: the
/// one planner argument of the command line and the xtask.
pub fn parse_planner_name(name: &str) -> Result<&'static PlannerEntry, UnknownPlanner> {
    planner_entry(name).ok_or_else(|| UnknownPlanner {
        name: name.to_string(),
    })
}
