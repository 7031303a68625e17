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
    let iso = Isolator::new(IsolatorParams {
        case: Case::Force,
        ..Default::default()
    })?;
    println!(
        "gaps {:?} Fst {} substeps {}",
        iso.static_gaps(),
        iso.static_force(),
        iso.substeps(25.0)
    );
    let opts = HarmonicRunOptions::default();
    let pid = ForcePid {
        kp: args[0],
        ki: args[1],
        kd: args[2],
    };
    let smc = ForceTwisting {
        lambda: args[3],
        r3: args[4],
        r4: args[5],
    };
    let air = *iso.air_spring();
    let fl = FeedbackLinearization {
        pid: ForcePid {
            kp: args[6],
            ki: args[7],
            kd: args[8],
        },
        model: iso.params().force_model,
        air,
        friction: iso.params().friction,
        amplifier_gain: 1.0,
    };
    println!("pid stability {:?}", check_controller(&iso, &pid));
    println!("fl stability {:?}", check_controller(&iso, &fl));
    for f in [3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 25.0] {
        let ex = HarmonicBase::new(0.5e-3, f)?;
        let r = iso.harmonic_response(None, ex, &opts)?;
        let lin = passive_transmissibility(&iso, ex.angular_frequency())?;
        let t = Instant::now();
        let rp = iso.harmonic_response(Some(&pid), ex, &opts)?;
        let e1 = t.elapsed();
        let t = Instant::now();
        let rs = iso.harmonic_response(
            Some(&smc),
            ex,
            &HarmonicRunOptions {
                max_settle_time: 3.0,
                ..opts
            },
        )?;
        let e2 = t.elapsed();
        let rf = iso.harmonic_response(Some(&fl), ex, &opts)?;
        println!("f {f:5} off {:.4} lin {:.4} | pid {:.4} red {:.1}% I {:.3} {} {:?} | smc {:.4} red {:.1}% rms {:.4} {} {:?} | fl {:.4} red {:.1}% {}",
            r.transmissibility, lin, rp.transmissibility, 100.0*(1.0-rp.transmissibility/r.transmissibility), rp.current_peak, rp.settled, e1,
            rs.transmissibility, 100.0*(1.0-rs.transmissibility/r.transmissibility), rs.output_rms / r.output_rms, rs.settled, e2,
            rf.transmissibility, 100.0*(1.0-rf.transmissibility/r.transmissibility), rf.settled);
    }
    Ok(())
}
