//! The collision world: the obstacles that matter at the flight altitude, inflated by the
//! clearance, behind a uniform grid so point, segment and polygon queries touch only the
//! few obstacles near them (paper Steps 2, 4 and 7).

use crate::geometry::point::Point;
use crate::geometry::rect::Rect;
use crate::world::map::Map;
use std::sync::Arc;

/// Grid cells along the longer side of the area, at most.
const GRID_CELLS_LONG_SIDE: f64 = 256.0;

/// Grid cells along the longer side of the area, at least.
const GRID_CELLS_MIN: f64 = 16.0;

/// Cells along the longer side per square root of the obstacle count: a grid about as fine as
/// the obstacles are dense (a city of 1,000 blocks gets about 64, one of 5,000 about 140), so
/// a cell holds a few obstacles and an obstacle meets a few cells.
const GRID_CELLS_PER_SQRT_OBSTACLE: f64 = 2.0;

/// Obstacle-list entries the grid may hold whatever the obstacles (4 bytes each).
const GRID_ITEMS_BASE: u64 = 1 << 22;

/// Further entries per obstacle: a building in a city meets a few cells.
const GRID_ITEMS_PER_OBSTACLE: u64 = 16;

/// Most entries of the obstacle lists for `n` obstacles.
fn grid_item_budget(n: usize) -> u64 {
    GRID_ITEMS_BASE + GRID_ITEMS_PER_OBSTACLE * n as u64
}

/// A query-ready view of a map's obstacles.
///
/// A point collides when it lies outside the flight area or within `clearance` of an
/// obstacle footprint (the footprint itself included: obstacles are closed sets).
#[derive(Clone, Debug)]
pub struct World {
    area: Rect,
    clearance: f64,
    /// The map's flight altitude.
    altitude: Option<f64>,
    /// Footprints of the obstacles that block the flight altitude (shared by grown worlds).
    rects: Arc<[Rect]>,
    /// For each entry of `rects`, its index in `map.obstacles`.
    source: Arc<[usize]>,
    /// The obstacle lists, built for a clearance of at least `clearance` (shared by the
    /// grown worlds whose clearance it covers).
    grid: Arc<ObstacleGrid>,
}

/// Obstacle indices per grid cell, in compressed rows.
#[derive(Clone, Debug)]
struct ObstacleGrid {
    cell: f64,
    nx: usize,
    ny: usize,
    /// `items[start[c]..start[c + 1]]` are the obstacles whose inflated box meets cell `c`.
    start: Vec<usize>,
    items: Vec<u32>,
    /// The clearance the lists were built for: they hold every obstacle within it of a cell.
    reach: f64,
}

impl World {
    /// Builds the world of a validated map.
    pub fn new(map: &Map) -> World {
        World::with_reach(map, map.clearance)
    }

    /// Builds the world of a validated map whose obstacle lists also serve the grown worlds
    /// ([`World::grown`]) of clearance up to `reach`, so that they are built once.
    pub fn with_reach(map: &Map, reach: f64) -> World {
        let altitude = map.altitude.unwrap_or(0.0);
        let (source, rects): (Vec<usize>, Vec<Rect>) = map
            .obstacles
            .iter()
            .enumerate()
            .filter(|(_, o)| o.height.is_none_or(|h| h >= altitude))
            .map(|(i, o)| (i, o.rect()))
            .unzip();
        let area = map.area();
        let grid = ObstacleGrid::new(area, &rects, reach.max(map.clearance));
        World {
            area,
            clearance: map.clearance,
            altitude: map.altitude,
            rects: rects.into(),
            source: source.into(),
            grid: Arc::new(grid),
        }
    }

    /// The same obstacles kept `clearance` away (the map's clearance replaced): the obstacle
    /// lists are shared when they were built for at least that clearance, else built anew.
    pub fn grown(&self, clearance: f64) -> World {
        let grid = if clearance <= self.grid.reach {
            Arc::clone(&self.grid)
        } else {
            Arc::new(ObstacleGrid::new(self.area, &self.rects, clearance))
        };
        World {
            clearance,
            rects: Arc::clone(&self.rects),
            source: Arc::clone(&self.source),
            grid,
            ..*self
        }
    }

