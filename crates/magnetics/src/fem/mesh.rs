//! The structured, graded mesh: a tensor grid of lines in `r` and `z` through every edge of
//! every region, each grid cell split into two right triangles along the same diagonal.
//!
//! # Grading
//! Along each axis the target cell size is the piecewise-linear function
//! `s(x) = min(h_max, min_e (h_edge + g |x - x_e|))` over the region edges `x_e`: fine at every
//! edge (where the field of a corner is singular), growing with distance from it, capped at
//! `h_max` inside the zone (the bodies' bounding box widened by `zone_margin D` on every side,
//! so that fields near the bodies are resolved too), and uncapped, with the slope `g_far`, from
//! the zone out to the far boundary. Between two consecutive lines of the geometry the exact
//! integral of `1/s` gives the number of cells and, inverted in closed form, their positions: a
//! cell count is an integer, but the positions are smooth functions of the geometry, so a sweep
//! whose counts stay the same gives results that vary smoothly from point to point, and meshes
//! of the same line counts share one [`super::solver::Topology`] (pattern and symbolic
//! factorization).
//!
//! Sizes scale with the problem: `h_max = D / (cells_per_size density)`,
//! `h_edge = h_max / edge_ratio`, with `D` the larger of the bounding box's height and outer
//! radius. The defaults (12 cells per size, edge ratio 16, growth 0.8 at the coarse level, i.e.
//! cells growing by up to 1.4 from one to the next at the default level) were chosen on the
//! validation cases: the force error is governed by `h_edge`, the interior field error by
//! `h_max`, and steep growth costs little accuracy with second-order elements (configuration 2
//! stack: 1.3e-5 force error at 43 thousand unknowns, against 1.7e-4 at 69 thousand with
//! growth 0.25 and edge ratio 8).
//!
//! # Levels
//! The counts are computed for a coarse level and doubled for the default ("fine") level, the
//! positions of the fine lines being the same closed-form map at twice the resolution: every
//! second fine line is a coarse line. The coarse mesh (half the cells in each direction, a
//! quarter in all) gives the mesh-refinement error estimate of every output. The doubling also
//! gives every interval, and so every air gap, at least two fine cells.
//!
//! # Far boundary
//! At `far_factor D` beyond the zone on every side (`A = 0` there, and on the axis). The default
//! `far_factor` is chosen so that doubling it changes the two-magnet validation force by less
//! than 1e-4 (measured in the tests; see [`MeshOptions::far_factor`]).
//!
//! # Limits
//! A gap between two facing bodies narrower than `h_edge / 16` is refused (the mesh cannot
//! resolve it; a higher density can); edges closer than `1e-9 D` are one line; at most
//! [`MAX_CELLS`] cells.

use super::error::FemError;
use super::geometry::{mm, Boundary, Problem, Rect, SNAP};

/// Coarse-level cells per bounding-box size `D` inside the zone (at density 1).
pub const CELLS_PER_SIZE: f64 = 12.0;
/// `h_max / h_edge`.
pub const EDGE_RATIO: f64 = 16.0;
/// Largest number of cells of a mesh.
pub const MAX_CELLS: usize = 4_000_000;
/// Marks a cell of air in [`Mesh::cell_region`].
pub const AIR: u32 = u32::MAX;

/// Element order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, hevis_model::Choice)]
pub enum ElementOrder {
    /// First-order (3-node) triangles: the fast mode.
    #[choice(name = "p1")]
    Linear,
    /// Second-order (6-node) triangles: the default.
    #[default]
    #[choice(name = "p2")]
    Quadratic,
}

impl ElementOrder {
    /// Nodes per element.
    pub const fn nodes(self) -> usize {
        match self {
            ElementOrder::Linear => 3,
            ElementOrder::Quadratic => 6,
        }
    }
}

