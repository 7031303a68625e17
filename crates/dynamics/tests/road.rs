//! The time-domain quarter car on a random road against independent references: the ISO 8608
//! class PSD (Welch's estimate of the synthesised profile), the exact H2 values of the frequency
//! domain (`hevis_suspension::evaluate`, Gramians, no simulation), and the energy balance.

use hevis_dynamics::friction::Friction;
use hevis_dynamics::road::control::{
    Fixed, Groundhook, Hybrid, LoadController, LoadLimits, MaxPower, Skyhook, SkyhookOnOff,
};
use hevis_dynamics::road::profile::{displacement_psd, Profile};
use hevis_dynamics::road::quarter_car::{simulate, Hydraulic, RoadCar, RunOptions};
use hevis_hydraulics::{TwinTubeDamper, TwinTubeParams};
use hevis_suspension::params::SIXTY_MPH;
use hevis_suspension::{evaluate, Band, Conditions, QuarterCar, Road, RoadClass};

/// In-place radix-2 FFT (length a power of two).
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -core::f64::consts::TAU / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (ang * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let tr = re[b] * c - im[b] * s;
                let ti = re[b] * s + im[b] * c;
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len <<= 1;
    }
}

/// Welch's one-sided PSD of `x` sampled every `dx`: Hann windows of `seg` samples, half
/// overlapping, each segment's least-squares line removed. Returns (frequency, PSD) per bin.
fn welch(x: &[f64], dx: f64, seg: usize) -> Vec<(f64, f64)> {
    let window: Vec<f64> = (0..seg)
        .map(|k| 0.5 - 0.5 * (core::f64::consts::TAU * k as f64 / seg as f64).cos())
        .collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    let mut acc = vec![0.0; seg / 2 + 1];
    let mut count = 0;
    let mut start = 0;
    let tm = (seg as f64 - 1.0) / 2.0;
    let stt: f64 = (0..seg).map(|k| (k as f64 - tm).powi(2)).sum();
    while start + seg <= x.len() {
        let s = &x[start..start + seg];
        let mean = s.iter().sum::<f64>() / seg as f64;
        let slope = s
            .iter()
            .enumerate()
            .map(|(k, v)| (k as f64 - tm) * (v - mean))
            .sum::<f64>()
            / stt;
        let mut re: Vec<f64> = s
            .iter()
            .enumerate()
            .map(|(k, v)| (v - mean - slope * (k as f64 - tm)) * window[k])
            .collect();
        let mut im = vec![0.0; seg];
        fft(&mut re, &mut im);
        for (k, a) in acc.iter_mut().enumerate() {
            *a += re[k] * re[k] + im[k] * im[k];
        }
        count += 1;
        start += seg / 2;
    }
    acc.iter()
        .enumerate()
        .map(|(k, a)| {
            let one_sided = if k == 0 || k == seg / 2 { 1.0 } else { 2.0 };
            (
                k as f64 / (seg as f64 * dx),
                one_sided * a * dx / (power * count as f64),
            )
        })
        .collect()
}

/// Welch's PSD of `profile` averaged over each octave from `lo` up to `top`, against the class's
/// `G_d(n0) (n0/n)^2` averaged over the same bins; returns the worst relative error.
fn worst_octave(road: Road, profile: &Profile, seg: usize, mut lo: f64, top: f64) -> f64 {
    let psd = welch(profile.heights(), profile.step(), seg);
    let mut worst: f64 = 0.0;
    while lo < top * (1.0 - 1e-9) {
        let hi = if 4.0 * lo > top * 1.0001 {
            top
        } else {
            2.0 * lo
        };
        let bins: Vec<&(f64, f64)> = psd.iter().filter(|(n, _)| *n >= lo && *n < hi).collect();
        assert!(bins.len() >= 4, "octave {lo}: {} bins", bins.len());
        let measured = bins.iter().map(|(_, p)| p).sum::<f64>() / bins.len() as f64;
        let class_value = bins
            .iter()
            .map(|(n, _)| displacement_psd(road, *n))
            .sum::<f64>()
            / bins.len() as f64;
        let err = measured / class_value - 1.0;
        eprintln!(
            "{road:?} {lo:.4}-{hi:.4} cycle/m: {measured:.4e} vs {class_value:.4e} ({:+.2} %)",
            100.0 * err
        );
        worst = worst.max(err.abs());
        lo = hi;
    }
    worst
}

/// ISO 8608's band, 0.011-2.83 cycle/m, in octaves: Welch's PSD (Hann, 50 % overlap, each
/// segment detrended) of synthesised profiles against the class. The lower half of the band
/// from 1000 km on a 10 cm grid (8192-sample segments, 819 m), the upper half from 100 km on
/// the default 1 cm grid (82 m segments): a 10 cm sampling would alias the `n^-2` spectrum by
/// `(pi n dx / sin(pi n dx))^2`, 14 % at 2 cycle/m, an artefact of the estimate, not of the road.
#[test]
fn synthesised_road_psd_matches_its_iso_class_over_the_band() {
    for (class, seed) in [(RoadClass::C, 11), (RoadClass::B, 12)] {
        let road = Road::Iso8608(class);
        let coarse = Profile::synthesise(road, 0.1, 1.0e6, seed).unwrap();
        let low = worst_octave(road, &coarse, 8192, 0.011, 0.352);
        let fine = Profile::synthesise(road, 0.01, 1.0e5, seed + 100).unwrap();
        let high = worst_octave(road, &fine, 8192, 0.352, 2.83);
        assert!(
            low < 0.05 && high < 0.05,
            "{class:?}: worst octaves {low}, {high}"
        );
    }
}

