//! Plane geometry: points, vectors and axis-aligned rectangles (the obstacles).

pub mod point;
pub mod rect;

pub use point::{Point, Vec2};
pub use rect::Rect;
