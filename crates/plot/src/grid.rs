//! The grid of a grid sweep: the distinct `x` and `y` values and the row of every cell, and the
//! contour lines of a column over it (marching squares on the cell centres).

/// The cells of a full-factorial sweep over two columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Distinct `x` values, ascending.
    pub xs: Vec<f64>,
    /// Distinct `y` values, ascending.
    pub ys: Vec<f64>,
    /// Row of cell `(i, j)` at `cells[j * xs.len() + i]`, `None` for a cell no row fills.
    pub cells: Vec<Option<usize>>,
}

/// What [`Grid::from_points`] found.
#[derive(Debug, Clone, PartialEq)]
pub enum GridFit {
    /// Every cell filled by exactly one row.
    Full(Grid),
    /// Some cells empty, none shared: sampled designs, drawn as a scatter.
    Sparse,
    /// Two rows share a cell: other inputs vary.
    Shared,
}

fn distinct(v: &[f64]) -> Vec<f64> {
    let mut d: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    d.sort_by(f64::total_cmp);
    d.dedup();
    d
}

impl Grid {
    /// Fit the points `(x[r], y[r])` to a grid of their distinct values.
    pub fn from_points(x: &[f64], y: &[f64]) -> GridFit {
        let xs = distinct(x);
        let ys = distinct(y);
        let mut cells = vec![None; xs.len() * ys.len()];
        let mut filled = 0usize;
        for r in 0..x.len() {
            let (Ok(i), Ok(j)) = (
                xs.binary_search_by(|v| v.total_cmp(&x[r])),
                ys.binary_search_by(|v| v.total_cmp(&y[r])),
            ) else {
                continue;
            };
            let cell = &mut cells[j * xs.len() + i];
            if cell.is_some() {
                return GridFit::Shared;
            }
            *cell = Some(r);
            filled += 1;
        }
        if filled == cells.len() && xs.len() > 1 && ys.len() > 1 {
            GridFit::Full(Grid { xs, ys, cells })
        } else {
            GridFit::Sparse
        }
    }

    /// Cell edges along one axis: midpoints between values (geometric means on a log axis),
    /// the outer edges half a step beyond the end values.
    pub fn edges(values: &[f64], log: bool) -> Vec<f64> {
        let t: Vec<f64> = if log {
            values.iter().map(|v| v.log10()).collect()
        } else {
            values.to_vec()
        };
        let n = t.len();
        let mut e = Vec::with_capacity(n + 1);
        if n == 1 {
            e.extend([t[0] - 0.5, t[0] + 0.5]);
        } else {
            e.push(t[0] - (t[1] - t[0]) / 2.0);
            for k in 0..n - 1 {
                e.push((t[k] + t[k + 1]) / 2.0);
            }
            e.push(t[n - 1] + (t[n - 1] - t[n - 2]) / 2.0);
        }
        if log {
            e.iter().map(|v| 10f64.powf(*v)).collect()
        } else {
            e
        }
    }
}

/// Contour line segments of `value` (indexed like [`Grid::cells`]) at `level`, by marching
/// squares over the cell centres; squares with a NaN corner are skipped.
pub fn contour_segments(grid: &Grid, value: &[f64], level: f64) -> Vec<[(f64, f64); 2]> {
    let nx = grid.xs.len();
    let at = |i: usize, j: usize| value[j * nx + i];
    let mut out = Vec::new();
    for j in 0..grid.ys.len().saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let v: Vec<f64> = corners.iter().map(|&(a, b)| at(a, b)).collect();
            if v.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let mut pts = Vec::new();
            for k in 0..4 {
                let (a, b) = (k, (k + 1) % 4);
                let (va, vb) = (v[a] - level, v[b] - level);
                if (va < 0.0) != (vb < 0.0) {
                    let t = va / (va - vb);
                    let (pa, pb) = (corners[a], corners[b]);
                    let x = grid.xs[pa.0] + t * (grid.xs[pb.0] - grid.xs[pa.0]);
                    let y = grid.ys[pa.1] + t * (grid.ys[pb.1] - grid.ys[pa.1]);
                    pts.push((x, y));
                }
            }
            for pair in pts.chunks_exact(2) {
                out.push([pair[0], pair[1]]);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_found_and_contour_of_a_plane() {
        // v = x + y on a 3 x 3 grid: the level 2 contour is the line x + y = 2.
        let x = [0.0, 1.0, 2.0, 0.0, 1.0, 2.0, 0.0, 1.0, 2.0];
        let y = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0];
        let GridFit::Full(g) = Grid::from_points(&x, &y) else {
            panic!("not a grid")
        };
        let v: Vec<f64> = g
            .cells
            .iter()
            .map(|c| x[c.unwrap()] + y[c.unwrap()])
            .collect();
        let segs = contour_segments(&g, &v, 1.5);
        assert!(!segs.is_empty());
        for s in segs {
            for (px, py) in s {
                assert!((px + py - 1.5).abs() < 1e-12);
            }
        }
        assert_eq!(Grid::from_points(&x[..8], &y[..8]), GridFit::Sparse);
        let xd = [0.0, 0.0];
        assert_eq!(Grid::from_points(&xd, &xd), GridFit::Shared);
        assert_eq!(Grid::edges(&[1.0, 10.0, 100.0], true)[1], 10f64.sqrt());
    }
}
