//! The `shadelab` command line: logging, then the command `shadelab::app::cli` parses and runs.

use std::process::ExitCode;

use clap::Parser;
use clap::error::{ContextKind, ContextValue, Error, ErrorKind};

fn main() -> ExitCode {
    shadelab::util::keep_freed_memory();
    let cli = shadelab::app::cli::Cli::try_parse().unwrap_or_else(|e| with_the_fix(e).exit());
    // Wayland's title-bar theme asks the desktop portal for the colour scheme and logs an error where there is
    // none (a bare compositor), then draws the light theme: not the user's concern.
    let level = if cli.verbose { "shadelab=info,warn,sctk_adwaita=off" } else { "warn,sctk_adwaita=off" };
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or(level)).format_timestamp(None).init();
    shadelab::app::cli::run(cli)
}

/// clap's error, with the fix where it has none to give: `shadelab --device 0 bench` names an option of the
/// command before the command, where only `render`'s (the default command's) options go.
fn with_the_fix(mut e: Error) -> Error {
    if e.kind() == ErrorKind::ArgumentConflict
        && let Some(ContextValue::String(command)) = e.get(ContextKind::InvalidSubcommand)
    {
        let tip = format!("a command's options go after its name (`shadelab {command} --help` lists them)");
        e.insert(ContextKind::Suggested, ContextValue::StyledStrs(vec![tip.into()]));
    }
    e
}
