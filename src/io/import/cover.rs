//! Occupancy grids and their cover by few rectangles: the bridge from cells and polygons to
//! the planner's rectangle obstacles.

use crate::geometry::point::Point;
use crate::geometry::rect::Rect;

/// Fraction of a cell an edge must reach into it to block it (merely touching does not).
const TOUCH_TOLERANCE: f64 = 1e-9;

/// A grid of blocked/free cells, row 0 at the south, column 0 at the west.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Grid {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `cells[row * width + col]` is `true` when blocked.
    pub cells: Vec<bool>,
}

/// A rectangle of whole cells: columns `x..x + w`, rows `y..y + h`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellRect {
    /// First column.
    pub x: usize,
    /// First row (south).
    pub y: usize,
    /// Columns.
    pub w: usize,
    /// Rows.
    pub h: usize,
}

impl Grid {
    /// An all-free grid.
    pub fn new(width: usize, height: usize) -> Self {
        Grid {
            width,
            height,
            cells: vec![false; width * height],
        }
    }

    /// The cell is blocked (cells outside the grid are free).
    pub fn blocked(&self, col: usize, row: usize) -> bool {
        col < self.width && row < self.height && self.cells[row * self.width + col]
    }

    /// Marks a cell blocked or free.
    pub fn set(&mut self, col: usize, row: usize, blocked: bool) {
        self.cells[row * self.width + col] = blocked;
    }

    /// How many cells are blocked.
    pub fn blocked_count(&self) -> usize {
        self.cells.iter().filter(|&&b| b).count()
    }

    /// Disjoint rectangles covering exactly the blocked cells, greedily.
    ///
    /// Cells are scanned row by row; at the first blocked cell not yet covered, the rectangle
    /// of largest area growing east and north from it over blocked, uncovered cells is taken.
    /// The same is done column by column, and the shorter list wins (strips along a rotated
    /// building's long side are fewer). Not the minimum partition (NP-hard with holes), but
    /// few rectangles on city grids.
    pub fn merge_rectangles(&self) -> Vec<CellRect> {
        let by_rows = self.merge_scanning_rows();
        let by_columns: Vec<CellRect> = self
            .transposed()
            .merge_scanning_rows()
            .into_iter()
            .map(|r| CellRect {
                x: r.y,
                y: r.x,
                w: r.h,
                h: r.w,
            })
            .collect();
        if by_columns.len() < by_rows.len() {
            by_columns
        } else {
            by_rows
        }
    }

    /// The grid mirrored about its diagonal (columns become rows).
    fn transposed(&self) -> Grid {
        let mut t = Grid::new(self.height, self.width);
        for row in 0..self.height {
            for col in 0..self.width {
                t.cells[col * self.height + row] = self.cells[row * self.width + col];
            }
        }
        t
    }

    fn merge_scanning_rows(&self) -> Vec<CellRect> {
        let mut covered = vec![false; self.cells.len()];
        let mut out = Vec::new();
        for row in 0..self.height {
            for col in 0..self.width {
                let i = row * self.width + col;
                if self.cells[i] && !covered[i] {
                    let r = self.largest_rect_from(col, row, &covered);
                    for rr in r.y..r.y + r.h {
                        covered[rr * self.width + r.x..rr * self.width + r.x + r.w].fill(true);
                    }
                    out.push(r);
                }
            }
        }
        out
    }

    /// The largest rectangle with south-west cell `(col, row)` over blocked, uncovered cells.
    fn largest_rect_from(&self, col: usize, row: usize, covered: &[bool]) -> CellRect {
        let open =
            |c: usize, r: usize| self.cells[r * self.width + c] && !covered[r * self.width + c];
        let mut best = CellRect {
            x: col,
            y: row,
            w: 1,
            h: 1,
        };
        let mut max_h = usize::MAX;
        for c in col..self.width {
            if !open(c, row) {
                break;
            }
            let run = (row..self.height)
                .take_while(|&r| r - row < max_h && open(c, r))
                .count();
            max_h = max_h.min(run);
            let w = c - col + 1;
            if w * max_h > best.w * best.h {
                best = CellRect {
                    x: col,
                    y: row,
                    w,
                    h: max_h,
                };
            }
        }
        best
    }
}

/// The cells of a `cell`-sized grid with south-west corner `corner` that a polygon touches.
///
/// `rings` are closed or open rings (outer boundary and holes, even-odd rule). A cell is
/// blocked when its centre is inside or any edge passes through it, so the cover holds the
/// whole polygon: conservative, as an obstacle must be.
pub fn rasterize_polygon(
    rings: &[Vec<Point>],
    corner: Point,
    cell: f64,
    width: usize,
    height: usize,
) -> Grid {
    let mut grid = Grid::new(width, height);
    for row in 0..height {
        let y = corner.y + (row as f64 + 0.5) * cell;
        let mut xs = scanline_crossings(rings, y);
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            let first = ((pair[0] - corner.x) / cell - 0.5).ceil().max(0.0) as usize;
            let last = ((pair[1] - corner.x) / cell - 0.5).floor();
            if last >= 0.0 {
                for col in first..=(last as usize).min(width.saturating_sub(1)) {
                    grid.set(col, row, true);
                }
            }
        }
    }
    for ring in rings {
        for (a, b) in ring_edges(ring) {
            mark_edge(&mut grid, a, b, corner, cell);
        }
    }
    grid
}

fn ring_edges(ring: &[Point]) -> impl Iterator<Item = (Point, Point)> + '_ {
    (0..ring.len()).map(move |i| (ring[i], ring[(i + 1) % ring.len()]))
}

