//! Records the git commit the crate is built from as `ASHEV_GIT_COMMIT` (read by
//! `output::provenance`): `git rev-parse HEAD` when the sources are a git checkout and `git` runs,
//! else the value of the `ASHEV_GIT_COMMIT` environment variable given to the build (for a packager
//! building from an archive), else "unknown". Never fails the build.
use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!s.is_empty()).then_some(s)
}

fn main() {
    println!("cargo:rerun-if-env-changed=ASHEV_GIT_COMMIT");
    let commit = git(&["rev-parse", "HEAD"])
        .or_else(|| {
            std::env::var("ASHEV_GIT_COMMIT")
                .ok()
                .filter(|s| !s.is_empty())
        })
        .unwrap_or_else(|| "unknown".to_string());
    // Build again when HEAD moves: HEAD itself, the branch it names and packed-refs (paths from git, so
    // a worktree's own HEAD is watched too).
    let mut watched = vec!["HEAD".to_string(), "packed-refs".to_string()];
    if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watched.push(branch);
    }
    for name in watched {
        if let Some(p) = git(&["rev-parse", "--git-path", &name]) {
            let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(p);
            if p.exists() {
                println!("cargo:rerun-if-changed={}", p.display());
            }
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rustc-env=ASHEV_GIT_COMMIT={commit}");
}
