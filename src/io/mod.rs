//! Files in and out: geographic frames, importers that turn other formats into a map, and
//! exporters that write a planned path for other tools.

pub mod export;
pub mod geo;
pub mod import;

pub use import::{Cover, ImportError};
