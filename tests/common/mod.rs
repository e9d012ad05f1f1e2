#![allow(dead_code)]
//! What both targets must agree on: one fixed-seed run on a paper map, asserted by the native
//! tests (`tests/paper_maps.rs`) and by the wasm tests (`tests/wasm.rs`, `wasm-pack test --node`).

/// The map of the fixed-seed run.
pub const PAPER_AREA_1: &str = include_str!("../../maps/paper-area-1.json");

/// `bppt plan maps/paper-area-1.json --mode paper --samples 200 --step 5 --seed 11`: a
/// run whose first fit hits a building, so that a removal (Step 8) and a refit show.
/// The fixed paper-mode run (`--mode paper`) whose numbers both targets must reproduce.
pub struct FixedRun;

impl FixedRun {
    pub const SAMPLES: usize = 200;
    pub const STEP: f64 = 5.0;
    pub const SEED: u64 = 11;
    pub const FREE_SAMPLES: usize = 170;
    pub const SELECTED: usize = 59;
    pub const POSITIONS_USED: usize = 60;
    pub const ITERATIONS: usize = 2;
    /// Bit for bit: the planner uses only IEEE-exact operations, so both targets agree.
    pub const LENGTH: f64 = 483.26157131637575;
}

pub mod independent;

pub mod cli;

use bppt::{Map, Obstacle, Point};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use std::ops::Range;

/// A map shipped in `maps/` (panics naming the file when it does not load).
pub fn shipped_map(name: &str) -> Map {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("maps")
        .join(name);
    Map::from_json_str(&std::fs::read_to_string(&path).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A random map: each side drawn from `side` metres, up to `obstacles` random rectangles of
/// 2 to 40 m, none within 1 m of the start (3, 3) or the goal (3 m from the far corner).
pub fn random_map(rng: &mut ChaCha8Rng, side: Range<f64>, obstacles: Range<i32>) -> Map {
    let (w, h) = (rng.random_range(side.clone()), rng.random_range(side));
    let mut m = Map::new(w, h, Point::new(3.0, 3.0), Point::new(w - 3.0, h - 3.0));
    for _ in 0..rng.random_range(obstacles) {
        let (ow, oh) = (rng.random_range(2.0..40.0), rng.random_range(2.0..40.0));
        let o = Obstacle::new(
            rng.random_range(0.0..w - ow),
            rng.random_range(0.0..h - oh),
            ow,
            oh,
        );
        if o.rect().distance_to_point(m.start) > 1.0 && o.rect().distance_to_point(m.goal) > 1.0 {
            m.obstacles.push(o);
        }
    }
    m
}

/// Issue 28's closed-form map: a 300 m square, start and goal 260 m apart on the line
/// y = 150 across one box 60 m deep (x in [120, 180]) and 260 m wide, `height` tall; flown at
/// 20 m (the default multirotor climbs over a 40 m box).
pub fn one_box(height: f64) -> bppt::Map {
    let mut m = bppt::Map::new(
        300.0,
        300.0,
        bppt::Point::new(20.0, 150.0),
        bppt::Point::new(280.0, 150.0),
    );
    m.altitude = Some(20.0);
    let mut o = bppt::Obstacle::new(120.0, 20.0, 60.0, 260.0);
    o.height = Some(height);
    m.obstacles.push(o);
    m
}
