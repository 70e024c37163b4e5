//! The `cabin` command line: parse, dispatch to the command's module (`cabin::cmd`), map a
//! failure to its message and exit status.

use cabin::cmd::{self, Fail};
use cabin::output::stdio::warn;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "cabin",
    version,
    about = "Cabin heat-balance and moist-air HVAC workbench"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Option<Cmd>,
}

#[derive(Subcommand)]
enum Cmd {
    /// The interactive workbench (also what `cabin` alone opens, on the lap).
    #[command(
        after_help = cabin::tui::keymap::cli_help(),
        mut_arg("sets", |a| a.help(cabin::cli::set_help::TUI))
    )]
    Tui(cmd::tui::TuiArgs),
    /// Run a drive cycle headless: CSV trace, JSON summary, table on stdout.
    #[command(mut_arg("sets", |a| a.help(cabin::cli::set_help::PLAY)))]
    Play(cmd::play::PlayArgs),
    /// An EPA air-conditioning test, AC on against AC off: `sc03` (40 CFR 86.160) or `ac17`
    /// (40 CFR 1066.845); prints the AC's fuel or range penalty (docs/cli.md).
    #[command(mut_arg("sets", |a| a.help(cabin::cli::set_help::PROCEDURE)))]
    Procedure(cmd::procedure::ProcedureArgs),
    /// Run variants of one cycle side by side and show what differs (table, traces, figures).
    #[command(mut_arg("sets", |a| a.help(cabin::cli::set_help::COMPARE)))]
    Compare(cmd::compare::CompareArgs),
    /// Run a grid — cycles × climates × settings — on all cores, one CSV row per run.
    #[command(
        args_conflicts_with_subcommands = true,
        subcommand_negates_reqs = true,
        mut_arg("sets", |a| a.help(cabin::cli::set_help::SWEEP))
    )]
    Sweep(cmd::sweep::SweepArgs),
    /// Run the validation cases of docs/validation.md: model against published values, with
    /// the band and pass/fail; exits 1 when any check fails or cannot run. No --set: each
    /// case fixes its own settings (docs/validation.md lists them).
    Validate(cmd::validate::ValidateArgs),
    /// Every settable key with its unit, allowed range and default; the climates and the
    /// procedures.
    Keys(cmd::keys::KeysArgs),
    /// List the available drive cycles with their statistics.
    Cycles(cmd::cycles::CyclesArgs),
}

fn main() -> ExitCode {
    cabin::output::stdio::guard_standard_streams();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        // `--help` and `--version` print to standard output: closed, full or a pipe no one
        // reads, that is a write error as for every other output (clap's own print ignored
        // it and exited 0; userpass12 #11). A terminal gets clap's colours.
        Err(e) if e.use_stderr() => e.exit(),
        Err(e) if std::io::IsTerminal::is_terminal(&std::io::stdout()) => e.exit(),
        Err(e) => {
            return match cabin::output::stdio::print(&e.render().to_string()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(err) => {
                    warn(&format!("error: write error: standard output: {err}"));
                    ExitCode::from(2)
                }
            };
        }
    };
    let result = match cli.cmd {
        None => cmd::tui::run_default(),
        Some(Cmd::Tui(a)) => cmd::tui::run(a),
        Some(Cmd::Play(a)) => cmd::play::run(a),
        Some(Cmd::Procedure(a)) => cmd::procedure::run(a),
        Some(Cmd::Compare(a)) => cmd::compare::run(a),
        Some(Cmd::Sweep(a)) => cmd::sweep::run(a),
        Some(Cmd::Validate(a)) => cmd::validate::run(a),
        Some(Cmd::Keys(a)) => cmd::keys::run(a),
        Some(Cmd::Cycles(a)) => cmd::cycles::run(a),
    };
    match result {
        Ok(code) => code,
        Err(Fail::Msg(e)) => {
            warn(&format!("error: {e}"));
            ExitCode::from(2)
        }
        // A closed pipe (`| head -0`) included: the output is lost, and the status says so as
        // GNU tools' "write error" does (standard error is still there to tell).
        Err(Fail::Stdout(e)) => {
            warn(&format!("error: write error: standard output: {e}"));
            ExitCode::from(2)
        }
    }
}
