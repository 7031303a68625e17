//! NSGA-II (Deb, Pratap, Agarwal and Meyarivan 2002) with pymoo 0.6's default operators and
//! Deb's (2000) constraint handling, seeded and deterministic whatever the number of threads.
//!
//! One generation: binary tournaments on random permutations of the population, as pymoo's
//! `TournamentSelection` (the smaller constraint violation wins if either design is
//! infeasible, a coin if they tie; between feasible designs domination, then crowding distance,
//! then a coin); bounded SBX (`eta = 15`, probability 0.9, each variable with probability 0.5)
//! and bounded polynomial mutation (`eta = 20`, per-variable probability `min(0.5, 1/n)`),
//! clamped to the bounds ([`crate::operators`]), whole-valued variables rounded after each
//! (pymoo's `RoundingRepair`); offspring that duplicate an existing design are discarded and
//! re-drawn (pymoo's `eliminate_duplicates=True`); then `(mu + lambda)` survival by the
//! constrained non-dominated sort and crowding distance ([`crate::sort`]). Any population size
//! `>= 4` works (children are produced in pairs and the last odd one dropped). An unconstrained,
//! all-continuous problem draws exactly the random numbers it drew before constraints and whole
//! values existed, so its fronts are unchanged.
//!
//! Determinism: all random numbers are drawn on one thread from a xoshiro256++ stream seeded by
//! `seed`; only the objective evaluations run in parallel (rayon), each writing its own row, so
//! the result is byte-identical for any thread count. Ties in sorting break by index.
//!
//! A run is a value ([`Nsga2`]) stepped one generation at a time, so its caller can write its
//! [`Nsga2State`] between generations (a checkpoint) and [`Nsga2::resume`] it later: the resumed
//! run draws the same numbers and reaches the same population as one that never stopped.
//! [`nsga2()`] runs every generation at once.

use std::collections::HashSet;

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

use crate::error::OptimizeError;
use crate::hypervolume::hypervolume;
use crate::operators::{self, PolynomialMutation, Sbx};
use crate::problem::Problem;
use crate::sort::{constrained_non_dominated_sort, crowding_distance, dominates};
use crate::state::{Archive, Nsga2State};

/// The reference point of the hypervolume recorded after every generation (minimisation).
#[derive(Debug, Clone, PartialEq)]
pub enum HypervolumeReference {
    /// This point.
    Point(Vec<f64>),
    /// The initial population's nadir pushed out by a tenth of its range: per objective, the
    /// worst value among the feasible initial designs plus 10 % of (worst - best), or of
    /// `|worst|` (or 1) when every design has the same value. Fixed once, after generation 0.
    InitialNadir,
}

/// NSGA-II settings. `Default` is pymoo's: population 100, SBX(15, 0.9), PM(20).
#[derive(Debug, Clone, PartialEq)]
pub struct Nsga2Config {
    /// Population size (`>= 4`).
    pub population: usize,
    /// Number of generations after the initial population.
    pub generations: usize,
    /// Seed of the random stream.
    pub seed: u64,
    /// Crossover settings.
    pub crossover: Sbx,
    /// Mutation settings.
    pub mutation: PolynomialMutation,
    /// Re-draw offspring identical to an existing design (pymoo's default: yes).
    pub eliminate_duplicates: bool,
    /// Record the rank-0 hypervolume after every generation with this reference point.
    pub hypervolume_reference: Option<HypervolumeReference>,
    /// Keep every evaluated design, to report the non-dominated set of the whole run.
    pub keep_archive: bool,
}

impl Default for Nsga2Config {
    fn default() -> Self {
        Self {
            population: 100,
            generations: 200,
            seed: 1,
            crossover: Sbx::default(),
            mutation: PolynomialMutation::default(),
            eliminate_duplicates: true,
            hypervolume_reference: None,
            keep_archive: false,
        }
    }
}

/// One member of the final population.
#[derive(Debug, Clone, PartialEq)]
pub struct Individual {
    /// Design variables.
    pub x: Vec<f64>,
    /// Objectives (minimised).
    pub f: Vec<f64>,
    /// Constraint violation (0 when feasible).
    pub violation: f64,
    /// Rank under constrained domination, 0 for the front.
    pub rank: usize,
    /// Crowding distance within its front (0 for an infeasible design).
    pub crowding: f64,
}

