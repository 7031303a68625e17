use hevis_dynamics::controller::*;
use hevis_dynamics::excitation::*;
use hevis_dynamics::isolator::*;
use hevis_dynamics::linear::*;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let iso = Isolator::new(IsolatorParams::default())?;
    println!(
        "gaps {:?} Fst {} fastest {} substeps {} R {}",
        iso.static_gaps(),
        iso.static_force(),
        iso.fastest_rate(),
        iso.substeps(25.0),
        iso.params().pneumatic.flow_resistance
    );
    let opts = HarmonicRunOptions::default();
    let pi = AccelerationPi {
        kp: args[0],
        ki: args[1],
    };
    let smc = AccelerationTwisting {
        gamma: args[2],
        r1: args[3],
        r2: args[4],
    };
    println!("pi stability {:?}", check_controller(&iso, &pi));
    for f in [3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 13.0, 20.0, 25.0] {
        let ex = HarmonicBase::new(0.5e-3, f)?;
        let t = Instant::now();
        let r = iso.harmonic_response(None, ex, &opts)?;
        let e0 = t.elapsed();
        let lin = passive_transmissibility(&iso, ex.angular_frequency())?;
        let t = Instant::now();
        let rp = iso.harmonic_response(Some(&pi), ex, &opts)?;
        let e1 = t.elapsed();
        let t = Instant::now();
        let rs = iso.harmonic_response(Some(&smc), ex, &opts)?;
        let e2 = t.elapsed();
        println!("f {f:5} off {:.4} lin {:.4} ({:?}) | pi {:.4} red {:.1}% I {:.3} settled {} {:?} | smc {:.4} red {:.1}% settled {} {:?}",
            r.transmissibility, lin, e0, rp.transmissibility, 100.0*(1.0-rp.transmissibility/r.transmissibility), rp.current_peak, rp.settled, e1,
            rs.transmissibility, 100.0*(1.0-rs.transmissibility/r.transmissibility), rs.settled, e2);
    }
    Ok(())
}
