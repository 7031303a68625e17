//! NSGA-II against test problems with known fronts, the hypervolume against pymoo's indicator,
//! and determinism across thread counts.

use hevis_optimize::test_problems::{Dtlz2, Zdt, ZdtProblem};
use hevis_optimize::{hypervolume, nsga2, Nsga2Config, Problem};

fn data(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../tests/data/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn true_front_hv(problem: &str) -> f64 {
    data("suspension_true_fronts.csv")
        .lines()
        .skip(1)
        .find(|l| l.starts_with(problem))
        .and_then(|l| l.rsplit(',').next())
        .and_then(|v| v.parse().ok())
        .unwrap()
}

#[test]
fn hypervolume_matches_pymoo() {
    let sets = data("suspension_hv_sets.csv");
    let values = data("suspension_hv_values.csv");
    for line in values.lines().skip(1) {
        let cols: Vec<&str> = line.split(',').collect();
        let set = cols[0];
        let dim: usize = cols[1].parse().unwrap();
        let expected: f64 = cols[5].parse().unwrap();
        let points: Vec<f64> = sets
            .lines()
            .skip(1)
            .filter(|l| l.split(',').next() == Some(set))
            .flat_map(|l| {
                l.split(',')
                    .skip(1)
                    .take(dim)
                    .map(|v| v.parse::<f64>().unwrap())
                    .collect::<Vec<_>>()
            })
            .collect();
        let hv = hypervolume(&points, &vec![1.1; dim]).unwrap();
        assert!(
            (hv - expected).abs() <= 1e-12 * expected,
            "set {set}: {hv} vs {expected}"
        );
    }
}

fn run<P: Problem>(problem: &P, population: usize, generations: usize, seed: u64) -> (f64, f64) {
    let reference = vec![1.1; problem.n_obj()];
    let config = Nsga2Config {
        population,
        generations,
        seed,
        keep_archive: true,
        ..Nsga2Config::default()
    };
    let result = nsga2(problem, &config).unwrap();
    let population_hv = hypervolume(&result.front_objectives(), &reference).unwrap();
    let archive = result.archive.unwrap();
    let archive_hv = hypervolume(&archive.f, &reference).unwrap();
    (population_hv, archive_hv)
}

#[test]
fn zdt_fronts_within_one_percent() {
    // Budget: population 200, 250 generations (50 200 evaluations), 30 variables.
    for (kind, name) in [(Zdt::One, "zdt1"), (Zdt::Two, "zdt2"), (Zdt::Three, "zdt3")] {
        let truth = true_front_hv(name);
        let (population_hv, archive_hv) = run(&ZdtProblem::new(kind, 30), 200, 250, 1);
        println!(
            "{name}: population {population_hv:.5} ({:.4}), archive {archive_hv:.5} ({:.4}), true {truth:.5}",
            population_hv / truth,
            archive_hv / truth
        );
        assert!(
            population_hv >= 0.99 * truth,
            "{name}: {population_hv} vs {truth}"
        );
    }
}

#[test]
fn dtlz2_archive_within_one_percent() {
    // Budget: population 100, 1000 generations (100 100 evaluations), 12 variables. The final
    // population alone cannot get within 1%: 100 points on the sphere octant cover at most
    // about 93% of the continuous front's hypervolume, so the run's non-dominated archive is
    // what is compared.
    let truth = true_front_hv("dtlz2");
    let (population_hv, archive_hv) = run(&Dtlz2::new(12), 100, 1000, 1);
    println!(
        "dtlz2: population {population_hv:.5} ({:.4}), archive {archive_hv:.5} ({:.4}), true {truth:.5}",
        population_hv / truth,
        archive_hv / truth
    );
    assert!(archive_hv >= 0.99 * truth, "{archive_hv} vs {truth}");
}

#[test]
fn deterministic_whatever_the_thread_count() {
    let problem = ZdtProblem::new(Zdt::One, 30);
    let config = Nsga2Config {
        population: 52,
        generations: 30,
        seed: 7,
        ..Nsga2Config::default()
    };
    let runs: Vec<_> = [1, 2, 3]
        .iter()
        .map(|&threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| nsga2(&problem, &config).unwrap())
        })
        .collect();
    assert_eq!(runs[0], runs[1]);
    assert_eq!(runs[0], runs[2]);
    let other_seed = nsga2(
        &problem,
        &Nsga2Config {
            seed: 8,
            ..config.clone()
        },
    )
    .unwrap();
    assert_ne!(runs[0], other_seed);
}

#[test]
fn bad_settings_are_typed_errors() {
    let problem = ZdtProblem::new(Zdt::One, 5);
    let small = Nsga2Config {
        population: 3,
        ..Nsga2Config::default()
    };
    assert!(nsga2(&problem, &small)
        .unwrap_err()
        .to_string()
        .contains("population"));
}
