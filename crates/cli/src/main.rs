//! The `hevis` binary: parses the command line and dispatches to `hevis_cli`.

use clap::FromArgMatches;
use hevis_cli::args::{Cli, Command, FitCommand, KernelCommand, SimulateCommand};
use hevis_cli::commands;
use hevis_cli::error::{outcome, Outcome};
use hevis_cli::signals::{self, Signals};
use hevis_cli::UsageError;
use hevis_sweep::SweepError;
use std::io::Write;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

fn main() -> ExitCode {
    let matches = commands::command().get_matches();
    // A forced SIMD path that is not one, or that this CPU lacks, is a usage error here (the
    // library alone would fall back to the best path with a warning).
    if let Err(e) = hevis_magnetics::simd::path_from_env() {
        eprintln!("error: {}: {e}", hevis_magnetics::simd::SIMD_ENV);
        return ExitCode::from(2);
    }
    let mut err = std::io::stderr();
    // The sweep writes stdout from its worker pool; the other commands hold the lock here.
    let mut signals = None;
    let result = match matches.subcommand() {
        Some(("sweep", sweep)) => match sweep.subcommand() {
            Some((model, flags)) => with_signals(&mut signals, |flag| {
                commands::sweep::run_cancellable(model, flags, Some(flag), &mut err)
            }),
            None => {
                Err(UsageError::new("hevis sweep needs a model (try hevis sweep --help)").into())
            }
        },
        Some(("sensitivity", study)) => match study.subcommand() {
            Some((model, flags)) => with_signals(&mut signals, |flag| {
                commands::sensitivity::run_command(model, flags, Some(&flag), &mut err)
            }),
            None => Err(UsageError::new("hevis sensitivity needs a model").into()),
        },
        Some(("tolerance", study)) => match study.subcommand() {
            Some((model, flags)) => with_signals(&mut signals, |flag| {
                commands::tolerance::run_command(model, flags, Some(&flag), &mut err)
            }),
            None => Err(UsageError::new("hevis tolerance needs a model").into()),
        },
        Some(("optimize", optimize)) => match optimize.subcommand() {
            Some((model, flags)) => with_signals(&mut signals, |flag| {
                commands::optimize::run_command(model, flags, Some(&flag), &mut err)
            }),
            None => Err(UsageError::new(
                "hevis optimize needs a model (try hevis optimize --help)",
            )
            .into()),
        },
        _ => match Cli::from_arg_matches(&matches) {
            Ok(cli) => {
                let stdout = std::io::stdout();
                let mut out = stdout.lock();
                run(&cli.command, &mut out, &mut err)
            }
            Err(e) => e.exit(),
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if interrupted(&e) => {
            let signal = signals.as_ref().and_then(Signals::received).unwrap_or(2);
            eprintln!("interrupted by {}: {e:#}", signals::name(signal));
            ExitCode::from((128 + signal) as u8)
        }
        Err(e) => match outcome(&e) {
            Outcome::ReaderGone => ExitCode::SUCCESS,
            Outcome::Usage => {
                eprintln!("error: {e:#}");
                ExitCode::from(2)
            }
            Outcome::Failure => {
                eprintln!("error: {e:#}");
                ExitCode::from(1)
            }
        },
    }
}

/// Installs the signal handlers (kept in `signals` for the exit status) and runs `job` with
/// the flag they set.
fn with_signals(
    signals: &mut Option<Signals>,
    job: impl FnOnce(Arc<AtomicBool>) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let installed =
        Signals::install().map_err(|e| anyhow::anyhow!("installing the signal handlers: {e}"))?;
    let flag = installed.flag();
    *signals = Some(installed);
    job(flag)
}

/// Whether a run stopped on a signal.
fn interrupted(e: &anyhow::Error) -> bool {
    e.chain().any(|cause| {
        matches!(
            cause.downcast_ref::<SweepError>(),
            Some(SweepError::Interrupted { .. })
        )
    })
}

fn run(command: &Command, out: &mut impl Write, err: &mut impl Write) -> anyhow::Result<()> {
    match command {
        Command::Kernel(KernelCommand::Cel(a)) => commands::kernel::cel(a, out, err),
        Command::Kernel(KernelCommand::Ellip(a)) => commands::kernel::ellip(a, out),
        Command::Field(a) => commands::field::run(a, out, err),
        Command::Force(a) => commands::force::run(a, out),
        Command::Inductance(a) => commands::inductance::run(a, out),
        Command::Merge(a) => {
            hevis_sweep::merge::merge(&a.output, &a.shards)?;
            Ok(())
        }
        Command::Plot(a) => commands::plot::run(a, err),
        Command::Simulate(SimulateCommand::Bump(a)) => {
            commands::simulate::bump_command(a, out, err)
        }
        Command::Simulate(SimulateCommand::Hydraulic(a)) => {
            commands::simulate::hydraulic(a, out, err)
        }
        Command::Simulate(SimulateCommand::HybridDamper(a)) => {
            commands::simulate::hybrid_damper(a, out, err)
        }
        Command::Simulate(SimulateCommand::Isolator(a)) => {
            commands::simulate::isolator(a, out, err)
        }
        Command::Simulate(SimulateCommand::Road(a)) => commands::simulate::road(a, out, err),
        Command::Fit(FitCommand::StackForce(a)) => commands::fit::stack_force(a, out, err),
        Command::Columns => {
            out.write_all(commands::columns::markdown().as_bytes())?;
            Ok(())
        }
        Command::Completions { shell } => {
            clap_complete::generate(*shell, &mut commands::command(), "hevis", out);
            Ok(())
        }
        Command::Man => {
            clap_mangen::Man::new(commands::command()).render(out)?;
            Ok(())
        }
    }
}