/// Where the horizontal line at `y` crosses the rings' edges (half-open rule at vertices).
fn scanline_crossings(rings: &[Vec<Point>], y: f64) -> Vec<f64> {
    let mut xs = Vec::new();
    for ring in rings {
        for (a, b) in ring_edges(ring) {
            if (a.y <= y) != (b.y <= y) {
                xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
            }
        }
    }
    xs
}

/// Marks every cell the segment `a b` meets.
fn mark_edge(grid: &mut Grid, a: Point, b: Point, corner: Point, cell: f64) {
    let range = |lo: f64, hi: f64, c: f64, n: usize| {
        let first = ((lo - c) / cell).floor().max(0.0) as usize;
        let last = ((hi - c) / cell).floor();
        (
            first,
            if last < 0.0 {
                None
            } else {
                Some((last as usize).min(n.saturating_sub(1)))
            },
        )
    };
    let (c0, c1) = range(a.x.min(b.x), a.x.max(b.x), corner.x, grid.width);
    let (r0, r1) = range(a.y.min(b.y), a.y.max(b.y), corner.y, grid.height);
    let (Some(c1), Some(r1)) = (c1, r1) else {
        return;
    };
    for row in r0..=r1 {
        for col in c0..=c1 {
            let x = corner.x + col as f64 * cell;
            let y = corner.y + row as f64 * cell;
            // Shrunk a hair so that an edge along a cell's border does not claim the neighbour.
            let inner = Rect::from_origin_size(x, y, cell, cell).inflate(-TOUCH_TOLERANCE * cell);
            if inner.intersects_segment(a, b) {
                grid.set(col, row, true);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid_from(rows_north_first: &[&str]) -> Grid {
        let height = rows_north_first.len();
        let width = rows_north_first[0].len();
        let mut g = Grid::new(width, height);
        for (i, line) in rows_north_first.iter().enumerate() {
            for (col, ch) in line.chars().enumerate() {
                g.set(col, height - 1 - i, ch == '#');
            }
        }
        g
    }

    fn assert_exact_cover(g: &Grid, rects: &[CellRect]) {
        let mut count = vec![0u32; g.cells.len()];
        for r in rects {
            for row in r.y..r.y + r.h {
                for col in r.x..r.x + r.w {
                    count[row * g.width + col] += 1;
                }
            }
        }
        for (i, &c) in count.iter().enumerate() {
            assert_eq!(c, u32::from(g.cells[i]), "cell {i}");
        }
    }

    #[test]
    fn an_l_shape_takes_two_rectangles() {
        let g = grid_from(&["##..", "##..", "####", "####"]);
        let rects = g.merge_rectangles();
        assert_eq!(rects.len(), 2);
        assert_eq!(rects[0].w * rects[0].h, 8);
        assert_exact_cover(&g, &rects);
    }

    #[test]
    fn a_full_grid_is_one_rectangle_and_an_empty_one_none() {
        let mut g = Grid::new(7, 5);
        assert!(g.merge_rectangles().is_empty());
        g.cells.fill(true);
        assert_eq!(
            g.merge_rectangles(),
            vec![CellRect {
                x: 0,
                y: 0,
                w: 7,
                h: 5
            }]
        );
    }

    #[test]
    fn random_grids_are_covered_exactly() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..20 {
            let mut g = Grid::new(23, 17);
            for c in g.cells.iter_mut() {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                *c = state.is_multiple_of(3);
            }
            assert_exact_cover(&g, &g.merge_rectangles());
        }
    }

    #[test]
    fn a_rotated_square_is_covered_conservatively() {
        // A square of side 10 rotated 45 degrees, centred at (10, 10).
        let r = 10.0 / 2f64.sqrt();
        let ring: Vec<Point> = [
            (10.0 + r, 10.0),
            (10.0, 10.0 + r),
            (10.0 - r, 10.0),
            (10.0, 10.0 - r),
        ]
        .iter()
        .map(|&(x, y)| Point::new(x, y))
        .collect();
        let g = rasterize_polygon(std::slice::from_ref(&ring), Point::ORIGIN, 1.0, 20, 20);
        // Every point of the polygon lies in a blocked cell; far corners stay free.
        for i in 0..=40 {
            for j in 0..=40 {
                let p = Point::new(i as f64 * 0.5, j as f64 * 0.5);
                let inside = (p.x - 10.0).abs() + (p.y - 10.0).abs() <= r;
                if inside {
                    let (c, rw) = ((p.x.min(19.99)) as usize, (p.y.min(19.99)) as usize);
                    assert!(g.blocked(c, rw), "{p:?}");
                }
            }
        }
        assert!(!g.blocked(0, 0) && !g.blocked(19, 19));
        // The cover is much tighter than the 14.1 m bounding square (200 cells).
        assert!(g.blocked_count() < 150, "{}", g.blocked_count());
    }

    #[test]
    fn holes_are_left_free() {
        let sq = |a: f64, b: f64| {
            vec![
                Point::new(a, a),
                Point::new(b, a),
                Point::new(b, b),
                Point::new(a, b),
            ]
        };
        let g = rasterize_polygon(&[sq(0.0, 10.0), sq(3.0, 7.0)], Point::ORIGIN, 1.0, 10, 10);
        assert!(g.blocked(1, 1) && g.blocked(2, 5) && !g.blocked(5, 5));
        // An edge along a cell border does not claim the cell beyond it.
        assert!(!g.blocked(3, 5));
    }
}
