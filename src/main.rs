//! The `shadelab` command line: logging, then the command `shadelab::app::cli` parses and runs.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    shadelab::util::keep_freed_memory();
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).format_timestamp(None).init();
    shadelab::app::cli::run(shadelab::app::cli::Cli::parse())
}
