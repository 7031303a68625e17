//! Sheet functions and inductances against reference values computed without them:
//! `tests/data/sheet_integrals_reference.csv` (W, U = ∫W and U1(0) by quadrature of Maxwell's
//! loop formula in mpmath, `scripts/reference_sheet_integrals.py`) and
//! `tests/data/inductance_reference.csv` (thick coils by Neumann's formula with mpmath, thin
//! sheets by Lorenz's formula, `scripts/reference_inductance.py`).

use hevis_magnetics::force::{
    coil_self_inductance, face_pair, face_pair_derivative, face_pair_potential,
    loop_mutual_inductance,
};
use hevis_magnetics::MU0;

fn rows(name: &str) -> Vec<Vec<f64>> {
    let path = format!("{}/../../tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip(1)
        .map(|line| {
            line.split(',')
                .filter_map(|x| x.parse::<f64>().ok())
                .collect()
        })
        .collect()
}

#[test]
fn sheet_functions_match_quadrature_of_maxwell() {
    let data = rows("sheet_integrals_reference.csv");
    assert!(data.len() >= 20);
    for r in data {
        let (r1, r2, d, w, u, u0) = (r[0], r[1], r[2], r[3], r[4], r[5]);
        // Both closed forms lose about (max/min radius) ulps to the difference of their two
        // integrals when one radius is much smaller than the other.
        let relative = 1e-15 * (r1.max(r2) / r1.min(r2) + 100.0);
        let got_w = face_pair(r1, r2, d);
        assert!(
            (got_w - w).abs() <= relative * w.abs(),
            "W({r1},{r2},{d}) = {got_w}, want {w}"
        );
        let got_u0 = face_pair_potential(r1, r2, 0.0);
        assert!(
            (got_u0 - u0).abs() <= relative * u0.abs(),
            "U1(0) = {got_u0}, want {u0}"
        );
        let got_u = face_pair_potential(r1, r2, d) - got_u0;
        // U = U1(d) - U1(0) loses about eps U1(0)/U when d is small against the radii.
        let tolerance = relative * u.abs() + 2e-15 * u0.abs();
        assert!(
            (got_u - u).abs() <= tolerance,
            "U({r1},{r2},{d}) = {got_u}, want {u}"
        );
    }
}

#[test]
fn self_inductance_matches_neumann_and_lorenz() {
    let data = rows("inductance_reference.csv");
    assert!(data.len() >= 10);
    for r in data {
        let (ri, ro, h, turns, want) = (r[0], r[1], r[2], r[3], r[4]);
        let got = coil_self_inductance(ri, ro, h, turns);
        // Flat coils (h/r below 1e-2) lose digits in U1(h) - U1(0): about eps U1(0)/V.
        let tolerance = if h / ro < 0.05 { 1e-7 } else { 1e-10 };
        assert!(
            (got / want - 1.0).abs() <= tolerance,
            "coil ({ri},{ro},{h},{turns}): {got} vs {want}"
        );
    }
}

#[test]
fn long_solenoid_and_loop_limits() {
    // A long sheet: L h / (mu0 N² pi a²) -> 1 - 8a/(3 pi h) + a²/(2h²) (Lorenz, expanded).
    let (a, h, n) = (0.01, 2.0, 1000.0);
    let l = coil_self_inductance(a, a, h, n);
    let expansion = 1.0 - 8.0 * a / (3.0 * core::f64::consts::PI * h) + a * a / (2.0 * h * h);
    assert!((l * h / (MU0 * n * n * core::f64::consts::PI * a * a) / expansion - 1.0).abs() < 1e-9);
    // dW/dd is 2/mu0 times Maxwell's loop inductance.
    for (r1, r2, d) in [(0.01, 0.02, 0.005), (0.02, 0.02, 0.001), (0.03, 0.005, 0.2)] {
        let h = 1e-5 * d;
        let fd = (face_pair(r1, r2, d + h) - face_pair(r1, r2, d - h)) / (2.0 * h);
        assert!((face_pair_derivative(r1, r2, d) / fd - 1.0).abs() < 1e-8);
        assert_eq!(
            face_pair_derivative(r1, r2, d),
            2.0 / MU0 * loop_mutual_inductance(r1, r2, d)
        );
    }
}
