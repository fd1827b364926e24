//! Interchange with other tools: ball-model export, OMPL benchmark logs, OMPL.app problems.

pub mod export;
pub mod ompl_log;
pub mod ompl_problem;