    /// The widest clearance the obstacle lists serve without a rebuild ([`World::grown`]).
    pub fn reach(&self) -> f64 {
        self.grid.reach
    }

    /// `other` is this world or a copy of it (or of a grown world of the same clearance): the
    /// same obstacle list, area, clearance and altitude, so every query answers the same.
    pub fn same_as(&self, other: &World) -> bool {
        Arc::ptr_eq(&self.rects, &other.rects)
            && self.area == other.area
            && self.clearance.to_bits() == other.clearance.to_bits()
            && self.altitude == other.altitude
    }

    /// The flight area.
    pub fn area(&self) -> Rect {
        self.area
    }

    /// The clearance every obstacle is inflated by.
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// The map's flight altitude, metres (`None`: every obstacle blocks).
    pub fn altitude(&self) -> Option<f64> {
        self.altitude
    }

    /// Footprints of the obstacles that block the flight altitude.
    pub fn obstacles(&self) -> &[Rect] {
        &self.rects
    }

    /// The index in the map's `obstacles` of the world obstacle `i`.
    pub fn source_index(&self, i: usize) -> usize {
        self.source[i]
    }

    /// The point is inside the area and clear of every obstacle.
    pub fn point_free(&self, p: Point) -> bool {
        self.point_hit(p).is_none()
    }

    /// What a point hits: `Some(None)` outside the area, `Some(Some(i))` obstacle `i`.
    pub fn point_hit(&self, p: Point) -> Option<Option<usize>> {
        if !self.area.contains(p) {
            return Some(None);
        }
        let c = self.grid.cell_of(p);
        self.grid
            .cell_items(c)
            .iter()
            .map(|&i| i as usize)
            .find(|&i| self.rect_hits_point(i, p))
            .map(Some)
    }

    fn rect_hits_point(&self, i: usize, p: Point) -> bool {
        self.rects[i].within(p, self.clearance)
    }

    /// The closed segment stays inside the area and clear of every obstacle.
    pub fn segment_free(&self, a: Point, b: Point) -> bool {
        self.segment_hit(a, b).is_none()
    }

    /// What the closed segment hits, as [`World::point_hit`] tells it: `None` nothing,
    /// `Some(None)` the area's edge, `Some(Some(i))` obstacle `i` (an index into
    /// [`World::obstacles`]), the first found walking from `a`.
    pub fn segment_hit(&self, a: Point, b: Point) -> Option<Option<usize>> {
        if !(self.area.contains(a) && self.area.contains(b)) {
            return Some(None);
        }
        let mut hit = None;
        self.grid.walk_segment(a, b, |items| {
            hit = items
                .iter()
                .map(|&i| i as usize)
                .find(|&i| self.rect_hits_segment(i, a, b));
            hit.is_none()
        });
        hit.map(Some)
    }

    /// The first obstacle (an index into [`World::obstacles`]) the closed segment comes within
    /// the clearance of and for which `also` holds, walking from `a` (the area's edge is not
    /// asked): a 3D check asks whether the segment is also below the roof there, and a
    /// survey of every obstacle near it answers `false` each time.
    pub fn segment_hit_where(
        &self,
        a: Point,
        b: Point,
        mut also: impl FnMut(usize) -> bool,
    ) -> Option<usize> {
        let mut hit = None;
        self.grid.walk_segment(a, b, |items| {
            hit = items
                .iter()
                .map(|&i| i as usize)
                .find(|&i| self.rect_hits_segment(i, a, b) && also(i));
            hit.is_none()
        });
        hit
    }