/// Outcome of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Nsga2Result {
    /// Final population, sorted by rank then decreasing crowding distance.
    pub population: Vec<Individual>,
    /// The hypervolume reference point used, if any.
    pub hypervolume_reference: Option<Vec<f64>>,
    /// Rank-0 hypervolume (feasible designs only) after the initial population and after each
    /// generation (empty without a reference point).
    pub hypervolume_history: Vec<f64>,
    /// Number of objective evaluations.
    pub evaluations: usize,
    /// Every evaluated design, if `keep_archive` was set.
    pub archive: Option<Archive>,
}

impl Nsga2Result {
    /// The first front of the final population.
    pub fn front(&self) -> Vec<&Individual> {
        self.population.iter().filter(|i| i.rank == 0).collect()
    }

    /// The first front's objectives, row-wise.
    pub fn front_objectives(&self) -> Vec<f64> {
        self.front()
            .iter()
            .flat_map(|i| i.f.iter().copied())
            .collect()
    }
}

fn validate<P: Problem>(problem: &P, config: &Nsga2Config) -> Result<(), OptimizeError<P::Error>> {
    let (lower, upper) = (problem.lower_bounds(), problem.upper_bounds());
    if lower.len() != upper.len() || lower.is_empty() {
        return Err(OptimizeError::LengthMismatch {
            name: "upper bounds",
            expected: lower.len(),
            got: upper.len(),
        });
    }
    let integer = problem.integer_variables();
    if !integer.is_empty() && integer.len() != lower.len() {
        return Err(OptimizeError::LengthMismatch {
            name: "whole-valued variable flags",
            expected: lower.len(),
            got: integer.len(),
        });
    }
    for (index, (&l, &u)) in lower.iter().zip(upper).enumerate() {
        let whole = integer.get(index).copied().unwrap_or(false);
        let ordered = if whole { l <= u } else { l < u };
        if !(l.is_finite() && u.is_finite() && ordered) {
            return Err(OptimizeError::BadBounds {
                index,
                lower: l,
                upper: u,
            });
        }
    }
    if problem.n_obj() == 0 {
        return Err(OptimizeError::BadSetting {
            name: "number of objectives",
            requirement: "at least 1",
            value: 0.0,
        });
    }
    if config.population < 4 {
        return Err(OptimizeError::BadSetting {
            name: "population",
            requirement: "at least 4",
            value: config.population as f64,
        });
    }
    let unit = |name, v: f64| {
        if (0.0..=1.0).contains(&v) {
            Ok(())
        } else {
            Err(OptimizeError::BadSetting {
                name,
                requirement: "a probability in [0, 1]",
                value: v,
            })
        }
    };
    unit("crossover probability", config.crossover.probability)?;
    unit(
        "crossover variable probability",
        config.crossover.variable_probability,
    )?;
    unit(
        "crossover exchange probability",
        config.crossover.exchange_probability,
    )?;
    unit("mutation probability", config.mutation.probability)?;
    if let Some(p) = config.mutation.variable_probability {
        unit("mutation variable probability", p)?;
    }
    for (name, eta) in [
        ("SBX eta", config.crossover.eta),
        ("PM eta", config.mutation.eta),
    ] {
        if !(eta.is_finite() && eta > 0.0) {
            return Err(OptimizeError::BadSetting {
                name,
                requirement: "positive",
                value: eta,
            });
        }
    }
    if let Some(HypervolumeReference::Point(r)) = &config.hypervolume_reference {
        if r.len() != problem.n_obj() {
            return Err(OptimizeError::LengthMismatch {
                name: "hypervolume reference point",
                expected: problem.n_obj(),
                got: r.len(),
            });
        }
        if r.iter().any(|v| v.is_nan()) {
            return Err(OptimizeError::NotANumber {
                name: "hypervolume reference coordinate",
            });
        }
    }
    Ok(())
}

/// Objectives (row-wise) and violations of a set of designs.
type Evaluations = (Vec<f64>, Vec<f64>);

