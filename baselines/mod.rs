//! Baseline methods, one folder each, behind the same `Method` trait as the slice method.

pub mod cells;
pub mod mccarthy;
