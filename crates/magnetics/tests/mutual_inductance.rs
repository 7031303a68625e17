//! Mutual inductance of coaxial thick coils against Neumann's double integral evaluated in
//! mpmath to 25 digits (`tests/data/mutual_inductance_reference.csv`, written by
//! `scripts/reference_mutual_inductance.py`, which does not use the cel closed forms).

use hevis_magnetics::inductance::{
    coupling, inductance_matrix, is_positive_definite, mutual_inductance, mutual_inductance_with,
};
use hevis_magnetics::Coil;

fn rows(name: &str) -> Vec<Vec<f64>> {
    let path = format!("{}/../../tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip(1)
        .map(|line| line.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
        .collect()
}

fn coil(v: &[f64]) -> Coil {
    Coil {
        r_inner: v[0],
        r_outer: v[1],
        height: v[2],
        z_center: v[3],
        turns: v[4],
        current: 0.0,
    }
}

#[test]
fn mutual_inductance_matches_neumann_in_mpmath() {
    let data = rows("mutual_inductance_reference.csv");
    assert!(data.len() >= 8);
    let mut worst: f64 = 0.0;
    for r in &data {
        let (a, b, want) = (coil(&r[0..5]), coil(&r[5..10]), r[10]);
        let got = mutual_inductance(&a, &b).unwrap();
        let error = (got / want - 1.0).abs();
        worst = worst.max(error);
        assert!(error <= 1e-9, "{a:?} {b:?}: {got} vs {want} ({error:e})");
        // and the same at twice the order: the default is converged
        let fine = mutual_inductance_with(&a, &b, 40).unwrap();
        assert!(
            (fine / want - 1.0).abs() <= 1e-9,
            "order 40: {fine} vs {want}"
        );
    }
    eprintln!("worst relative error at the default order: {worst:e}");
}

#[test]
fn a_stack_of_damper_coils_has_a_symmetric_positive_definite_matrix() {
    let h = 25.4e-3 / 3.0;
    let coils: Vec<Coil> = (0..6)
        .map(|k| coil(&[20.4e-3, 24.27e-3, h, k as f64 * h, 245.0]))
        .collect();
    let m = inductance_matrix(&coils).unwrap();
    let n = coils.len();
    for i in 0..n {
        for j in 0..n {
            assert_eq!(m[i * n + j], m[j * n + i]);
            let k = coupling(m[i * n + j], m[i * n + i], m[j * n + j]);
            assert!(k > 0.0 && k <= 1.0, "k[{i}][{j}] = {k}");
        }
    }
    assert!(is_positive_definite(&m, n));
    // Coupling falls with distance.
    assert!(m[1] > m[2] && m[2] > m[3]);
}