/// How the mesh is made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshOptions {
    /// Element order.
    pub order: ElementOrder,
    /// Multiplies the cell counts in every direction (1 = default).
    pub density: f64,
    /// Distance from the bodies' bounding box to the outer boundary, in units of its size `D`
    /// (ignored with [`Boundary::Box`]).
    pub far_factor: f64,
    /// Growth of the cell size per unit distance from an edge inside the zone, at the coarse
    /// level (the fine level grows by half as much per cell).
    pub growth: f64,
    /// The same outside the zone.
    pub far_growth: f64,
    /// Coarse-level cells per bounding-box size `D` inside the zone, at density 1.
    pub cells_per_size: f64,
    /// `h_max / h_edge`: how much finer the cells are at region edges than inside the zone.
    pub edge_ratio: f64,
    /// How far the zone of capped cell size extends beyond the bodies' bounding box, in units
    /// of its size `D`.
    pub zone_margin: f64,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            order: ElementOrder::Quadratic,
            density: 1.0,
            far_factor: 25.0,
            growth: 0.8,
            far_growth: 0.5,
            zone_margin: 0.5,
            cells_per_size: CELLS_PER_SIZE,
            edge_ratio: EDGE_RATIO,
        }
    }
}

impl MeshOptions {
    /// Checks the options.
    pub fn validate(&self) -> Result<(), FemError> {
        for (name, value) in [
            ("mesh density", self.density),
            ("far-boundary factor", self.far_factor),
            ("mesh growth", self.growth),
            ("far mesh growth", self.far_growth),
            ("zone margin", self.zone_margin),
            ("cells per size", self.cells_per_size),
            ("edge ratio", self.edge_ratio),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(FemError::Mesh(format!(
                    "{name} {value} must be positive and finite"
                )));
            }
        }
        if self.density > 64.0 {
            return Err(FemError::Mesh(format!(
                "mesh density {} is above the supported 64",
                self.density
            )));
        }
        Ok(())
    }
}

/// One interval between consecutive geometry lines, with the closed-form cell-size map.
#[derive(Clone, Copy, Debug)]
struct Interval {
    a: f64,
    b: f64,
    ha: f64,
    hb: f64,
    cap: f64,
    g: f64,
}

impl Interval {
    /// `(x1, x2)`: the left cone holds on `[a, x1]`, the cap on `[x1, x2]`, the right cone on
    /// `[x2, b]`.
    fn pieces(&self) -> (f64, f64) {
        let (a, b, g) = (self.a, self.b, self.g);
        let meet = ((self.hb - self.ha + g * (a + b)) / (2.0 * g)).clamp(a, b);
        let x1 = (a + (self.cap - self.ha).max(0.0) / g).clamp(a, b);
        let x2 = (b - (self.cap - self.hb).max(0.0) / g).clamp(a, b);
        if x1 <= x2 {
            (x1, x2)
        } else {
            (meet, meet)
        }
    }

    /// `∫_a^x 1/s` for `x` in the interval.
    fn cumulative(&self, x: f64) -> f64 {
        let (x1, x2) = self.pieces();
        let left = |x: f64| ((self.ha + self.g * (x - self.a)) / self.ha).ln() / self.g;
        if x <= x1 {
            return left(x);
        }
        let i1 = left(x1);
        let cap = self.cap.min(self.ha + self.g * (x1 - self.a));
        if x <= x2 {
            return i1 + (x - x1) / cap;
        }
        let i2 = i1 + (x2 - x1) / cap;
        let s2 = self.hb + self.g * (self.b - x2);
        let s = self.hb + self.g * (self.b - x);
        i2 + (s2 / s).ln() / self.g
    }

    /// The inverse of [`Interval::cumulative`].
    fn position(&self, t: f64) -> f64 {
        let (x1, x2) = self.pieces();
        let i1 = self.cumulative(x1);
        if t <= i1 {
            return self.a + self.ha * ((self.g * t).exp() - 1.0) / self.g;
        }
        let cap = self.cap.min(self.ha + self.g * (x1 - self.a));
        let i2 = i1 + (x2 - x1) / cap;
        if t <= i2 {
            return x1 + (t - i1) * cap;
        }
        let s2 = self.hb + self.g * (self.b - x2);
        let s = s2 * (-(self.g * (t - i2))).exp();
        self.b - (s - self.hb) / self.g
    }
}

/// One axis of the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The grid lines, increasing.
    pub lines: Vec<f64>,
    /// The geometry's lines (region edges, axis and boundary), increasing.
    pub breaks: Vec<f64>,
    /// The grid line index of each break.
    pub break_line: Vec<usize>,
}

