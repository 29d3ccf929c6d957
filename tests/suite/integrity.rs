//! Results that cannot be corrupted (issue 12): a results directory held by
//! one process, result files put in place as one set or not at all (a full
//! disk at every write), outputs that are not regular files written through
//! or refused, exit codes as the README gives them, bounded inputs, and a
//! seeded fuzz of the shipped studies and space files.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use sha2::{Digest, Sha256};

use chairsim::run::output::FAIL_WRITE_ENV;

use crate::harness::cli::{Sandbox, files_in, root};

/// A study of tiny scenarios (30 ms simulated), `samples` of them.
fn tiny(samples: u64, seed: u64) -> String {
    format!(
        r#"
[study]
name = "tiny"
model = "crash"
samples = {samples}
sampler = "sobol"
seed = {seed}

[fixed]
sim_duration_ms = 20
settle_ms = 10
pulse_peak_g = 6

[vary]
mu_seat = {{ dist = "uniform", min = 0.3, max = 0.6 }}
occupant_mass_kg = {{ dist = "truncnormal", mean = 78, sd = 15, min = 50, max = 115 }}
"#
    )
}

/// A Saltelli ranking study of tiny scenarios.
fn tiny_ranking(samples: u64) -> String {
    tiny(samples, 3).replace(
        "sampler = \"sobol\"",
        "sampler = \"saltelli\"\nreplicates = 2",
    )
}

