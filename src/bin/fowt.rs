//! The `fowt` binary: see `fowt --help`.

use clap::Parser;

fn main() {
    // SAFETY: first in `main`, before any other thread exists.
    unsafe { fowt::gpu::context::private_runtime_dir() };
    if let Err(e) = fowt::cli::run(fowt::cli::Cli::parse()) {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
