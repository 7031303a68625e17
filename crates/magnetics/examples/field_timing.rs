//! Times `cylinder_field` on points written by `scripts/peer_magpylib_field.py` (little-endian
//! f64 quadruples r, z, B_r, B_z with magpylib's values) and reports the largest difference to
//! magpylib relative to |B|. Usage: field_timing POINTS_FILE
use hevis_magnetics::field::cylinder_field;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: field_timing POINTS_FILE");
    let bytes = std::fs::read(&path).expect("readable points file");
    let values: Vec<f64> = bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    let rows: Vec<&[f64]> = values.chunks_exact(4).collect();
    let mut best = f64::INFINITY;
    let mut out = vec![(0.0, 0.0); rows.len()];
    for _ in 0..3 {
        let t = Instant::now();
        for (o, row) in out.iter_mut().zip(&rows) {
            *o = cylinder_field(0.01, 0.02, 1.3, black_box(row[0]), row[1]);
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    let mut worst: f64 = 0.0;
    for ((br, bz), row) in out.iter().zip(&rows) {
        let scale = row[2].hypot(row[3]);
        if br.is_finite() && scale > 0.0 {
            worst = worst.max((br - row[2]).abs().max((bz - row[3]).abs()) / scale);
        }
    }
    println!(
        "hevis cylinder_field on {} points: {best:.3} s, {:.1} ns per point; largest difference to magpylib {worst:.1e} of |B|",
        rows.len(),
        best / rows.len() as f64 * 1e9
    );
}
