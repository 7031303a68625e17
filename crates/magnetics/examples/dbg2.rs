//! timing scratch
use hevis_magnetics::{quadrature::GaussLegendre, stack::*};
use std::time::Instant;
fn main() {
    let rule = GaussLegendre::new(8).unwrap();
    let pair = StackPair::new(StackGeometry::default(), StackMaterials::default(), &rule).unwrap();
    for z in [1e-4, 1e-3, 4e-3, 1.1e-2, 2.5e-2, 5e-2] {
        let n = 2000;
        let t = Instant::now();
        let mut a = 0.0;
        for i in 0..n {
            a += pair.magnet_force_and_slope(z + i as f64 * 1e-12).1;
        }
        println!(
            "z={z:e}: {:.2} us {a:e}",
            t.elapsed().as_secs_f64() / n as f64 * 1e6
        );
    }
}
