//! The `hevis` binary: parses the command line and dispatches to `hevis_cli`.

use clap::{CommandFactory, FromArgMatches};
use hevis_cli::args::{Cli, Command, FitCommand, KernelCommand, OptimizeCommand, SimulateCommand};
use hevis_cli::commands;
use hevis_cli::UsageError;
use std::process::ExitCode;

fn main() -> ExitCode {
    let matches = Cli::command()
        .subcommand(commands::sweep::command())
        .get_matches();
    let mut err = std::io::stderr();
    // The sweep writes stdout from its worker pool; the other commands hold the lock here.
    let result = match matches.subcommand() {
        Some(("sweep", sweep)) => match sweep.subcommand() {
            Some((model, flags)) => commands::sweep::run(model, flags, &mut err),
            None => {
                Err(UsageError::new("hevis sweep needs a model (try hevis sweep --help)").into())
            }
        },
        _ => match Cli::from_arg_matches(&matches) {
            Ok(cli) => {
                let stdout = std::io::stdout();
                let mut out = stdout.lock();
                match &cli.command {
                    Command::Kernel(KernelCommand::Cel(a)) => {
                        commands::kernel::cel(a, &mut out, &mut err)
                    }
                    Command::Kernel(KernelCommand::Ellip(a)) => {
                        commands::kernel::ellip(a, &mut out)
                    }
                    Command::Field(a) => commands::field::run(a, &mut out, &mut err),
                    Command::Force(a) => commands::force::run(a, &mut out),
                    Command::Merge(a) => commands::merge::run(&a.output, &a.shards),
                    Command::Optimize(OptimizeCommand::Suspension(a)) => {
                        commands::optimize::run(a, &mut out, &mut err)
                    }
                    Command::Simulate(SimulateCommand::Bump(a)) => {
                        commands::simulate::bump_command(a, &mut out)
                    }
                    Command::Simulate(SimulateCommand::Hydraulic(a)) => {
                        commands::simulate::hydraulic(a, &mut out)
                    }
                    Command::Simulate(SimulateCommand::HybridDamper(a)) => {
                        commands::simulate::hybrid_damper(a, &mut out)
                    }
                    Command::Simulate(SimulateCommand::Isolator(a)) => {
                        commands::simulate::isolator(a, &mut out)
                    }
                    Command::Fit(FitCommand::StackForce(a)) => {
                        commands::fit::stack_force(a, &mut out, &mut err)
                    }
                }
            }
            Err(e) => e.exit(),
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let usage = e.downcast_ref::<UsageError>().is_some();
            eprintln!("error: {e:#}");
            ExitCode::from(if usage { 2 } else { 1 })
        }
    }
}
