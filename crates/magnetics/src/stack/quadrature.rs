//! The coils' radial quadrature: one Gauss-Legendre order for every coil integral, or orders
//! chosen per design point for a stated relative error in `k1` and `k2`.
//!
//! # Why the order depends on the design
//! `k1` integrates the force between a magnet's equivalent current sheets and the coil's thin
//! sheets over the coil's radial build `w`; `k2` the sheet-pair force over both coils' builds
//! (the triangle below the diagonal). The integrands are analytic on the build, with their
//! nearest singularity where two sheets of equal radius face each other across the gap `z`:
//! at complex radii `r ± i z`, one gap from the build's end (`k1`, the magnet's outer side
//! meets the coil's inner side) or from the diagonal (`k2`). Gauss-Legendre then converges
//! geometrically, at a rate set by `w / z`: `n` points reach a relative error `10^-L` for
//! `n ≈ 3 + B L sqrt(w / z) / (1 + 0.1 log2(1 + e / z))` (`e` the stack height, whose faces
//! farther off soften the kernel's near-singular part). A fixed order is therefore too coarse for
//! a thick coil at a small gap and wasted on a thin one: at the default 4 mm gap order 8 holds
//! `k1` to 2e-8 for coils up to two gaps wide but only to 1.4e-3 at fourteen (`tests/stack.rs`),
//! and to 7e-3 at a 1 mm gap.
//!
//! # The rule
//! [`CoilOrders::for_tolerance`] takes `B = 0.85` for `k1` and `B = 0.72` for `k2`: the
//! smallest constants that met every tolerance from 1e-4 to 1e-10 on a calibration grid of
//! 1800 designs (`b/a` 0.03-0.9, `d/c` 0.03-0.8, `e` 2-30 mm, gaps 0.5-16 mm, outer radii
//! 20-150 mm) against order 64 (`scripts/calibrate_coil_orders.py`: 0.815 and 0.685), raised by
//! about 5 %. `k2` costs `3 n²` Landen moduli and `k1` `6 n`, so the two orders are chosen
//! separately. Tested on designs drawn at random from a wider box (`tests/stack.rs`,
//! `coil_orders_meet_their_tolerance`).
//!
//! # Domain
//! Orders are clamped to `2..=`[`MAX_ORDER`]; where the rule asks for more (`w / z` above about
//! 200 at 1e-6: a thick coil less than a quarter of a millimetre from its mirror image) the
//! tolerance is not guaranteed, and [`CoilOrders::clamped`] says so (in a sweep, the
//! `k1_coil_order` and `k2_coil_order` columns read 64). `F0` has no coil and needs no order.

use super::pair::StackGeometry;
use crate::quadrature::MAX_ORDER;

/// How the coils' radial integrals are discretised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CoilQuadrature {
    /// One Gauss-Legendre order (`1..=MAX_ORDER`) for every coil integral.
    Order(usize),
    /// Orders chosen per design point for this relative error in `k1` and `k2`
    /// ([`CoilOrders::for_tolerance`]).
    Tolerance(f64),
}

/// Gauss-Legendre orders of one design point's coil integrals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CoilOrders {
    /// The magnet-coil integrals (`k1`, and the coil's field at a magnet).
    pub magnet_coil: usize,
    /// The coil-coil integral (`k2`).
    pub coil_coil: usize,
    /// Whether an order was clamped to [`MAX_ORDER`], so that the tolerance is not guaranteed.
    pub clamped: bool,
}

/// The default relative error of `k1` and `k2` the coils' orders are chosen for.
pub const DEFAULT_COIL_TOLERANCE: f64 = 1e-6;
/// The smallest relative tolerance [`CoilOrders::for_tolerance`] is calibrated for.
pub const MIN_COIL_TOLERANCE: f64 = 1e-10;
/// The largest relative tolerance [`CoilOrders::for_tolerance`] is calibrated for.
pub const MAX_COIL_TOLERANCE: f64 = 1e-2;

impl CoilOrders {
    /// The same order for both integrals.
    pub fn fixed(order: usize) -> CoilOrders {
        CoilOrders {
            magnet_coil: order,
            coil_coil: order,
            clamped: false,
        }
    }

    /// The orders that hold `k1` and `k2` of `geometry` at `gap` (m) to `tolerance` relative
    /// error (see the [module documentation](self)); `tolerance` is taken inside
    /// [`MIN_COIL_TOLERANCE`]..=[`MAX_COIL_TOLERANCE`].
    pub fn for_tolerance(geometry: &StackGeometry, gap: f64, tolerance: f64) -> CoilOrders {
        let build = geometry.outer_radius - geometry.magnet_outer_radius();
        let digits = (1.0 / tolerance.clamp(MIN_COIL_TOLERANCE, MAX_COIL_TOLERANCE)).log10();
        let reach =
            digits * (build / gap).sqrt() / (1.0 + 0.1 * (1.0 + geometry.height / gap).log2());
        let order = |slope: f64| -> (usize, bool) {
            let n = (3.0 + slope * reach).ceil();
            if n.is_nan() || n > MAX_ORDER as f64 {
                (MAX_ORDER, true)
            } else {
                ((n as usize).max(2), false)
            }
        };
        let (magnet_coil, clamped_k1) = order(MAGNET_COIL_SLOPE);
        let (coil_coil, clamped_k2) = order(COIL_COIL_SLOPE);
        CoilOrders {
            magnet_coil,
            coil_coil,
            clamped: clamped_k1 || clamped_k2,
        }
    }
}

/// The rule's `B` for the magnet-coil integrals.
const MAGNET_COIL_SLOPE: f64 = 0.85;
/// The rule's `B` for the coil-coil integral.
const COIL_COIL_SLOPE: f64 = 0.72;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thin_coils_and_wide_gaps_need_few_points_thick_coils_at_small_gaps_many() {
        let thin = StackGeometry {
            magnet_ratio: 0.95,
            ..StackGeometry::default()
        };
        let thick = StackGeometry {
            magnet_ratio: 0.05,
            height: 0.003,
            ..StackGeometry::default()
        };
        let few = CoilOrders::for_tolerance(&thin, 0.016, 1e-4);
        let many = CoilOrders::for_tolerance(&thick, 0.001, 1e-8);
        assert!(few.magnet_coil <= 5 && few.coil_coil <= 5, "{few:?}");
        assert!(
            many.magnet_coil > 30 && many.coil_coil > 25 && !many.clamped,
            "{many:?}"
        );
        let beyond = CoilOrders::for_tolerance(&thick, 1e-5, 1e-10);
        assert_eq!(beyond.magnet_coil, MAX_ORDER);
        assert!(beyond.clamped);
    }
}
