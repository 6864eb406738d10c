//! Soak: creatures of every kind under random controls (speeds from a stop to a fifth above
//! their own, turns, stops; a deterministic generator) on rolling ground through the plugin,
//! checked every simulated tenth of a second: every joint's and socket's `GlobalTransform`
//! finite, walkers' planted feet on the ground and within their legs' reach of the hips, and
//! the body over its feet.
//!
//! ```text
//! cargo run --release -p bevy_creature --example soak -- --minutes 60 --count 100
//! ```
//!
//! Prints a one-line summary; exits non-zero on the first failed check, naming it.

mod run;

use std::process::ExitCode;

use clap::Parser;

/// Random controls on rough ground for a long time, checked all along.
#[derive(Parser)]
struct Args {
    /// Simulated minutes.
    #[arg(long, default_value_t = 60.0)]
    minutes: f64,
    /// Creatures of each kind (walking, flying, swimming).
    #[arg(long, default_value_t = 100)]
    count: usize,
    /// Seed of the genomes and the controls.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run::soak(run::Soak { minutes: args.minutes, count: args.count, seed: args.seed }) {
        Ok(report) => {
            println!("soak ok: {report}");
            ExitCode::SUCCESS
        }
        Err(failure) => {
            println!("soak FAILED: {failure}");
            ExitCode::FAILURE
        }
    }
}
