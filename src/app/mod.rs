//! What users run: the command line ([`cli`]) and the window ([`demo`]).

pub mod cli;
pub mod demo;
