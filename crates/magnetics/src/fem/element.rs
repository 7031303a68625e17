//! Lagrange triangles in the meridian plane, evaluated at quadrature points for the weighted
//! axisymmetric formulation.
//!
//! # Formulation
//! The unknown is the azimuthal vector potential `A = A_phi(r, z)`; `B = curl(A e_phi)`:
//! `B_r = -dA/dz`, `B_z = dA/dr + A/r`. Each basis function `N_i` therefore has the "curl"
//! `c_i = (-dN_i/dz, dN_i/dr + N_i/r)`, and every integral carries the volume weight `2 pi r`
//! (the standard weighted formulation, not the `r A` substitution: the stream function `r A`
//! has `d(rA)/dr != 0` on the axis for any polynomial that is not identically `O(r^2)`, and its
//! energy `∫ |grad(rA)|^2 / r` is then infinite; in `A` with the weight `r` every integrand is
//! bounded). `A = 0` on the axis is imposed as a Dirichlet condition.
//!
//! # The axis
//! With `A = 0` on the axis every free basis function vanishes there, so `N_i / r` is bounded:
//! on an element with an edge on the axis it is a polynomial (the barycentric coordinate of the
//! opposite vertex is proportional to `r`), and the degree-5 rule integrates the element
//! exactly; on an element that touches the axis at one vertex only it is bounded but not a
//! polynomial, and the collapsed rule [`super::quadrature::DuffyRule`] is used there.

use super::mesh::{ElementOrder, Mesh};
use super::quadrature::{rotate, DuffyRule, TrianglePoint, RADON_7};

/// Largest number of quadrature points of an element.
pub const MAX_POINTS: usize = 64;
/// Points per direction of the collapsed rule on elements touching the axis at one vertex.
pub const AXIS_RULE: usize = 6;

/// A basis evaluated at one quadrature point of one element.
#[derive(Clone, Copy, Debug, Default)]
pub struct Point {
    /// Radius (m).
    pub r: f64,
    /// Height (m).
    pub z: f64,
    /// Quadrature weight including the volume factor `2 pi r` and the area (m³).
    pub weight: f64,
    /// Basis values.
    pub value: [f64; 6],
    /// Basis curls `(c_r, c_z)` (1/m).
    pub curl: [[f64; 2]; 6],
}

impl Point {
    /// `B = curl(A_phi)` here, `(B_r, B_z)`, from the element's first `n` nodal values `a`.
    #[inline]
    pub fn curl_of(&self, a: &[f64], n: usize) -> [f64; 2] {
        let mut b = [0.0; 2];
        for k in 0..n {
            b[0] += a[k] * self.curl[k][0];
            b[1] += a[k] * self.curl[k][1];
        }
        b
    }
}

/// Quadrature rules shared by all elements.
#[derive(Clone, Copy, Debug)]
pub struct Rules {
    axis: DuffyRule,
}

impl Default for Rules {
    fn default() -> Self {
        Rules {
            axis: DuffyRule::new(AXIS_RULE),
        }
    }
}

/// Gradients of the barycentric coordinates and the area of a triangle.
#[inline]
fn barycentric_gradients(v: &[(f64, f64); 3]) -> ([[f64; 2]; 3], f64) {
    let [(r0, z0), (r1, z1), (r2, z2)] = *v;
    let twice = (r1 - r0) * (z2 - z0) - (r2 - r0) * (z1 - z0);
    let inv = 1.0 / twice;
    (
        [
            [(z1 - z2) * inv, (r2 - r1) * inv],
            [(z2 - z0) * inv, (r0 - r2) * inv],
            [(z0 - z1) * inv, (r1 - r0) * inv],
        ],
        0.5 * twice,
    )
}

