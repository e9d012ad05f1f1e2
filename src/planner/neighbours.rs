//! Nearest-neighbour queries over the sampled positions, through a bucket grid, so that the
//! selection of Step 5 costs about `L log L`, not `L^2`.

use crate::geometry::point::Point;
use crate::geometry::rect::Rect;

/// Average number of points per bucket the grid aims for.
const POINTS_PER_BUCKET: f64 = 2.0;

/// Most buckets along one side, so that a huge sparse area stays small in memory.
const MAX_BUCKETS_PER_SIDE: usize = 2048;

/// A fixed set of points in buckets of a uniform grid; the first `loose` of them (a roadmap's
/// start and goal) are outside the buckets, and every query looks at them one by one.
#[derive(Clone, Debug)]
pub struct PointGrid {
    points: Vec<Point>,
    loose: usize,
    x0: f64,
    y0: f64,
    cell: f64,
    /// `1 / cell`: a bucket index is a product, not a quotient.
    inv_cell: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl PointGrid {
    /// Buckets `points` (which should lie in `bounds`).
    pub fn new(points: Vec<Point>, bounds: Rect) -> Self {
        Self::with_loose(points, bounds, 0)
    }

    /// Buckets `points[loose..]`; the first `loose` points stay out of the buckets.
    pub fn with_loose(points: Vec<Point>, bounds: Rect, loose: usize) -> Self {
        let n = points.len();
        Self::sized_for(points, bounds, loose, n)
    }

    /// [`PointGrid::with_loose`] with buckets sized for `n` points (so that points can be
    /// joined to them later, [`PointGrid::joined`]). Answers do not depend on the bucket size.
    pub fn sized_for(points: Vec<Point>, bounds: Rect, loose: usize, n: usize) -> Self {
        let loose = loose.min(points.len());
        let n = n.max(1) as f64;
        let extent = bounds.width().max(bounds.height()).max(1e-9);
        let cell = ((bounds.area().max(1e-18) * POINTS_PER_BUCKET / n).sqrt())
            .max(extent / MAX_BUCKETS_PER_SIDE as f64)
            .max(1e-9);
        let nx = ((bounds.width() / cell).ceil() as usize).clamp(1, MAX_BUCKETS_PER_SIDE);
        let ny = ((bounds.height() / cell).ceil() as usize).clamp(1, MAX_BUCKETS_PER_SIDE);
        let mut grid = PointGrid {
            points,
            loose,
            x0: bounds.x0,
            y0: bounds.y0,
            cell,
            inv_cell: 1.0 / cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            items: Vec::new(),
        };
        // A counting sort: each bucket's count, then its end (a running sum), then the points
        // placed from the last, each bucket's end moving down to its start; a bucket's points
        // stay in index order.
        let cells: Vec<u32> = grid.points[loose..]
            .iter()
            .map(|&p| grid.cell_index(p) as u32)
            .collect();
        for &c in &cells {
            grid.start[c as usize] += 1;
        }
        for c in 1..nx * ny {
            grid.start[c] += grid.start[c - 1];
        }
        grid.start[nx * ny] = cells.len() as u32;
        grid.items = vec![0; cells.len()];
        for (i, &c) in cells.iter().enumerate().rev() {
            let end = &mut grid.start[c as usize];
            *end -= 1;
            grid.items[*end as usize] = (loose + i) as u32;
        }
        grid
    }

    /// `front` then the points of `back` (which has no loose points), in `back`'s buckets:
    /// what [`PointGrid::with_loose`] of them all would answer (each bucket in index order,
    /// `front`'s points first), without bucketing `back`'s points again.
    pub fn joined(front: Vec<Point>, loose: usize, back: &PointGrid) -> PointGrid {
        debug_assert_eq!(back.loose, 0, "joined onto loose points");
        let f = front.len();
        let loose = loose.min(f);
        let buckets = back.nx * back.ny;
        let mut grid = PointGrid {
            points: front,
            loose,
            start: Vec::with_capacity(buckets + 1),
            items: Vec::with_capacity(f - loose + back.items.len()),
            ..*back
        };
        grid.points.extend_from_slice(&back.points);
        // `front`'s bucketed points by bucket, then index: between two buckets that hold some,
        // `back`'s buckets are copied as one block, their starts moved up by the points of
        // `front` placed before them and their points' indices by `front`'s length.
        let mut placed: Vec<u64> = (loose..f)
            .map(|i| (grid.cell_index(grid.points[i]) as u64) << 32 | i as u64)
            .collect();
        placed.sort_unstable();
        let (shift, mut added, mut from) = (f as u32, 0u32, 0usize);
        let mut rest = &placed[..];
        while let Some(&first) = rest.first() {
            let c = (first >> 32) as usize;
            let here = rest
                .iter()
                .take_while(|&&e| (e >> 32) as usize == c)
                .count();
            grid.start
                .extend(back.start[from..=c].iter().map(|&s| s + added));
            let (b0, b1) = (back.start[c] as usize, back.start[c + 1] as usize);
            let before = &back.items[back.start[from] as usize..b0];
            grid.items.extend(before.iter().map(|&i| i + shift));
            grid.items.extend(rest[..here].iter().map(|&e| e as u32));
            grid.items
                .extend(back.items[b0..b1].iter().map(|&i| i + shift));
            added += here as u32;
            rest = &rest[here..];
            from = c + 1;
        }
        grid.start
            .extend(back.start[from..].iter().map(|&s| s + added));
        let tail = &back.items[back.start[from] as usize..];
        grid.items.extend(tail.iter().map(|&i| i + shift));
        grid
    }

    /// The points, in the order given.
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    fn cell_xy(&self, p: Point) -> (isize, isize) {
        // `floor` then clamp, without the libm call: the cast truncates (the floor of a
        // non-negative value) and saturates (NaN and negatives give 0).
        let cx = (((p.x - self.x0) * self.inv_cell) as usize).min(self.nx - 1) as isize;
        let cy = (((p.y - self.y0) * self.inv_cell) as usize).min(self.ny - 1) as isize;
        (cx, cy)
    }

    fn cell_index(&self, p: Point) -> usize {
        let (cx, cy) = self.cell_xy(p);
        cy as usize * self.nx + cx as usize
    }

    /// The `k` nearest points to `q` among those `accept` lets through, nearest first, as
    /// `(squared distance, index)`. Ties are broken by index, so results are deterministic.
    /// `accept` is asked only of points near enough to join the answer.
    pub fn k_nearest(
        &self,
        q: Point,
        k: usize,
        accept: impl FnMut(usize) -> bool,
        out: &mut Vec<(f64, usize)>,
    ) {
        let all = vec![true; self.loose];
        self.k_nearest_in(&self.items, &self.start[1..], &all, q, k, accept, out);
    }

    /// [`PointGrid::k_nearest`] over the loose points `i` where `loose_live[i]` and the buckets
    /// `items[start[c]..end[c]]`.
    #[allow(clippy::too_many_arguments)]
    fn k_nearest_in(
        &self,
        items: &[u32],
        end: &[u32],
        loose_live: &[bool],
        q: Point,
        k: usize,
        mut accept: impl FnMut(usize) -> bool,
        out: &mut Vec<(f64, usize)>,
    ) {
        out.clear();
        if k == 0 {
            return;
        }
        // `accept` is asked only of a point that would join the answer: one farther than a
        // full answer's last cannot, whether accepted or not.
        let mut offer = |out: &mut Vec<(f64, usize)>, i: usize| {
            let item = (q.distance_squared(self.points[i]), i);
            if (out.len() < k || nearer(&item, &out[k - 1])) && accept(i) {
                insert_bounded(out, k, item);
            }
        };
        for (i, _) in loose_live.iter().enumerate().filter(|e| *e.1) {
            offer(out, i);
        }
        let (qx, qy) = self.cell_xy(q);
        let max_ring = self.nx.max(self.ny) as isize;
        for ring in 0..=max_ring {
            self.visit_ring(qx, qy, ring, |c| {
                for &i in &items[self.start[c] as usize..end[c] as usize] {
                    offer(out, i as usize);
                }
            });
            // Points in later rings are at least `ring * cell` away.
            let reach = ring as f64 * self.cell;
            if out.len() == k && out[k - 1].0 <= reach * reach {
                break;
            }
        }
    }

    /// A copy of the buckets that points can be taken out of ([`LiveSet::remove`]), so that a
    /// search's neighbour queries no longer walk over the points it is done with.
    pub fn live(&self) -> LiveSet<'_> {
        LiveSet {
            grid: self,
            items: self.items.clone(),
            end: self.start[1..].to_vec(),
            loose: vec![true; self.loose],
        }
    }

