//! Every command shown in the code blocks of README.md and docs/GUIDE.md runs and succeeds (issue 31): a
//! user who copies a block gets what it says. Each `sh` block runs as one bash script (`set -e`: the
//! first failing line fails the test) in a scratch folder that holds a link to the repository's
//! `scenarios/`; each `yaml` block is a scenario file, validated and run; each `python` block is run by
//! `tests/python/test_readme.py` (it needs the built module). Any other block fails this test.
//!
//! What is changed before a block runs, and why (nothing else is):
//! - `target/release/ashev` and `cargo run --release -p ashev-cli --` become the `ashev` binary cargo
//!   built for this test (the same sources, the test profile: no second, release, build of the workspace);
//! - `cargo build --release -p ashev-cli` is then not needed and becomes `true`.
//!
//! Lines that are not run, each with its reason ([`NOT_RUN`]); a line of a block that is neither run
//! nor listed there cannot exist, since every other line is run.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Lines shown in the documents that this test does not run: (the line's command, why).
const NOT_RUN: &[(&str, &str)] = &[
    (
        "bash tests/all.sh",
        "the whole test suite, of which this test is a part",
    ),
    (
        "pip install --only-binary :all: ashev-0.1.0-cp39-abi3-manylinux_2_35_x86_64.whl",
        "tests/python/suite.sh builds that wheel and installs it with this command, in a venv with no cargo",
    ),
    (
        "pip install ./crates/ashev-py",
        "tests/python/suite.sh installs the module with exactly this command",
    ),
    (
        "bash tests/python/upgrade-pins.sh",
        "resolves the newest versions from the registry and rewrites the pins: a deliberate act, not a test",
    ),
];

/// The documents whose blocks are run.
const DOCUMENTS: &[&str] = &["README.md", "docs/GUIDE.md"];

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// The fenced code blocks of a Markdown text: (language, first line number, body), the body's lines
/// without the fence's own indentation (a block inside a list item).
fn blocks(text: &str) -> Vec<(String, usize, String)> {
    let mut out = Vec::new();
    let mut open: Option<(String, usize, String, usize)> = None;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        let indent = line.len() - t.len();
        match (&mut open, t.strip_prefix("```")) {
            (None, Some(lang)) => {
                open = Some((lang.trim().to_string(), i + 1, String::new(), indent));
            }
            (Some(_), Some(rest)) if rest.trim().is_empty() => {
                out.extend(open.take().map(|(l, n, b, _)| (l, n, b)));
            }
            (Some((_, _, body, fence)), _) => {
                let cut = indent.min(*fence);
                body.push_str(&line[cut..]);
                body.push('\n');
            }
            (None, None) => {}
        }
    }
    assert!(open.is_none(), "a code block is not closed");
    out
}

/// The command of a shell line: the text before a `#` comment, trimmed.
fn command(line: &str) -> &str {
    line.split(" #").next().unwrap_or("").trim()
}

/// `body` as a script this test runs: substitutions made, lines of [`NOT_RUN`] left out (and counted).
fn script(body: &str, skipped: &mut Vec<String>) -> String {
    let mut s = String::from("set -euo pipefail\n");
    for line in body.lines() {
        let cmd = command(line);
        if cmd.is_empty() {
            continue;
        }
        if let Some((c, _)) = NOT_RUN.iter().find(|(c, _)| *c == cmd) {
            skipped.push(c.to_string());
            continue;
        }
        let line = cmd
            .replace("cargo build --release -p ashev-cli", "true")
            .replace("cargo run --release -p ashev-cli --", "\"$ASHEV\"")
            .replace("target/release/ashev", "\"$ASHEV\"");
        s.push_str(&line);
        s.push('\n');
    }
    s
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev-readme-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::os::unix::fs::symlink(repo().join("scenarios"), d.join("scenarios")).unwrap();
    d
}

fn run(dir: &Path, what: &str, cmd: &mut Command) {
    let o = cmd
        .current_dir(dir)
        .env("ASHEV", env!("CARGO_BIN_EXE_ashev"))
        .output()
        .expect("start the block");
    assert!(
        o.status.success(),
        "{what} failed (exit {:?}):\n--- stdout\n{}\n--- stderr\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn every_command_in_the_readme_and_the_guide_runs() {
    let mut skipped = Vec::new();
    let mut ran = 0;
    for doc in DOCUMENTS {
        let text = std::fs::read_to_string(repo().join(doc)).unwrap();
        for (lang, line, body) in blocks(&text) {
            let what = format!("{doc}:{line} ({lang} block)");
            let dir = scratch(&format!("{}-{line}", doc.replace('/', "_")));
            match lang.as_str() {
                "sh" => {
                    let s = script(&body, &mut skipped);
                    run(&dir, &what, Command::new("bash").args(["-c", &s]));
                }
                "yaml" => {
                    let file = dir.join("example.yaml");
                    std::fs::write(&file, &body).unwrap();
                    let exe = env!("CARGO_BIN_EXE_ashev");
                    run(
                        &dir,
                        &what,
                        Command::new(exe).args(["validate", "example.yaml"]),
                    );
                    run(
                        &dir,
                        &what,
                        Command::new(exe).args([
                            "run",
                            "example.yaml",
                            "--formats",
                            "none",
                            "--quiet",
                        ]),
                    );
                }
                // Run by tests/python/test_readme.py, which needs the built module.
                "python" => {
                    let py = repo().join("tests/python/test_readme.py");
                    assert!(py.is_file(), "{what}: {} runs Python blocks", py.display());
                    continue;
                }
                other => panic!("{what}: no way to run a `{other}` block; add one to this test"),
            }
            ran += 1;
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
    assert!(ran >= 3, "only {ran} blocks ran");
    // Every line of NOT_RUN is still shown somewhere (a stale entry would hide nothing, but mislead).
    for (c, why) in NOT_RUN {
        assert!(
            skipped.iter().any(|s| s == c),
            "NOT_RUN lists `{c}` ({why}), which no document shows any more"
        );
    }
}