fn linear_car(car: QuarterCar) -> RoadCar {
    RoadCar {
        car,
        hydraulic: Hydraulic::Linear,
        friction: Friction::none(),
        limits: LoadLimits::new(car.machine_constant, car.coil_resistance, 0.0, 1000.0).unwrap(),
        converter_lag: 0.0,
    }
}

/// Thesis Table 4.2 case 1 with R_l = 0.3 R_c, class C at 60 mph, 600 s: the record's RMS
/// values against the exact H2 norms of `sweep suspension`. The statistical error of a 600 s
/// record is measured by batch means (10 batches of 60 s): about 0.6 % for ride comfort and
/// 0.3 % for road holding; the test asks for 2 % and for 3 standard errors. The road's
/// `sinc^2` roll-off (1 cm grid) and the Tustin filter bias are below 0.2 %.
#[test]
fn long_record_rms_agrees_with_the_exact_h2_values() {
    let car = QuarterCar {
        load_ratio: 0.3,
        ..QuarterCar::with_design(9808.5, 189.7, 23.12, 197.55)
    };
    let road = Road::Iso8608(RoadClass::C);
    let speed = SIXTY_MPH;
    let exact = evaluate(
        &car,
        &Conditions {
            speed,
            road,
            band: Band::FULL,
        },
    )
    .unwrap();
    let duration = 600.0;
    let profile = Profile::synthesise(road, 0.01, speed * duration + 1.0, 2026).unwrap();
    let options = RunOptions {
        speed,
        duration,
        settle: 2.0,
        substeps: 1,
        record_every: 0,
    };
    let rc = linear_car(car);
    let r = simulate(
        &rc,
        &profile,
        &Fixed {
            load: car.load_resistance(),
        },
        &options,
    )
    .unwrap();
    let pairs = [
        (
            "ride_comfort",
            r.ride_comfort,
            exact.ride_comfort,
            r.ride_comfort_stderr,
        ),
        (
            "road_holding",
            r.road_holding,
            exact.road_holding,
            r.road_holding_stderr,
        ),
        ("power_W", r.power, exact.power, f64::NAN),
    ];
    for (name, got, want, se) in pairs {
        let rel = got / want - 1.0;
        eprintln!(
            "{name}: time domain {got:.6} exact H2 {want:.6} ({:+.3} %, standard error {:.3} %)",
            100.0 * rel,
            100.0 * se / want
        );
        assert!(rel.abs() < 0.02, "{name}: {got} against {want}");
        if se.is_finite() {
            assert!(
                rel.abs() < 3.0 * se / want + 2e-3,
                "{name}: {rel} beyond 3 standard errors"
            );
        }
    }
    assert!(r.ledger.relative_imbalance().abs() < 1e-6);
}

fn controllers(limits: &LoadLimits) -> Vec<Box<dyn LoadController>> {
    let _ = limits;
    vec![
        Box::new(Fixed { load: 6.936 }),
        Box::new(SkyhookOnOff),
        Box::new(Skyhook { c_sky: 3000.0 }),
        Box::new(Groundhook { c_ground: 3000.0 }),
        Box::new(Hybrid {
            c_sky: 3000.0,
            c_ground: 3000.0,
            weight: 0.5,
        }),
        Box::new(MaxPower {
            bound: 0.5,
            window: 0.5,
            c_sky: 3000.0,
        }),
    ]
}

/// Road work = hydraulic + friction + coil + load + change in stored energy, to 1e-6 of the
/// road work, for every controller, with friction, a converter lag, and the twin-tube model.
#[test]
fn energy_balance_closes_for_every_controller() {
    let car = QuarterCar::with_design(9808.5, 189.7, 23.12, 197.55);
    let speed = SIXTY_MPH;
    let duration = 10.0;
    let profile =
        Profile::synthesise(Road::Iso8608(RoadClass::C), 0.01, speed * duration + 1.0, 5).unwrap();
    let options = RunOptions {
        speed,
        duration,
        settle: 0.0,
        substeps: 1,
        record_every: 0,
    };
    let variants = [
        ("linear", linear_car(car)),
        (
            "linear+friction+lag",
            RoadCar {
                friction: Friction::new(20.0, 30.0, 0.01).unwrap(),
                converter_lag: 2e-3,
                ..linear_car(car)
            },
        ),
        (
            "twin-tube",
            RoadCar {
                hydraulic: Hydraulic::TwinTube(Box::new(
                    TwinTubeDamper::new(TwinTubeParams::default()).unwrap(),
                )),
                car: QuarterCar {
                    hydraulic_damping: 0.0,
                    ..car
                },
                friction: Friction::new(0.0, 30.0, 0.01).unwrap(),
                ..linear_car(car)
            },
        ),
    ];
    for (name, rc) in &variants {
        for c in controllers(&rc.limits) {
            let r = simulate(rc, &profile, c.as_ref(), &options).unwrap();
            let l = r.ledger;
            eprintln!(
                "{name} {}: road {:.4} J = hyd {:.4} + fric {:.4} + coil {:.4} + load {:.4} + stored {:.4}; imbalance {:.2e}; ride {:.4} hold {:.4} power {:.2} W",
                c.name(),
                l.road_work,
                l.hydraulic,
                l.friction,
                l.coil,
                l.load,
                l.stored_change,
                l.relative_imbalance(),
                r.ride_comfort,
                r.road_holding,
                r.power
            );
            assert!(l.road_work > 0.0);
            assert!(
                l.relative_imbalance().abs() < 1e-6,
                "{name} {}: {}",
                c.name(),
                l.relative_imbalance()
            );
        }
    }
}