impl Axis {
    /// The grid line index of the break nearest to `x`.
    fn line_of(&self, x: f64) -> usize {
        let k = self.breaks.partition_point(|&b| b < x);
        let k = if k == self.breaks.len()
            || (k > 0 && (x - self.breaks[k - 1]).abs() < (self.breaks[k] - x).abs())
        {
            k - 1
        } else {
            k
        };
        self.break_line[k]
    }

    /// The cell containing `x` (clamped to the grid): `lines[c] <= x <= lines[c + 1]`.
    #[inline]
    pub fn cell_of(&self, x: f64) -> usize {
        let n = self.lines.len();
        self.lines.partition_point(|&l| l <= x).clamp(1, n - 1) - 1
    }
}

/// A structured triangular mesh of a [`Problem`].
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Element order.
    pub order: ElementOrder,
    /// Lines along `r`.
    pub r: Axis,
    /// Lines along `z`.
    pub z: Axis,
    /// The region of each cell `i + j (nr - 1)`, or [`AIR`].
    pub cell_region: Vec<u32>,
    /// Node coordinates along `r` (the lines, and for second order also the midpoints).
    pub node_r: Vec<f64>,
    /// Node coordinates along `z`.
    pub node_z: Vec<f64>,
    /// The smallest air gap between facing bodies the mesh accepts (m).
    pub min_gap: f64,
}

/// Local node `k` of a triangle as `(di, dj)` offsets on the node grid from the cell's lower
/// left node, in units of half a cell for second order. Triangle 0 is `(i, j), (i+1, j),
/// (i+1, j+1)`, triangle 1 is `(i, j), (i+1, j+1), (i, j+1)`; the midpoints follow the vertices
/// in the order of the edges `01, 12, 20`.
const P2_OFFSETS: [[(usize, usize); 6]; 2] = [
    [(0, 0), (2, 0), (2, 2), (1, 0), (2, 1), (1, 1)],
    [(0, 0), (2, 2), (0, 2), (1, 1), (1, 2), (0, 1)],
];
const P1_OFFSETS: [[(usize, usize); 3]; 2] = [[(0, 0), (1, 0), (1, 1)], [(0, 0), (1, 1), (0, 1)]];

/// Checks that `problem` can be meshed with `options` without building the mesh: the problem's
/// own validation, the options, and every gap between facing bodies against the smallest the
/// mesh resolves. Cheap: what a sweep runs on every design point before starting.
pub fn check(problem: &Problem, options: &MeshOptions) -> Result<(), FemError> {
    options.validate()?;
    problem.validate()?;
    let size = problem.size();
    let h_edge = size / (options.cells_per_size * options.density) / options.edge_ratio;
    check_gaps(problem, h_edge / 16.0, size)
}

