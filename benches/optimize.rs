//! Criterion benchmarks of `hevis optimize MODEL`: the generic optimiser (a model's rows through
//! NSGA-II, as the command runs it, without writing) at the population and generations users
//! run. `optimize/suspension_100x200` is the chapter-4 problem on the suspension model;
//! `optimize/codesign_100x200` the co-design model with the lumped damper, whose goal is
//! within 3x of the former measured in the same run; `optimize/stack_100x100` the stack example
//! with its 600 N constraint.

use criterion::{criterion_group, criterion_main, Criterion};
use hevis::model::{model, Model};
use hevis::optimize::Nsga2;
use hevis::sweep::optimize::{ModelProblem, OptimizePlan, OptimizeRequest};
use std::hint::black_box;

fn plan(model: Box<dyn Model>, request: OptimizeRequest) -> OptimizePlan {
    OptimizePlan::new(model, &request).expect("a valid optimisation")
}

fn run(plan: &OptimizePlan) -> usize {
    let problem = ModelProblem::new(plan);
    let result = Nsga2::start(&problem, &plan.config)
        .and_then(|run| run.run())
        .expect("a run");
    result.evaluations
}

fn optimise(c: &mut Criterion) {
    let suspension = plan(
        model(hevis::suspension::table::SuspensionStudy),
        OptimizeRequest {
            population: 100,
            generations: 200,
            ..OptimizeRequest::default()
        },
    );
    let codesign = plan(
        model(hevis::codesign::CodesignStudy),
        OptimizeRequest {
            population: 100,
            generations: 200,
            ..OptimizeRequest::default()
        },
    );
    let stack = plan(
        model(hevis::magnetics::stack::StackStudy::new()),
        OptimizeRequest {
            maximize: vec!["force_variation_per_kg_N_per_kg".to_string()],
            minimize: vec!["mass_kg".to_string()],
            constraints: vec!["force0_N>=600".to_string()],
            population: 100,
            generations: 100,
            ..OptimizeRequest::default()
        },
    );
    let mut group = c.benchmark_group("optimize");
    group.sample_size(10);
    group.bench_function("suspension_100x200", |b| {
        b.iter(|| run(black_box(&suspension)))
    });
    group.bench_function("codesign_100x200", |b| b.iter(|| run(black_box(&codesign))));
    group.bench_function("stack_100x100", |b| b.iter(|| run(black_box(&stack))));
    group.finish();
}

criterion_group!(benches, optimise);
criterion_main!(benches);
