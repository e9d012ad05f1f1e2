//! Curves: clamped B-splines (paper §2.2) and their polynomial pieces.

pub mod bezier;
pub mod bspline;
pub mod curvature;
pub mod derivative;
pub mod knots;
pub mod pieces;

pub use bspline::BSpline;
pub use derivative::DerivativeCurve;
