//! The `cagebench` binary: parses the command line and dispatches to [`cagebench::cli`].

use clap::Parser;
use std::io::Write as _;

/// Writes the collected standard output once, so that a closed pipe (`| head`) ends the
/// program quietly instead of with a panic.
fn flush(out: &str) {
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout
        .write_all(out.as_bytes())
        .and_then(|_| stdout.flush())
    {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("error: cannot write to stdout: {e}");
            std::process::exit(2);
        }
    }
}

fn main() {
    let cli = cagebench::cli::Cli::parse();
    let mut out = String::new();
    let result = cagebench::cli::run(cli, &mut out);
    flush(&out);
    match result {
        Ok(0) => {}
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::exit(2);
        }
    }
}
