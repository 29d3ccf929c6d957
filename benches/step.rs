//! Criterion benchmarks of the CPU engine: one integration step, one whole
//! scenario, and a rayon batch of the reference study. Throughput is in
//! scenario-steps so the figures compare directly with `chairsim bench`.

use chairsim::models::Crash;
use chairsim::models::crash::dynamics::{CrashState, step};
use chairsim::models::crash::geometry::Setup;
use chairsim::models::crash::params::CrashParams;
use chairsim::models::crash::{BATCH_LANES, BatchReal, Tables, simulate, simulate_batch};
use chairsim::num::real::Real;
use chairsim::run::{Precision, run_in_memory, scenario_steps};
use chairsim::study::Study;
use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

/// A settled nominal state, so the step is measured with its contacts loaded.
fn settled<T: Real>() -> (Setup<T>, CrashState<T>, Tables<T>) {
    let setup = Setup::new(&CrashParams::defaults().cast::<T>());
    let tables = Tables::default();
    let mut state = CrashState::initial(&setup);
    for _ in 0..setup.settle_steps {
        step(&setup, &mut state, &tables);
    }
    (setup, state, tables)
}

fn bench_step<T: Real>(c: &mut Criterion, name: &str) {
    let (setup, state, tables) = settled::<T>();
    let mut group = c.benchmark_group("step");
    group.throughput(Throughput::Elements(1));
    group.bench_function(name, |b| {
        b.iter_batched(
            || state,
            |mut st| black_box(step(&setup, &mut st, &tables)),
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

fn bench_scenario<T: Real>(c: &mut Criterion, name: &str) {
    let p = CrashParams::defaults();
    let steps = scenario_steps(&p);
    let params = p.cast::<T>();
    let tables = Tables::default();
    let mut group = c.benchmark_group("scenario");
    group.throughput(Throughput::Elements(steps));
    group.sample_size(20);
    group.bench_function(name, |b| b.iter(|| black_box(simulate(&params, &tables))));
    group.finish();
}

/// The batch step: `BATCH_LANES` nominal scenarios side by side, against
/// `scenario/nominal_*` (the same scenario one at a time); throughput in
/// scenario-steps.
fn bench_lanes<T: BatchReal>(c: &mut Criterion, name: &str) {
    let p = CrashParams::defaults();
    let steps = scenario_steps(&p) * BATCH_LANES as u64;
    let params = vec![p.cast::<T>(); BATCH_LANES];
    let tables = Tables::default();
    let mut group = c.benchmark_group("scenario_lanes");
    group.throughput(Throughput::Elements(steps));
    group.sample_size(20);
    group.bench_function(name, |b| {
        b.iter(|| black_box(simulate_batch(&params, &tables)))
    });
    group.finish();
}

fn bench_batch(c: &mut Criterion) {
    let study =
        Study::from_file(Path::new("studies/rail-reference.toml")).expect("reference study");
    let samples = 128;
    let steps: u64 = (0..samples)
        .map(|i| scenario_steps(&study.scenario::<Crash>(i, &mut vec![0.0; study.dims()])))
        .sum();
    let mut group = c.benchmark_group("batch");
    group.throughput(Throughput::Elements(steps));
    group.sample_size(10);
    for (name, threads) in [
        ("reference_128_1_thread", Some(1)),
        ("reference_128_all_threads", None),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| black_box(run_in_memory(&study, samples, Precision::F64, threads).unwrap()))
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_step::<f64>(c, "f64");
    bench_step::<f32>(c, "f32");
    bench_scenario::<f64>(c, "nominal_f64");
    bench_scenario::<f32>(c, "nominal_f32");
    bench_lanes::<f64>(c, "nominal_f64");
    bench_lanes::<f32>(c, "nominal_f32");
    bench_batch(c);
}

criterion_group!(chairsim_benches, benches);
criterion_main!(chairsim_benches);
