//! An independent witness for the certified planner's tests: a flood over an `n x n` lattice
//! of points, each joined to its eight neighbours where the test says so.

/// Whether a flood from the lattice points `seeds` (indices `j * n + i`), growing from each
/// reached point `c` to each of its eight neighbours `k` with `joined(c, k)`, reaches a point
/// for which `goal` holds.
pub fn flood(
    n: usize,
    seeds: Vec<usize>,
    joined: impl Fn(usize, usize) -> bool,
    goal: impl Fn(usize) -> bool,
) -> bool {
    let mut seen = vec![false; n * n];
    for &k in &seeds {
        seen[k] = true;
    }
    let mut stack = seeds;
    while let Some(c) = stack.pop() {
        if goal(c) {
            return true;
        }
        let (i, j) = ((c % n) as i64, (c / n) as i64);
        for (di, dj) in [
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
        ] {
            let (x, y) = (i + di, j + dj);
            if x < 0 || y < 0 || x >= n as i64 || y >= n as i64 {
                continue;
            }
            let k = y as usize * n + x as usize;
            if !seen[k] && joined(c, k) {
                seen[k] = true;
                stack.push(k);
            }
        }
    }
    false
}