    /// The closed segment comes within the clearance of obstacle `i` (an index into
    /// [`World::obstacles`]).
    pub fn rect_hits_segment(&self, i: usize, a: Point, b: Point) -> bool {
        let r = self.rects[i];
        let c = self.clearance;
        // The segment's box farther than the clearance from the rectangle along an axis: clear
        // (most of the candidates of the cells a segment crosses).
        if a.x.min(b.x) > r.x1 + c
            || a.x.max(b.x) < r.x0 - c
            || a.y.min(b.y) > r.y1 + c
            || a.y.max(b.y) < r.y0 - c
        {
            return false;
        }
        if c == 0.0 {
            r.intersects_segment(a, b)
        } else {
            r.segment_within(a, b, c)
        }
    }

    /// The convex polygon (vertices in order) lies inside the area and clear of every obstacle.
    pub fn convex_polygon_free(&self, poly: &[Point]) -> bool {
        let Some(bounds) = Rect::bounding(poly) else {
            return true;
        };
        if !poly.iter().all(|&p| self.area.contains(p)) {
            return false;
        }
        self.candidates_near(bounds, |i| !self.rect_hits_convex_polygon(i, poly))
    }

    fn rect_hits_convex_polygon(&self, i: usize, poly: &[Point]) -> bool {
        let r = self.rects[i];
        let c = self.clearance;
        if poly.iter().any(|&p| r.distance_to_point(p) <= c) {
            return true;
        }
        if convex_polygon_contains(poly, r.center()) {
            return true;
        }
        let n = poly.len();
        (0..n).any(|e| {
            let (a, b) = (poly[e], poly[(e + 1) % n]);
            if c == 0.0 {
                r.intersects_segment(a, b)
            } else {
                r.distance_to_segment(a, b) <= c
            }
        })
    }

    /// The distance from `bounds` to the nearest obstacle is more than the clearance,
    /// as far as can be told from boxes: `false` means "maybe not".
    pub fn box_clear(&self, bounds: Rect) -> bool {
        self.candidates_near(bounds, |i| {
            self.rects[i].distance_to_rect(bounds) > self.clearance
        })
    }

    /// The least distance from `bounds` to an obstacle footprint that blocks the flight
    /// altitude, by `distance(footprint, least so far)` (a lower bound of the true one, as
    /// the caller needs; it may answer any value at least the least so far when it can tell
    /// the footprint is no nearer, and skip the rest of its work), among the footprints
    /// within `cap` of `bounds`; `cap` itself (or more) when none is. Only the grid cells
    /// within `cap` are visited: the caller grows `cap` when it needs more.
    pub fn least_distance_near(
        &self,
        bounds: Rect,
        cap: f64,
        mut distance: impl FnMut(Rect, f64) -> f64,
    ) -> f64 {
        let mut best = cap;
        let near = bounds.inflate(cap);
        // A footprint within `cap` of `bounds` meets `near`, so the cells meeting `near` list it.
        self.candidates_near(near, |i| {
            best = best.min(distance(self.rects[i], best));
            true
        });
        best
    }

    /// Calls `keep_going(i)` for every obstacle whose grid cells meet `bounds`; stops and
    /// returns `false` at the first `false`.
    fn candidates_near(&self, bounds: Rect, mut keep_going: impl FnMut(usize) -> bool) -> bool {
        let (cx0, cy0) = self.grid.cell_xy(Point::new(bounds.x0, bounds.y0));
        let (cx1, cy1) = self.grid.cell_xy(Point::new(bounds.x1, bounds.y1));
        for cy in cy0..=cy1 {
            for cx in cx0..=cx1 {
                if !self
                    .grid
                    .cell_items(cy * self.grid.nx + cx)
                    .iter()
                    .all(|&i| keep_going(i as usize))
                {
                    return false;
                }
            }
        }
        true
    }
}

/// The convex polygon (either orientation) holds `p`, boundary included.
pub fn convex_polygon_contains(poly: &[Point], p: Point) -> bool {
    let n = poly.len();
    if n < 3 {
        return false;
    }
    let (mut pos, mut neg) = (false, false);
    for e in 0..n {
        let c = (poly[(e + 1) % n] - poly[e]).cross(p - poly[e]);
        pos |= c > 0.0;
        neg |= c < 0.0;
    }
    !(pos && neg)
}

