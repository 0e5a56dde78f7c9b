//! The `sealdrag` command line. Each subcommand's arguments (clap) and its printing live in a
//! module here; the library has no command-line parsing, only functions and option structs.

mod assess;
mod bench;
mod conditions;
mod package;
mod solve;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "sealdrag",
    version,
    about = "Disc-brake drag from piston/seal tribology, as FMI 2.0 FMUs"
)]
struct Cli {
    /// On an error, print its full debug form (the Rust backtrace too when RUST_BACKTRACE=1);
    /// without it an error is one line, whatever RUST_BACKTRACE says.
    #[arg(long, global = true)]
    debug: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve one point of the seal contact and print it.
    Solve(solve::SolveArgs),
    /// Package the FMUs into target/fmu/.
    Package(package::PackageArgs),
    /// Run the drag assessment of typical braking conditions through the FMUs.
    Assess(assess::AssessArgs),
    /// Find typical braking conditions in driving logs.
    Conditions(conditions::ConditionsArgs),
    /// Measure solver and FMU speed and print the figures.
    Bench(bench::BenchArgs),
    /// List every FMU parameter with its default, unit, range and FMU.
    Params(ParamsArgs),
}

#[derive(clap::Args)]
struct ParamsArgs {
    /// Print a TOML file of the defaults, for `sealdrag solve --config`.
    #[arg(long)]
    toml: bool,
}

fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Solve(a) => solve::run(a),
        Command::Package(a) => package::run(a),
        Command::Assess(a) => assess::run(a),
        Command::Conditions(a) => conditions::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Params(a) => {
            print!("{}", sealdrag::config::params_text(a.toml));
            Ok(())
        }
    }
}

/// Errors are for people: `error: ` and the cause chain on one line, exit code 1. A panic (a
/// bug) says so in one line too. The backtraces that RUST_BACKTRACE would add to both appear
/// only with `--debug`.
fn main() -> ExitCode {
    let cli = Cli::parse();
    if !cli.debug {
        std::panic::set_hook(Box::new(|info| {
            let msg = info
                .payload()
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| info.payload().downcast_ref::<String>().cloned())
                .unwrap_or_default();
            let at = info
                .location()
                .map(|l| format!(" at {l}"))
                .unwrap_or_default();
            eprintln!("internal error (a bug, please report it): {msg}{at}; --debug shows more");
        }));
    }
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if cli.debug => {
            eprintln!("error: {e:?}");
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