    /// Every point within distance `r` of `q` (eq. (1)'s `N_x`), as indices in increasing
    /// order, so the result does not depend on the bucket layout.
    pub fn within(&self, q: Point, r: f64, out: &mut Vec<usize>) {
        out.clear();
        out.extend((0..self.loose).filter(|&i| q.distance_squared(self.points[i]) <= r * r));
        let (qx, qy) = self.cell_xy(q);
        let rings = ((r / self.cell).ceil() as isize + 1).min(self.nx.max(self.ny) as isize);
        for ring in 0..=rings {
            self.visit_ring(qx, qy, ring, |c| {
                for &i in &self.items[self.start[c] as usize..self.start[c + 1] as usize] {
                    if q.distance_squared(self.points[i as usize]) <= r * r {
                        out.push(i as usize);
                    }
                }
            });
        }
        out.sort_unstable();
    }

    /// The nearest accepted point to `q`.
    pub fn nearest(&self, q: Point, accept: impl FnMut(usize) -> bool) -> Option<(f64, usize)> {
        let mut out = Vec::with_capacity(1);
        self.k_nearest(q, 1, accept, &mut out);
        out.first().copied()
    }

    /// Calls `f` with each bucket (cell index) of the square ring `ring` cells from `(qx, qy)`.
    fn visit_ring(&self, qx: isize, qy: isize, ring: isize, mut f: impl FnMut(usize)) {
        let mut cell = |cx: isize, cy: isize| {
            if cx >= 0 && cy >= 0 && (cx as usize) < self.nx && (cy as usize) < self.ny {
                f(cy as usize * self.nx + cx as usize);
            }
        };
        if ring == 0 {
            cell(qx, qy);
            return;
        }
        for cx in qx - ring..=qx + ring {
            cell(cx, qy - ring);
            cell(cx, qy + ring);
        }
        for cy in qy - ring + 1..qy + ring {
            cell(qx - ring, cy);
            cell(qx + ring, cy);
        }
    }
}

