//! Curves: clamped B-splines (paper §2.2) and their polynomial pieces.

pub mod bspline;
pub mod pieces;

pub use bspline::BSpline;
