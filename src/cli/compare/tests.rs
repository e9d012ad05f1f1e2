//! Tests of `compare.rs`.

use super::*;

fn case(group: &str, id: &str, optimum: Option<f64>) -> Case {
    Case {
        group: group.into(),
        id: id.into(),
        map: Map::new(
            10.0,
            10.0,
            bppt::Point::new(1.0, 1.0),
            bppt::Point::new(9.0, 9.0),
        ),
        optimum,
    }
}

fn run(case: usize, planner: &str, round: usize, ms: f64) -> Outcome {
    Outcome {
        case,
        round,
        planner: planner.into(),
        found: true,
        clear: true,
        length: 1.0,
        max_curvature: None,
        certified: false,
        ms,
        used: 2,
    }
}

/// The ratio table: per scenario, bppt's median over the rounds over the peer's; per
/// group, the street scenarios and all, the median of those ratios; then each street
/// scenario's medians and ratio.
#[test]
fn the_ratio_rows_are_medians_of_per_scenario_ratios() {
    let cases = [
        case("Town", "Town/line-1", Some(10.0)),
        case("Town", "Town/line-2", Some(10.0)),
        case("Town", "Town/line-3", Some(10.0)),
        case("forest", "forest/1", None),
        case("Town", "Town/line-4", Some(10.0)),
    ];
    let peer = "ompl RRTConnect";
    let mut runs = Vec::new();
    // bppt's times per case over three rounds (medians 1, 2, 3, 8), the peer's 4 each:
    // ratios 0.25, 0.5, 0.75 and 2.
    for (c, times) in [
        [1.0, 9.0, 0.5],
        [2.0, 2.0, 7.0],
        [3.0, 0.1, 3.0],
        [8.0, 8.0, 8.0],
    ]
    .iter()
    .enumerate()
    {
        for (round, &t) in times.iter().enumerate() {
            runs.push(run(c, "certified", round, t));
            runs.push(run(c, peer, round, 4.0));
        }
    }
    // A case the peer never timed (a crash) has no ratio.
    runs.push(run(0, "ompl PRM", 0, f64::NAN));
    runs.push(run(4, "certified", 0, 5.0));
    runs.push(run(4, peer, 0, f64::NAN));
    let table = ratios(&cases, &runs);
    let cells = |label: &str| -> Vec<String> {
        let line = table
            .lines()
            .find(|l| l.starts_with(&format!("| {label} |")))
            .unwrap_or_else(|| panic!("no {label} row: {table}"));
        line.split('|').map(|c| c.trim().to_string()).collect()
    };
    assert!(table.contains("| maps | ompl RRTConnect |"), "{table}");
    // The street scenarios one by one: bppt's median, the peer's and the ratio; the forest
    // image is not a street scenario.
    assert!(
        table.contains("| Town/line-1 | 1.000 | 4.000 (0.25) |"),
        "{table}"
    );
    assert!(
        table.contains("| Town/line-3 | 3.000 | 4.000 (0.75) |"),
        "{table}"
    );
    assert!(table.contains("| Town/line-4 | 5.000 | – (–) |"), "{table}");
    assert!(!table.contains("| forest/1 |"), "{table}");
    assert_eq!(cells("Town")[2], "0.50");
    assert_eq!(cells("forest")[2], "2.00");
    assert_eq!(cells("street scenarios")[2], "0.50");
    // Four ratios: 0.25, 0.5, 0.75, 2 -> the middle two's mean.
    assert_eq!(cells("all scenarios")[2], "0.62");
    // Without street cases, no street row.
    let table = ratios(
        &cases[3..4],
        &runs
            .iter()
            .filter(|r| r.case == 3)
            .map(|r| Outcome {
                case: 0,
                ..r.clone()
            })
            .collect::<Vec<_>>(),
    );
    assert!(!table.contains("street scenarios"), "{table}");
    assert!(!table.contains("one by one"), "{table}");
    assert!(table.contains("| all scenarios | 2.00 |"), "{table}");
}

#[test]
fn the_table_counts_found_beside_clear_everywhere() {
    // Two paper-mode runs found at their check points, one of them cutting a building.
    let cases = [
        case("paper area 1", "a", None),
        case("paper area 1", "b", None),
    ];
    let cut = Outcome {
        clear: false,
        ..run(1, "paper", 0, 1.0)
    };
    let t = table(&cases, &[run(0, "paper", 0, 1.0), cut]);
    assert!(t.contains("| found | clear everywhere |"), "{t}");
    assert!(
        t.contains("| paper area 1 (2) | paper | 2/2 | 1/2 |"),
        "{t}"
    );
}
