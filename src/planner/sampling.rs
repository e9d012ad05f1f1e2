//! Step 3 (paper §2): random positions on the grid of the discretization step `Δ`, over the
//! whole area and, in the §4 variant (Fig. 13), in a sub-area around each obstacle.

use crate::geometry::point::Point;
use crate::geometry::rect::Rect;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// A sub-area reaches this fraction of the obstacle's shorter side beyond it.
pub const SUBAREA_MARGIN_FRACTION: f64 = 0.5;

/// ... but at least this many discretization steps.
pub const SUBAREA_MIN_MARGIN_STEPS: f64 = 2.0;

/// Where a sampled position came from. Serializes as the map obstacle index, or `-1` for the
/// whole area (the trace's JSON and `Int32Array` form).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleOrigin {
    /// Drawn over the whole area.
    Area,
    /// Drawn in the sub-area of the map obstacle with this index.
    SubArea(usize),
}

impl SampleOrigin {
    /// The wire form: the obstacle index, or `-1` for [`SampleOrigin::Area`].
    pub fn code(self) -> i32 {
        match self {
            SampleOrigin::Area => -1,
            SampleOrigin::SubArea(i) => i32::try_from(i).unwrap_or(i32::MAX),
        }
    }
}

impl serde::Serialize for SampleOrigin {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_i32(self.code())
    }
}

/// `count` positions drawn uniformly from the grid points `(i Δ, j Δ)` inside `region`.
///
/// Draws are integer grid indices (`u64`), so every target gets the same positions.
/// Returns nothing when `region` holds no grid point.
pub fn grid_positions(
    rng: &mut ChaCha8Rng,
    region: Rect,
    step: f64,
    count: usize,
    out: &mut Vec<Point>,
) {
    let (i0, i1) = ((region.x0 / step).ceil(), (region.x1 / step).floor());
    let (j0, j1) = ((region.y0 / step).ceil(), (region.y1 / step).floor());
    if i1 < i0 || j1 < j0 {
        return;
    }
    let (i0, i1, j0, j1) = (i0 as u64, i1 as u64, j0 as u64, j1 as u64);
    out.reserve(count);
    for _ in 0..count {
        let i = rng.random_range(i0..=i1);
        let j = rng.random_range(j0..=j1);
        out.push(Point::new(i as f64 * step, j as f64 * step));
    }
}

/// `count` distinct grid points `(i Δ, j Δ)` inside `region`, drawn uniformly without
/// replacement (every grid point when it has no more than `count`): the paper mode's
/// `distinct` reading of Step 3.
///
/// A draw that repeats a point already taken is drawn again; past half the grid a partial
/// Fisher–Yates shuffle of all its points is cheaper than the repeats.
pub fn distinct_grid_positions(
    rng: &mut ChaCha8Rng,
    region: Rect,
    step: f64,
    count: usize,
    out: &mut Vec<Point>,
) {
    let (i0, i1) = ((region.x0 / step).ceil(), (region.x1 / step).floor());
    let (j0, j1) = ((region.y0 / step).ceil(), (region.y1 / step).floor());
    if i1 < i0 || j1 < j0 {
        return;
    }
    let (i0, i1, j0, j1) = (i0 as u64, i1 as u64, j0 as u64, j1 as u64);
    let (cols, rows) = (i1 - i0 + 1, j1 - j0 + 1);
    let cells = cols.saturating_mul(rows);
    let at = |c: u64| Point::new((i0 + c % cols) as f64 * step, (j0 + c / cols) as f64 * step);
    let count = (count as u64).min(cells);
    if count.saturating_mul(2) > cells {
        // cells < 2 count <= 2 MAX_TOTAL_SAMPLES, so the list is small.
        let mut all: Vec<u64> = (0..cells).collect();
        for k in 0..count as usize {
            let pick = rng.random_range(k as u64..cells) as usize;
            all.swap(k, pick);
            out.push(at(all[k]));
        }
        return;
    }
    let mut taken = std::collections::HashSet::with_capacity(count as usize);
    while (taken.len() as u64) < count {
        let i = rng.random_range(i0..=i1);
        let j = rng.random_range(j0..=j1);
        if taken.insert((i, j)) {
            out.push(Point::new(i as f64 * step, j as f64 * step));
        }
    }
}

