//! `hevis sweep codesign`'s table against independent references: the flags it shares with
//! `sweep damper` and `sweep suspension` are theirs; with `--mass-convention none` it gives
//! `sweep suspension`'s numbers bit for bit at the derived `k_v`, `R_c`, `alpha`; the masses are
//! the ring volumes of the geometry by hand; the thesis prototype's constants; failures and
//! notes are rows, never panics or silent NaN.

use hevis_codesign::{CodesignInputs, CodesignOutputs, CodesignStudy, MassConvention};
use hevis_magnetics::tubular::{DamperInputs, TubularDamper};
use hevis_model::{default_row, model, validate, Inputs, Outputs, Status};
use hevis_suspension::table::{SuspensionInputs, SuspensionStudy};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The default row with `changes` (column, value in the flag's unit; a choice by name).
fn row(changes: &[(&str, &str)]) -> Vec<f64> {
    let table = CodesignInputs::table();
    let mut row = default_row(table).expect("constant defaults");
    for (name, text) in changes {
        let k = table
            .iter()
            .position(|i| i.name == *name)
            .unwrap_or_else(|| panic!("no input {name}"));
        row[k] = match table[k].choices().iter().position(|c| c == text) {
            Some(index) => index as f64,
            None => text.parse().unwrap(),
        };
    }
    row
}

/// Evaluates a row: the outputs and the status.
fn evaluate(row: &[f64]) -> (CodesignOutputs, Status) {
    let m = model(CodesignStudy);
    m.check(row).unwrap();
    let mut out = vec![f64::NAN; CodesignOutputs::TABLE.len()];
    let status = m.evaluate(row, &mut out);
    (CodesignOutputs::from_row(&out), status)
}

fn ok(changes: &[(&str, &str)]) -> CodesignOutputs {
    let (out, status) = evaluate(&row(changes));
    assert_eq!(status, Status::Ok, "{changes:?}");
    out
}

#[test]
fn the_table_is_consistent_and_shares_the_damper_and_car_flags() {
    validate(model(CodesignStudy).as_ref()).unwrap();
    let mine = CodesignInputs::table();
    let shared = |other: &[hevis_model::Input], skip: &[&str]| {
        let mut count = 0;
        for theirs in other {
            if let Some(input) = mine.iter().find(|i| i.name == theirs.name) {
                assert_eq!(input.help, theirs.help, "{}", input.name);
                assert_eq!(input.unit, theirs.unit, "{}", input.name);
                assert_eq!(
                    input.default_text(),
                    theirs.default_text(),
                    "{}",
                    input.name
                );
                assert_eq!(input.kind, theirs.kind, "{}", input.name);
                assert_eq!(input.aliases, theirs.aliases, "{}", input.name);
                assert_eq!(input.below, theirs.below, "{}", input.name);
                count += 1;
            } else {
                assert!(skip.contains(&theirs.name), "{} is missing", theirs.name);
            }
        }
        count
    };
    let damper_only = [
        "freq_hz",
        "amp_mm",
        "r_ext_ohm",
        "model",
        "steps_per_cycle",
        "cycles",
        "mesh_density",
        "fem_order",
        "error_estimate",
        "newton_max",
        "tube_overhang_mm",
        "fem_positions",
        // The damper's continuous rating and demagnetisation check; the co-design keeps its
        // own temperature-rise estimate and shares only the convective coefficient.
        "ambient_C",
        "winding_limit_C",
        "winding_conductivity_W_per_m_K",
        "demag_samples",
        "coercivity_kA_per_m",
        "coercivity_coefficient_pct_per_K",
    ];
    assert_eq!(shared(DamperInputs::table(), &damper_only), 27);
    assert_eq!(
        shared(SuspensionInputs::table(), &["rc", "kv", "alpha"]),
        11
    );
    // The damper mapping is sweep damper's.
    let damper_row = default_row(DamperInputs::table()).unwrap();
    let (design, _, _) = DamperInputs::from_row(&damper_row).design();
    assert_eq!(CodesignInputs::from_row(&row(&[])).damper(), design);
    assert_eq!(design, TubularDamper::default());
}

#[test]
fn no_mass_reproduces_sweep_suspension_bit_for_bit() {
    let cases: &[&[(&str, &str)]] = &[
        &[],
        &[
            ("connection", "delta"),
            ("offset_mm", "3"),
            ("kv_amp_mm", "5"),
        ],
        &[
            ("connection", "star"),
            ("scale", "1.4"),
            ("poles", "6"),
            ("ks", "9808.5"),
            ("cs", "189.7"),
            ("rl_ratio", "1"),
            ("road_class", "C"),
            ("band_hi_rad_s", "200"),
        ],
        &[("inductance", "alpha"), ("awg", "24"), ("speed_m_s", "15")],
    ];
    for changes in cases {
        let mut changes = changes.to_vec();
        changes.push(("mass_convention", "none"));
        let out = ok(&changes);
        let susp_table = SuspensionInputs::table();
        let mut srow = default_row(susp_table).unwrap();
        let codesign_row = row(&changes);
        for (k, input) in susp_table.iter().enumerate() {
            srow[k] = match input.name {
                "rc" => out.rc.unwrap(),
                "kv" => out.kv.unwrap(),
                "alpha" => out.alpha.unwrap(),
                "rl_ratio" => out.rl_ratio_used.unwrap(),
                name => {
                    let j = CodesignInputs::table()
                        .iter()
                        .position(|i| i.name == name)
                        .unwrap();
                    codesign_row[j]
                }
            };
        }
        let s = model(SuspensionStudy);
        s.check(&srow).unwrap();
        let mut sout = vec![f64::NAN; s.outputs().len()];
        assert_eq!(s.evaluate(&srow, &mut sout), Status::Ok);
        let names: Vec<&str> = s.outputs().iter().map(|o| o.name).collect();
        assert_eq!(
            names,
            [
                "ride_comfort",
                "road_holding",
                "power_W",
                "ce_N_s_per_m",
                "road_gr_used_m"
            ]
        );
        let mine = [
            out.ride_comfort,
            out.road_holding,
            out.power,
            out.ce,
            out.road_gr_used,
        ];
        for (name, (a, b)) in names.iter().zip(mine.iter().zip(&sout)) {
            assert_eq!(a.unwrap().to_bits(), b.to_bits(), "{name} {changes:?}");
        }
        assert_eq!(out.ms_used, Some(362.7));
        assert_eq!(out.mu_used, Some(40.0));
    }
}

#[test]
fn masses_are_the_ring_volumes_of_the_geometry() {
    let pi = core::f64::consts::PI;
    let ring = |ro: f64, ri: f64, h: f64| pi * (ro * ro - ri * ri) * h; // mm^3
    let kg = |mm3: f64, rho: f64| mm3 * 1e-9 * rho;
    // The prototype: r_s 6.35, r_w 19.05, r_a 20.4, r_c 24.27, r_p 25.4 mm, tau_m 19.05,
    // tau_i 6.35 mm, 4 poles, 3 magnets, 5 coils a phase of 275 turns of AWG 28.
    let out = ok(&[]);
    let d = 0.127 * 92f64.powf((36.0 - 28.0) / 39.0); // mm
    let magnets = kg(3.0 * ring(19.05, 6.35, 19.05), 7500.0);
    let poles = kg(4.0 * ring(19.05, 6.35, 6.35), 7870.0);
    let shaft = kg(ring(6.35, 0.0, 4.0 * 6.35 + 3.0 * 19.05), 2700.0);
    let wire = 275.0 * pi * (20.4 + 24.27); // mm, mean turn 2 pi (r_a + r_c) / 2
    let copper = kg(15.0 * wire * pi * d * d / 4.0, 8960.0);
    let tube = kg(ring(25.4, 24.27, 5.0 * 25.4), 7870.0);
    for (got, want) in [
        (out.magnet_mass, magnets),
        (out.pole_mass, poles),
        (out.shaft_mass, shaft),
        (out.copper_mass, copper),
        (out.tube_mass, tube),
        (out.moving_mass, magnets + poles + shaft),
        (out.fixed_mass, copper + tube),
        (out.damper_mass, magnets + poles + shaft + copper + tube),
    ] {
        assert!(rel(got.unwrap(), want) < 1e-12, "{got:?} vs {want}");
    }
    eprintln!("prototype: {:.4} kg", out.damper_mass.unwrap());
    // Length: the stator (127 mm) or the armature (82.55 mm) plus the 76.2 mm travel.
    // (The output struct holds SI: metres.)
    assert!(rel(out.damper_length.unwrap(), (82.55 + 76.2) * 1e-3) < 1e-12);
    assert!(rel(out.stator_length.unwrap(), 127.0e-3) < 1e-12);
    assert!(rel(out.damper_outer_diameter.unwrap(), 50.8e-3) < 1e-12);
    // The default convention: the armature on the body, the stator on the wheel.
    assert_eq!(out.ms_used, Some(362.7 + out.moving_mass.unwrap()));
    assert_eq!(out.mu_used, Some(40.0 + out.fixed_mass.unwrap()));

    // Scale 1.5, 6 poles, 3 coils a phase, armature 2 mm (at scale 1) off centre.
    let out = ok(&[
        ("scale", "1.5"),
        ("poles", "6"),
        ("coils_per_phase", "3"),
        ("offset_mm", "2"),
    ]);
    let s = 1.5;
    let magnets = kg(5.0 * ring(19.05 * s, 6.35 * s, 19.05 * s), 7500.0);
    let tube = kg(ring(25.4 * s, 24.27 * s, 3.0 * 25.4 * s), 7870.0);
    assert!(rel(out.magnet_mass.unwrap(), magnets) < 1e-12);
    assert!(rel(out.tube_mass.unwrap(), tube) < 1e-12);
    // Armature 1.5 (6 x 6.35 + 5 x 19.05) = 200.025 mm reaching (200.025 + 76.2) / 2 either
    // side of +3 mm; the stator is 114.3 mm.
    let reach = (200.025 + 76.2) / 2.0;
    assert!(rel(out.damper_length.unwrap(), 2.0 * reach * 1e-3) < 1e-12);
    let turns = out.turns.unwrap();
    let copper = kg(
        9.0 * turns * pi * s * (20.4 + 24.27) * pi * d * d / 4.0,
        8960.0,
    );
    assert!(rel(out.copper_mass.unwrap(), copper) < 1e-12);
    // The other conventions.
    let (m, f) = (out.moving_mass.unwrap(), out.fixed_mass.unwrap());
    for (name, sprung, unsprung) in [
        ("stator-sprung", f, m),
        ("all-unsprung", 0.0, m + f),
        ("none", 0.0, 0.0),
    ] {
        let o = ok(&[
            ("scale", "1.5"),
            ("poles", "6"),
            ("coils_per_phase", "3"),
            ("offset_mm", "2"),
            ("mass_convention", name),
        ]);
        assert_eq!(o.ms_used, Some(362.7 + sprung), "{name}");
        assert_eq!(o.mu_used, Some(40.0 + unsprung), "{name}");
    }
    assert_eq!(MassConvention::default(), MassConvention::StatorUnsprung);
}

/// The square profile's turn flux by its definition, independently of the library's
/// antiderivatives: the magnets' plateaus `(-1)^j phi`, linear across each pole, 0 outside.
fn turn_flux(u: f64, poles: usize, tau_m: f64, tau_i: f64, phi: f64) -> f64 {
    let length = poles as f64 * tau_i + (poles - 1) as f64 * tau_m;
    let plateau = |j: i64| {
        if j < 0 || j >= poles as i64 - 1 {
            0.0
        } else if j % 2 == 0 {
            phi
        } else {
            -phi
        }
    };
    let y = u + 0.5 * length;
    let pitch = tau_m + tau_i;
    let j = (y / pitch).floor() as i64;
    let within = y - j as f64 * pitch;
    if within < tau_i {
        let (a, b) = (plateau(j - 1), plateau(j));
        a + (b - a) * within / tau_i
    } else {
        plateau(j)
    }
}

#[test]
fn thesis_prototype_constants() {
    let out = ok(&[]);
    // One coil: the thesis's 7.97 ohm (section 2.4.1); eq 2.14's coil constant as sweep damper
    // gives it, 48.2 V s/m.
    assert!(rel(out.coil_resistance.unwrap(), 7.97) < 0.005);
    assert_eq!(out.rc, out.coil_resistance);
    let damper = hevis_magnetics::tubular::evaluate(
        &TubularDamper::default(),
        &Default::default(),
        Default::default(),
    )
    .unwrap();
    assert_eq!(out.kv_coil, Some(damper.kv_v_s_per_m));
    assert!(rel(out.kv_coil.unwrap(), 48.2) < 0.001);
    // Eq 4.1's k_v is the root-sum-square of the 15 coils' d lambda / dx at the centred
    // armature: integrate the turn flux over each coil (Simpson) and difference it.
    let machine = TubularDamper::default().build().unwrap();
    let (tau_m, tau_i) = (19.05e-3, 6.35e-3);
    let phi = machine.circuit.flux;
    let coil = 25.4e-3 / 3.0;
    let n = 275.0 / coil;
    let linkage = |k: usize, x: f64| {
        let (a, steps) = (-7.5 * coil + k as f64 * coil, 4000);
        let h = coil / steps as f64;
        let f = |z: f64| turn_flux(z - x, 4, tau_m, tau_i, phi);
        let mut sum = f(a) + f(a + coil);
        for i in 1..steps {
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + i as f64 * h);
        }
        n * sum * h / 3.0
    };
    let dx = 1e-7;
    let sum_k2: f64 = (0..15)
        .map(|k| {
            let g = (linkage(k, dx) - linkage(k, -dx)) / (2.0 * dx);
            g * g
        })
        .sum();
    eprintln!(
        "prototype: k_v {} V s/m (by hand {}), R_c {} ohm; eq 2.14 {} V s/m",
        out.kv.unwrap(),
        sum_k2.sqrt(),
        out.rc.unwrap(),
        out.kv_coil.unwrap()
    );
    assert!(rel(out.kv.unwrap(), sum_k2.sqrt()) < 1e-6);
    assert!(rel(out.kv.unwrap(), 40.44) < 1e-3);
    // The shorted machine's damping k_v^2 / R_c is sweep damper's small-stroke damping at a
    // low frequency; eq 2.14 with the coil alone (48.2^2 / 7.97 = 291 N s/m) overstates it.
    let ce_short = out.kv.unwrap().powi(2) / out.rc.unwrap();
    assert!(ce_short < 0.75 * out.kv_coil.unwrap().powi(2) / out.rc.unwrap());
    // Scale 1.5 at the same fill: R, k_v (both) ~ Sc^3 at a fixed gauge (eqs 2.45, 2.47):
    // 27 ohm and eq 2.14's 163 V s/m; eq 4.1's constant 3.375 times the prototype's.
    let big = ok(&[("scale", "1.5")]);
    assert!(rel(big.rc.unwrap(), 7.97 * 3.375) < 0.01);
    assert!(rel(big.kv_coil.unwrap(), 163.0) < 0.01);
    assert!(rel(big.kv.unwrap(), 3.375 * out.kv.unwrap()) < 0.005);
    // The built prototype (245 turns, 5.3e7 S/m) averaged over the 3.82 mm stroke of the
    // thesis's figure 3.8: k_v^2 / R_c within 10 % of the ~200 N s/m measured shorted.
    let built = ok(&[
        ("turns_given", "245"),
        ("conductivity", "5.3e7"),
        ("kv_amp_mm", "3.82"),
    ]);
    let measured = built.kv.unwrap().powi(2) / built.rc.unwrap();
    eprintln!("built, 3.82 mm: k_v^2 / R_c = {measured} N s/m against ~200 measured");
    assert!(rel(measured, 200.0) < 0.1);
}

