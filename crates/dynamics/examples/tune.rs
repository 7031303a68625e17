use hevis_dynamics::controller::*;
use hevis_dynamics::excitation::*;
use hevis_dynamics::isolator::*;
use hevis_dynamics::linear::*;

fn eval(iso: &Isolator, c: &dyn Controller) -> String {
    let opts = HarmonicRunOptions::default();
    let stab = check_controller(iso, c).map(|s| s.map(|s| s.spectral_radius));
    let mut s = format!("{:?} ", stab);
    for f in [5.0, 10.0, 25.0] {
        let ex = HarmonicBase::new(0.5e-3, f).unwrap();
        let off = iso.harmonic_response(None, ex, &opts).unwrap();
        match iso.harmonic_response(Some(c), ex, &opts) {
            Ok(on) => {
                s += &format!(
                    "{f}Hz {:.1}% (rms {:.1}%) I {:.2} | ",
                    100.0 * (1.0 - on.transmissibility / off.transmissibility),
                    100.0 * (1.0 - on.output_rms / off.output_rms),
                    on.current_peak
                )
            }
            Err(e) => s += &format!("{f}Hz ERR {e} | "),
        }
    }
    let rb = RandomBase::new(5.0, 30.0, 100, 0.2e-3, 1).unwrap();
    let off = iso.random_response(None, &rb, 2.0, 8.0).unwrap();
    match iso.random_response(Some(c), &rb, 2.0, 8.0) {
        Ok(on) => {
            s += &format!(
                "random off {:.4} on {:.4} red {:.1}% I {:.2}",
                off.transmissibility,
                on.transmissibility,
                100.0 * (1.0 - on.transmissibility / off.transmissibility),
                on.current_peak
            )
        }
        Err(e) => s += &format!("random ERR {e}"),
    }
    s
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let g: Vec<f64> = a[1..].iter().map(|s| s.parse().unwrap()).collect();
    let acc = Isolator::new(IsolatorParams::default()).unwrap();
    let force = Isolator::new(IsolatorParams {
        case: Case::Force,
        ..Default::default()
    })
    .unwrap();
    let s = match a[0].as_str() {
        "pi" => eval(&acc, &AccelerationPi { kp: g[0], ki: g[1] }),
        "smca" => eval(
            &acc,
            &AccelerationTwisting {
                gamma: g[0],
                r1: g[1],
                r2: g[2],
            },
        ),
        "pid" => eval(
            &force,
            &ForcePid {
                kp: g[0],
                ki: g[1],
                kd: g[2],
            },
        ),
        "smcf" => eval(
            &force,
            &ForceTwisting {
                lambda: g[0],
                r3: g[1],
                r4: g[2],
            },
        ),
        "fl" => eval(
            &force,
            &FeedbackLinearization {
                pid: ForcePid {
                    kp: g[0],
                    ki: g[1],
                    kd: g[2],
                },
                model: force.params().force_model,
                air: *force.air_spring(),
                friction: force.params().friction,
                amplifier_gain: 1.0,
            },
        ),
        _ => panic!(),
    };
    println!("{} {:?}: {s}", a[0], g);
}
