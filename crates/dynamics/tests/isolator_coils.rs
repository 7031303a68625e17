//! The isolator's coils: the inductance matrix of the column against the coaxial-coil closed
//! forms computed here coil by coil, the parallel and series equivalents against their
//! two-coil closed forms, the uncoupled limit; and the coil's thermal transient integrated with
//! the plant against the network's steady closed form and the exact two-exponential solution
//! of its linear equations written out here.

use hevis_dynamics::controller::{Amplifier, ControllerKind, Gains};
use hevis_dynamics::excitation::HarmonicBase;
use hevis_dynamics::isolator::coils::{parallel_inductance, series_inductance};
use hevis_dynamics::isolator::{Connection, CurrentLoop, Isolator, IsolatorParams, StackCoils};
use hevis_magnetics::inductance::{is_positive_definite, mutual_inductance, self_inductance};
use hevis_magnetics::stack::ThermalSettings;
use hevis_magnetics::thermal::{copper_resistance, COPPER_ALPHA, REFERENCE_C};
use hevis_magnetics::Coil;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn the_column_matrix_is_symmetric_positive_definite_with_opposed_neighbours() {
    for stacks in [2, 3, 4] {
        let iso = Isolator::new(IsolatorParams {
            stacks,
            ..IsolatorParams::default()
        })
        .unwrap();
        let c = iso.coil_circuit().unwrap();
        let n = c.coils;
        assert_eq!(n, stacks);
        for i in 0..n {
            for j in 0..n {
                assert_eq!(c.matrix[i * n + j], c.matrix[j * n + i]);
                let sign = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
                assert!(sign * c.matrix[i * n + j] > 0.0, "winding sense {i} {j}");
            }
        }
        assert!(is_positive_definite(&c.matrix, n));
        assert!(c.adjacent_coupling() > 0.0 && c.adjacent_coupling() < 1.0);
        assert_eq!(c.next_coupling().is_some(), n > 2);
    }
}

/// Two coils placed here by hand from the stack geometry: the bottom stack fills `-e..0`, the
/// top one `z..z + e`.
fn hand_pair(coils: &StackCoils, gap: f64) -> (f64, f64) {
    let g = &coils.geometry;
    let turns = coils.winding().unwrap().turns;
    let coil = |z| Coil {
        r_inner: g.magnet_outer_radius(),
        r_outer: g.outer_radius,
        height: g.height,
        z_center: z,
        turns,
        current: 0.0,
    };
    let (a, b) = (coil(-0.5 * g.height), coil(gap + 0.5 * g.height));
    (
        self_inductance(&a).unwrap(),
        mutual_inductance(&a, &b).unwrap(),
    )
}

#[test]
fn two_coils_in_parallel_and_in_series_against_the_closed_forms() {
    let iso = Isolator::new(IsolatorParams::default()).unwrap();
    let gap = iso.static_gaps()[0];
    let coils = StackCoils::default();
    let (l, m) = hand_pair(&coils, gap);
    // Opposed winding sense: the terminal mutual inductance is -m.
    let mt = -m;
    let c = iso.coil_circuit().unwrap();
    assert!(rel(c.matrix[0], l) < 1e-14);
    assert!(rel(c.matrix[1], mt) < 1e-14);
    let parallel = (l * l - mt * mt) / (l + l - 2.0 * mt);
    assert!(rel(c.equivalent_inductance, parallel) < 1e-12);
    let r = coils.winding().unwrap().resistance();
    assert!(rel(c.equivalent_resistance, r / 2.0) < 1e-15);
    assert!(rel(c.time_constant, parallel / (r / 2.0)) < 1e-12);
    assert!(rel(c.coupling[1], mt / l) < 1e-14);
    let series = Isolator::new(IsolatorParams {
        coils: StackCoils {
            connection: Connection::Series,
            ..coils
        },
        ..IsolatorParams::default()
    })
    .unwrap()
    .coil_circuit()
    .unwrap();
    assert!(rel(series.equivalent_inductance, l + l + 2.0 * mt) < 1e-12);
    assert!(rel(series.equivalent_resistance, 2.0 * r) < 1e-15);
    // Two identical coils: both connections have the time constant (L + M) / R.
    assert!(rel(series.time_constant, c.time_constant) < 1e-12);
    // Unequal coils by the closed forms, directly.
    let (l1, l2, m12) = (2.0, 0.5, 0.3);
    let matrix = [l1, m12, m12, l2];
    let want = (l1 * l2 - m12 * m12) / (l1 + l2 - 2.0 * m12);
    assert!(rel(parallel_inductance(&matrix, 2).unwrap(), want) < 1e-15);
    assert!(rel(series_inductance(&matrix, 2), l1 + l2 + 2.0 * m12) < 1e-15);
    assert!(parallel_inductance(&[1.0, 2.0, 2.0, 1.0], 2).is_none());
    // The coupling's change over a 1 mm stroke (documented as about 3.5 %).
    let k_at = |z: f64| coils.circuit(&[z]).unwrap().adjacent_coupling();
    let (k0, up, down) = (k_at(gap), k_at(gap + 1e-3), k_at(gap - 1e-3));
    eprintln!("k {down} {k0} {up}");
    assert!(rel(up, k0) < 0.04 && rel(down, k0) < 0.04);
}

