//! Prints the numbers of the dynamics README: the hybrid damper's damping range, the passive
//! isolator's resonance, and the reductions hevis's default gains reach, harmonic (figures
//! 6.6c, 6.9c) and random (tables 6.1, 6.2), with and without the pneumatic tank.
//!
//! `cargo run --release -p hevis-dynamics --example dynamics_tables`

use hevis_dynamics::controller::{ControllerKind, Gains};
use hevis_dynamics::excitation::{HarmonicBase, RandomBase};
use hevis_dynamics::hybrid_damper::{HybridDamper, HybridDamperParams};
use hevis_dynamics::isolator::{HarmonicRunOptions, Isolator, IsolatorParams};
use hevis_dynamics::linear::check_controller;
use hevis_dynamics::Case;
use hevis_hydraulics::{Harmonic, HarmonicOptions};
use std::error::Error;

fn damper_range() -> Result<(), Box<dyn Error>> {
    println!("## Hybrid damper: total equivalent damping over R_ext (N s/m)");
    println!("| stroke | hydraulic c_v | friction c_r | c_E shorted | open circuit | shorted | without friction |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    let damper = HybridDamper::new(&HybridDamperParams::default())?;
    for (f, amp) in [
        (10.0, 4e-3),
        (10.0, 3.82e-3),
        (5.0, 4e-3),
        (15.0, 4e-3),
        (15.0, 12.7e-3),
    ] {
        let stroke = Harmonic::new(amp, f)?;
        let range = damper.damping_range(stroke, &HarmonicOptions::default())?;
        let hydraulic = range.open_circuit - range.friction;
        println!(
            "| {f} Hz, {} mm | {hydraulic:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {hydraulic:.1}-{:.1} |",
            amp * 1e3,
            range.friction,
            range.electromagnetic_short,
            range.open_circuit,
            range.short_circuit,
            hydraulic + range.electromagnetic_short
        );
    }
    Ok(())
}

fn passive_peak(iso: &Isolator) -> Result<(f64, f64), Box<dyn Error>> {
    let opts = HarmonicRunOptions::default();
    let mut best = (0.0, 0.0);
    let mut f = 3.0;
    while f <= 9.0 + 1e-9 {
        let t = iso
            .harmonic_response(None, HarmonicBase::new(0.5e-3, f)?, &opts)?
            .transmissibility;
        if t > best.1 {
            best = (f, t);
        }
        f += 0.05;
    }
    Ok(best)
}

fn harmonic_table(tank: bool) -> Result<(), Box<dyn Error>> {
    let gains = Gains::default();
    let opts = HarmonicRunOptions::default();
    let accel = Isolator::new(IsolatorParams {
        tank,
        ..Default::default()
    })?;
    let (f_peak, t_peak) = passive_peak(&accel)?;
    println!(
        "\n## Harmonic, 0.5 mm, tank {}: passive T_a peak {t_peak:.3} at {f_peak:.2} Hz",
        if tank { "on" } else { "off" }
    );
    println!("| case, controller | spectral radius | {f_peak:.2} Hz | 5 Hz | 10 Hz | 15 Hz | 20 Hz | 25 Hz |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for (case, kinds) in [
        (
            Case::Acceleration,
            &[ControllerKind::Off, ControllerKind::Pi, ControllerKind::Smc][..],
        ),
        (
            Case::Force,
            &[
                ControllerKind::Off,
                ControllerKind::Pid,
                ControllerKind::Smc,
                ControllerKind::Fl,
                ControllerKind::SmcBl,
                ControllerKind::SmcSt,
            ][..],
        ),
    ] {
        let iso = Isolator::new(IsolatorParams {
            case,
            tank,
            ..Default::default()
        })?;
        for &kind in kinds {
            let c = iso.controller(kind, &gains)?;
            let radius = match &c {
                Some(c) => match check_controller(&iso, c.as_dyn())? {
                    Some(s) => format!("{:.4}", s.spectral_radius),
                    None => "(smc)".to_string(),
                },
                None => String::new(),
            };
            let mut line = format!("| {case:?}, {} | {radius} |", kind.name());
            for f in [f_peak, 5.0, 10.0, 15.0, 20.0, 25.0] {
                let ex = HarmonicBase::new(0.5e-3, f)?;
                let off = iso.harmonic_response(None, ex, &opts)?;
                match &c {
                    None => line += &format!(" {:.4} |", off.transmissibility),
                    Some(c) => {
                        let on = iso.harmonic_response(Some(c.as_dyn()), ex, &opts)?;
                        line += &format!(
                            " {:.1} % (I {:.2} A) |",
                            100.0 * (1.0 - on.transmissibility / off.transmissibility),
                            on.current_peak
                        );
                    }
                }
            }
            println!("{line}");
        }
    }
    Ok(())
}

fn random_table(tank: bool) -> Result<(), Box<dyn Error>> {
    let gains = Gains::default();
    println!(
        "\n## Random 5-30 Hz, 0.2 mm RMS, 100 components, 2 s + 8 s, tank {}: RMS ratio (reduction), seeds 1-5",
        if tank { "on" } else { "off" }
    );
    println!("| case | controller | seed 1 | mean over seeds 1-5 | reduction (seed 1) | mean reduction |");
    println!("| --- | --- | --- | --- | --- | --- |");
    for (case, kinds) in [
        (
            Case::Acceleration,
            &[ControllerKind::Off, ControllerKind::Smc, ControllerKind::Pi][..],
        ),
        (
            Case::Force,
            &[
                ControllerKind::Off,
                ControllerKind::Smc,
                ControllerKind::Fl,
                ControllerKind::SmcBl,
                ControllerKind::SmcSt,
                ControllerKind::Pid,
            ][..],
        ),
    ] {
        let iso = Isolator::new(IsolatorParams {
            case,
            tank,
            ..Default::default()
        })?;
        let mut off = Vec::new();
        for seed in 1..=5 {
            let motion = RandomBase::new(5.0, 30.0, 100, 0.2e-3, seed)?;
            off.push(
                iso.random_response(None, &motion, 2.0, 8.0)?
                    .transmissibility,
            );
        }
        for &kind in kinds {
            let c = iso.controller(kind, &gains)?;
            let mut on = Vec::new();
            for seed in 1..=5 {
                let motion = RandomBase::new(5.0, 30.0, 100, 0.2e-3, seed)?;
                on.push(
                    iso.random_response(c.as_ref().map(|c| c.as_dyn()), &motion, 2.0, 8.0)?
                        .transmissibility,
                );
            }
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
            let reductions: Vec<f64> = on
                .iter()
                .zip(&off)
                .map(|(a, b)| 100.0 * (1.0 - a / b))
                .collect();
            println!(
                "| {case:?} | {} | {:.4} | {:.4} | {:.1} % | {:.1} % |",
                kind.name(),
                on[0],
                mean(&on),
                reductions[0],
                mean(&reductions)
            );
        }
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    damper_range()?;
    for tank in [true, false] {
        harmonic_table(tank)?;
        random_table(tank)?;
    }
    Ok(())
}
