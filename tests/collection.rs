//! Every map the page offers (maps/index.json) plans: the certified mode always, clear
//! everywhere, verified against the map by the independent checker; and the page's default
//! map plans with the page's default settings in the paper's mode too.

mod common;

use bppt::{Map, Mode, PlanRequest, Status, plan};
use common::independent::{around_map, at_spacing, dense, free};
use serde_json::Value;

const SEEDS: u64 = 20;

fn collection() -> Vec<(String, Map, bool)> {
    let root = env!("CARGO_MANIFEST_DIR");
    let index: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{root}/maps/index.json")).unwrap())
            .unwrap();
    index
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            let file = e["file"].as_str().unwrap();
            let text = std::fs::read_to_string(format!("{root}/maps/{file}")).unwrap();
            (
                file.to_string(),
                Map::from_json_str(&text).unwrap_or_else(|err| panic!("{file}: {err}")),
                e["default"].as_bool() == Some(true),
            )
        })
        .collect()
}

#[test]
fn certified_mode_plans_every_collection_map_clear_everywhere_and_flyable() {
    for (file, map, _) in collection() {
        for seed in 0..SEEDS {
            // The default vehicle (5 m/s, 1 rad/s), which the page also uses.
            let req = PlanRequest {
                samples: 1000,
                step: 2.0,
                seed,
                mode: Mode::Certified,
                ..PlanRequest::default()
            };
            let p = plan(&map, &req).unwrap();
            assert_eq!(
                p.status,
                Status::Found,
                "{file} seed {seed}: {:?}",
                p.reason
            );
            assert!(p.stats.continuous_clear, "{file} seed {seed}");
            assert!(
                p.stats.flyable && p.stats.max_curvature <= p.stats.curvature_bound,
                "{file} seed {seed}: curvature {} over {}",
                p.stats.max_curvature,
                p.stats.curvature_bound
            );
            let poly = dense(p.spline.as_ref().unwrap(), 3000);
            let around = around_map(&map, &p);
            for q in at_spacing(&poly, req.step) {
                assert!(free(&around, q), "{file} seed {seed}: {q:?} in collision");
            }
        }
    }
}

#[test]
fn the_default_map_plans_with_the_default_settings_in_paper_mode() {
    let (file, map, _) = collection()
        .into_iter()
        .find(|m| m.2)
        .expect("a default map in maps/index.json");
    // The page's defaults: L = 200, Δ = 5, eq. (3), cubic.
    let found = (0..100)
        .filter(|&seed| {
            plan(
                &map,
                &PlanRequest {
                    seed,
                    mode: Mode::Paper,
                    ..PlanRequest::default()
                },
            )
            .unwrap()
            .status
                == Status::Found
        })
        .count();
    eprintln!("{file}: paper mode, page defaults: {found} of 100 seeds found");
    assert!(found >= 80, "{file}: {found} of 100");
}
