//! Print the thesis prototype's lumped and dynamic figures (the numbers quoted in the damper
//! README): `cargo run --release -p hevis-magnetics --example tubular_prototype`.

use hevis_magnetics::tubular::{
    evaluate, AtanBh, Connection, DynamicOptions, Excitation, FluxProfile, IronModel, Model,
    TubularDamper,
};

fn show(label: &str, design: &TubularDamper, excitation: &Excitation, model: Model) {
    match evaluate(design, excitation, model) {
        Ok(e) => println!(
            "{label:<48} Bm {:.4} T  tube {:.3} T  N {:.0}  R {:.3} ohm  L {:.3} mH  kv {:.2}  \
             c_short {:.1}  Fmax {:.1} N  c_peak {:.1}  c_eq {:.1}  P {:.2} W  thesis {:.0}",
            e.bm_t,
            e.tube_flux_density_t,
            e.turns,
            e.coil_resistance_ohm,
            e.coil_inductance_h * 1e3,
            e.kv_v_s_per_m,
            e.damping_short_n_s_per_m,
            e.force_max_n,
            e.damping_peak_n_s_per_m,
            e.damping_energy_n_s_per_m,
            e.power_mean_w,
            e.damping_short_thesis_n_s_per_m
        ),
        Err(err) => println!("{label}: {err}"),
    }
}

fn main() {
    let dynamic = Model::Dynamic(DynamicOptions::default());
    let designed = TubularDamper::default();
    let built = TubularDamper::built_prototype();
    let saturating = |d: &TubularDamper| TubularDamper {
        iron: IronModel::Atan(AtanBh::default()),
        ..d.clone()
    };
    let smoothed = |d: &TubularDamper| TubularDamper {
        flux_profile: FluxProfile::Smoothed {
            half_width: 24.27e-3 - 19.05e-3,
        },
        ..d.clone()
    };
    let fig38 = Excitation::default();
    let design_point = Excitation {
        frequency: 15.0,
        amplitude: 12.7e-3,
        ..fig38
    };
    for (name, ex) in [("10 Hz 3.82 mm", fig38), ("15 Hz 12.7 mm", design_point)] {
        println!("== {name}");
        for (label, d) in [
            ("designed, linear, square", designed.clone()),
            ("designed, atan, square", saturating(&designed)),
            ("designed, linear, smoothed", smoothed(&designed)),
            ("designed, atan, smoothed", smoothed(&saturating(&designed))),
            ("built, linear, square", built.clone()),
            ("built, atan, square", saturating(&built)),
            ("built, linear, smoothed", smoothed(&built)),
            ("built, atan, smoothed", smoothed(&saturating(&built))),
        ] {
            show(&format!("{label} lumped"), &d, &ex, Model::Lumped);
            show(&format!("{label} dynamic"), &d, &ex, dynamic);
        }
    }
    println!("== connections, built, linear, square, 10 Hz 4.03 mm, r = R_ext / R_branch = 1");
    for conn in [Connection::Standard, Connection::Star, Connection::Delta] {
        let r_branch = if conn == Connection::Standard {
            7.0
        } else {
            35.0
        };
        let ex = Excitation {
            frequency: 10.0,
            amplitude: 4.03e-3,
            load_resistance: r_branch,
            connection: conn,
        };
        show(&format!("{conn:?}"), &built, &ex, dynamic);
    }
}
