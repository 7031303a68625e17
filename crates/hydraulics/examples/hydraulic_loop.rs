//! Writes the default twin-tube damper's loop at a given stroke as CSV and prints the
//! equivalent damping, with the step counts of the implicit and explicit integrators.
//!
//! `cargo run --release -p hevis-hydraulics --example hydraulic_loop -- [FREQ_HZ] [AMP_MM] [OUT.csv]`

use std::error::Error;

use hevis_hydraulics::harmonic::{HarmonicOptions, Method};
use hevis_hydraulics::{Harmonic, TwinTubeDamper, TwinTubeParams};

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let frequency: f64 = args.first().map(|s| s.parse()).transpose()?.unwrap_or(10.0);
    let amplitude_mm: f64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(4.0);
    let out = args
        .get(2)
        .cloned()
        .unwrap_or_else(|| "hydraulic_loop.csv".to_string());

    let damper = TwinTubeDamper::new(TwinTubeParams::default())?;
    let excitation = Harmonic::new(amplitude_mm * 1e-3, frequency)?;
    let options = HarmonicOptions::default();
    let response = damper.simulate_harmonic(excitation, &options)?;

    let mut writer = csv::Writer::from_path(&out)?;
    writer.write_record([
        "time_s",
        "displacement_m",
        "velocity_m_per_s",
        "force_N",
        "pressure_b_Pa",
        "pressure_c_Pa",
        "pressure_d_Pa",
        "pressure_e_Pa",
    ])?;
    for (s, p) in response.samples.iter().zip(response.sample_states()) {
        let row = [
            s.time,
            s.displacement,
            s.velocity,
            s.force,
            p[0],
            p[1],
            p[2],
            p[3],
        ];
        writer.write_record(row.iter().map(|v| v.to_string()))?;
    }
    writer.flush()?;

    println!(
        "equivalent_damping_N_s_per_m {}",
        response.equivalent_damping()
    );
    let cycles = (options.settle_cycles + options.recorded_cycles) as f64;
    for (name, method) in [
        ("bdf", Method::Bdf),
        ("tr-bdf2", Method::TrBdf2),
        ("esdirk34", Method::Esdirk34),
        ("tsit45 (explicit)", Method::Tsit45),
    ] {
        let start = std::time::Instant::now();
        let r = damper.simulate_harmonic(excitation, &HarmonicOptions { method, ..options })?;
        let elapsed = start.elapsed().as_secs_f64();
        println!(
            "{name}: rtol {} steps/cycle {:.0} rejected/cycle {:.0} rhs/cycle {:.0} time/cycle {:.3} ms c_eq {}",
            options.relative_tolerance,
            r.stats.steps as f64 / cycles,
            r.stats.rejected as f64 / cycles,
            r.stats.rhs_evaluations as f64 / cycles,
            1e3 * elapsed / cycles,
            r.equivalent_damping()
        );
    }
    eprintln!("wrote {out}");
    Ok(())
}
