//! The world a plan lives in: the map (area, obstacles, start, goal), the collision world
//! built from it, and the collision checks of a curve against that world.

pub mod check;
pub mod clearance;
pub mod collision;
pub mod endpoints;
pub mod map;

pub use collision::World;
pub use map::{Map, MapError, Obstacle};