impl Mesh {
    /// Builds the mesh of `problem` at `level` (0 = coarse, 1 = the default fine level; every
    /// level doubles the cells in each direction).
    pub fn build(problem: &Problem, options: &MeshOptions, level: u32) -> Result<Mesh, FemError> {
        options.validate()?;
        problem.validate()?;
        let bbox = problem
            .bounding_box()
            .ok_or_else(|| FemError::Geometry("the problem has no regions".into()))?;
        let size = problem.size();
        let h_max = size / (options.cells_per_size * options.density);
        let h_edge = h_max / options.edge_ratio;
        let g = options.growth / options.density;
        let g_far = options.far_growth / options.density;
        let min_gap = h_edge / 16.0;
        check_gaps(problem, min_gap, size)?;
        let (r_far, z_lo, z_hi) = match problem.boundary {
            Boundary::Auto => (
                bbox.r_max + options.far_factor * size,
                bbox.z_min - options.far_factor * size,
                bbox.z_max + options.far_factor * size,
            ),
            Boundary::Box {
                r_max,
                z_min,
                z_max,
            } => (r_max, z_min, z_max),
        };
        let scale = 1u32.checked_shl(level).unwrap_or(1) as usize;
        let tol = SNAP * size;
        let mut r_edges: Vec<f64> = problem
            .regions
            .iter()
            .flat_map(|p| [p.rect.r_min, p.rect.r_max])
            .collect();
        let mut z_edges: Vec<f64> = problem
            .regions
            .iter()
            .flat_map(|p| [p.rect.z_min, p.rect.z_max])
            .collect();
        let spec = AxisSpec {
            h_edge,
            h_max,
            g,
            g_far,
            tol,
            scale,
        };
        let margin = options.zone_margin * size;
        let r = spec.build(
            &mut r_edges,
            (0.0, r_far),
            (0.0, (bbox.r_max + margin).min(r_far)),
            false,
        )?;
        let z = spec.build(
            &mut z_edges,
            (z_lo, z_hi),
            (
                (bbox.z_min - margin).max(z_lo),
                (bbox.z_max + margin).min(z_hi),
            ),
            true,
        )?;
        let (nr, nz) = (r.lines.len() - 1, z.lines.len() - 1);
        if nr.saturating_mul(nz) > MAX_CELLS {
            return Err(FemError::Mesh(format!(
                "the mesh would have {nr} x {nz} cells, above the limit of {MAX_CELLS}; lower the mesh density"
            )));
        }
        let mut cell_region = vec![AIR; nr * nz];
        for (index, region) in problem.regions.iter().enumerate() {
            let p = region.rect;
            let (i0, i1) = (r.line_of(p.r_min), r.line_of(p.r_max));
            let (j0, j1) = (z.line_of(p.z_min), z.line_of(p.z_max));
            for j in j0..j1 {
                for i in i0..i1 {
                    cell_region[i + j * nr] = index as u32;
                }
            }
        }
        let nodes = |lines: &[f64]| -> Vec<f64> {
            match options.order {
                ElementOrder::Linear => lines.to_vec(),
                ElementOrder::Quadratic => {
                    let mut out = Vec::with_capacity(2 * lines.len() - 1);
                    for w in lines.windows(2) {
                        out.push(w[0]);
                        out.push(0.5 * (w[0] + w[1]));
                    }
                    out.push(lines[lines.len() - 1]);
                    out
                }
            }
        };
        let (node_r, node_z) = (nodes(&r.lines), nodes(&z.lines));
        Ok(Mesh {
            order: options.order,
            r,
            z,
            cell_region,
            node_r,
            node_z,
            min_gap,
        })
    }

    /// Cells along `r` and `z`.
    #[inline]
    pub fn cells(&self) -> (usize, usize) {
        (self.r.lines.len() - 1, self.z.lines.len() - 1)
    }

    /// Nodes along `r` and `z`.
    #[inline]
    pub fn node_dims(&self) -> (usize, usize) {
        (self.node_r.len(), self.node_z.len())
    }

    /// Number of triangles.
    #[inline]
    pub fn elements(&self) -> usize {
        let (nr, nz) = self.cells();
        2 * nr * nz
    }

    /// The flat node indices `I + J NI` of element `e` (cell `e / 2`, triangle `e % 2`),
    /// vertices first, written to `out[..order.nodes()]`.
    #[inline]
    pub fn element_nodes(&self, e: usize, out: &mut [usize; 6]) {
        let (nr, _) = self.cells();
        let cell = e / 2;
        let t = e % 2;
        let (i, j) = (cell % nr, cell / nr);
        let ni = self.node_r.len();
        match self.order {
            ElementOrder::Quadratic => {
                for (k, &(di, dj)) in P2_OFFSETS[t].iter().enumerate() {
                    out[k] = (2 * i + di) + (2 * j + dj) * ni;
                }
            }
            ElementOrder::Linear => {
                for (k, &(di, dj)) in P1_OFFSETS[t].iter().enumerate() {
                    out[k] = (i + di) + (j + dj) * ni;
                }
            }
        }
    }

    /// The vertex coordinates `[(r, z); 3]` of element `e`.
    #[inline]
    pub fn element_vertices(&self, e: usize) -> [(f64, f64); 3] {
        let (nr, _) = self.cells();
        let cell = e / 2;
        let (i, j) = (cell % nr, cell / nr);
        let (r0, r1) = (self.r.lines[i], self.r.lines[i + 1]);
        let (z0, z1) = (self.z.lines[j], self.z.lines[j + 1]);
        if e % 2 == 0 {
            [(r0, z0), (r1, z0), (r1, z1)]
        } else {
            [(r0, z0), (r1, z1), (r0, z1)]
        }
    }

