//! Progress (issue 15, item 6): a run counts the scenarios its workers
//! have simulated (`RunOptions::activity`) before their chunk is written,
//! so a run shorter than one 4096-scenario chunk still shows progress;
//! `progress` stays the count written and checkpointed, after each chunk.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use chairsim::run::{RunOptions, run_study};
use chairsim::study::Study;

#[test]
fn a_run_shorter_than_one_chunk_counts_scenarios_before_it_ends() {
    let text = r#"
[study]
name = "short"
model = "crash"
samples = 2048
sampler = "sobol"
seed = 1

[fixed]
sim_duration_ms = 60
settle_ms = 10

[vary]
mu_seat = { dist = "uniform", min = 0.3, max = 0.6 }
"#;
    let study =
        Study::from_toml_str(text, "short.toml", std::path::Path::new("."), "short").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let activity = Arc::new(AtomicU64::new(0));
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        threads: Some(2),
        activity: Some(activity.clone()),
        ..Default::default()
    };
    let written = std::sync::Mutex::new(Vec::new());
    let finished = AtomicBool::new(false);
    let seen = std::thread::scope(|scope| {
        // What a progress display polling the counter sees while it runs.
        let watcher = scope.spawn(|| {
            let mut seen = Vec::new();
            while !finished.load(Ordering::Relaxed) {
                let n = activity.load(Ordering::Relaxed);
                if seen.last() != Some(&n) {
                    seen.push(n);
                }
                std::thread::yield_now();
            }
            seen
        });
        run_study(&study, &opts, &|done| written.lock().unwrap().push(done)).unwrap();
        finished.store(true, Ordering::Relaxed);
        watcher.join().unwrap()
    });
    // The written count comes once, at the end of the one chunk.
    assert_eq!(*written.lock().unwrap(), [2048]);
    // The simulated count moved through the run, only forward, to the end.
    let between: Vec<u64> = seen
        .iter()
        .copied()
        .filter(|&n| n > 0 && n < 2048)
        .collect();
    assert!(between.len() >= 4, "seen {seen:?}");
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
    assert_eq!(activity.load(Ordering::Relaxed), 2048);
}
