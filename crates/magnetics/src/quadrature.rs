//! Gauss-Legendre quadrature rules, computed once and held on the stack.
//!
//! Thick coils are radial integrals of thin current sheets; the kernels take a
//! [`GaussLegendre`] rule by reference so a sweep builds it once and no kernel allocates.
//! Nodes are the roots of `P_n`, found by Newton's method from Tricomi's initial guess and
//! polished to machine precision; weights are `2 / ((1 - x²) P_n'(x)²)`. The rule integrates
//! polynomials of degree `2n - 1` exactly (checked in the tests).

use crate::GeometryError;

/// The largest order a [`GaussLegendre`] rule supports.
pub const MAX_ORDER: usize = 64;

/// An `n`-point Gauss-Legendre rule on `[-1, 1]`, `1 <= n <= MAX_ORDER`.
#[derive(Clone, Copy, Debug)]
pub struct GaussLegendre {
    order: usize,
    nodes: [f64; MAX_ORDER],
    weights: [f64; MAX_ORDER],
}

impl GaussLegendre {
    /// The `order`-point rule; an order of 0 or above [`MAX_ORDER`] is an error.
    pub fn new(order: usize) -> Result<Self, GeometryError> {
        if order == 0 || order > MAX_ORDER {
            return Err(GeometryError::BadOrder {
                order,
                max: MAX_ORDER,
            });
        }
        let mut nodes = [0.0; MAX_ORDER];
        let mut weights = [0.0; MAX_ORDER];
        let n = order as f64;
        for i in 0..order.div_ceil(2) {
            // Tricomi's approximation to the i-th largest root, then Newton.
            let theta = core::f64::consts::PI * (4.0 * i as f64 + 3.0) / (4.0 * n + 2.0);
            let mut x = (1.0 - (n - 1.0) / (8.0 * n * n * n)) * theta.cos();
            let mut derivative = 1.0;
            for _ in 0..100 {
                let (p, dp) = legendre_and_derivative(order, x);
                derivative = dp;
                let dx = p / dp;
                x -= dx;
                if dx.abs() <= 1e-17 {
                    break;
                }
            }
            let (_, dp) = legendre_and_derivative(order, x);
            if dp.is_finite() {
                derivative = dp;
            }
            let w = 2.0 / ((1.0 - x * x) * derivative * derivative);
            nodes[i] = x;
            weights[i] = w;
            nodes[order - 1 - i] = -x;
            weights[order - 1 - i] = w;
        }
        if order % 2 == 1 {
            nodes[order / 2] = 0.0;
        }
        Ok(GaussLegendre {
            order,
            nodes,
            weights,
        })
    }

    /// The number of points.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Nodes and weights mapped onto `[a, b]`: `∫_a^b f ≈ Σ w_i f(x_i)`.
    pub fn on_interval(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let half = 0.5 * (b - a);
        let mid = 0.5 * (a + b);
        self.nodes[..self.order]
            .iter()
            .zip(&self.weights[..self.order])
            .map(move |(&x, &w)| (mid + half * x, half * w))
    }

    /// `∫_a^b f(x) dx` by this rule.
    pub fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        self.on_interval(a, b).map(|(x, w)| w * f(x)).sum()
    }
}

/// The `order`-point rule from a table built once per process (orders `1..=MAX_ORDER`), for
/// kernels that pick their own order and must not rebuild a rule per call.
pub fn shared_rule(order: usize) -> &'static GaussLegendre {
    static RULES: std::sync::OnceLock<Vec<GaussLegendre>> = std::sync::OnceLock::new();
    let rules = RULES.get_or_init(|| {
        (1..=MAX_ORDER)
            .map(|n| GaussLegendre::new(n).expect("orders 1..=MAX_ORDER are valid"))
            .collect()
    });
    &rules[order.clamp(1, MAX_ORDER) - 1]
}

/// `P_n(x)` and `P_n'(x)` by the three-term recurrence.
fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    for k in 2..=n {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    if n == 0 {
        return (1.0, 0.0);
    }
    let n = n as f64;
    (p1, n * (x * p1 - p0) / (x * x - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_polynomials_up_to_degree_2n_minus_1() {
        for order in [1, 2, 3, 5, 8, 13, 32, 64] {
            let rule = GaussLegendre::new(order).expect("valid order");
            for degree in 0..2 * order {
                let got = rule.integrate(0.0, 1.0, |x| x.powi(degree as i32));
                let want = 1.0 / (degree as f64 + 1.0);
                assert!(
                    (got - want).abs() <= 4e-15,
                    "order {order} degree {degree}: {got}"
                );
            }
        }
    }

    #[test]
    fn rejects_bad_orders() {
        assert!(GaussLegendre::new(0).is_err());
        assert!(GaussLegendre::new(MAX_ORDER + 1).is_err());
    }
}