    /// The region index of element `e`, or [`AIR`].
    #[inline]
    pub fn element_region(&self, e: usize) -> u32 {
        self.cell_region[e / 2]
    }

    /// The element containing `(r, z)` (clamped into the domain) and its barycentric
    /// coordinates.
    pub fn locate(&self, r: f64, z: f64) -> (usize, [f64; 3]) {
        let (nr, _) = self.cells();
        let i = self.r.cell_of(r);
        let j = self.z.cell_of(z);
        let (r0, r1) = (self.r.lines[i], self.r.lines[i + 1]);
        let (z0, z1) = (self.z.lines[j], self.z.lines[j + 1]);
        let u = ((r - r0) / (r1 - r0)).clamp(0.0, 1.0);
        let v = ((z - z0) / (z1 - z0)).clamp(0.0, 1.0);
        let cell = i + j * nr;
        if v <= u {
            // triangle 0: (0,0), (1,0), (1,1): l0 = 1 - u, l2 = v
            (2 * cell, [1.0 - u, u - v, v])
        } else {
            // triangle 1: (0,0), (1,1), (0,1): l0 = 1 - v, l1 = u
            (2 * cell + 1, [1.0 - v, u, v - u])
        }
    }

    /// The domain `0..r_max x z_min..z_max`.
    pub fn domain(&self) -> Rect {
        Rect::new(
            0.0,
            self.r.lines[self.r.lines.len() - 1],
            self.z.lines[0],
            self.z.lines[self.z.lines.len() - 1],
        )
    }
}

/// Sizes shared by both axes.
struct AxisSpec {
    h_edge: f64,
    h_max: f64,
    g: f64,
    g_far: f64,
    tol: f64,
    scale: usize,
}

impl AxisSpec {
    /// The lines of one axis from the region edges on it, the domain ends and the zone.
    fn build(
        &self,
        edges: &mut Vec<f64>,
        ends: (f64, f64),
        zone: (f64, f64),
        ends_are_free: bool,
    ) -> Result<Axis, FemError> {
        edges.sort_by(f64::total_cmp);
        edges.dedup_by(|a, b| (*a - *b).abs() <= self.tol);
        let (lo, hi) = ends;
        // breaks: the domain ends, then the edges strictly inside
        let mut breaks = vec![lo];
        let mut is_edge = vec![false];
        for &e in edges.iter() {
            if e > lo + self.tol && e < hi - self.tol {
                breaks.push(e);
                is_edge.push(true);
            } else if !ends_are_free && (e - lo).abs() <= self.tol {
                // a region edge on the axis is no corner: the axis stays a plain break
            } else if e <= lo + self.tol || e >= hi - self.tol {
                return Err(FemError::Geometry(format!(
                    "a region edge at {} mm lies on or outside the outer boundary",
                    mm(e)
                )));
            }
        }
        // the zone's ends are plain breaks, so that no interval straddles them
        for x in [zone.0, zone.1] {
            if x > lo + self.tol
                && x < hi - self.tol
                && breaks.iter().all(|b| (b - x).abs() > self.tol)
            {
                let k = breaks.partition_point(|&b| b < x);
                breaks.insert(k, x);
                is_edge.insert(k, false);
            }
        }
        breaks.push(hi);
        is_edge.push(false);
        let in_zone = |x: f64| x >= zone.0 - self.tol && x <= zone.1 + self.tol;
        let edge_positions: Vec<f64> = breaks
            .iter()
            .zip(&is_edge)
            .filter(|(_, &e)| e)
            .map(|(&x, _)| x)
            .collect();
        let size_at = |k: usize| -> f64 {
            if is_edge[k] {
                return self.h_edge;
            }
            let x = breaks[k];
            let mut s = f64::INFINITY;
            for &e in &edge_positions {
                let slope = if in_zone(x) { self.g } else { self.g_far };
                s = s.min(self.h_edge + slope * (x - e).abs());
            }
            if s.is_infinite() {
                s = self.h_max;
            }
            if in_zone(x) {
                s.min(self.h_max)
            } else {
                s
            }
        };
        let mut lines = vec![lo];
        let mut break_line = vec![0];
        for k in 0..breaks.len() - 1 {
            let (a, b) = (breaks[k], breaks[k + 1]);
            let inside = in_zone(a) && in_zone(b);
            let interval = Interval {
                a,
                b,
                ha: size_at(k),
                hb: size_at(k + 1),
                cap: if inside { self.h_max } else { f64::INFINITY },
                g: if inside { self.g } else { self.g_far },
            };
            let total = interval.cumulative(b);
            let coarse = (total.round() as usize).max(1);
            let n = coarse.saturating_mul(self.scale);
            // Refused before allocating: an axis longer than the whole mesh may be (a body
            // metres wide meshed at the cell size of a millimetre gap) would exhaust memory.
            if lines.len().saturating_add(n) > MAX_CELLS {
                return Err(FemError::Mesh(format!(
                    "the mesh would have more than {MAX_CELLS} cells along one axis (the bodies span {:.3e} m at cells of {:.3e} m); lower the mesh density or the size ratio of the bodies",
                    hi - lo,
                    self.h_edge
                )));
            }
            for c in 1..n {
                lines.push(interval.position(total * c as f64 / n as f64));
            }
            lines.push(b);
            break_line.push(lines.len() - 1);
        }
        Ok(Axis {
            lines,
            breaks,
            break_line,
        })
    }
}

