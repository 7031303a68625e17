//! Times `cylinder_field` on points written by `scripts/peer_magpylib_field.py` (little-endian
//! f64 quadruples r, z, B_r, B_z with magpylib's values) and reports the largest difference to
//! magpylib relative to |B|, on the process's SIMD path (`HEVIS_SIMD`, or the best this CPU has),
//! which it prints first. Usage: field_timing POINTS_FILE
use hevis_magnetics::field::{cylinder_field, cylinder_field_batch};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: field_timing POINTS_FILE");
    println!("SIMD path: {}", hevis_magnetics::simd::simd_path());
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
    let rs: Vec<f64> = rows.iter().map(|row| row[0]).collect();
    let zs: Vec<f64> = rows.iter().map(|row| row[1]).collect();
    let (mut br_b, mut bz_b) = (vec![0.0; rs.len()], vec![0.0; rs.len()]);
    let mut best_batch = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        cylinder_field_batch(0.01, 0.02, 1.3, black_box(&rs), &zs, &mut br_b, &mut bz_b);
        best_batch = best_batch.min(t.elapsed().as_secs_f64());
    }
    let mut worst: f64 = 0.0;
    for ((br, bz), row) in out.iter().zip(&rows) {
        let scale = row[2].hypot(row[3]);
        if br.is_finite() && scale > 0.0 {
            worst = worst.max((br - row[2]).abs().max((bz - row[3]).abs()) / scale);
        }
    }
    for ((br, bz), row) in br_b.iter().zip(&bz_b).zip(&rows) {
        let scale = row[2].hypot(row[3]);
        if br.is_finite() && scale > 0.0 {
            worst = worst.max((br - row[2]).abs().max((bz - row[3]).abs()) / scale);
        }
    }
    let n = rows.len() as f64;
    println!(
        "hevis cylinder_field (point by point) on {} points: {best:.3} s, {:.1} ns per point",
        rows.len(),
        best / n * 1e9
    );
    println!(
        "hevis cylinder_field_batch on {} points: {best_batch:.3} s, {:.1} ns per point; largest difference to magpylib {worst:.1e} of |B|",
        rows.len(),
        best_batch / n * 1e9
    );
}
