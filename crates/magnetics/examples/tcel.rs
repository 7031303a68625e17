use hevis_magnetics::elliptic::*;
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
    let mut v = vec![];
    for i in 0..n {
        let kc = 10f64.powf(-2.0 + 2.0 * rnd());
        let mag = 10f64.powf(-2.0 + 4.0 * rnd());
        let p = if i % 4 == 0 { -mag } else { mag };
        v.push((kc, p, 2.0 * rnd() - 1.0, 2.0 * rnd() - 1.0));
    }
    for _ in 0..3 {
        let t = Instant::now();
        let mut acc = 0.0;
        for _ in 0..200 {
            for &(a, b, c, d) in &v {
                acc += cel(std::hint::black_box(a), b, c, d);
            }
        }
        let th = t.elapsed().as_secs_f64() / (200.0 * n as f64) * 1e9;
        let t = Instant::now();
        let mut acc2 = 0.0;
        for _ in 0..200 {
            for &(a, b, c, d) in &v {
                acc2 += ellip::cel(std::hint::black_box(a), b, c, d).unwrap_or(0.0);
            }
        }
        let te = t.elapsed().as_secs_f64() / (200.0 * n as f64) * 1e9;
        println!(
            "hevis {th:.2} ns  ellip {te:.2} ns  ratio {:.2}  ({acc} {acc2})",
            te / th
        );
    }
}
