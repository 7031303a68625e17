//! Eq 4.1's single circuit against the coil-by-coil model it stands for: the time-domain
//! simulation of every coil's circuit (`hevis_magnetics::tubular::dynamic`), driven by the same
//! sinusoidal relative motion, must give the same energy-equivalent damping (mean force per
//! velocity) and the same mean load power within 1 % for every connection, centred and offset
//! armatures, small and large strokes, and frequencies where the inductance matters; delta
//! within 3 % at the wheel-hop frequency (its circulating loop's time constant differs from the
//! loaded channels', and eq 4.1 has one).

use hevis_codesign::SingleCircuit;
use hevis_magnetics::tubular::dynamic::{simulate, DynamicOptions, Workspace};
use hevis_magnetics::tubular::{Connection, TubularDamper};

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_single_circuit_gives_the_coil_by_coil_force_and_power() {
    let options = DynamicOptions {
        steps_per_cycle: 4096,
        cycles: 1,
    };
    let mut workspace = Workspace::default();
    let mut worst = 0.0f64;
    for (scale, offset, poles) in [(1.0, 0.0, 4), (1.0, 3.0e-3, 4), (1.4, -2.0e-3, 6)] {
        let damper = TubularDamper {
            scale,
            armature_offset: offset,
            poles,
            ..TubularDamper::default()
        };
        let machine = damper.build().expect("a valid damper");
        for connection in [Connection::Standard, Connection::Star, Connection::Delta] {
            for ratio in [0.3, 1.0, 3.0] {
                for (frequency, amplitude) in [(1.0, 1.0e-3), (1.5, 8.0e-3), (8.0, 4.0e-3)] {
                    let circuit =
                        SingleCircuit::derive(&machine, connection, ratio, amplitude).unwrap();
                    let (coil_by_coil, _) = simulate(
                        &machine,
                        connection,
                        circuit.branch_load,
                        frequency,
                        amplitude,
                        &options,
                        &mut workspace,
                    )
                    .unwrap();
                    let omega = 2.0 * std::f64::consts::PI * frequency;
                    let (damping, power) = circuit.sinusoidal(omega, amplitude);
                    let case = format!(
                        "{connection:?} scale {scale} offset {offset} poles {poles} \
                         R_l/R_c {ratio} f {frequency} A {amplitude}"
                    );
                    let e_force = relative(damping, coil_by_coil.damping_energy);
                    let e_power = relative(power, coil_by_coil.power_load_mean);
                    // Delta's circulating loop has its own time constant, which eq 4.1's one
                    // L_c matches to first order only (crate::circuit): exact at low
                    // frequency, 1 % up to the body mode, a few per cent at the wheel hop.
                    let tolerance = if connection == Connection::Delta && frequency > 2.0 {
                        0.03
                    } else {
                        0.01
                    };
                    assert!(e_force < tolerance, "force {e_force:.2e}: {case}");
                    assert!(e_power < tolerance, "power {e_power:.2e}: {case}");
                    if connection != Connection::Delta || frequency <= 2.0 {
                        worst = worst.max(e_force).max(e_power);
                    }
                }
            }
        }
    }
    eprintln!("largest relative difference within 1 %: {worst:.2e}");
}
