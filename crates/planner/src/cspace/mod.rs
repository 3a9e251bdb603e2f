//! Joint-space (c-space) tools: fast inverse kinematics by cyclic coordinate
//! descent, and RRT-Connect with certified edges.

pub(crate) mod ik;
pub(crate) mod rrt;