/// Objectives and violations of the designs `xs` (row-wise, `n` variables), in order.
fn evaluate_all<P: Problem>(
    problem: &P,
    xs: &[f64],
    n: usize,
    m: usize,
) -> Result<Evaluations, OptimizeError<P::Error>> {
    let count = xs.len() / n;
    let mut f = vec![0.0; count * m];
    let mut violation = vec![0.0; count];
    f.par_chunks_mut(m)
        .zip(violation.par_iter_mut())
        .zip(xs.par_chunks(n))
        .try_for_each(|((f, v), x)| {
            *v = problem.evaluate(x, f)?.0;
            Ok(())
        })
        .map_err(OptimizeError::Evaluation)?;
    for (k, &v) in violation.iter().enumerate() {
        if v.is_nan() || v < 0.0 {
            return Err(OptimizeError::BadSetting {
                name: "constraint violation",
                requirement: "0 or positive",
                value: v,
            });
        }
        if v == 0.0 && f[k * m..(k + 1) * m].iter().any(|x| x.is_nan()) {
            return Err(OptimizeError::NotANumber {
                name: "objective value",
            });
        }
    }
    Ok((f, violation))
}

/// Ranks, crowding distances and fronts of a population under constrained domination.
fn rank_and_crowding(
    f: &[f64],
    m: usize,
    violation: &[f64],
) -> (Vec<usize>, Vec<f64>, Vec<Vec<usize>>) {
    let count = violation.len();
    let fronts = constrained_non_dominated_sort(f, m, violation);
    let mut rank = vec![0; count];
    let mut crowding = vec![0.0; count];
    for (r, front) in fronts.iter().enumerate() {
        let feasible = violation[front[0]] == 0.0;
        let d = if feasible {
            crowding_distance(f, m, front)
        } else {
            vec![0.0; front.len()]
        };
        for (k, &i) in front.iter().enumerate() {
            rank[i] = r;
            crowding[i] = d[k];
        }
    }
    (rank, crowding, fronts)
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Rounds the whole-valued variables of `x` to the nearest whole number within the bounds.
fn round_whole(x: &mut [f64], integer: &[bool], lower: &[f64], upper: &[f64]) {
    for (i, &whole) in integer.iter().enumerate() {
        if whole {
            x[i] = x[i].round().clamp(lower[i].ceil(), upper[i].floor());
        }
    }
}

/// The rank-0 hypervolume of a population (its feasible designs), or NaN if it cannot be had.
fn front_hypervolume(state: &Nsga2State, fronts: &[Vec<usize>]) -> Option<f64> {
    let reference = state.hypervolume_reference.as_ref()?;
    let m = state.n_obj;
    let front: Vec<f64> = fronts
        .first()
        .into_iter()
        .flatten()
        .filter(|&&i| state.violation[i] == 0.0)
        .flat_map(|&i| state.f[i * m..(i + 1) * m].iter().copied())
        .collect();
    Some(if m < 2 {
        front
            .iter()
            .map(|&v| (reference[0] - v).max(0.0))
            .fold(0.0, f64::max)
    } else {
        hypervolume(&front, reference).unwrap_or(f64::NAN)
    })
}

/// The reference point [`HypervolumeReference::InitialNadir`] describes, from a population.
fn initial_nadir(f: &[f64], m: usize, violation: &[f64]) -> Option<Vec<f64>> {
    let usable: Vec<usize> = {
        let feasible: Vec<usize> = (0..violation.len())
            .filter(|&i| violation[i] == 0.0)
            .collect();
        if feasible.is_empty() {
            (0..violation.len())
                .filter(|&i| f[i * m..(i + 1) * m].iter().all(|v| v.is_finite()))
                .collect()
        } else {
            feasible
        }
    };
    if usable.is_empty() {
        return None;
    }
    let reference = (0..m)
        .map(|j| {
            let values = usable.iter().map(|&i| f[i * m + j]);
            let worst = values.clone().fold(f64::NEG_INFINITY, f64::max);
            let best = values.fold(f64::INFINITY, f64::min);
            let range = worst - best;
            let margin = if range > 0.0 {
                range
            } else if worst != 0.0 {
                worst.abs()
            } else {
                1.0
            };
            worst + 0.1 * margin
        })
        .collect::<Vec<f64>>();
    reference.iter().all(|v| v.is_finite()).then_some(reference)
}

/// An NSGA-II run on a problem, between generations.
pub struct Nsga2<'p, P: Problem> {
    problem: &'p P,
    config: Nsga2Config,
    state: Nsga2State,
    rank: Vec<usize>,
    crowding: Vec<f64>,
}