#[test]
fn without_coupling_the_coils_are_one_coil_n_times() {
    let (l, r) = (1.7, 260.0);
    for n in [2usize, 3, 5] {
        let mut m = vec![0.0; n * n];
        for i in 0..n {
            m[i * n + i] = l;
        }
        assert!(rel(parallel_inductance(&m, n).unwrap(), l / n as f64) < 1e-15);
        assert!(rel(series_inductance(&m, n), l * n as f64) < 1e-15);
        // tau = (L/n) / (R/n) = L / R, one coil's.
        assert!(rel((l / n as f64) / (r / n as f64), l / r) < 1e-15);
    }
    // Stacks 1 m apart (placed directly: the force law floats nothing there): the mutual
    // inductance all but vanishes and the column's time constant is one coil's L/R.
    let coils = StackCoils::default();
    let c = coils.circuit(&[1.0]).unwrap();
    let (l1, _) = hand_pair(&coils, 1.0);
    let r1 = coils.winding().unwrap().resistance();
    assert!(c.adjacent_coupling() < 1e-3, "{}", c.adjacent_coupling());
    assert!(rel(c.time_constant, l1 / r1) < 2e-3);
}

#[test]
fn the_coils_current_loop_is_the_circuits_time_constant() {
    let given = Isolator::new(IsolatorParams::default()).unwrap();
    let iso = Isolator::new(IsolatorParams {
        current_loop: CurrentLoop::Coils,
        ..IsolatorParams::default()
    })
    .unwrap();
    let tau = iso.params().amplifier.time_constant();
    assert_eq!(tau, given.coil_circuit().unwrap().time_constant);
    let c = given.coil_circuit().unwrap();
    eprintln!(
        "L {} H, M {} H, k {}, L_eq {} H, R_eq {} ohm, tau {} ms",
        c.matrix[0],
        c.matrix[1],
        c.coupling[1],
        c.equivalent_inductance,
        c.equivalent_resistance,
        tau * 1e3
    );
    assert!(tau > 1e-3 && tau < 1e-2, "{tau}");
    assert_eq!(iso.current_index(), Some(iso.plant_len() - 1));
    assert_eq!(given.current_index(), None);
}

/// The exact solution of `C_w T_w' = I² R20 (1 + alpha (T_w - 20)) - (T_w - T_h)/R_wh`,
/// `C_h T_h' = (T_w - T_h)/R_wh - (T_h - T_a)/R_ha` from `(w0, h0)` after `t`, by the
/// eigenvectors of the 2 x 2 matrix, and its two rates.
struct Exact {
    steady: [f64; 2],
    lambda: [f64; 2],
    vectors: [[f64; 2]; 2],
}

