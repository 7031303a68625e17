use hevis_magnetics::{force::coil_self_inductance, quadrature::GaussLegendre, stack::*};
use std::time::Instant;
fn main() {
    let rule = GaussLegendre::new(8).unwrap();
    let pair = StackPair::new(StackGeometry::default(), StackMaterials::default(), &rule).unwrap();
    let n = 2000;
    let t = Instant::now();
    let mut a = 0.0;
    for i in 0..n {
        a += pair.coefficients(0.004 + i as f64 * 1e-9).k2;
    }
    println!(
        "coefficients {:.2} us",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let t = Instant::now();
    for i in 0..n {
        a += pair.magnet_force_and_slope(0.004 + i as f64 * 1e-9).1;
    }
    println!(
        "f0+slope {:.2} us",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let t = Instant::now();
    for i in 0..n {
        a += pair
            .equilibrium_gap(600.0 + i as f64 * 1e-6, (1e-4, 5e-2))
            .unwrap_or(0.0);
    }
    println!(
        "equilibrium {:.2} us",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let t = Instant::now();
    for i in 0..n {
        a += coil_self_inductance(0.0385, 0.06, 0.025 + i as f64 * 1e-9, 4000.0, &rule);
    }
    println!(
        "inductance {:.2} us",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let t = Instant::now();
    for i in 0..n {
        a += pair.report(0.004 + i as f64 * 1e-9, 1.0).force;
    }
    println!(
        "report {:.2} us  {a}",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
}