/// The points of a [`PointGrid`] that are still in play: each bucket's live points first, a
/// removed one swapped past its bucket's end.
pub struct LiveSet<'a> {
    grid: &'a PointGrid,
    items: Vec<u32>,
    /// Per bucket, the end of its live points in `items`.
    end: Vec<u32>,
    /// Per loose point, whether it is live.
    loose: Vec<bool>,
}

impl LiveSet<'_> {
    /// Takes point `i` out of later queries (once; removing it again changes nothing). A
    /// bucket holds a few points: `i` is found by a scan of its live ones.
    pub fn remove(&mut self, i: usize) {
        if i < self.loose.len() {
            self.loose[i] = false;
            return;
        }
        let c = self.grid.cell_index(self.grid.points[i]);
        let (from, end) = (self.grid.start[c] as usize, self.end[c] as usize);
        if let Some(at) = self.items[from..end].iter().position(|&j| j as usize == i) {
            self.items.swap(from + at, end - 1);
            self.end[c] -= 1;
        }
    }

    /// [`PointGrid::k_nearest`] among the points not removed (every one accepted).
    pub fn k_nearest(&self, q: Point, k: usize, out: &mut Vec<(f64, usize)>) {
        self.grid
            .k_nearest_in(&self.items, &self.end, &self.loose, q, k, |_| true, out);
    }
}