impl Exact {
    fn new(rwh: f64, rha: f64, cw: f64, ch: f64, ta: f64, loss20: f64) -> Exact {
        let g = loss20 * COPPER_ALPHA;
        let (a11, a12) = (-(1.0 / rwh - g) / cw, 1.0 / (rwh * cw));
        let (a21, a22) = (1.0 / (rwh * ch), -(1.0 / rwh + 1.0 / rha) / ch);
        let (b1, b2) = (
            loss20 * (1.0 - COPPER_ALPHA * REFERENCE_C) / cw,
            ta / (rha * ch),
        );
        // Steady: A x = -b.
        let det = a11 * a22 - a12 * a21;
        let steady = [(-b1 * a22 + b2 * a12) / det, (-b2 * a11 + b1 * a21) / det];
        let tr = a11 + a22;
        let disc = (tr * tr - 4.0 * det).sqrt();
        let lambda = [0.5 * (tr + disc), 0.5 * (tr - disc)];
        let vectors = lambda.map(|l| [a12, l - a11]);
        Exact {
            steady,
            lambda,
            vectors,
        }
    }

    fn at(&self, w0: f64, h0: f64, t: f64) -> [f64; 2] {
        let (d1, d2) = (w0 - self.steady[0], h0 - self.steady[1]);
        let [v, u] = self.vectors;
        let det = v[0] * u[1] - u[0] * v[1];
        let c1 = (d1 * u[1] - u[0] * d2) / det;
        let c2 = (v[0] * d2 - d1 * v[1]) / det;
        let (e1, e2) = ((self.lambda[0] * t).exp(), (self.lambda[1] * t).exp());
        [
            self.steady[0] + c1 * e1 * v[0] + c2 * e2 * u[0],
            self.steady[1] + c1 * e1 * v[1] + c2 * e2 * u[1],
        ]
    }
}

#[test]
fn the_coil_temperature_transient_at_a_saturated_current() {
    // A twisting sliding mode whose every command saturates the amplifier: |I| = I_max after
    // the first sample (where s = ds/dt = 0 at rest), so the copper loss is I_max² R(T_w).
    // Strong cooling puts the network's time constants at tenths of a second.
    let imax = 2.0;
    let thermal = ThermalSettings {
        heat_transfer: 3e5,
        winding_conductivity: 3e3,
        ..ThermalSettings::default()
    };
    let params = IsolatorParams {
        amplifier: Amplifier::new(1.0, imax, 0.0).unwrap(),
        coils: StackCoils {
            thermal,
            ..StackCoils::default()
        },
        ..IsolatorParams::default()
    };
    let iso = Isolator::new(params).unwrap();
    let gains = Gains {
        gamma: 5.0,
        r1: 10.0,
        r2: 5.0,
        ..Gains::default()
    };
    let controller = iso
        .controller(ControllerKind::Smc, &gains)
        .unwrap()
        .unwrap();
    let motion = HarmonicBase::new(0.2e-3, 5.0).unwrap();
    let net = *iso.thermal_network();
    let r20 = iso.coil_resistance();
    let (slow, fast) = net.time_constants_at(imax, r20).unwrap();
    assert!(slow < 1.0 && fast > 1e-3, "{slow} {fast}");
    let duration = 30.0 * slow;
    let series = iso
        .time_series(Some(controller.as_dyn()), &motion, None, duration, 1)
        .unwrap();
    assert!(series[5..].iter().all(|s| s.current.abs() == imax));
    let steady = net.steady(imax, r20).unwrap();
    let last = series.last().unwrap();
    assert!(steady.winding - net.ambient > 0.5, "a visible rise");
    assert!(
        (last.coil_temperature - steady.winding).abs() < 1e-6,
        "{} {}",
        last.coil_temperature,
        steady.winding
    );
    assert!((last.housing_temperature - steady.housing).abs() < 1e-6);
    assert!(rel(last.coil_resistance, steady.resistance) < 1e-12);
    // The whole transient after the first samples against the exact solution.
    let exact = Exact::new(
        net.winding_to_housing,
        net.housing_to_ambient,
        net.winding_capacity,
        net.housing_capacity,
        net.ambient,
        imax * imax * r20,
    );
    assert!((exact.steady[0] - steady.winding).abs() < 1e-9);
    let taus = [-1.0 / exact.lambda[0], -1.0 / exact.lambda[1]];
    assert!(
        rel(taus[0], slow) < 1e-10 && rel(taus[1], fast) < 1e-10,
        "{taus:?}"
    );
    let start = &series[5];
    let mut worst: f64 = 0.0;
    for s in &series[5..] {
        let [w, h] = exact.at(
            start.coil_temperature,
            start.housing_temperature,
            s.time - start.time,
        );
        worst = worst
            .max((s.coil_temperature - w).abs())
            .max((s.housing_temperature - h).abs());
        assert!(
            rel(
                s.coil_resistance,
                copper_resistance(r20, s.coil_temperature)
            ) < 1e-14
        );
    }
    eprintln!(
        "final {:.3e} K from the steady closed form, transient {worst:.3e} K from the exact solution, tau {slow} s {fast} s",
        last.coil_temperature - steady.winding
    );
    assert!(worst < 1e-7, "{worst} K");
}