/// Basis values and gradients `(dN/dr, dN/dz)` at barycentric `l`.
#[inline]
pub fn basis(
    order: ElementOrder,
    l: [f64; 3],
    grad_l: &[[f64; 2]; 3],
) -> ([f64; 6], [[f64; 2]; 6]) {
    let mut value = [0.0; 6];
    let mut grad = [[0.0; 2]; 6];
    match order {
        ElementOrder::Linear => {
            value[..3].copy_from_slice(&l);
            grad[..3].copy_from_slice(grad_l);
        }
        ElementOrder::Quadratic => {
            for k in 0..3 {
                value[k] = l[k] * (2.0 * l[k] - 1.0);
                let f = 4.0 * l[k] - 1.0;
                grad[k] = [f * grad_l[k][0], f * grad_l[k][1]];
            }
            for (m, (a, b)) in [(0usize, 1usize), (1, 2), (2, 0)].into_iter().enumerate() {
                value[3 + m] = 4.0 * l[a] * l[b];
                grad[3 + m] = [
                    4.0 * (l[a] * grad_l[b][0] + l[b] * grad_l[a][0]),
                    4.0 * (l[a] * grad_l[b][1] + l[b] * grad_l[a][1]),
                ];
            }
        }
    }
    (value, grad)
}

/// Whether the collapsed rule applies: the vertex on the axis if exactly one vertex is.
#[inline]
fn axis_apex(v: &[(f64, f64); 3]) -> Option<usize> {
    let on: [bool; 3] = [v[0].0 == 0.0, v[1].0 == 0.0, v[2].0 == 0.0];
    match on {
        [true, false, false] => Some(0),
        [false, true, false] => Some(1),
        [false, false, true] => Some(2),
        _ => None,
    }
}

impl Rules {
    /// Evaluates element `e` of `mesh` at its quadrature points into `out`; returns how many.
    pub fn points(&self, mesh: &Mesh, e: usize, out: &mut [Point; MAX_POINTS]) -> usize {
        let v = mesh.element_vertices(e);
        let (grad_l, area) = barycentric_gradients(&v);
        let order = mesh.order;
        let n = order.nodes();
        let mut fill = |k: usize, p: TrianglePoint| {
            let l = p.lambda;
            let r = l[0] * v[0].0 + l[1] * v[1].0 + l[2] * v[2].0;
            let z = l[0] * v[0].1 + l[1] * v[1].1 + l[2] * v[2].1;
            let (value, grad) = basis(order, l, &grad_l);
            let slot = &mut out[k];
            slot.r = r;
            slot.z = z;
            slot.weight = core::f64::consts::TAU * r * area * p.weight;
            slot.value = value;
            let inv_r = 1.0 / r;
            for i in 0..n {
                slot.curl[i] = [-grad[i][1], grad[i][0] + value[i] * inv_r];
            }
        };
        match axis_apex(&v) {
            Some(apex) => {
                let pts = self.axis.points();
                for (k, &p) in pts.iter().enumerate() {
                    fill(k, rotate(p, apex));
                }
                pts.len()
            }
            None => {
                for (k, &p) in RADON_7.iter().enumerate() {
                    fill(k, p);
                }
                RADON_7.len()
            }
        }
    }
}

/// The potential, its gradient and `B` at barycentric `l` of element `e` with local values `a`.
/// On the axis (`r = 0`) `B_z` is its limit `2 dA/dr`.
pub fn evaluate(mesh: &Mesh, e: usize, l: [f64; 3], a: &[f64; 6]) -> (f64, [f64; 2]) {
    let v = mesh.element_vertices(e);
    let (grad_l, _) = barycentric_gradients(&v);
    let (value, grad) = basis(mesh.order, l, &grad_l);
    let r = l[0] * v[0].0 + l[1] * v[1].0 + l[2] * v[2].0;
    let n = mesh.order.nodes();
    let (mut pot, mut dr, mut dz) = (0.0, 0.0, 0.0);
    for i in 0..n {
        pot += a[i] * value[i];
        dr += a[i] * grad[i][0];
        dz += a[i] * grad[i][1];
    }
    let bz = if r > 0.0 { dr + pot / r } else { 2.0 * dr };
    (pot, [-dz, bz])
}
