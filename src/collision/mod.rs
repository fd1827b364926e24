//! Collision and distance queries for a posed object against the obstacles.
//!
//! [`PolygonModel`]: the real geometry (polygons and explicit discs), edge based with parry.
//! [`BallModel`]: the ball model (METHOD.md section 1) behind an R-tree of obstacle discs.
//! The signed distance `min_(i,j) |t + Rot(theta) Y_i - X_j| - r_i - R_j` is the separation
//! distance when positive (every motion moving each object point less than it stays free) and
//! minus the penetration bound when negative (every motion moving each point less than
//! `-signed` keeps the deepest pair overlapping).

mod ball;
mod polygon;

pub use ball::BallModel;
pub use polygon::PolygonModel;
