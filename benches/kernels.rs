//! Kernel throughput, each hevis kernel beside its peer in one criterion group.
//!
//! Inputs are drawn once from a fixed-seed generator so every run and every peer sees the same
//! values. Run with `cargo bench --bench kernels`. The batch kernels and the scalar `cel` are
//! measured on the process's SIMD path (`HEVIS_SIMD`, or the best this CPU has) and again on every
//! path the CPU supports (`.../portable`, `.../avx2`, `.../avx512`), side by side with their peers.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use hevis::magnetics::simd::SimdPath;
use hevis::magnetics::{elliptic, field, force};
use std::hint::black_box;

/// A small deterministic generator (SplitMix64) so inputs are reproducible without a dependency.
struct SplitMix(u64);
impl SplitMix {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

const N: usize = 4096;

/// cel inputs as the field and force kernels produce them: kc in (0.01, 1], p of both signs
/// (a quarter negative), c and s in [-1, 1].
fn cel_inputs() -> [Vec<f64>; 4] {
    let mut rng = SplitMix(0x5EED);
    let mut kc = Vec::with_capacity(N);
    let mut p = Vec::with_capacity(N);
    let mut c = Vec::with_capacity(N);
    let mut s = Vec::with_capacity(N);
    for i in 0..N {
        kc.push(10f64.powf(rng.uniform(-2.0, 0.0)));
        let mag = 10f64.powf(rng.uniform(-2.0, 2.0));
        p.push(if i % 4 == 0 { -mag } else { mag });
        c.push(rng.uniform(-1.0, 1.0));
        s.push(rng.uniform(-1.0, 1.0));
    }
    [kc, p, c, s]
}

fn bench_cel(crit: &mut Criterion) {
    let [kc, p, c, s] = cel_inputs();
    let mut group = crit.benchmark_group("cel");
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function("hevis::cel", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..N {
                acc += elliptic::cel(black_box(kc[i]), p[i], c[i], s[i]);
            }
            acc
        })
    });
    let mut out = vec![0.0; N];
    group.bench_function("hevis::cel_batch", |b| {
        b.iter(|| {
            elliptic::cel_batch(black_box(&kc), &p, &c, &s, &mut out);
            out[N - 1]
        })
    });
    for path in SimdPath::supported() {
        group.bench_function(BenchmarkId::new("hevis::cel_batch", path.name()), |b| {
            b.iter(|| {
                elliptic::cel_batch_on(path, black_box(&kc), &p, &c, &s, &mut out)
                    .expect("a supported path");
                out[N - 1]
            })
        });
        // Through `cel_on`, which checks the path on each call (about a nanosecond).
        group.bench_function(BenchmarkId::new("hevis::cel", path.name()), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    acc += elliptic::cel_on(path, black_box(kc[i]), p[i], c[i], s[i])
                        .unwrap_or(f64::NAN);
                }
                acc
            })
        });
    }
    group.bench_function("ellip::cel", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..N {
                acc += ellip::cel(black_box(kc[i]), p[i], c[i], s[i]).unwrap_or(f64::NAN);
            }
            acc
        })
    });
    group.finish();
}

fn bench_legendre(crit: &mut Criterion) {
    let mut rng = SplitMix(0xE111);
    let m: Vec<f64> = (0..N).map(|_| rng.uniform(0.0, 0.999)).collect();
    let n: Vec<f64> = (0..N)
        .map(|i| {
            if i % 4 == 0 {
                rng.uniform(1.1, 5.0)
            } else {
                rng.uniform(-5.0, 0.9)
            }
        })
        .collect();
    let mut group = crit.benchmark_group("legendre");
    group.throughput(Throughput::Elements(N as u64));
    for (name, hevis_fn, ellip_fn) in [
        (
            "K",
            elliptic::ellip_k as fn(f64) -> f64,
            (|x| ellip::ellipk(x).unwrap_or(f64::NAN)) as fn(f64) -> f64,
        ),
        ("E", elliptic::ellip_e, |x| {
            ellip::ellipe(x).unwrap_or(f64::NAN)
        }),
    ] {
        group.bench_function(BenchmarkId::new("hevis", name), |b| {
            b.iter(|| m.iter().map(|&x| hevis_fn(black_box(x))).sum::<f64>())
        });
        group.bench_function(BenchmarkId::new("ellip", name), |b| {
            b.iter(|| m.iter().map(|&x| ellip_fn(black_box(x))).sum::<f64>())
        });
    }
    group.bench_function(BenchmarkId::new("hevis", "Pi"), |b| {
        b.iter(|| {
            m.iter()
                .zip(&n)
                .map(|(&x, &y)| elliptic::ellip_pi(black_box(y), x))
                .sum::<f64>()
        })
    });
    group.bench_function(BenchmarkId::new("ellip", "Pi"), |b| {
        b.iter(|| {
            m.iter()
                .zip(&n)
                .map(|(&x, &y)| ellip::ellippi(black_box(y), x).unwrap_or(f64::NAN))
                .sum::<f64>()
        })
    });
    group.finish();
}

fn bench_field(crit: &mut Criterion) {
    let mut rng = SplitMix(0xF1E1D);
    let pts: Vec<(f64, f64)> = (0..N)
        .map(|_| (rng.uniform(0.0, 0.03), rng.uniform(-0.03, 0.03)))
        .collect();
    let mut group = crit.benchmark_group("field");
    group.throughput(Throughput::Elements(N as u64));
    let rs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let zs: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let (mut br, mut bz) = (vec![0.0; N], vec![0.0; N]);
    group.bench_function("hevis::cylinder_field_batch", |b| {
        b.iter(|| {
            field::cylinder_field_batch(0.01, 0.02, 1.3, black_box(&rs), &zs, &mut br, &mut bz);
            br[N - 1] + bz[N - 1]
        })
    });
    for path in SimdPath::supported() {
        let id = BenchmarkId::new("hevis::cylinder_field_batch", path.name());
        group.bench_function(id, |b| {
            b.iter(|| {
                field::cylinder_field_batch_on(
                    path,
                    0.01,
                    0.02,
                    1.3,
                    black_box(&rs),
                    &zs,
                    &mut br,
                    &mut bz,
                )
                .expect("a supported path");
                br[N - 1] + bz[N - 1]
            })
        });
    }
    group.bench_function("hevis::cylinder_field", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &(r, z) in &pts {
                let (br, bz) = field::cylinder_field(0.01, 0.02, 1.3, black_box(r), z);
                acc += br + bz;
            }
            acc
        })
    });
    group.finish();
}

fn bench_force(crit: &mut Criterion) {
    let mut rng = SplitMix(0xF0);
    let gaps: Vec<f64> = (0..N).map(|_| rng.uniform(0.0105, 0.05)).collect();
    let mut group = crit.benchmark_group("force");
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function("hevis::coaxial_cylinders_force", |b| {
        b.iter(|| {
            gaps.iter()
                .map(|&dz| {
                    force::coaxial_cylinders_force(
                        0.01,
                        0.01,
                        1.3,
                        0.008,
                        0.012,
                        1.3,
                        black_box(dz),
                    )
                })
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, bench_cel, bench_legendre, bench_field, bench_force);
criterion_main!(benches);