impl<'p, P: Problem> Nsga2<'p, P> {
    /// Checks the settings, draws and evaluates the initial population (generation 0).
    ///
    /// Fails before any evaluation if the bounds or the settings cannot be used
    /// ([`OptimizeError::BadBounds`], [`OptimizeError::BadSetting`],
    /// [`OptimizeError::LengthMismatch`]), and if the problem fails
    /// ([`OptimizeError::Evaluation`]) or returns a NaN objective for a feasible design
    /// ([`OptimizeError::NotANumber`]).
    pub fn start(problem: &'p P, config: &Nsga2Config) -> Result<Self, OptimizeError<P::Error>> {
        validate(problem, config)?;
        let n = problem.n_var();
        let m = problem.n_obj();
        let size = config.population;
        let (lower, upper) = (problem.lower_bounds(), problem.upper_bounds());
        let integer = problem.integer_variables();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(config.seed);
        let mut x: Vec<f64> = (0..size * n)
            .map(|k| {
                let i = k % n;
                // A whole-valued variable is drawn over [l - 1/2, u + 1/2] and rounded, so each
                // of its values, the ends included, is equally likely.
                let (l, u) = if integer.get(i).copied().unwrap_or(false) {
                    (lower[i] - 0.5, upper[i] + 0.5)
                } else {
                    (lower[i], upper[i])
                };
                l + rng.random::<f64>() * (u - l)
            })
            .collect();
        if !integer.is_empty() {
            for row in x.chunks_exact_mut(n) {
                round_whole(row, integer, lower, upper);
            }
        }
        let (f, violation) = evaluate_all(problem, &x, n, m)?;
        let archive = config.keep_archive.then(|| Archive {
            x: x.clone(),
            f: f.clone(),
            violation: violation.clone(),
        });
        let hypervolume_reference = match &config.hypervolume_reference {
            None => None,
            Some(HypervolumeReference::Point(r)) => Some(r.clone()),
            Some(HypervolumeReference::InitialNadir) => initial_nadir(&f, m, &violation),
        };
        let state = Nsga2State {
            generation: 0,
            n_var: n,
            n_obj: m,
            rng,
            x,
            f,
            violation,
            evaluations: size,
            hypervolume_reference,
            hypervolume_history: Vec::new(),
            archive,
        };
        let mut run = Self::from_state(problem, config, state);
        run.record();
        Ok(run)
    }

    /// Continues a run from a state it wrote (a checkpoint), with the same settings: the result
    /// is the one the run would have reached without stopping. Fails if the state does not fit
    /// the problem or the settings (another number of variables, objectives or designs, or an
    /// archive kept in one and not the other).
    pub fn resume(
        problem: &'p P,
        config: &Nsga2Config,
        state: Nsga2State,
    ) -> Result<Self, OptimizeError<P::Error>> {
        validate(problem, config)?;
        let fits = |name, expected: usize, got: usize| {
            if expected == got {
                Ok(())
            } else {
                Err(OptimizeError::LengthMismatch {
                    name,
                    expected,
                    got,
                })
            }
        };
        fits("checkpoint design variables", problem.n_var(), state.n_var)?;
        fits("checkpoint objectives", problem.n_obj(), state.n_obj)?;
        fits(
            "checkpoint population",
            config.population * state.n_var,
            state.x.len(),
        )?;
        fits(
            "checkpoint objective values",
            config.population * state.n_obj,
            state.f.len(),
        )?;
        fits(
            "checkpoint violations",
            config.population,
            state.violation.len(),
        )?;
        fits(
            "checkpoint hypervolume history",
            if config.hypervolume_reference.is_some() && state.hypervolume_reference.is_some() {
                state.generation + 1
            } else {
                state.hypervolume_history.len()
            },
            state.hypervolume_history.len(),
        )?;
        fits(
            "checkpoint archive (kept: 1, not kept: 0)",
            usize::from(config.keep_archive),
            usize::from(state.archive.is_some()),
        )?;
        Ok(Self::from_state(problem, config, state))
    }

