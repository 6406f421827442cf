//! The `fowt` binary: see `fowt --help`.

use clap::Parser;

fn main() {
    private_runtime_dir();
    if let Err(e) = fowt::cli::run(fowt::cli::Cli::parse()) {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}

/// Mesa's Vulkan drivers print an error when XDG_RUNTIME_DIR is unset (batch jobs,
/// containers) as the GPU backends probe for adapters: point it at a private (0700)
/// directory under the temporary directory. Nothing is written there by fowt.
fn private_runtime_dir() {
    use std::os::unix::fs::{DirBuilderExt, PermissionsExt};
    if std::env::var_os("XDG_RUNTIME_DIR").is_some() {
        return;
    }
    let dir = std::env::temp_dir().join("fowt-runtime");
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    let private = std::fs::metadata(&dir)
        .is_ok_and(|m| m.is_dir() && m.permissions().mode() & 0o777 == 0o700);
    if private {
        // SAFETY: called first in `main`, before any other thread exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
}
