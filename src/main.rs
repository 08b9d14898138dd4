//! The `shadelab` command line: logging, then the command `shadelab::app::cli` parses and runs.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    shadelab::util::keep_freed_memory();
    let cli = shadelab::app::cli::Cli::parse();
    // Wayland's title-bar theme asks the desktop portal for the colour scheme and logs an error where there is
    // none (a bare compositor), then draws the light theme: not the user's concern.
    let level = if cli.verbose { "shadelab=info,warn,sctk_adwaita=off" } else { "warn,sctk_adwaita=off" };
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or(level)).format_timestamp(None).init();
    shadelab::app::cli::run(cli)
}