impl ObstacleGrid {
    /// A grid as fine as the obstacles are dense ([`GRID_CELLS_PER_SQRT_OBSTACLE`], within
    /// [`GRID_CELLS_MIN`] and [`GRID_CELLS_LONG_SIDE`]) while its lists stay within
    /// [`grid_item_budget`]: obstacles that each cover much of the area (many thousands
    /// over one spot) make it coarser, so memory grows with the obstacle count, not with
    /// obstacles times cells.
    fn new(area: Rect, rects: &[Rect], clearance: f64) -> Self {
        let budget = grid_item_budget(rects.len());
        let mut cells_long_side = (GRID_CELLS_PER_SQRT_OBSTACLE * (rects.len() as f64).sqrt())
            .round()
            .clamp(GRID_CELLS_MIN, GRID_CELLS_LONG_SIDE);
        loop {
            let grid = ObstacleGrid::empty(area, cells_long_side);
            let ranges: Vec<_> = rects
                .iter()
                .map(|r| grid.cell_range(r.inflate(clearance)))
                .collect();
            let total: u64 = ranges
                .iter()
                .map(|&(x0, y0, x1, y1)| ((x1 - x0 + 1) * (y1 - y0 + 1)) as u64)
                .sum();
            if total <= budget || cells_long_side <= 1.0 {
                return ObstacleGrid {
                    reach: clearance,
                    ..grid.filled(&ranges, total as usize)
                };
            }
            cells_long_side = (cells_long_side / 2.0).floor();
        }
    }

    fn empty(area: Rect, cells_long_side: f64) -> Self {
        let cell = (area.width().max(area.height()) / cells_long_side).max(f64::MIN_POSITIVE);
        let nx = ((area.width() / cell).ceil() as usize).clamp(1, cells_long_side as usize);
        let ny = ((area.height() / cell).ceil() as usize).clamp(1, cells_long_side as usize);
        ObstacleGrid {
            cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            items: Vec::new(),
            reach: 0.0,
        }
    }

