//! cagebench: certified path non-existence and caging for a rigid object in the plane, and a
//! harness that compares proving methods on scenes with known truth.
//!
//! Pipeline: [`families`] or [`scene`] files give a [`scene::Scene`] (polygons and their
//! [`cover`] ball model); a [`method::Method`] (the [`slice`] method, or a baseline) is
//! prepared and built into a [`method::Solution`]; [`solve`] turns it into a
//! [`solve::Report`].

#[path = "../baselines/mod.rs"]
pub mod baselines;
pub mod cli;
pub mod collision;
pub mod cover;
pub mod error;
pub mod families;
pub mod geometry;
pub mod harness;
pub mod interop;
pub mod limits;
pub mod method;
pub mod passages;
pub mod render;
pub mod scene;
pub mod slice;
pub mod solve;
pub mod summary;
pub mod truth;

pub use error::{Error, Result};
