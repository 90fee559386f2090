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

/// A staging folder named after a live PID is an earlier run's when the process of that PID started at
/// another time (the PID was given to a new process): it is cleared; one of the live process itself is
/// left to it. The live process here is this test's own.
#[cfg(target_os = "linux")]
#[test]
fn a_staging_folder_of_a_reused_pid_is_cleared_and_a_live_ones_is_kept() {
    let d = dir("reused");
    std::fs::write(d.join("s.yaml"), SHORT).unwrap();
    let out = d.join("out");
    let scen = out.join("s");
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap();
    let start: u64 = stat
        .rsplit_once(')')
        .unwrap()
        .1
        .split_whitespace()
        .nth(19)
        .unwrap()
        .parse()
        .unwrap();
    let pid = std::process::id();
    let reused = scen.join(format!(".v.partial-{pid}-{}", start + 1));
    let live = scen.join(format!(".v.partial-{pid}-{start}"));
    std::fs::create_dir_all(&reused).unwrap();
    std::fs::create_dir_all(&live).unwrap();
    let st = bin()
        .args(["run", "-q", "--formats", "none", "--out"])
        .arg(&out)
        .arg(d.join("s.yaml"))
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(0));
    assert!(
        !reused.exists(),
        "the reused PID's staging folder was cleared"
    );
    assert!(
        live.exists(),
        "the live process's staging folder was left to it"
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

/// `-'` is a plain scalar in YAML, not the start of a quoted one: a scan of characters that took it for a
/// quote let 100 000 nested lists through to the parser (42 s to refuse). The parser's own events are
/// the bound now: the file is refused at the line where it stops being YAML, and nothing is written.
#[test]
fn a_quote_inside_a_plain_scalar_does_not_hide_deep_nesting() {
    let d = dir("quote");
    let f = d.join("deep.yaml");
    std::fs::write(&f, format!("x: -'\ny: {}", "[\n".repeat(100_000))).unwrap();
    let out_dir = d.join("out");
    for args in [
        vec!["validate"],
        vec!["run", "--out", out_dir.to_str().unwrap()],
    ] {
        let cmd = args[0];
        let out = bin().args(&args).arg(&f).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{cmd}: {err}");
        assert!(
            err.contains(&format!("{}:3:1: not valid YAML", f.display())),
            "{cmd}: {err}"
        );
        assert!(!out_dir.exists(), "{cmd} wrote a result");
    }
    // Indented so that it is well-formed YAML: refused for its depth.
    std::fs::write(&f, format!("x: -'\ny:\n{}", " [\n".repeat(100_000))).unwrap();
    let out = bin().arg("validate").arg(&f).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("nested deeper than 64"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// A signal the caller had ignored when ashev started (`nohup` ignores SIGHUP; a script's `cmd &`
/// ignores SIGINT) stays ignored: the run goes on. A signal not ignored still ends it cleanly.
#[test]
fn signals_ignored_on_entry_stay_ignored() {
    let d = dir("ignored");
    let long = "version: 1\nname: long\nvehicle: {base: small_car}\nroad: {iso8608: {class: C}}\n\
                cycle: {constant: {speed_kmh: 60, duration_s: 3600}}\n";
    std::fs::write(d.join("long.yaml"), long).unwrap();
    let scen = d.join("out/long");
    let script = format!(
        "trap '' HUP INT; exec '{}' run -q --out '{}' '{}'",
        env!("CARGO_BIN_EXE_ashev"),
        d.join("out").display(),
        d.join("long.yaml").display()
    );
    let mut child = Command::new("bash").args(["-c", &script]).spawn().unwrap();
    let start = Instant::now();
    while partials(&scen).is_empty() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(!partials(&scen).is_empty(), "the run never started writing");
    for signal in ["-HUP", "-INT"] {
        let st = Command::new("kill")
            .arg(signal)
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(st.success());
    }
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        child.try_wait().unwrap().is_none(),
        "an ignored signal ended the run"
    );
    assert!(!partials(&scen).is_empty());
    Command::new("kill")
        .arg("-TERM")
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert_eq!(child.wait().unwrap().code(), Some(143));
    assert!(partials(&scen).is_empty(), "{:?}", partials(&scen));
    std::fs::remove_dir_all(&d).unwrap();
}

/// A file-size limit (`ulimit -f`) fails the write that reaches it, like a full disk: exit 1, the
/// earlier result of the same folder kept, no staging folder left (it was SIGXFSZ's default: killed).
#[test]
fn a_file_size_limit_is_a_failed_write_not_a_kill() {
    let d = dir("fsize");
    let out = d.join("out");
    let ride = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/ride_bump.yaml"
    );
    let first = bin()
        .args(["run", "-q", "--out"])
        .arg(&out)
        .arg(ride)
        .status()
        .unwrap();
    assert!(first.success());
    let summary = out.join("ride_bump/active/summary.json");
    let before = std::fs::read(&summary).unwrap();
    let script = format!(
        "ulimit -f 200; exec '{}' run -q --out '{}' '{}'",
        env!("CARGO_BIN_EXE_ashev"),
        out.display(),
        ride
    );
    let o = Command::new("bash").args(["-c", &script]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("File too large"), "{err}");
    assert_eq!(std::fs::read(&summary).unwrap(), before);
    assert!(partials(&out.join("ride_bump")).is_empty());
    std::fs::remove_dir_all(&d).unwrap();
}

/// A UTF-8 byte-order mark is not a second document: `validate` reports the file ok and warns of nothing.
#[test]
fn a_byte_order_mark_gives_no_warning_in_validate() {
    let d = dir("bom");
    let f = d.join("bom.yaml");
    let mut text = "\u{feff}".to_string();
    text.push_str(SHORT);
    std::fs::write(&f, text).unwrap();
    let out = bin().arg("validate").arg(&f).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains(": ok (1 variant(s): v)"));
    std::fs::remove_dir_all(&d).unwrap();
}

