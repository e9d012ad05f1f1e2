#![allow(dead_code)]
//! What both targets must agree on: one fixed-seed run on a paper map, asserted by the native
//! tests (`tests/paper_maps.rs`) and by the wasm tests (`tests/wasm.rs`, `wasm-pack test --node`).

/// The map of the fixed-seed run.
pub const PAPER_AREA_1: &str = include_str!("../../maps/paper-area-1.json");

/// `bppt plan maps/paper-area-1.json --samples 200 --step 5 --seed 7` (paper mode).
/// The fixed paper-mode run (`--mode paper`) whose numbers both targets must reproduce.
pub struct FixedRun;

impl FixedRun {
    pub const SAMPLES: usize = 200;
    pub const STEP: f64 = 5.0;
    pub const SEED: u64 = 7;
    pub const FREE_SAMPLES: usize = 139;
    pub const SELECTED: usize = 27;
    pub const POSITIONS_USED: usize = 28;
    pub const ITERATIONS: usize = 2;
    /// Bit for bit: the planner uses only IEEE-exact operations, so both targets agree.
    pub const LENGTH: f64 = 302.18723116788;
}

pub mod independent;
