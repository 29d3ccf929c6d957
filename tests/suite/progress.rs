//! Progress (issue 15, item 6): a run reports the scenarios simulated as
//! its workers finish them, not only at the end of each 4096-scenario
//! chunk, so a run shorter than one chunk still moves and has an ETA.

use std::sync::Mutex;

use chairsim::run::{RunOptions, run_study};
use chairsim::study::Study;

#[test]
fn a_run_shorter_than_one_chunk_reports_progress_before_it_ends() {
    let text = r#"
[study]
name = "short"
model = "crash"
samples = 2048
sampler = "sobol"
seed = 1

[fixed]
sim_duration_ms = 20
settle_ms = 10

[vary]
mu_seat = { dist = "uniform", min = 0.3, max = 0.6 }
"#;
    let study =
        Study::from_toml_str(text, "short.toml", std::path::Path::new("."), "short").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let seen = Mutex::new(Vec::new());
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        threads: Some(2),
        ..Default::default()
    };
    run_study(&study, &opts, &|done| seen.lock().unwrap().push(done)).unwrap();
    let seen = seen.into_inner().unwrap();
    // Many updates, each further than the last, the last at the end.
    assert!(seen.len() >= 16, "{} updates: {seen:?}", seen.len());
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
    assert_eq!(*seen.last().unwrap(), 2048);
    assert!(seen[0] < 2048 / 4, "the first update comes early: {seen:?}");
}