/// A setting that takes no effect is reported by `run` as by `validate`: once, on stderr; the run goes on.
#[test]
fn run_reports_a_setting_that_takes_no_effect() {
    let d = dir("shadow");
    let f = d.join("sh.yaml");
    std::fs::write(
        &f,
        "version: 1\nname: sh\nvehicle: {base: small_car}\n\
         suspension: {mode: passive, c_sky_n_s_per_m: 2000}\nroad: {flat: {}}\n\
         cycle: {constant: {speed_kmh: 40, duration_s: 1}}\n",
    )
    .unwrap();
    let out = bin()
        .args(["run", "-q", "--formats", "none", "--out"])
        .arg(d.join("out"))
        .arg(&f)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert_eq!(
        err.matches("`suspension.c_sky_n_s_per_m` takes no effect")
            .count(),
        1,
        "{err}"
    );
    assert!(err.contains("its suspension: passive"), "{err}");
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

/// A result folder an earlier run left (a variant since dropped or failing) is not drawn as if
/// current: the report leaves it out and says so, on stderr and on the page.
#[test]
fn the_report_leaves_out_what_only_an_earlier_run_wrote() {
    let d = dir("stale-report");
    let head =
        "version: 1\nname: st\nvehicle: {base: small_car}\nroad: {bumps: {height_m: 0.05}}\n\
                cycle: {constant: {speed_kmh: 40, duration_s: 1}}\nvariants:\n  - name: kept\n";
    let two = d.join("two.yaml");
    std::fs::write(&two, format!("{head}  - name: dropped\n")).unwrap();
    let one = d.join("one.yaml");
    std::fs::write(&one, head).unwrap();
    let out = d.join("out");
    let first = bin()
        .args(["run", "-q", "--out"])
        .arg(&out)
        .arg(&two)
        .status()
        .unwrap();
    assert!(first.success());
    let o = bin()
        .args(["run", "-q", "--report", "--out"])
        .arg(&out)
        .arg(&one)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("left out of the report") && err.contains("st/dropped"),
        "{err}"
    );
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        page.contains("Left out, results of an earlier run"),
        "the page says nothing"
    );
    std::fs::remove_dir_all(&d).unwrap();
}
