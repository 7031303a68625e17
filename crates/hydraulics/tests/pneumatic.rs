//! Pneumatic spring: time-domain responses against the closed-form dynamic stiffness.

use hevis_hydraulics::harmonic::HarmonicOptions;
use hevis_hydraulics::pneumatic::{NishimuraSpring, PneumaticSpringParams, PolytropicAirSpring};
use hevis_hydraulics::{Harmonic, HydraulicsError};

/// Enough cycles for the start-up transient, which decays at the loss-peak rate, to fall
/// below 1e-9.
fn settled_options(frequency: f64, decay_rate: f64) -> HarmonicOptions {
    let settle_time = 21.0 / decay_rate;
    HarmonicOptions {
        settle_cycles: (settle_time * frequency).ceil() as usize + 1,
        recorded_cycles: 1,
        relative_tolerance: 1e-10,
        ..Default::default()
    }
}

fn relative_error(a: nalgebra::Complex<f64>, b: nalgebra::Complex<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn nishimura_time_domain_matches_closed_form_stiffness() {
    let params = PneumaticSpringParams {
        effective_area_slope: 0.02,
        ..Default::default()
    };
    let coefficients = params.nishimura().unwrap();
    let spring = NishimuraSpring { coefficients };
    let decay = coefficients.loss_peak_angular_frequency();
    for frequency in [0.5, 3.0, 20.0] {
        let ex = Harmonic::new(2e-3, frequency).unwrap();
        let r = spring
            .simulate_harmonic(ex, &settled_options(frequency, decay))
            .unwrap();
        let expected = coefficients.dynamic_stiffness(ex.angular_frequency());
        let err = relative_error(r.dynamic_stiffness(), expected);
        eprintln!(
            "nishimura {frequency} Hz: K = {expected:.6e}, relative error {err:.2e}, steps {}",
            r.stats.steps
        );
        assert!(
            err < 1e-6,
            "{frequency} Hz: {} vs {expected}: {err}",
            r.dynamic_stiffness()
        );
    }
}

/// The nonlinear two-volume model at a stroke of 1e-6 of the spring's height: its first
/// harmonic departs from the linearisation by the square of that, far below 1e-6.
#[test]
fn polytropic_model_linearises_to_nishimura() {
    let params = PneumaticSpringParams {
        effective_area_slope: 0.02,
        ..Default::default()
    };
    let coefficients = params.nishimura().unwrap();
    let spring = PolytropicAirSpring::new(params).unwrap();
    let height = params.spring_volume / params.effective_area;
    let decay = coefficients.loss_peak_angular_frequency();
    for frequency in [0.5, 3.0, 20.0] {
        let ex = Harmonic::new(1e-6 * height, frequency).unwrap();
        let r = spring
            .simulate_harmonic(ex, &settled_options(frequency, decay))
            .unwrap();
        let expected = coefficients.dynamic_stiffness(ex.angular_frequency());
        let err = relative_error(r.dynamic_stiffness(), expected);
        eprintln!(
            "polytropic {frequency} Hz: relative error {err:.2e}, steps {}",
            r.stats.steps
        );
        assert!(
            err < 1e-6,
            "{frequency} Hz: {} vs {expected}: {err}",
            r.dynamic_stiffness()
        );
        let static_force = coefficients.static_force();
        assert!((r.mean_force() / static_force - 1.0).abs() < 1e-6);
    }
}

#[test]
fn stiffness_limits_are_one_volume_and_spring_alone() {
    let p = PneumaticSpringParams::default();
    let c = p.nishimura().unwrap();
    let a2 = p.effective_area * p.effective_area;
    let low = c.dynamic_stiffness(0.0);
    let one_volume =
        p.polytropic_index * a2 * p.initial_pressure / (p.spring_volume + p.tank_volume);
    assert!((low.re / one_volume - 1.0).abs() < 1e-12 && low.im == 0.0);
    let high = c.dynamic_stiffness(1e12);
    let spring_alone = p.polytropic_index * a2 * p.initial_pressure / p.spring_volume;
    assert!((high.re / spring_alone - 1.0).abs() < 1e-9);
    // the loss (imaginary part) peaks where (1 + lambda) k1 = w c_n
    let w = c.loss_peak_angular_frequency();
    let peak = c.dynamic_stiffness(w).im;
    assert!(c.dynamic_stiffness(0.9 * w).im < peak && c.dynamic_stiffness(1.1 * w).im < peak);
}

#[test]
fn bad_parameters_are_named() {
    let p = PneumaticSpringParams {
        initial_pressure: 0.5e5,
        ..Default::default()
    };
    assert!(matches!(
        p.nishimura(),
        Err(HydraulicsError::BelowAtmospheric {
            name: "initial_pressure",
            ..
        })
    ));
    let p = PneumaticSpringParams {
        tank_volume: -1.0,
        ..Default::default()
    };
    assert!(matches!(
        p.nishimura(),
        Err(HydraulicsError::BadParameter {
            name: "tank_volume",
            ..
        })
    ));
    let p = PneumaticSpringParams {
        effective_area: 0.0,
        ..Default::default()
    };
    assert!(PolytropicAirSpring::new(p).is_err());
    let spring = PolytropicAirSpring::new(PneumaticSpringParams::default()).unwrap();
    assert!(spring
        .simulate_harmonic(
            Harmonic::new(1.0, 1.0).unwrap(),
            &HarmonicOptions::default()
        )
        .is_err());
}