#[test]
fn a_sweep_of_the_stroke_heats_the_coils_and_their_resistance_follows() {
    use hevis_dynamics::table::{IsolatorInputs, IsolatorOutputs, IsolatorStudy};
    use hevis_model::{Inputs, Study};
    let row = hevis_model::default_row(IsolatorInputs::table()).unwrap();
    let mut x = IsolatorInputs::from_row(&row);
    x.case = hevis_dynamics::Case::Force;
    x.controller = ControllerKind::Pid;
    let network = Isolator::new(IsolatorParams::default())
        .unwrap()
        .thermal_network()
        .to_owned();
    // The network's total resistance written out from the stack (c = 60 mm, e = 25 mm, coil
    // from d + b to c, k = 0.8, h = 25), not from the library.
    let (c, e): (f64, f64) = (0.06, 0.025);
    let ri = c / 12.0 + 0.6 * (c - c / 12.0);
    let (a2, b2) = (ri * ri, c * c);
    let w = b2 - a2;
    let rwh = (0.25 - a2 / (2.0 * w) + a2 * a2 * (c / ri).ln() / (w * w))
        / (core::f64::consts::TAU * 0.8 * e);
    let rha = 1.0 / (25.0 * core::f64::consts::TAU * c * e);
    assert!(rel(network.total_resistance(), rwh + rha) < 1e-12);
    eprintln!(
        "default network: {network:?}, time constants {:?} s",
        network.time_constants()
    );
    let mut last = (0.0, 0.0, 0.0);
    for amp_mm in [0.25, 0.5, 1.0] {
        x.amp = amp_mm * 1e-3;
        let mut out = IsolatorOutputs::default();
        let status = IsolatorStudy.evaluate(&x, &mut out);
        assert!(
            !matches!(status, hevis_model::Status::Failed(_)),
            "{status:?}"
        );
        let (i, r20) = (out.current_rms, out.coil_resistance);
        let t = out.coil_temperature.unwrap();
        // Independent route: iterate T -> T_a + I² R(T) R_th.
        let mut fixed = network.ambient;
        for _ in 0..500 {
            fixed = network.ambient
                + i * i * r20 * (1.0 + COPPER_ALPHA * (fixed - REFERENCE_C)) * (rwh + rha);
        }
        assert!((t - fixed).abs() < 1e-9, "{t} {fixed}");
        let hot = out.coil_resistance_hot.unwrap();
        assert!(rel(hot, r20 * (1.0 + COPPER_ALPHA * (t - REFERENCE_C))) < 1e-14);
        assert!(
            i > last.0 && t > last.1 && hot > last.2,
            "rises with the stroke"
        );
        last = (i, t, hot);
        // The continuous current's steady winding temperature is the limit.
        let ic = out.continuous_current;
        let s = network.steady(ic, r20).unwrap();
        assert!((s.winding - 155.0).abs() < 1e-6, "{}", s.winding);
        eprintln!(
            "amp {amp_mm} mm: I_rms {i} A, T {t} C, R {hot} ohm, I_c {ic} A, dF_c {} N",
            out.force_variation_continuous
        );
    }
}
