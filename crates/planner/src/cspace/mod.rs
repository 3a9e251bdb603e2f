//! Joint-space (c-space) tools: fast inverse kinematics by cyclic coordinate
//! descent, and RRT-Connect with certified edges, on a joint-space metric
//! and workspace-path helpers of their own (so neither depends on the other
//! for them).

pub(crate) mod ik;
pub(crate) mod metric;
pub(crate) mod nearest;
pub(crate) mod path;
pub(crate) mod rrt;
