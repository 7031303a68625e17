//! The magnetics kernels against high-precision reference values computed independently in
//! mpmath by the committed scripts (`scripts/reference_elliptic.py`, `scripts/reference_field.py`,
//! `scripts/reference_force.py`); each file's header and each script's docstring say how every
//! value was computed. The measures are stated per test.

use hevis::magnetics::elliptic::{
    cel, cel_batch_on, cel_on, ellip_e, ellip_e_kc, ellip_k, ellip_k_kc, ellip_pi, ellip_pi_kc,
};
use hevis::magnetics::field::{cylinder_field, cylinder_field_batch_on};
use hevis::magnetics::simd::SimdPath;

/// The rows of `tests/data/NAME` as (numbers, region tag).
fn table(name: &str) -> (Vec<String>, Vec<(Vec<f64>, String)>) {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            let (numbers, tag) = fields.split_at(fields.len() - 1);
            (
                numbers
                    .iter()
                    .map(|x| x.parse::<f64>().unwrap_or(f64::NAN))
                    .collect(),
                tag[0].to_string(),
            )
        })
        .collect();
    (header, rows)
}

/// `|got - want| / max(|want|, scale)`, with equal infinities counted as exact.
fn error(got: f64, want: f64, scale: f64) -> f64 {
    if got == want {
        return 0.0;
    }
    (got - want).abs() / want.abs().max(scale)
}

/// cel: error at most 2e-15 times the largest contribution to the value (`scale`, which is the
/// value itself unless its c and s parts, or the two sides of a principal value, cancel), scalar
/// and batched, on every SIMD path this CPU supports.
#[test]
fn cel_matches_mpmath_to_2e15_of_the_largest_contribution() {
    let (header, rows) = table("elliptic_cel.csv");
    assert_eq!(header, ["kc", "p", "c", "s", "value", "scale", "region"]);
    assert!(rows.len() >= 2000, "{} points", rows.len());
    let mut worst = (0.0, String::new());
    for (r, region) in &rows {
        let got = cel(r[0], r[1], r[2], r[3]);
        let e = error(got, r[4], r[5]);
        assert!(
            e <= 2e-15,
            "{region}: cel({}, {}, {}, {}) = {got:e}, mpmath {:e} (error {e:e} of the scale)",
            r[0],
            r[1],
            r[2],
            r[3],
            r[4]
        );
        if e > worst.0 {
            worst = (e, region.clone());
        }
    }
    for path in SimdPath::supported() {
        check_cel_path(path, &rows);
    }
    eprintln!(
        "cel: {} points, worst error {:.2e} of the scale ({}); paths {:?}",
        rows.len(),
        worst.0,
        worst.1,
        SimdPath::supported()
    );
}

/// The scalar and batched `cel` on `path` against the reference rows.
fn check_cel_path(path: SimdPath, rows: &[(Vec<f64>, String)]) {
    for (r, region) in rows {
        let got = cel_on(path, r[0], r[1], r[2], r[3]).expect("a supported path");
        let e = error(got, r[4], r[5]);
        assert!(
            e <= 2e-15,
            "{region} ({path}): cel({}, {}, {}, {}) = {got:e}, mpmath {:e} (error {e:e})",
            r[0],
            r[1],
            r[2],
            r[3],
            r[4]
        );
    }
    // The batch in file order, then with the points of the fraction form's domain packed
    // together so that whole vector groups take it (in file order most groups mix in a point
    // outside it).
    let inside: Vec<&(Vec<f64>, String)> = rows
        .iter()
        .filter(|(r, _)| {
            let cs = r[2].abs().max(r[3].abs());
            (0.004..=1.0).contains(&r[0].abs())
                && (1e-12..=1e8).contains(&r[1].abs())
                && (1e-200..=1e30).contains(&cs)
        })
        .collect();
    assert!(
        inside.len() >= 400,
        "{} points in the fraction domain",
        inside.len()
    );
    for (order, set) in [
        ("file order", rows.iter().collect::<Vec<_>>()),
        ("packed", inside),
    ] {
        let column = |j: usize| -> Vec<f64> { set.iter().map(|(r, _)| r[j]).collect() };
        let mut out = vec![0.0; set.len()];
        cel_batch_on(
            path,
            &column(0),
            &column(1),
            &column(2),
            &column(3),
            &mut out,
        )
        .expect("a supported path");
        for ((r, region), got) in set.iter().map(|x| (&x.0, &x.1)).zip(&out) {
            let e = error(*got, r[4], r[5]);
            assert!(
                e <= 2e-15,
                "{region} ({order}, {path}): cel_batch({}, {}, {}, {}) = {got:e}, mpmath {:e}",
                r[0],
                r[1],
                r[2],
                r[3],
                r[4]
            );
        }
    }
}

