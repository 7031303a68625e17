//! Convergence of the thick-coil force against the Gauss-Legendre order of its radial quadrature.
use hevis_magnetics::{force::body_force, quadrature::GaussLegendre, Body, Coil, Magnet};
fn main() {
    let mag = Body::Magnet(Magnet {
        r_inner: 0.005,
        r_outer: 0.035,
        height: 0.025,
        z_center: 0.0,
        polarization: 1.3,
    });
    let c1 = Body::Coil(Coil {
        r_inner: 0.035,
        r_outer: 0.06,
        height: 0.025,
        z_center: 0.0,
        turns: 300.0,
        current: 1.0,
    });
    let c2 = Body::Coil(Coil {
        r_inner: 0.035,
        r_outer: 0.06,
        height: 0.025,
        z_center: 0.029,
        turns: 300.0,
        current: 1.0,
    });
    let m2 = Body::Magnet(Magnet {
        r_inner: 0.005,
        r_outer: 0.035,
        height: 0.025,
        z_center: 0.029,
        polarization: -1.3,
    });
    let c3 = Body::Coil(Coil {
        r_inner: 0.02,
        r_outer: 0.05,
        height: 0.025,
        z_center: 0.029,
        turns: 300.0,
        current: 1.0,
    });
    let refr = GaussLegendre::new(64).unwrap();
    for (name, a, b) in [
        ("mag-coil2", &mag, &c2),
        ("coil1-mag2", &c1, &m2),
        ("coil-coil", &c1, &c2),
        ("mag-coil3(overlap r)", &mag, &c3),
        ("coil1-coil3", &c1, &c3),
    ] {
        let r = body_force(a, b, &refr);
        print!("{name:22} ref {r:.15e}:");
        for n in [2, 3, 4, 6, 8, 12, 16] {
            let f = body_force(a, b, &GaussLegendre::new(n).unwrap());
            print!(" {n}:{:.1e}", (f / r - 1.0).abs());
        }
        println!();
    }
}
