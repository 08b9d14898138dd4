//! The `shadelab` command line: logging, then the command `shadelab::app::cli` parses and runs.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    shadelab::util::keep_freed_memory();
    let cli = shadelab::app::cli::Cli::parse();
    let level = if cli.verbose { "shadelab=info,warn" } else { "warn" };
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or(level)).format_timestamp(None).init();
    shadelab::app::cli::run(cli)
}