    fn from_state(problem: &'p P, config: &Nsga2Config, state: Nsga2State) -> Self {
        let (rank, crowding, _) = rank_and_crowding(&state.f, state.n_obj, &state.violation);
        Self {
            problem,
            config: config.clone(),
            state,
            rank,
            crowding,
        }
    }

    fn record(&mut self) {
        let fronts =
            constrained_non_dominated_sort(&self.state.f, self.state.n_obj, &self.state.violation);
        if let Some(hv) = front_hypervolume(&self.state, &fronts) {
            self.state.hypervolume_history.push(hv);
        }
    }

    /// Generations completed after the initial population.
    pub fn generation(&self) -> usize {
        self.state.generation
    }

    /// Whether the run has completed its generations.
    pub fn is_done(&self) -> bool {
        self.state.generation >= self.config.generations
    }

    /// The state, to be written as a checkpoint.
    pub fn state(&self) -> &Nsga2State {
        &self.state
    }

    /// Runs one generation: mating, evaluation, survival.
    pub fn step(&mut self) -> Result<(), OptimizeError<P::Error>> {
        let problem = self.problem;
        let config = &self.config;
        let state = &mut self.state;
        let (n, m) = (state.n_var, state.n_obj);
        let size = config.population;
        let (lower, upper) = (problem.lower_bounds(), problem.upper_bounds());
        let integer = problem.integer_variables();
        // --- mating (serial: consumes the random stream in a fixed order) ---
        let mut seen: HashSet<Vec<u64>> = if config.eliminate_duplicates {
            state.x.chunks_exact(n).map(bits).collect()
        } else {
            HashSet::new()
        };
        let mut children: Vec<f64> = Vec::with_capacity(size * n);
        let mut attempts = 0;
        let parents = Parents {
            f: &state.f,
            m,
            violation: &state.violation,
            crowding: &self.crowding,
        };
        while children.len() < size * n {
            attempts += 1;
            let pairs = (size * n - children.len()).div_ceil(n).div_ceil(2);
            let winners = parents.tournament(size, 2 * pairs, &mut state.rng);
            for pair in winners.chunks_exact(2) {
                let mut a = state.x[pair[0] * n..(pair[0] + 1) * n].to_vec();
                let mut b = state.x[pair[1] * n..(pair[1] + 1) * n].to_vec();
                let rng = &mut state.rng;
                operators::sbx(&config.crossover, &mut a, &mut b, lower, upper, rng);
                operators::polynomial_mutation(&config.mutation, &mut a, lower, upper, rng);
                operators::polynomial_mutation(&config.mutation, &mut b, lower, upper, rng);
                for mut child in [a, b] {
                    if children.len() >= size * n {
                        break;
                    }
                    round_whole(&mut child, integer, lower, upper);
                    // After 100 rounds accept duplicates rather than loop forever (pymoo's limit).
                    if !config.eliminate_duplicates || attempts > 100 || seen.insert(bits(&child)) {
                        children.extend_from_slice(&child);
                    }
                }
            }
        }
        // --- evaluation (parallel, order-preserving) ---
        let (child_f, child_violation) = evaluate_all(problem, &children, n, m)?;
        state.evaluations += size;
        if let Some(archive) = state.archive.as_mut() {
            archive.extend(&children, &child_f, &child_violation);
        }
        // --- (mu + lambda) survival ---
        let mut merged_x = std::mem::take(&mut state.x);
        merged_x.extend_from_slice(&children);
        let mut merged_f = std::mem::take(&mut state.f);
        merged_f.extend_from_slice(&child_f);
        let mut merged_violation = std::mem::take(&mut state.violation);
        merged_violation.extend_from_slice(&child_violation);
        let (_, merged_crowding, merged_fronts) =
            rank_and_crowding(&merged_f, m, &merged_violation);
        let mut chosen: Vec<usize> = Vec::with_capacity(size);
        for front in &merged_fronts {
            if chosen.len() + front.len() <= size {
                chosen.extend_from_slice(front);
            } else {
                let mut rest = front.clone();
                rest.sort_by(|&a, &b| {
                    merged_crowding[b]
                        .total_cmp(&merged_crowding[a])
                        .then(a.cmp(&b))
                });
                chosen.extend_from_slice(&rest[..size - chosen.len()]);
            }
            if chosen.len() == size {
                break;
            }
        }
        let pick = |values: &[f64], width: usize| -> Vec<f64> {
            chosen
                .iter()
                .flat_map(|&i| values[i * width..(i + 1) * width].iter().copied())
                .collect()
        };
        state.x = pick(&merged_x, n);
        state.f = pick(&merged_f, m);
        state.violation = pick(&merged_violation, 1);
        state.generation += 1;
        (self.rank, self.crowding, _) = rank_and_crowding(&state.f, m, &state.violation);
        self.record();
        Ok(())
    }