    /// Two passes (count, then fill) give compact rows without per-cell allocations.
    fn filled(mut self, ranges: &[(usize, usize, usize, usize)], total: usize) -> Self {
        let nx = self.nx;
        // Half-open ranges: `a..=b` loops compile to slower code.
        for &(x0, y0, x1, y1) in ranges {
            for cy in y0..y1 + 1 {
                for cx in x0..x1 + 1 {
                    self.start[cy * nx + cx + 1] += 1;
                }
            }
        }
        for c in 0..nx * self.ny {
            self.start[c + 1] += self.start[c];
        }
        let mut fill = self.start.clone();
        self.items = vec![0; total];
        for (i, &(x0, y0, x1, y1)) in ranges.iter().enumerate() {
            for cy in y0..y1 + 1 {
                for cx in x0..x1 + 1 {
                    let c = cy * nx + cx;
                    self.items[fill[c]] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        self
    }

    fn cell_xy(&self, p: Point) -> (usize, usize) {
        // `floor` then clamp, without the libm call: a cast truncates, which is the floor of
        // a non-negative value and saturates (NaN and negatives give 0).
        let cx = ((p.x / self.cell) as usize).min(self.nx - 1);
        let cy = ((p.y / self.cell) as usize).min(self.ny - 1);
        (cx, cy)
    }

    fn cell_of(&self, p: Point) -> usize {
        let (cx, cy) = self.cell_xy(p);
        cy * self.nx + cx
    }

    fn cell_range(&self, r: Rect) -> (usize, usize, usize, usize) {
        let (x0, y0) = self.cell_xy(Point::new(r.x0, r.y0));
        let (x1, y1) = self.cell_xy(Point::new(r.x1, r.y1));
        (x0, y0, x1, y1)
    }

    fn cell_items(&self, c: usize) -> &[u32] {
        &self.items[self.start[c]..self.start[c + 1]]
    }

    /// Visits the obstacle lists of every cell the segment passes through (Amanatides–Woo),
    /// until `visit` returns `false`.
    fn walk_segment(&self, a: Point, b: Point, mut visit: impl FnMut(&[u32]) -> bool) {
        let (mut cx, mut cy) = self.cell_xy(a);
        let (ex, ey) = self.cell_xy(b);
        let d = b - a;
        let step_x: isize = if d.x > 0.0 { 1 } else { -1 };
        let step_y: isize = if d.y > 0.0 { 1 } else { -1 };
        let next_boundary =
            |c: usize, step: isize| (c as f64 + if step > 0 { 1.0 } else { 0.0 }) * self.cell;
        let mut t_max_x = if d.x != 0.0 {
            (next_boundary(cx, step_x) - a.x) / d.x
        } else {
            f64::INFINITY
        };
        let mut t_max_y = if d.y != 0.0 {
            (next_boundary(cy, step_y) - a.y) / d.y
        } else {
            f64::INFINITY
        };
        let t_delta_x = if d.x != 0.0 {
            self.cell / d.x.abs()
        } else {
            f64::INFINITY
        };
        let t_delta_y = if d.y != 0.0 {
            self.cell / d.y.abs()
        } else {
            f64::INFINITY
        };
        let max_steps = self.nx + self.ny + 2;
        for _ in 0..max_steps {
            if !visit(self.cell_items(cy * self.nx + cx)) {
                return;
            }
            if cx == ex && cy == ey {
                return;
            }
            // A corner crossing steps in x first; the missed diagonal cell is visited when it
            // holds the segment, because the y step then follows at the same t.
            if t_max_x <= t_max_y {
                let nx = cx as isize + step_x;
                if nx < 0 || nx >= self.nx as isize {
                    return;
                }
                cx = nx as usize;
                t_max_x += t_delta_x;
            } else {
                let ny = cy as isize + step_y;
                if ny < 0 || ny >= self.ny as isize {
                    return;
                }
                cy = ny as usize;
                t_max_y += t_delta_y;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::Obstacle;

    fn world(clearance: f64) -> World {
        let mut m = Map::new(100.0, 80.0, Point::new(1.0, 1.0), Point::new(99.0, 79.0));
        m.clearance = clearance;
        m.obstacles.push(Obstacle::new(40.0, 30.0, 20.0, 10.0));
        let mut low = Obstacle::new(10.0, 50.0, 10.0, 10.0);
        low.height = Some(5.0);
        m.obstacles.push(low);
        m.altitude = Some(10.0);
        World::new(&m)
    }

    /// Issue 10 item 1: 262,145 obstacles over the whole area overflowed a `u32` count
    /// (index out of bounds) and 30,000 took 2 GB; the grid now coarsens instead.
    #[test]
    fn many_obstacles_over_the_whole_area_build_a_small_grid() {
        let mut m = Map::new(
            1000.0,
            1000.0,
            Point::new(1.0, 1.0),
            Point::new(999.0, 999.0),
        );
        m.obstacles = vec![Obstacle::new(0.0, 0.0, 1000.0, 1000.0); 262_145];
        let w = World::new(&m);
        assert!(w.grid.items.len() as u64 <= grid_item_budget(262_145));
        assert!(!w.point_free(Point::new(500.0, 500.0)));
        assert!(!w.segment_free(Point::new(1.0, 1.0), Point::new(2.0, 2.0)));
        // Small obstacles get a grid as fine as they are dense: one obstacle the coarsest,
        // 10,000 small ones 200 cells a side.
        let w = world(0.0);
        assert_eq!((w.grid.nx, w.grid.ny), (16, 13));
        m.obstacles = (0..10_000)
            .map(|k| Obstacle::new((k % 100) as f64 * 10.0, (k / 100) as f64 * 10.0, 2.0, 2.0))
            .collect();
        assert_eq!(World::new(&m).grid.nx, 200);
    }

    #[test]
    fn obstacles_lower_than_the_altitude_are_flown_over() {
        let w = world(0.0);
        assert_eq!(w.obstacles().len(), 1);
        assert!(w.point_free(Point::new(15.0, 55.0)));
        assert!(!w.point_free(Point::new(50.0, 35.0)));
    }

    #[test]
    fn edges_and_corners_collide_and_outside_the_area_collides() {
        let w = world(0.0);
        assert!(!w.point_free(Point::new(40.0, 30.0)));
        assert!(!w.point_free(Point::new(60.0, 35.0)));
        assert!(w.point_free(Point::new(60.0 + 1e-9, 35.0)));
        assert_eq!(w.point_hit(Point::new(-1.0, 5.0)), Some(None));
        assert_eq!(w.point_hit(Point::new(50.0, 35.0)), Some(Some(0)));
    }

    #[test]
    fn clearance_rounds_the_corners() {
        let w = world(2.0);
        assert!(!w.point_free(Point::new(38.5, 35.0)));
        // 1.5 m out on both axes from a corner is 2.12 m away: free.
        assert!(w.point_free(Point::new(38.5, 28.5)));
        assert!(!w.point_free(Point::new(38.7, 28.7)));
    }

    /// Coordinates in `[0, 100)` from a xorshift stream.
    fn coordinates(seed: u64) -> impl FnMut() -> f64 {
        let mut rng = seed;
        move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng % 10_000) as f64 / 100.0
        }
    }

    #[test]
    fn segments_against_brute_force() {
        let w = world(1.0);
        let mut next = coordinates(12345);
        for _ in 0..5000 {
            let a = Point::new(next(), next() * 0.8);
            let b = Point::new(next(), next() * 0.8);
            let brute = w
                .obstacles()
                .iter()
                .all(|r| r.distance_to_segment(a, b) > 1.0);
            assert_eq!(w.segment_free(a, b), brute, "{a:?} {b:?}");
        }
    }

    /// A grown world answers as a world built at its clearance, whether it shares the
    /// obstacle lists (built for a wider reach) or builds its own.
    #[test]
    fn grown_worlds_answer_as_built_ones() {
        let mut m = Map::new(100.0, 80.0, Point::new(1.0, 1.0), Point::new(99.0, 79.0));
        for k in 0..30 {
            let f = k as f64;
            m.obstacles.push(Obstacle::new(
                (f * 37.0) % 90.0,
                (f * 23.0) % 70.0,
                1.0 + f % 7.0,
                1.0 + (f * 3.0) % 5.0,
            ));
        }
        let base = World::with_reach(&m, 2.5);
        let mut next = coordinates(99);
        for clearance in [0.0, 0.05, 1.0, 2.5, 4.0] {
            let grown = base.grown(clearance);
            let built = World::new(&Map {
                clearance,
                ..m.clone()
            });
            assert_eq!(Arc::ptr_eq(&grown.grid, &base.grid), clearance <= 2.5);
            for _ in 0..2000 {
                let a = Point::new(next(), next() * 0.8);
                let b = Point::new(next(), next() * 0.8);
                assert_eq!(
                    grown.point_free(a),
                    built.point_free(a),
                    "{clearance} {a:?}"
                );
                assert_eq!(
                    grown.segment_free(a, b),
                    built.segment_free(a, b),
                    "{clearance} {a:?} {b:?}"
                );
            }
        }
    }

    #[test]
    fn triangle_around_an_obstacle_collides() {
        let w = world(0.0);
        let big = [
            Point::new(20.0, 20.0),
            Point::new(90.0, 20.0),
            Point::new(50.0, 70.0),
        ];
        assert!(!w.convex_polygon_free(&big));
        let small = [
            Point::new(1.0, 1.0),
            Point::new(5.0, 1.0),
            Point::new(3.0, 4.0),
        ];
        assert!(w.convex_polygon_free(&small));
        // An edge that clips the obstacle's corner.
        let clip = [
            Point::new(30.0, 35.0),
            Point::new(45.0, 32.0),
            Point::new(30.0, 20.0),
        ];
        assert!(!w.convex_polygon_free(&clip));
    }
}