/// `a` comes before `b` in a nearest-first answer: nearer, or as near with a lower index.
fn nearer(a: &(f64, usize), b: &(f64, usize)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// Puts `item` into the nearest-first answer `out` of at most `k` (`k >= 1`), dropping the
/// farthest past `k`: an insertion from the far end, where most new items land (the rings are
/// walked outward).
fn insert_bounded(out: &mut Vec<(f64, usize)>, k: usize, item: (f64, usize)) {
    if out.len() >= k {
        if !nearer(&item, &out[k - 1]) {
            return;
        }
        out.truncate(k - 1);
    }
    let mut i = out.len();
    out.push(item);
    while i > 0 && nearer(&item, &out[i - 1]) {
        out[i] = out[i - 1];
        i -= 1;
    }
    out[i] = item;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cloud(n: usize) -> Vec<Point> {
        let mut s = 99u64;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let x = (s >> 33) as f64 / (1u64 << 31) as f64 * 200.0;
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let y = (s >> 33) as f64 / (1u64 << 31) as f64 * 150.0;
                Point::new(x, y)
            })
            .collect()
    }

    #[test]
    fn k_nearest_matches_brute_force() {
        let pts = cloud(3000);
        let grid = PointGrid::new(pts.clone(), Rect::from_origin_size(0.0, 0.0, 200.0, 150.0));
        let mut out = Vec::new();
        for q in cloud(50) {
            grid.k_nearest(q, 7, |i| i % 3 != 0, &mut out);
            let mut brute: Vec<(f64, usize)> = pts
                .iter()
                .enumerate()
                .filter(|(i, _)| i % 3 != 0)
                .map(|(i, p)| (q.distance_squared(*p), i))
                .collect();
            brute.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            assert_eq!(out, brute[..7].to_vec());
        }
    }

    #[test]
    fn a_live_set_answers_as_the_grid_without_its_removed_points() {
        let pts = cloud(3000);
        let grid = PointGrid::new(pts.clone(), Rect::from_origin_size(0.0, 0.0, 200.0, 150.0));
        let mut live = grid.live();
        let mut removed = vec![false; pts.len()];
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for (round, q) in cloud(60).into_iter().enumerate() {
            // Take out the answer of each query (as a search closes the nodes it reaches),
            // some twice, and a stride of others.
            grid.k_nearest(q, 9, |i| !removed[i], &mut a);
            live.k_nearest(q, 9, &mut b);
            assert_eq!(a, b, "round {round}");
            for &(_, i) in a.iter().take(5) {
                live.remove(i);
                live.remove(i);
                removed[i] = true;
            }
            for i in (round..pts.len()).step_by(97) {
                live.remove(i);
                removed[i] = true;
            }
        }
    }

    #[test]
    fn points_joined_to_kept_buckets_answer_as_a_grid_built_with_them() {
        // A plan's start, goal and positions joined to a margin's kept corners.
        let bounds = Rect::from_origin_size(0.0, 0.0, 200.0, 150.0);
        let corners = cloud(1500);
        let back = PointGrid::sized_for(corners.clone(), bounds, 0, 1800);
        let (mut a, mut b, mut c, mut d) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (round, q) in cloud(40).into_iter().enumerate() {
            // Ends and positions of their own, some on top of a corner (a tie broken by index).
            let mut front = vec![
                Point::new(q.y, q.x * 0.7),
                q.lerp(Point::new(100.0, 75.0), 0.9),
            ];
            front.extend(cloud(round * 7).iter().map(|p| Point::new(p.y, p.x * 0.75)));
            front.push(corners[round * 31]);
            let mut all = front.clone();
            all.extend_from_slice(&corners);
            let joined = PointGrid::joined(front.clone(), 2, &back);
            let built = PointGrid::with_loose(all.clone(), bounds, 2);
            assert_eq!(joined.points(), built.points());
            joined.k_nearest(q, 6, |i| i % 5 != 1, &mut a);
            built.k_nearest(q, 6, |i| i % 5 != 1, &mut b);
            assert_eq!(a, b, "round {round}");
            let on_corner = front.len() - 1;
            joined.k_nearest(all[on_corner], 2, |_| true, &mut a);
            assert_eq!(a[0], (0.0, on_corner), "the lower index first");
            joined.within(q, 20.0, &mut c);
            built.within(q, 20.0, &mut d);
            assert_eq!(c, d, "round {round}");
            let mut live = joined.live();
            let mut built_live = built.live();
            for i in [0, 7, 1, round + 2, front.len() + round] {
                live.remove(i);
                built_live.remove(i);
            }
            live.k_nearest(front[1], 4, &mut a);
            built_live.k_nearest(front[1], 4, &mut b);
            assert_eq!(a, b, "round {round}, live");
        }
    }

    #[test]
    fn within_matches_brute_force() {
        let pts = cloud(2000);
        let grid = PointGrid::new(pts.clone(), Rect::from_origin_size(0.0, 0.0, 200.0, 150.0));
        let mut out = Vec::new();
        for (q, r) in cloud(40)
            .into_iter()
            .zip([0.5, 3.0, 11.0, 40.0].into_iter().cycle())
        {
            grid.within(q, r, &mut out);
            let brute: Vec<usize> = (0..pts.len())
                .filter(|&i| q.distance(pts[i]) <= r)
                .collect();
            assert_eq!(out, brute, "q {q:?}, r {r}");
        }
    }

    #[test]
    fn nearest_from_outside_the_bounds_and_with_nothing_accepted() {
        let pts = vec![Point::new(1.0, 1.0), Point::new(9.0, 9.0)];
        let grid = PointGrid::new(pts, Rect::from_origin_size(0.0, 0.0, 10.0, 10.0));
        assert_eq!(
            grid.nearest(Point::new(50.0, 50.0), |_| true).map(|e| e.1),
            Some(1)
        );
        assert_eq!(grid.nearest(Point::new(5.0, 5.0), |_| false), None);
    }
}