#[test]
fn failures_and_notes_are_rows() {
    // Too many turns for the window: a note, the circuit and the masses without copper.
    let (out, status) = evaluate(&row(&[("turns_given", "2000")]));
    assert_eq!(status, Status::Note("winding_does_not_fit"));
    assert!(out.bm.is_some() && out.magnet_mass.is_some() && out.damper_length.is_some());
    assert!(out.copper_mass.is_none() && out.damper_mass.is_none() && out.kv.is_none());
    assert!(out.ride_comfort.is_none());
    // No inductance is a car the suspension model refuses (alpha must be positive): failed,
    // with the reason on one line.
    let (out, status) = evaluate(&row(&[
        ("inductance", "alpha"),
        ("coil_time_constant_s", "0"),
    ]));
    let Status::Failed(why) = status else {
        panic!("{status:?}")
    };
    assert!(why.contains("alpha") && !why.contains('\n'), "{why}");
    assert!(out.kv.is_none() && out.ride_comfort.is_none());
    // The armature beside the stator: no flux, no k_v.
    let (_, status) = evaluate(&row(&[("offset_mm", "500")]));
    let Status::Failed(why) = status else {
        panic!("{status:?}")
    };
    assert!(why.contains("k_v is 0"), "{why}");
    // An evaluated row has no empty and no NaN output.
    let out = ok(&[
        ("connection", "delta"),
        ("offset_mm", "2"),
        ("kv_amp_mm", "8"),
    ]);
    let mut cells = vec![0.0; CodesignOutputs::TABLE.len()];
    out.write_row(&mut cells);
    assert!(cells.iter().all(|v| v.is_finite()), "{cells:?}");
    // The check refuses what the damper sweep refuses.
    let err = model(CodesignStudy)
        .check(&row(&[("iron", "atan"), ("mu_iron", "1")]))
        .unwrap_err();
    assert!(err.contains("--mu-iron"), "{err}");
    let err = model(CodesignStudy)
        .check(&row(&[("rs_mm", "20")]))
        .unwrap_err();
    assert!(err.contains("--rs-mm") && err.contains("--rw-mm"), "{err}");
}