/// Every file under `dir` (recursively, hidden ones too) with the SHA-256
/// of its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, String> {
    fn walk(base: &Path, dir: &Path, out: &mut BTreeMap<String, String>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries {
            let p = e.unwrap().path();
            let name = p.strip_prefix(base).unwrap().display().to_string();
            if p.is_dir() {
                out.insert(name.clone() + "/", String::new());
                walk(base, &p, out);
            } else {
                let bytes = std::fs::read(&p).unwrap();
                out.insert(name, format!("{:x}", Sha256::digest(&bytes)));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn run_ok(cmd: &mut Command) -> Output {
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{cmd:?}: {}", stderr(&o));
    o
}

#[test]
fn a_held_results_directory_refuses_a_second_run_merge_or_rank() {
    let sb = Sandbox::new();
    let long = sb.write("long.toml", &tiny(40_000, 1));
    let short = sb.write("short.toml", &tiny(64, 2));
    let out = sb.path("res");
    // A shard to merge into `res` while it is held.
    run_ok(
        sb.command()
            .args(["run", "short.toml", "--shard", "0/1", "--out", "shard0"]),
    );
    let mut first = sb
        .command()
        .arg("run")
        .arg(&long)
        .args(["--threads", "1", "--out"])
        .arg(&out)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let lock = out.join(chairsim::run::outdir::LOCK);
    let t0 = Instant::now();
    while !std::fs::read_to_string(&lock).is_ok_and(|t| t.contains("pid")) {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the first run never took the lock"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let holder = format!("pid {}", first.id());
    let out_arg = out.display().to_string();
    let short_arg = short.display().to_string();
    let second: [Vec<&str>; 3] = [
        vec!["run", &short_arg, "--out", &out_arg],
        vec!["merge", "shard0", "--out", &out_arg],
        vec!["rank", &out_arg, "--method", "prcc"],
    ];
    for args in &second {
        let o = sb.command().args(args).output().unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains("in use") && e.contains(&holder), "{args:?}: {e}");
    }
    let status = first.wait().unwrap();
    let mut e = String::new();
    first.stderr.take().unwrap().read_to_string(&mut e).unwrap();
    assert!(status.success(), "{e}");
    // The first run's files, whole and its own.
    assert_eq!(
        files_in(&out),
        ["report.html", "scenarios.csv", "summary.json"]
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["samples"], 40_000);
    assert_eq!(summary["seed"], 1);
    let rows = std::fs::read_to_string(out.join("scenarios.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 40_001);
}

/// Runs `args` with the k-th output write failing, for k = 1, 2, ... until
/// the command succeeds: every failed run must exit 1 saying the disk is
/// full and leave `dir` exactly as it was (the earlier results, nothing
/// stray). Returns the failures' messages.
fn every_write_fails_cleanly(sb: &Sandbox, args: &[&str], dir: &Path) -> Vec<String> {
    let before = snapshot(dir);
    let mut failures = Vec::new();
    for k in 1..=500u64 {
        let o = sb
            .command()
            .args(args)
            .env(FAIL_WRITE_ENV, k.to_string())
            .output()
            .unwrap();
        if o.status.success() {
            assert_ne!(
                snapshot(dir),
                before,
                "{args:?}: the new results are in place"
            );
            return failures;
        }
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?} failing write {k}: {e}");
        assert!(
            e.contains("no space left"),
            "{args:?} failing write {k}: {e}"
        );
        assert_eq!(
            snapshot(dir),
            before,
            "{args:?} failing write {k} changed the results directory: {e}"
        );
        failures.push(e);
    }
    panic!("{args:?} never succeeded");
}

/// Whether some failure was at a write of `name`.
fn failed_at(failures: &[String], name: &str) -> bool {
    failures.iter().any(|e| e.contains(name))
}

#[test]
fn a_full_disk_at_any_write_leaves_the_earlier_results_untouched() {
    let sb = Sandbox::new();
    sb.write("a.toml", &tiny(300, 1));
    sb.write("b.toml", &tiny(500, 2));
    sb.write("rank.toml", &tiny_ranking(16));
    // An ordinary run over an earlier one.
    run_ok(sb.command().args(["run", "a.toml", "--out", "res"]));
    let failed =
        every_write_fails_cleanly(&sb, &["run", "b.toml", "--out", "res"], &sb.path("res"));
    // Every file of the set, and each step of the swap, was hit.
    for name in [
        "checkpoint",
        "summary.json",
        "report.html",
        "cannot move aside",
        "cannot rename into",
    ] {
        assert!(failed_at(&failed, name), "no failure at {name}: {failed:?}");
    }
    // A Parquet run over it: its file, too, goes in with the set or not
    // at all.
    let failed = every_write_fails_cleanly(
        &sb,
        &["run", "a.toml", "--out", "res", "--format", "parquet"],
        &sb.path("res"),
    );
    assert!(failed_at(&failed, "scenarios.parquet"), "{failed:?}");
    assert_eq!(
        files_in(&sb.path("res")),
        ["report.html", "scenarios.parquet", "summary.json"]
    );
    // A ranking run (ranking.csv) over it, then `rank` adding a ranking.
    let rank_args = ["run", "rank.toml", "--out", "res"];
    let failed = every_write_fails_cleanly(&sb, &rank_args, &sb.path("res"));
    assert!(failed_at(&failed, "ranking.csv"), "{failed:?}");
    assert!(sb.path("res/ranking.csv").is_file());
    let failed =
        every_write_fails_cleanly(&sb, &["rank", "res", "--method", "prcc"], &sb.path("res"));
    assert!(failed_at(&failed, "ranking-prcc.csv") && failed_at(&failed, "report.html"));
    assert!(sb.path("res/ranking-prcc.csv").is_file());
    // A merge over all of that.
    let big = sb.write("big.toml", &tiny(70_000, 4));
    for i in 0..2 {
        let shard = format!("{i}/2");
        let out = format!("shard{i}");
        run_ok(
            sb.command()
                .arg("run")
                .arg(&big)
                .args(["--shard", &shard, "--out", &out]),
        );
    }
    every_write_fails_cleanly(
        &sb,
        &["merge", "shard0", "shard1", "--out", "res"],
        &sb.path("res"),
    );
    // One whole set from the merge: the earlier ranking files are gone.
    assert_eq!(
        files_in(&sb.path("res")),
        ["report.html", "scenarios.csv", "summary.json"]
    );
}

#[test]
fn a_new_run_leaves_no_file_of_an_earlier_one() {
    let sb = Sandbox::new();
    sb.write("rank.toml", &tiny_ranking(16));
    sb.write("plain.toml", &tiny(50, 1));
    run_ok(sb.command().args(["run", "rank.toml", "--out", "res"]));
    run_ok(sb.command().args(["rank", "res", "--method", "src"]));
    assert!(sb.path("res/ranking-src.csv").is_file());
    sb.write("res/notes.txt", "the user's own");
    run_ok(sb.command().args(["run", "plain.toml", "--out", "res"]));
    assert_eq!(
        files_in(&sb.path("res")),
        ["notes.txt", "report.html", "scenarios.csv", "summary.json"]
    );
}

#[cfg(unix)]
#[test]
fn outputs_that_are_not_regular_files_are_written_through_or_refused() {
    use std::os::unix::fs::FileTypeExt;
    let sb = Sandbox::new();
    // A FIFO: written through to its reader, still a FIFO after.
    let fifo = sb.path("trace.fifo");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    run_ok(
        sb.command()
            .args(["simulate", "--trace-every", "50", "--trace"])
            .arg(&fifo),
    );
    let through = reader.join().unwrap();
    assert!(
        through.starts_with("time_s,"),
        "{}",
        &through[..through.len().min(80)]
    );
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    // A character device: written through, never replaced.
    run_ok(sb.command().args(["simulate", "--plot", "/dev/null"]));
    assert!(
        std::fs::symlink_metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    // `-`: standard output.
    let o = run_ok(
        sb.command()
            .args(["simulate", "--trace-every", "50", "--trace", "-"]),
    );
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("time_s,"));
    // A symbolic link: followed, and it stays a link.
    sb.write("real.csv", "old");
    std::os::unix::fs::symlink("real.csv", sb.path("link.csv")).unwrap();
    run_ok(
        sb.command()
            .args(["simulate", "--trace-every", "50", "--trace", "link.csv"]),
    );
    assert!(
        std::fs::symlink_metadata(sb.path("link.csv"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(sb.read("real.csv").starts_with("time_s,"));
    // In a results directory: a result name that is not a regular file is
    // refused before anything runs, and left alone.
    sb.write("a.toml", &tiny(20, 1));
    std::fs::create_dir(sb.path("res")).unwrap();
    std::os::unix::fs::symlink("/dev/null", sb.path("res/summary.json")).unwrap();
    let o = sb
        .command()
        .args(["run", "a.toml", "--out", "res"])
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("summary.json") && e.contains("symbolic link"),
        "{e}"
    );
    assert_eq!(files_in(&sb.path("res")), ["summary.json"]);
    assert_eq!(
        files_in(sb.root())
            .iter()
            .filter(|n| n.starts_with('.'))
            .count(),
        0
    );
}

#[test]
fn missing_or_unreadable_inputs_exit_2() {
    let sb = Sandbox::new();
    sb.write("bad.toml", "");
    std::fs::write(sb.path("bad.toml"), [0xff, 0xfe, b'\n']).unwrap();
    std::fs::write(sb.path("bad.csv"), [b't', 0xff, b'\n']).unwrap();
    let cases: [&[&str]; 7] = [
        &["run", "missing.toml", "--out", "res"],
        &["run", "bad.toml", "--out", "res"],
        &["simulate", "missing.toml"],
        &[
            "sa",
            "sample",
            "--method",
            "random",
            "--space",
            "missing.toml",
            "--n",
            "4",
            "--out",
            "s.csv",
        ],
        &["comfort", "weigh", "--weighting", "wd", "missing.csv"],
        &["comfort", "weigh", "--weighting", "wd", "bad.csv"],
        &["rank", "no-such-dir"],
    ];
    for args in cases {
        let o = sb.command().args(args).output().unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(
            !sb.path("res").exists() && !sb.path("s.csv").exists(),
            "{args:?}"
        );
    }
}

#[test]
fn a_broken_pipe_on_stdout_is_a_quiet_success() {
    let sb = Sandbox::new();
    for _ in 0..20 {
        let mut child = sb
            .command()
            .args(["params", "--json"])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut head = [0u8; 1500];
        child.stdout.take().unwrap().read_exact(&mut head).unwrap();
        // The pipe's read end is closed here, mid-output.
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(o.stderr.is_empty(), "{}", stderr(&o));
    }
}

#[test]
fn a_pulse_file_without_the_file_shape_is_a_warning() {
    let sb = Sandbox::new();
    sb.write("p.csv", "time_s,decel_g\n0,0\n0.1,5\n0.2,0\n");
    let o = run_ok(sb.command().args(["simulate", "--set", "pulse_file=p.csv"]));
    let e = stderr(&o);
    assert!(
        e.contains("warning") && e.contains("pulse_file") && e.contains("pulse_shape"),
        "{e}"
    );
    let o = run_ok(sb.command().args([
        "simulate",
        "--set",
        "pulse_file=p.csv",
        "--set",
        "pulse_shape=file",
    ]));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
}

#[test]
fn huge_counts_and_strings_are_refused_before_anything_is_allocated() {
    let sb = Sandbox::new();
    sb.write(
        "space.toml",
        "[vary]\na = { dist = \"uniform\", min = 0, max = 1 }\nb = { dist = \"uniform\", min = 0, max = 1 }\n",
    );
    sb.write(
        "twice.toml",
        "[vary]\na = { dist = \"uniform\", min = 0, max = 1 }\nb = { dist = \"uniform\", min = 0, max = 1 }\n[groups]\ng = [\"a\", \"a\"]\n",
    );
    let study = |extra: &str| tiny(16, 1).replace("seed = 1", &format!("seed = 1\n{extra}"));
    sb.write("cand.toml", &study("sampler = \"morris\"\ncandidates = -1"));
    sb.write(
        "cand2.toml",
        &study("sampler = \"morris\"\ncandidates = 100000"),
    );
    sb.write(
        "traj.toml",
        &study("sampler = \"morris\"").replace("samples = 16", "samples = 1000000000000"),
    );
    sb.write(
        "repl.toml",
        &study("sampler = \"saltelli\"\nreplicates = 1000000000000"),
    );
    sb.write(
        "many.toml",
        &tiny(1, 1).replace("samples = 1", "samples = 9223372036854775807"),
    );
    let long_key = "x".repeat(3_000_000);
    sb.write("key.toml", &format!("{}\n{long_key} = 1\n", tiny(4, 1)));
    sb.write(
        "name.toml",
        &tiny(4, 1).replace("name = \"tiny\"", &format!("name = \"{long_key}\"")),
    );
    let n = |s: &'static str| -> Vec<&'static str> {
        let mut v = vec!["sa", "sample", "--space", "space.toml", "--out", "s.csv"];
        v.extend(s.split(' '));
        v
    };
    let cases: Vec<Vec<&str>> = vec![
        vec![
            "sa",
            "sample",
            "--method",
            "saltelli",
            "--space",
            "twice.toml",
            "--n",
            "8",
            "--out",
            "s.csv",
        ],
        n("--method saltelli --n 18446744073709551615"),
        n("--method random --n 18446744073709551615"),
        n("--method lhs --n 1000000000000"),
        n("--method morris --n 1000000000"),
        n("--method morris --n 10 --candidates 1000000000000"),
        n("--method morris --n 10 --candidates 4000 --levels 1000000"),
        n("--method saltelli --n 8 --replicates 1000000000000"),
        n("--method saltelli --n 1000000000 --replicates 1000"),
        vec!["run", "cand.toml", "--out", "res"],
        vec!["run", "cand2.toml", "--out", "res"],
        vec!["run", "traj.toml", "--out", "res"],
        vec!["run", "repl.toml", "--out", "res"],
        vec!["run", "many.toml", "--out", "res"],
        vec!["run", "key.toml", "--out", "res"],
        vec!["run", "name.toml", "--out", "res"],
        vec!["run", "cand.toml", "--threads", "100000", "--out", "res"],
        vec![
            "run",
            "cand.toml",
            "--samples",
            "18446744073709551615",
            "--out",
            "res",
        ],
        vec!["bench", "--scenarios", "100000000000"],
        vec!["simulate", "--trace-every", "18446744073709551615"],
    ];
    for args in &cases {
        let o = sb.command().args(args).output().unwrap();
        let e = stderr(&o);
        let shown = &e[..e.len().min(300)];
        assert_eq!(o.status.code(), Some(2), "{args:?}: {shown}");
        assert!(
            e.len() < 1024,
            "{args:?}: a {} byte message: {shown}",
            e.len()
        );
        assert!(
            !sb.path("res").exists() && !sb.path("s.csv").exists(),
            "{args:?}"
        );
    }
}

/// A seeded stream of pseudo-random numbers (SplitMix64), for the fuzzer.
struct Mix(u64);
impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Values a hostile or careless user might put anywhere.
const HOSTILE: &[&str] = &[
    "-1",
    "0",
    "1",
    "2",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    "inf",
    "-inf",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "4294967296",
    "0.5",
    "\"\"",
    "\"x\"",
    "true",
    "[]",
    "{}",
    "[1, 2]",
    "\"uniform\"",
    "\"truncnormal\"",
    "\"file\"",
    "\"none\"",
    "\"saltelli\"",
    "\"morris\"",
    "\"ride\"",
    "{ dist = \"uniform\", min = 1, max = 0 }",
    "{ dist = \"normal\", mean = 0, sd = 1e300 }",
    "1000000",
    "65536",
];

/// One mutation of `text`: a token replaced by a hostile value, a line
/// dropped, duplicated or moved, bytes flipped or the text cut short.
fn mutate(text: &str, rng: &mut Mix) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        return text.to_string();
    }
    let rounds = 1 + rng.below(3);
    for _ in 0..rounds {
        let i = rng.below(lines.len());
        match rng.below(8) {
            0..=2 => {
                // A value after `=` (or inside a table) replaced.
                let line = &lines[i];
                let eqs: Vec<usize> = line.match_indices('=').map(|(k, _)| k).collect();
                if let Some(&at) = eqs.get(rng.below(eqs.len().max(1))) {
                    let rest = &line[at + 1..];
                    let end = rest.find([',', '}']).map_or(line.len(), |e| at + 1 + e);
                    let v = HOSTILE[rng.below(HOSTILE.len())];
                    lines[i] = format!("{} {v}{}", &line[..=at], &line[end..]);
                }
            }
            3 => {
                lines.remove(i);
                if lines.is_empty() {
                    lines.push(String::new());
                }
            }
            4 => {
                let l = lines[i].clone();
                lines.insert(rng.below(lines.len() + 1), l);
            }
            5 => {
                let l = lines.remove(i);
                lines.insert(rng.below(lines.len() + 1), l);
            }
            6 => {
                let mut b = lines[i].clone().into_bytes();
                if !b.is_empty() {
                    let k = rng.below(b.len());
                    b[k] ^= 1 << rng.below(7);
                }
                lines[i] = String::from_utf8_lossy(&b).into_owned();
            }
            _ => {
                let keep = rng.below(lines.len() + 1);
                lines.truncate(keep.max(1));
            }
        }
    }
    lines.join("\n") + "\n"
}

/// Exit 0 or 2 (never a panic's 101, an abort's signal or 1), and after a
/// failure nothing at `out`.
fn check_case(sb: &Sandbox, args: &[&str], out: &Path, text: &str) -> Option<i32> {
    let mut child = sb
        .command()
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if t0.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("{args:?} hung on:\n{text}");
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let mut e = String::new();
    child.stderr.take().unwrap().read_to_string(&mut e).unwrap();
    let code = status.code();
    assert!(
        matches!(code, Some(0) | Some(2)),
        "{args:?} exited {status:?} on:\n{text}\n{}",
        &e[..e.len().min(2000)]
    );
    assert!(e.len() < 64 * 1024, "{args:?}: a {} byte message", e.len());
    if code == Some(2) {
        assert!(
            files_in(out).is_empty(),
            "{args:?} failed but left {:?}:\n{text}",
            files_in(out)
        );
    }
    code
}

#[test]
fn fuzzed_studies_and_space_files_exit_0_or_2_and_leave_nothing_after_a_failure() {
    let sb = Sandbox::new();
    let studies: Vec<(String, String)> = std::fs::read_dir(root().join("studies"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                // One Saltelli replicate, so a ranking study's few base
                // rows run in a fraction of a second.
                std::fs::read_to_string(&p)
                    .unwrap()
                    .replace("replicates = 8", "replicates = 1"),
            )
        })
        .collect();
    assert!(studies.len() >= 5);
    let space = "[vary]\nmu_seat = { dist = \"uniform\", min = 0.3, max = 0.6 }\nmass = { dist = \"truncnormal\", mean = 78, sd = 15, min = 50, max = 115 }\nangle = { dist = \"triangular\", min = 0, mode = 15, max = 60 }\nbrakes = { dist = \"bernoulli\", p = 0.8 }\n[groups]\nfriction = [\"mu_seat\", \"angle\"]\n";
    let mut rng = Mix(12);
    let (mut ok, mut refused) = (0, 0);
    let cases = 2000;
    for case in 0..cases {
        let out: PathBuf = sb.path("out");
        let _ = std::fs::remove_dir_all(&out);
        let code = if case % 4 == 3 {
            let text = mutate(space, &mut rng);
            sb.write("space.toml", &text);
            let method = ["saltelli", "morris", "random", "lhs"][rng.below(4)];
            std::fs::create_dir(&out).unwrap();
            let args = [
                "sa",
                "sample",
                "--method",
                method,
                "--space",
                "space.toml",
                "--n",
                "4",
                "--out",
                "out/s.csv",
            ];
            check_case(&sb, &args, &out, &text)
        } else {
            let (_, base) = &studies[rng.below(studies.len())];
            let text = mutate(base, &mut rng);
            sb.write("study.toml", &text);
            // One scenario (a ranking study: one base row) on one thread:
            // the fuzz is of the input, and the `[study]` samples are
            // checked all the same.
            let args = [
                "run",
                "study.toml",
                "--samples",
                "1",
                "--threads",
                "1",
                "--out",
                "out",
            ];
            check_case(&sb, &args, &out, &text)
        };
        match code {
            Some(0) => ok += 1,
            _ => refused += 1,
        }
    }
    eprintln!("fuzz: {cases} cases, {ok} ran, {refused} refused with exit 2");
    assert!(
        ok > 50 && refused > 500,
        "{ok} ran, {refused} refused: the mutator lost its edge"
    );
}

#[test]
fn a_killed_run_leaves_nothing_behind_once_the_next_one_has_run() {
    let sb = Sandbox::new();
    sb.write("long.toml", &tiny(400_000, 1));
    sb.write("short.toml", &tiny(30, 2));
    sb.write(
        "space.toml",
        "[vary]\na = { dist = \"uniform\", min = 0, max = 1 }\n",
    );
    let mut long = sb
        .command()
        .args(["run", "long.toml", "--threads", "1", "--out", "res"])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    // Killed once its partial file has rows and a checkpoint is written.
    while !sb.path("res/.chairsim-checkpoint.json").exists()
        || std::fs::metadata(sb.path("res/.scenarios.csv.partial")).map_or(0, |m| m.len()) < 1000
    {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the run never started"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    long.kill().unwrap();
    long.wait().unwrap();
    assert!(files_in(&sb.path("res")).iter().any(|n| n.starts_with('.')));
    run_ok(sb.command().args(["run", "short.toml", "--out", "res"]));
    assert_eq!(
        files_in(&sb.path("res")),
        ["report.html", "scenarios.csv", "summary.json"]
    );
    // A sample file's writer killed mid-file: its temporary file is taken
    // over by the next write of that file.
    std::fs::write(sb.path(".s.csv.chairsim-tmp"), "half a file").unwrap();
    run_ok(sb.command().args([
        "sa",
        "sample",
        "--method",
        "random",
        "--space",
        "space.toml",
        "--n",
        "8",
        "--out",
        "s.csv",
    ]));
    assert!(!sb.path(".s.csv.chairsim-tmp").exists());
    assert!(sb.read("s.csv").lines().count() == 9);
}

#[test]
fn a_header_naming_a_column_twice_is_refused_by_every_reader() {
    let sb = Sandbox::new();
    // A signal for `comfort weigh`.
    let mut signal = String::from("time_s,az,az\n");
    for i in 0..400 {
        let t = i as f64 / 100.0;
        signal.push_str(&format!("{t},{},{}\n", (t * 20.0).sin(), (t * 3.0).sin()));
    }
    sb.write("sig.csv", &signal);
    let o = sb
        .command()
        .args(["comfort", "weigh", "--weighting", "wk", "sig.csv"])
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("sig.csv") && e.contains("twice"), "{e}");
    // A finished run whose scenarios.csv repeats a column: `rank` (the
    // ranking's reader and the report's) refuses it and changes nothing.
    sb.write("a.toml", &tiny(64, 1));
    run_ok(sb.command().args(["run", "a.toml", "--out", "res"]));
    let csv = sb.read("res/scenarios.csv");
    let (head, rest) = csv.split_once('\n').unwrap();
    let head = head.replacen("occupant_mass_kg", "mu_seat", 1);
    sb.write("res/scenarios.csv", &format!("{head}\n{rest}"));
    let before = snapshot(&sb.path("res"));
    let o = sb
        .command()
        .args(["rank", "res", "--method", "prcc"])
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("scenarios.csv") && e.contains("twice"), "{e}");
    assert_eq!(snapshot(&sb.path("res")), before);
}
