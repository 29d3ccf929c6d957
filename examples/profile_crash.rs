//! A fixed, deterministic CPU workload for profiling the crash step: the
//! first N scenarios of the reference study, simulated one after another on
//! this thread, with a checksum of every outcome (equal checksums before and
//! after a change that claims to be exact).
//!
//! Usage (from the repository root):
//!
//! ```text
//! cargo build --release --example profile_crash
//! valgrind --tool=callgrind target/release/examples/profile_crash 16
//! callgrind_annotate --inclusive=yes callgrind.out.<pid>
//! ```
//!
//! Arguments: `[N] [f32|f64] [batch]` (defaults 8, f64, one scenario at a
//! time; `batch` runs them through `simulate_batch`). 16 scenarios are 112 000
//! steps (3 000 settling and 4 000 tracked each).

use chairsim::models::Crash;
use chairsim::models::crash::{BatchReal, Tables, simulate, simulate_batch};
use chairsim::run::scenario_steps;
use chairsim::study::Study;
use std::hint::black_box;
use std::path::Path;

fn run<T: BatchReal>(study: &Study, n: u64, batch: bool) -> (u64, f64) {
    let tables: Tables<T> = study.tables::<Crash>().cast();
    let mut scratch = vec![0.0; study.dims()];
    let mut steps = 0;
    let mut params = Vec::new();
    for i in 0..n {
        let p = study.scenario::<Crash>(i, &mut scratch);
        steps += scenario_steps(&p);
        params.push(p.cast::<T>());
    }
    let outs = if batch {
        simulate_batch(black_box(&params), &tables)
    } else {
        params
            .iter()
            .map(|p| simulate(black_box(p), &tables))
            .collect()
    };
    let check = outs
        .iter()
        .map(|o| o.values().iter().sum::<f64>())
        .sum::<f64>();
    (steps, check)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u64 = args.get(1).map_or(8, |s| s.parse().expect("N"));
    let f32 = args.get(2).is_some_and(|s| s == "f32");
    let batch = args.get(3).is_some_and(|s| s == "batch");
    let study =
        Study::from_file(Path::new("studies/rail-reference.toml")).expect("reference study");
    let (steps, check) = if f32 {
        run::<f32>(&study, n, batch)
    } else {
        run::<f64>(&study, n, batch)
    };
    println!("scenarios {n} steps {steps} checksum {check:.17e}");
}
