//! The `hevis` binary: parses the command line and dispatches to `hevis_cli`.

use clap::Parser;
use hevis_cli::args::{Cli, Command, KernelCommand};
use hevis_cli::commands;
use hevis_cli::UsageError;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut err = std::io::stderr();
    let result = match &cli.command {
        Command::Kernel(KernelCommand::Cel(a)) => commands::kernel::cel(a, &mut out, &mut err),
        Command::Kernel(KernelCommand::Ellip(a)) => commands::kernel::ellip(a, &mut out),
        Command::Field(a) => commands::field::run(a, &mut out, &mut err),
        Command::Force(a) => commands::force::run(a, &mut out),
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