    /// Runs the remaining generations and returns the result.
    pub fn run(mut self) -> Result<Nsga2Result, OptimizeError<P::Error>> {
        while !self.is_done() {
            self.step()?;
        }
        Ok(self.finish())
    }

    /// The result as it stands: the population sorted by rank, then decreasing crowding.
    pub fn finish(self) -> Nsga2Result {
        let Nsga2 {
            state,
            rank,
            crowding,
            ..
        } = self;
        let (n, m) = (state.n_var, state.n_obj);
        let mut order: Vec<usize> = (0..state.violation.len()).collect();
        order.sort_by(|&a, &b| {
            rank[a]
                .cmp(&rank[b])
                .then(crowding[b].total_cmp(&crowding[a]))
                .then(a.cmp(&b))
        });
        let population = order
            .into_iter()
            .map(|i| Individual {
                x: state.x[i * n..(i + 1) * n].to_vec(),
                f: state.f[i * m..(i + 1) * m].to_vec(),
                violation: state.violation[i],
                rank: rank[i],
                crowding: crowding[i],
            })
            .collect();
        Nsga2Result {
            population,
            hypervolume_reference: state.hypervolume_reference,
            hypervolume_history: state.hypervolume_history,
            evaluations: state.evaluations,
            archive: state.archive,
        }
    }
}

/// Runs NSGA-II on `problem` for every generation of `config`; errors as [`Nsga2::start`] and
/// [`Nsga2::step`].
pub fn nsga2<P: Problem>(
    problem: &P,
    config: &Nsga2Config,
) -> Result<Nsga2Result, OptimizeError<P::Error>> {
    Nsga2::start(problem, config)?.run()
}

/// The population as mating sees it.
struct Parents<'a> {
    f: &'a [f64],
    m: usize,
    violation: &'a [f64],
    crowding: &'a [f64],
}

impl Parents<'_> {
    /// pymoo's binary tournament: candidates from concatenated random permutations; if either
    /// is infeasible the smaller violation wins (a coin on a tie), else the dominating one, else
    /// the larger crowding distance, else a coin.
    fn tournament(&self, size: usize, winners: usize, rng: &mut Xoshiro256PlusPlus) -> Vec<usize> {
        let needed = 2 * winners;
        let mut candidates = Vec::with_capacity(needed + size);
        while candidates.len() < needed {
            let mut permutation: Vec<usize> = (0..size).collect();
            for i in (1..size).rev() {
                let j = rng.random_range(0..=i);
                permutation.swap(i, j);
            }
            candidates.extend_from_slice(&permutation);
        }
        let m = self.m;
        candidates[..needed]
            .chunks_exact(2)
            .map(|pair| {
                let (a, b) = (pair[0], pair[1]);
                let (va, vb) = (self.violation[a], self.violation[b]);
                if va > 0.0 || vb > 0.0 {
                    return if va < vb {
                        a
                    } else if vb < va {
                        b
                    } else if rng.random::<f64>() < 0.5 {
                        a
                    } else {
                        b
                    };
                }
                let (fa, fb) = (&self.f[a * m..(a + 1) * m], &self.f[b * m..(b + 1) * m]);
                if dominates(fa, fb) {
                    a
                } else if dominates(fb, fa) {
                    b
                } else if self.crowding[a] > self.crowding[b] {
                    a
                } else if self.crowding[b] > self.crowding[a] {
                    b
                } else if rng.random::<f64>() < 0.5 {
                    a
                } else {
                    b
                }
            })
            .collect()
    }
}
