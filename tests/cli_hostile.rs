//! Issue 16 through the `ashev` binary: a closed pipe, interrupts, what a killed run left, a file
//! where a result belongs.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ashev"))
}

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev-cli-hostile-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The pid of a process that has exited and been reaped.
fn dead_pid() -> u32 {
    let mut c = Command::new("true").spawn().unwrap();
    let pid = c.id();
    c.wait().unwrap();
    pid
}

fn partials(d: &Path) -> Vec<String> {
    std::fs::read_dir(d)
        .map(|r| {
            r.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.contains(".partial-") || n.contains(".old-"))
                .collect()
        })
        .unwrap_or_default()
}

const SHORT: &str = "version: 1\nname: s\nvehicle: {base: small_car}\nroad: {flat: {}}\n\
                     cycle: {constant: {speed_kmh: 40, duration_s: 1}}\nvariants:\n  - name: v\n";

#[test]
fn a_closed_pipe_ends_the_table_quietly_with_exit_0() {
    let mut child = bin()
        .arg("list")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The reader goes away before the first line is written.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn what_a_killed_run_left_is_cleared_by_the_next_run() {
    let d = dir("stale");
    std::fs::write(d.join("s.yaml"), SHORT).unwrap();
    let out = d.join("out");
    let scen = out.join("s");
    // A staging folder of a dead run, and the previous result it had moved aside (no result came in).
    let pid = dead_pid();
    std::fs::create_dir_all(scen.join(format!(".v.partial-{pid}"))).unwrap();
    std::fs::create_dir_all(scen.join(format!(".v.old-{pid}"))).unwrap();
    std::fs::write(scen.join(format!(".v.old-{pid}/summary.json")), "{}").unwrap();
    let st = bin()
        .args(["run", "-q", "--formats", "none", "--out"])
        .arg(&out)
        .arg(d.join("s.yaml"))
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(0));
    assert!(partials(&scen).is_empty(), "{:?}", partials(&scen));
    let summary = std::fs::read_to_string(scen.join("v/summary.json")).unwrap();
    assert!(
        summary.contains("\"variant\""),
        "the new result replaced the restored one"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_file_where_a_result_belongs_is_refused_and_kept() {
    let d = dir("file");
    std::fs::write(d.join("s.yaml"), SHORT).unwrap();
    let scen = d.join("out/s");
    std::fs::create_dir_all(&scen).unwrap();
    std::fs::write(scen.join("v"), "mine").unwrap();
    let out = bin()
        .args(["run", "-q", "--formats", "none", "--out"])
        .arg(d.join("out"))
        .arg(d.join("s.yaml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("is in the way: a file, not a result folder"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(scen.join("v")).unwrap(), "mine");
    assert!(partials(&scen).is_empty(), "{:?}", partials(&scen));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn sigint_and_sigterm_remove_the_staging_folders() {
    let d = dir("signal");
    // Long enough to be interrupted (an hour of a random road), one variant.
    let long = "version: 1\nname: long\nvehicle: {base: small_car}\nroad: {iso8608: {class: C}}\n\
                cycle: {constant: {speed_kmh: 60, duration_s: 3600}}\n";
    std::fs::write(d.join("long.yaml"), long).unwrap();
    let scen = d.join("out/long");
    for (signal, code) in [("-INT", 130), ("-TERM", 143)] {
        let mut child = bin()
            .args(["run", "-q", "--out"])
            .arg(d.join("out"))
            .arg(d.join("long.yaml"))
            .spawn()
            .unwrap();
        let start = Instant::now();
        while partials(&scen).is_empty() && start.elapsed() < Duration::from_secs(60) {
            std::thread::sleep(Duration::from_millis(20));
        }
        assert!(!partials(&scen).is_empty(), "the run never started writing");
        let st = Command::new("kill")
            .arg(signal)
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(st.success());
        assert_eq!(child.wait().unwrap().code(), Some(code));
        assert!(partials(&scen).is_empty(), "{:?}", partials(&scen));
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_bad_state_feedback_gain_or_state_name_is_one_located_line_exit_2_nothing_written() {
    let d = dir("gain");
    for (tag, control, field) in [
        (
            "shape",
            "{state_feedback: {states: [body_bounce_vel_m_per_s], gain: [[-1], [-1], [-1]]}}",
            "variants[0].suspension.control.state_feedback.gain",
        ),
        (
            "name",
            "{state_feedback: {states: [body_speed], gain: [[-1], [-1], [-1], [-1]]}}",
            "variants[0].suspension.control.state_feedback.states[0]",
        ),
    ] {
        let text = format!(
            "version: 1\nname: s\nvehicle: {{base: small_car}}\nroad: {{flat: {{}}}}\n\
             cycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\nvariants:\n  - name: v\n    \
             suspension: {{control: {control}}}\n"
        );
        let file = d.join(format!("{tag}.yaml"));
        std::fs::write(&file, text).unwrap();
        let out = bin()
            .args(["run", "-q", "--out"])
            .arg(d.join("out"))
            .arg(&file)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{tag}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{tag}: {err}");
        assert!(
            err.starts_with(&format!("error: {}:8:", file.display())),
            "{tag}: {err}"
        );
        assert!(err.contains(field), "{tag}: {err}");
        assert!(!d.join("out").exists(), "{tag}: nothing written");
    }
    std::fs::remove_dir_all(&d).unwrap();
}
