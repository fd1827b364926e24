//! Bakes the git commit of the source tree (and whether it had uncommitted changes) into the
//! binary, so that a result folder records the code that produced it, wherever it is run.
//! Without git, or outside a repository, both read `unknown`.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let dir = std::env::var("CARGO_MANIFEST_DIR").ok()?;
    let out = Command::new("git")
        .args(args)
        .current_dir(dir)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let commit = git(&["rev-parse", "HEAD"]).filter(|s| !s.is_empty());
    let dirty = match &commit {
        None => "unknown".to_string(),
        Some(_) => match git(&["status", "--porcelain", "--untracked-files=no"]) {
            Some(s) => (!s.is_empty()).to_string(),
            None => "unknown".to_string(),
        },
    };
    println!(
        "cargo:rustc-env=CAGEBENCH_GIT_COMMIT={}",
        commit.as_deref().unwrap_or("unknown")
    );
    println!("cargo:rustc-env=CAGEBENCH_GIT_DIRTY={dirty}");
    // Re-run when HEAD moves or the index or a tracked source changes.
    if let Some(d) = git(&["rev-parse", "--absolute-git-dir"]) {
        println!("cargo:rerun-if-changed={d}/HEAD");
        println!("cargo:rerun-if-changed={d}/index");
        if let Some(r) = git(&["rev-parse", "--symbolic-full-name", "HEAD"]) {
            if let Some(c) = git(&["rev-parse", "--git-common-dir"]) {
                let c = std::path::Path::new(&std::env::var("CARGO_MANIFEST_DIR").unwrap()).join(c);
                println!("cargo:rerun-if-changed={}", c.join(&r).display());
                println!("cargo:rerun-if-changed={}", c.join("packed-refs").display());
            }
        }
    }
    for p in ["src", "baselines", "Cargo.toml", "Cargo.lock", "build.rs"] {
        println!("cargo:rerun-if-changed={p}");
    }
}