/// K, E and Pi in the parameter form and the complementary-modulus form: K and E to 2e-15
/// relative; Pi to 2e-15 of `pi_scale` (its value, or the larger side of a principal value).
#[test]
fn legendre_integrals_match_mpmath() {
    let (header, rows) = table("elliptic_legendre.csv");
    assert_eq!(header, ["m", "n", "K", "E", "Pi", "pi_scale", "region"]);
    for (r, region) in &rows {
        let (m, n) = (r[0], r[1]);
        for (name, got, want, scale) in [
            ("K", ellip_k(m), r[2], r[2].abs()),
            ("E", ellip_e(m), r[3], r[3].abs()),
            ("Pi", ellip_pi(n, m), r[4], r[5]),
        ] {
            let e = error(got, want, scale);
            assert!(
                e <= 2e-15,
                "{region}: {name}(n={n}, m={m}) = {got:e}, mpmath {want:e}"
            );
        }
    }
    let (header, rows) = table("elliptic_legendre_kc.csv");
    assert_eq!(header, ["kc", "n", "K", "E", "Pi", "pi_scale", "region"]);
    for (r, region) in &rows {
        let (kc, n) = (r[0], r[1]);
        for (name, got, want, scale) in [
            ("K", ellip_k_kc(kc), r[2], r[2].abs()),
            ("E", ellip_e_kc(kc), r[3], r[3].abs()),
            ("Pi", ellip_pi_kc(n, kc), r[4], r[5]),
        ] {
            let e = error(got, want, scale);
            assert!(
                e <= 2e-15,
                "{region}: {name}(n={n}, kc={kc}) = {got:e}, mpmath {want:e}"
            );
        }
        // Pi is cel(kc, 1 - n, 1, 1) (and E, for m > 0.9, cel(kc, 1, 1, kc²)): on every path.
        for path in SimdPath::supported() {
            let got = cel_on(path, kc, 1.0 - n, 1.0, 1.0).expect("a supported path");
            let e = error(got, r[4], r[5]);
            assert!(
                e <= 2e-15,
                "{region} ({path}): Pi(n={n}, kc={kc}) = {got:e}"
            );
            if kc.abs() < 0.316 && kc != 0.0 {
                let got = cel_on(path, kc, 1.0, 1.0, kc * kc).expect("a supported path");
                let e = error(got, r[3], r[3].abs());
                assert!(e <= 2e-15, "{region} ({path}): E(kc={kc}) = {got:e}");
            }
        }
    }
}

/// The cylinder field: each component within 1e-13 of |B| of the same formula evaluated in
/// mpmath at 60+ digits, point by point and batched on every SIMD path this CPU supports.
#[test]
fn cylinder_field_matches_mpmath_to_1e13() {
    let (header, rows) = table("field_cylinder.csv");
    assert_eq!(
        header,
        [
            "radius",
            "height",
            "polarization",
            "r",
            "z",
            "br",
            "bz",
            "region"
        ]
    );
    assert!(rows.len() >= 500);
    let mut worst = (0.0, String::new());
    for (r, region) in &rows {
        let (br, bz) = cylinder_field(r[0], r[1], r[2], r[3], r[4]);
        let magnitude = r[5].hypot(r[6]);
        let e = ((br - r[5]).abs().max((bz - r[6]).abs())) / magnitude;
        assert!(
            e <= 1e-13,
            "{region}: a={} h={} at r={:e}, z={:e}: ({br:e}, {bz:e}) vs ({:e}, {:e}), error {e:e}",
            r[0],
            r[1],
            r[3],
            r[4],
            r[5],
            r[6]
        );
        if e > worst.0 {
            worst = (e, region.clone());
        }
    }
    eprintln!(
        "field: {} points, worst error {:.2e} of |B| ({})",
        rows.len(),
        worst.0,
        worst.1
    );
    // The batch on every path, the points of each cylinder together and repeated to fill whole
    // vector groups (32 points on AVX-512, 8 on the chunk paths) as well as a remainder.
    let mut geometries: Vec<[f64; 3]> = vec![];
    for (r, _) in &rows {
        if !geometries.contains(&[r[0], r[1], r[2]]) {
            geometries.push([r[0], r[1], r[2]]);
        }
    }
    for path in SimdPath::supported() {
        for g in &geometries {
            let set: Vec<&(Vec<f64>, String)> = rows
                .iter()
                .filter(|(r, _)| [r[0], r[1], r[2]] == *g)
                .collect();
            let repeat = |j: usize| -> Vec<f64> {
                (0..3)
                    .flat_map(|_| set.iter().map(move |(r, _)| r[j]))
                    .collect()
            };
            let (rs, zs) = (repeat(3), repeat(4));
            let (mut br, mut bz) = (vec![0.0; rs.len()], vec![0.0; rs.len()]);
            cylinder_field_batch_on(path, g[0], g[1], g[2], &rs, &zs, &mut br, &mut bz)
                .expect("a supported path");
            for (i, (r, region)) in set.iter().cycle().take(rs.len()).enumerate() {
                let magnitude = r[5].hypot(r[6]);
                let e = ((br[i] - r[5]).abs().max((bz[i] - r[6]).abs())) / magnitude;
                assert!(
                    e <= 1e-13,
                    "{region} ({path}): batch at r={:e}, z={:e}: ({:e}, {:e}) vs ({:e}, {:e})",
                    r[3],
                    r[4],
                    br[i],
                    bz[i],
                    r[5],
                    r[6]
                );
            }
        }
    }
}