/// The sub-area around an obstacle footprint (paper §4), clipped to the flight area.
pub fn subarea(obstacle: Rect, clearance: f64, step: f64, area: Rect) -> Option<Rect> {
    let side = obstacle.width().min(obstacle.height());
    let margin = clearance + (SUBAREA_MARGIN_FRACTION * side).max(SUBAREA_MIN_MARGIN_STEPS * step);
    obstacle.inflate(margin).intersection(area)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn positions_lie_on_the_grid_inside_the_region() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut out = Vec::new();
        let region = Rect::from_origin_size(3.2, 1.0, 10.0, 7.7);
        grid_positions(&mut rng, region, 0.5, 2000, &mut out);
        assert_eq!(out.len(), 2000);
        for p in &out {
            assert!(region.contains(*p));
            assert_eq!((p.x / 0.5).fract(), 0.0);
            assert_eq!((p.y / 0.5).fract(), 0.0);
        }
        // Both extreme grid columns are reached.
        assert!(out.iter().any(|p| p.x == 3.5) && out.iter().any(|p| p.x == 13.0));
    }

    #[test]
    fn distinct_positions_are_distinct_on_the_grid_and_cover_a_small_grid() {
        let region = Rect::from_origin_size(0.0, 0.0, 20.0, 10.0);
        // 5 x 3 = 15 grid points at 5 m: a request of 10 takes 10 distinct ones (the shuffle
        // branch), 4 the rejection branch, 40 all 15.
        for (count, want) in [(4, 4), (10, 10), (40, 15)] {
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let mut out = Vec::new();
            distinct_grid_positions(&mut rng, region, 5.0, count, &mut out);
            assert_eq!(out.len(), want);
            let mut keys: Vec<(i64, i64)> = out.iter().map(|p| (p.x as i64, p.y as i64)).collect();
            keys.sort_unstable();
            keys.dedup();
            assert_eq!(keys.len(), want, "{count}: repeated points");
            for p in &out {
                assert!(region.contains(*p));
                assert_eq!((p.x / 5.0).fract(), 0.0);
                assert_eq!((p.y / 5.0).fract(), 0.0);
            }
        }
        // With replacement the same seed repeats points on this small grid.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut out = Vec::new();
        grid_positions(&mut rng, region, 5.0, 10, &mut out);
        let mut keys: Vec<(i64, i64)> = out.iter().map(|p| (p.x as i64, p.y as i64)).collect();
        keys.sort_unstable();
        keys.dedup();
        assert!(keys.len() < 10);
    }

    #[test]
    fn same_seed_same_positions() {
        let draw = |seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut out = Vec::new();
            grid_positions(
                &mut rng,
                Rect::from_origin_size(0.0, 0.0, 200.0, 150.0),
                5.0,
                100,
                &mut out,
            );
            out
        };
        assert_eq!(draw(3), draw(3));
        assert_ne!(draw(3), draw(4));
    }

    #[test]
    fn region_without_grid_points_gives_nothing() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut out = Vec::new();
        grid_positions(
            &mut rng,
            Rect::from_origin_size(0.1, 0.1, 0.2, 0.2),
            1.0,
            10,
            &mut out,
        );
        assert!(out.is_empty());
    }

    #[test]
    fn subarea_surrounds_the_obstacle_and_stays_in_the_area() {
        let area = Rect::from_origin_size(0.0, 0.0, 100.0, 100.0);
        let s = subarea(
            Rect::from_origin_size(90.0, 10.0, 20.0, 10.0),
            0.0,
            1.0,
            area,
        )
        .unwrap();
        assert_eq!(
            s,
            Rect {
                x0: 85.0,
                y0: 5.0,
                x1: 100.0,
                y1: 25.0
            }
        );
    }
}
