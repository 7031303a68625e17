//! Minimum-of-batches timing of one exact-H2 evaluation and of the stability check, for a
//! machine shared with other work: criterion reports means, which other processes inflate; the
//! fastest of 400 batches of 200 calls is what one call costs when it has a core to itself.
//! The speed goals live in `cargo bench --bench suspension`; this complements it.
//!
//! Usage: `cargo run --release -p hevis-suspension --example min_timing`

use hevis_suspension::linalg::is_hurwitz;
use hevis_suspension::model::{check_stability, transfer_polynomials};
use hevis_suspension::objectives::unit_variances_h2;
use hevis_suspension::{evaluate, Conditions, QuarterCar};
use std::hint::black_box;
use std::time::Instant;

const BATCHES: usize = 400;
const CALLS: usize = 200;

/// The fastest batch's time per call (s).
fn fastest(mut call: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..BATCHES {
        let start = Instant::now();
        for _ in 0..CALLS {
            call();
        }
        best = best.min(start.elapsed().as_secs_f64() / CALLS as f64);
    }
    best
}

fn main() {
    let car = QuarterCar::with_design(9808.5, 189.7, 23.12, 197.55);
    let conditions = Conditions::default();
    let full = fastest(|| {
        black_box(evaluate(black_box(&car), black_box(&conditions)).ok());
    });
    let gramians = fastest(|| {
        black_box(unit_variances_h2(black_box(&car)).ok());
    });
    let stability = fastest(|| {
        black_box(check_stability(black_box(&car)).is_ok());
    });
    let heap_stability = fastest(|| {
        black_box(is_hurwitz(&transfer_polynomials(black_box(&car)).denominator).is_ok());
    });
    println!("evaluate (validation + exact H2): {:.3} us", full * 1e6);
    println!(
        "unit_variances_h2 (no validation): {:.3} us",
        gramians * 1e6
    );
    println!("stability check, fixed array: {:.3} us", stability * 1e6);
    println!(
        "stability check, heap polynomials (before): {:.3} us",
        heap_stability * 1e6
    );
}