/// Refuses a gap between two facing bodies narrower than `min_gap`.
fn check_gaps(problem: &Problem, min_gap: f64, size: f64) -> Result<(), FemError> {
    let tol = SNAP * size;
    let bodies: Vec<_> = problem
        .regions
        .iter()
        .filter(|r| r.material.is_body())
        .collect();
    for (k, a) in bodies.iter().enumerate() {
        for b in &bodies[k + 1..] {
            let (p, q) = (a.rect, b.rect);
            let r_overlap = p.r_max.min(q.r_max) - p.r_min.max(q.r_min);
            let z_overlap = p.z_max.min(q.z_max) - p.z_min.max(q.z_min);
            let z_gap = (q.z_min - p.z_max).max(p.z_min - q.z_max);
            let r_gap = (q.r_min - p.r_max).max(p.r_min - q.r_max);
            let thin = |gap: f64, overlap: f64| overlap > tol && gap > tol && gap < min_gap;
            if thin(z_gap, r_overlap) || thin(r_gap, z_overlap) {
                let gap = if thin(z_gap, r_overlap) { z_gap } else { r_gap };
                return Err(FemError::Geometry(format!(
                    "the air gap of {} mm between '{}' and '{}' is thinner than the mesh can \
                     resolve ({} mm at this density); widen it or raise the mesh density",
                    mm(gap),
                    a.label,
                    b.label,
                    mm(min_gap)
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interval_map_is_consistent() {
        for &(ha, hb, cap, g) in &[
            (0.1, 0.1, 1.0, 0.25),
            (0.1, 0.5, 1.0, 0.25),
            (0.1, 0.1, f64::INFINITY, 0.25),
            (0.3, 0.05, 0.2, 0.5),
        ] {
            let it = Interval {
                a: 2.0,
                b: 7.0,
                ha,
                hb,
                cap,
                g,
            };
            let total = it.cumulative(7.0);
            assert!(total > 0.0);
            // inverse
            for k in 0..=50 {
                let t = total * k as f64 / 50.0;
                let x = it.position(t);
                assert!(
                    (it.cumulative(x) - t).abs() < 1e-9 * total.max(1.0),
                    "{ha} {hb} {cap} {g}"
                );
            }
            // against numerical quadrature of 1/s
            let s = |x: f64| (ha + g * (x - 2.0)).min(hb + g * (7.0 - x)).min(cap);
            let n = 200_000;
            let h = 5.0 / n as f64;
            let numeric: f64 = (0..n).map(|k| h / s(2.0 + (k as f64 + 0.5) * h)).sum();
            assert!(
                (numeric - total).abs() < 1e-6 * total,
                "{numeric} vs {total}"
            );
        }
    }
}
