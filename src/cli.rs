//! Command-line interface (in progress).
use clap::Parser;

#[derive(Parser)]
#[command(name = "pfc", about = "Proof-check toolkit for predictor-feedback formation control under time-varying delays")]
struct Cli {}

pub fn run() -> i32 {
    let _ = Cli::parse();
    0
}
