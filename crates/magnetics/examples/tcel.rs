//! Side-by-side timing of hevis's `cel` and `ellip::cel` on the benchmark's random inputs,
//! interleaved chunk by chunk and reporting the fastest chunk of each, which is robust to other
//! load on a shared machine. The criterion benchmark `cargo bench --bench kernels` is the
//! reference measurement; this is a quick check.
use hevis_magnetics::elliptic::cel;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let mut x: u64 = 12345;
    let mut rnd = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let n = 4096;
    let v: Vec<(f64, f64, f64, f64)> = (0..n)
        .map(|i| {
            let mag = 10f64.powf(-2.0 + 4.0 * rnd());
            (
                10f64.powf(-2.0 + 2.0 * rnd()),
                if i % 4 == 0 { -mag } else { mag },
                2.0 * rnd() - 1.0,
                2.0 * rnd() - 1.0,
            )
        })
        .collect();
    let (kc, p, c, s): (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) = (
        v.iter().map(|x| x.0).collect(),
        v.iter().map(|x| x.1).collect(),
        v.iter().map(|x| x.2).collect(),
        v.iter().map(|x| x.3).collect(),
    );
    let mut out = vec![0.0; n];
    let mut best_b = f64::INFINITY;
    let (mut best_h, mut best_e) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..400 {
        let t = Instant::now();
        let mut acc = 0.0;
        for &(a, b, c, d) in &v {
            acc += cel(black_box(a), b, c, d);
        }
        black_box(acc);
        best_h = best_h.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let mut acc = 0.0;
        for &(a, b, c, d) in &v {
            acc += ellip::cel(black_box(a), b, c, d).unwrap_or(0.0);
        }
        black_box(acc);
        best_e = best_e.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        hevis_magnetics::elliptic::cel_batch(black_box(&kc), &p, &c, &s, &mut out);
        black_box(&out);
        best_b = best_b.min(t.elapsed().as_secs_f64());
    }
    let b = best_b / n as f64 * 1e9;
    let (h, e) = (best_h / n as f64 * 1e9, best_e / n as f64 * 1e9);
    println!("hevis::cel {h:.2} ns, ellip::cel {e:.2} ns, ratio {:.2}; cel_batch {b:.2} ns per element, ratio {:.2}", e / h, e / b);
}
