//! Validation of the sensitivity analysis (issue 4) against functions with
//! known indices, and the `chairsim sa` command line.
//!
//! Run with `--nocapture` to see the validation tables.

// Index loops read as the formulas they check.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;
use std::path::Path;

use chairsim::sampling::dist::Distribution;
use chairsim::sampling::rng::Philox;
use chairsim::sampling::space::{Factor, Space};
use chairsim::sampling::{PointSet, Sampler};
use chairsim::sensitivity::design::{MorrisDesign, SaltelliDesign};
use chairsim::sensitivity::morris::{MorrisOutputs, morris_indices};
use chairsim::sensitivity::regression::{prcc, ranks, src};
use chairsim::sensitivity::sobol::{
    CiChoice, CiMethod, SaltelliOutputs, SobolOptions, evaluate_design, sobol_indices,
    until_target_with_model,
};
use chairsim::sensitivity::testfn::{
    g_function, g_function_indices, g_function_morris_mu_star, ishigami, ishigami_indices,
};

use crate::harness::cli::Sandbox;

const A: f64 = 7.0;
const B: f64 = 0.1;
const G_A: [f64; 8] = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0];

fn ishigami_space() -> Space {
    Space::new(
        (1..=3)
            .map(|i| Factor {
                name: format!("x{i}"),
                dist: Distribution::Uniform { min: -PI, max: PI },
            })
            .collect(),
    )
}

fn design(space: &Space, n: u64, seed: u64, second_order: bool) -> SaltelliDesign {
    SaltelliDesign::new(space.k(), space.group_members(), n, seed, second_order).unwrap()
}

fn ishigami_data(n: u64, seed: u64, second_order: bool) -> SaltelliOutputs {
    let space = ishigami_space();
    evaluate_design(&design(&space, n, seed, second_order), &space, |x| {
        ishigami(x, A, B)
    })
}

fn g_data(n: u64, seed: u64) -> SaltelliOutputs {
    let space = Space::unit(8);
    evaluate_design(&design(&space, n, seed, false), &space, |x| {
        g_function(x, &G_A)
    })
}

fn boot(resamples: usize) -> SobolOptions {
    SobolOptions {
        ci: CiChoice::Bootstrap,
        resamples,
        seed: 11,
        level: 0.95,
    }
}

#[test]
fn ishigami_and_g_function_indices_at_n_2_14() {
    let n = 1 << 14;
    eprintln!("\nSobol' indices at N = 2^14 (seed 1, 1000 bootstrap resamples)");
    eprintln!(
        "{:<10} {:>4} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "function", "i", "S1 true", "S1 est", "S1 err", "ST true", "ST est", "ST err", "ST ±"
    );
    let cases = [
        (
            "ishigami",
            ishigami_data(n, 1, false),
            ishigami_indices(A, B),
        ),
        ("G", g_data(n, 1), g_function_indices(&G_A)),
    ];
    for (name, data, truth) in cases {
        let est = sobol_indices(&[data], &boot(1000)).unwrap();
        assert_eq!(est.method, CiMethod::Bootstrap { resamples: 1000 });
        for i in 0..truth.s1.len() {
            let e1 = est.s1[i] - truth.s1[i];
            let et = est.st[i] - truth.st[i];
            eprintln!(
                "{name:<10} {:>4} {:>9.5} {:>9.5} {:>9.5} {:>9.5} {:>9.5} {:>9.5} {:>9.5}",
                i + 1,
                truth.s1[i],
                est.s1[i],
                e1,
                truth.st[i],
                est.st[i],
                et,
                est.st_ci[i].half_width()
            );
            assert!(e1.abs() <= 0.02, "{name} S1[{i}] error {e1}");
            assert!(et.abs() <= 0.005, "{name} ST[{i}] error {et}");
            assert!(est.s1_ci[i].low <= est.s1_ci[i].high);
        }
    }
}

#[test]
fn ishigami_second_order() {
    let data = ishigami_data(1 << 14, 2, true);
    let est = sobol_indices(&[data], &boot(200)).unwrap();
    let truth = ishigami_indices(A, B);
    // Pairs (1,2), (1,3), (2,3).
    for p in 0..3 {
        let err = est.s2[p] - truth.s2[p];
        eprintln!(
            "S2 pair {p}: true {:.4} est {:.4} [{:.4}, {:.4}]",
            truth.s2[p], est.s2[p], est.s2_ci[p].low, est.s2_ci[p].high
        );
        assert!(err.abs() < 0.03, "S2[{p}] error {err}");
        assert!(est.s2_ci[p].contains(truth.s2[p]));
    }
    // The first-order and total indices are unchanged by the BA blocks.
    for i in 0..3 {
        assert!((est.st[i] - truth.st[i]).abs() < 0.01);
    }
}

struct Coverage {
    rmse: f64,
    mean_half: f64,
    covered: usize,
}

/// Over `runs` independent analyses: RMSE of the estimates, mean interval
/// half-width and how often the interval covers the truth, per index.
fn coverage(
    runs: &[(Vec<f64>, Vec<chairsim::sensitivity::Interval>)],
    truth: &[f64],
) -> Vec<Coverage> {
    (0..truth.len())
        .map(|i| {
            let r = runs.len() as f64;
            let mse = runs
                .iter()
                .map(|(e, _)| (e[i] - truth[i]).powi(2))
                .sum::<f64>()
                / r;
            Coverage {
                rmse: mse.sqrt(),
                mean_half: runs.iter().map(|(_, c)| c[i].half_width()).sum::<f64>() / r,
                covered: runs.iter().filter(|(_, c)| c[i].contains(truth[i])).count(),
            }
        })
        .collect()
}

/// Prints one row of the coverage table per index; returns the failures of
/// the coverage and, when `width` is set, of the width criterion (mean
/// half-width ≤ 5 × 1.96 × RMSE), and the number of intervals that covered.
///
/// Coverage: a 95 % interval covers in 18 or more of 20 runs with
/// probability 0.925 only, so over the ~20 indices of a table one or two
/// would miss 18/20 by chance alone. The criterion "at least 90 % of 20
/// replicates" is therefore applied to the pooled coverage of each table
/// (by the caller), and each single index must cover in at least 16/20
/// (a 1.6 % chance of failing at nominal 95 %).
fn check_coverage(
    label: &str,
    what: &str,
    cov: &[Coverage],
    runs: usize,
    width: bool,
) -> (Vec<String>, usize) {
    let mut failures = Vec::new();
    let mut covered = 0;
    for (i, c) in cov.iter().enumerate() {
        let ratio = c.mean_half / (1.96 * c.rmse);
        eprintln!(
            "{label:<34} {what}{:<2} RMSE {:.5}  mean half-width {:.5}  ratio {:>5.2}  covered {:>2}/{runs}",
            i + 1,
            c.rmse,
            c.mean_half,
            ratio,
            c.covered
        );
        covered += c.covered;
        if c.covered * 10 < runs * 8 {
            failures.push(format!(
                "{label} {what}{}: covered {}/{runs}",
                i + 1,
                c.covered
            ));
        }
        // An index whose estimates are exact to rounding (the G-function's
        // a = 99 factors: ~1e-7) has no meaningful RMSE to compare with.
        if width && c.rmse > 1e-6 && ratio > 5.0 {
            failures.push(format!(
                "{label} {what}{}: half-width / (1.96 RMSE) = {ratio:.2} > 5",
                i + 1
            ));
        }
    }
    (failures, covered)
}

/// 20 independent analyses at 2^14 base rows each: the bootstrap on one
/// scramble, replicate intervals from 8 scrambles of 2^11 rows, and the
/// bootstrap on a plain Monte Carlo base (its home ground).
#[test]
fn interval_coverage_over_20_independent_replicates() {
    let runs = 20;
    eprintln!("\ninterval coverage over {runs} independent analyses (N = 2^14 base rows each)");
    type Make = Box<dyn Fn(Sampler, u64, u64) -> SaltelliOutputs>;
    let ishigami_make: Make = Box::new(|sampler, n, seed| {
        let space = ishigami_space();
        let d = SaltelliDesign::with_sampler(sampler, 3, space.group_members(), n, seed, false)
            .unwrap();
        evaluate_design(&d, &space, |x| ishigami(x, A, B))
    });
    let g_make: Make = Box::new(|sampler, n, seed| {
        let space = Space::unit(8);
        let d = SaltelliDesign::with_sampler(sampler, 8, space.group_members(), n, seed, false)
            .unwrap();
        evaluate_design(&d, &space, |x| g_function(x, &G_A))
    });
    let mut failures = Vec::new();
    for (name, truth, make) in [
        ("ishigami", ishigami_indices(A, B), ishigami_make),
        ("G", g_function_indices(&G_A), g_make),
    ] {
        let mut qmc_boot = Vec::new();
        let mut qmc_reps = Vec::new();
        let mut mc_boot = Vec::new();
        for run in 0..runs as u64 {
            let one = make(Sampler::Sobol, 1 << 14, 1000 + run);
            let b = sobol_indices(&[one], &boot(300)).unwrap();
            qmc_boot.push((b.s1, b.s1_ci, b.st, b.st_ci));
            let reps: Vec<SaltelliOutputs> = (0..8)
                .map(|m| make(Sampler::Sobol, 1 << 11, 5000 + 8 * run + m))
                .collect();
            let r = sobol_indices(&reps, &SobolOptions::default()).unwrap();
            assert_eq!(r.method, CiMethod::Replicates { replicates: 8 });
            qmc_reps.push((r.s1, r.s1_ci, r.st, r.st_ci));
            let mc = make(Sampler::Random, 1 << 14, 9000 + run);
            let b = sobol_indices(&[mc], &boot(300)).unwrap();
            mc_boot.push((b.s1, b.s1_ci, b.st, b.st_ci));
        }
        for (label, rs, width) in [
            ("Sobol' base, replicates 8 × 2^11", &qmc_reps, true),
            ("random base, bootstrap", &mc_boot, true),
            // The bootstrap treats QMC rows as independent: it covers, but
            // is several times wider than the QMC error (not asserted).
            ("Sobol' base, bootstrap", &qmc_boot, false),
        ] {
            let s1: Vec<_> = rs.iter().map(|r| (r.0.clone(), r.1.clone())).collect();
            let st: Vec<_> = rs.iter().map(|r| (r.2.clone(), r.3.clone())).collect();
            let label = format!("{name}, {label}");
            let (f1, c1) = check_coverage(&label, "S1_", &coverage(&s1, &truth.s1), runs, width);
            let (ft, ct) = check_coverage(&label, "ST_", &coverage(&st, &truth.st), runs, width);
            let total = runs * (truth.s1.len() + truth.st.len());
            eprintln!(
                "{label}: pooled coverage {}/{total} = {:.1} %",
                c1 + ct,
                100.0 * (c1 + ct) as f64 / total as f64
            );
            failures.extend(f1);
            failures.extend(ft);
            if (c1 + ct) * 10 < total * 9 {
                failures.push(format!(
                    "{label}: pooled coverage {}/{total} < 90 %",
                    c1 + ct
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn grouped_g_function_gives_closed_group_indices() {
    // Groups {x1, x2}, {x3..x8}: S1 of a group is its closed index, ST one
    // minus the closed index of the rest.
    let text = "[vary]\n".to_string()
        + &(1..=8)
            .map(|i| format!("x{i} = {{ dist = \"uniform\", min = 0, max = 1 }}\n"))
            .collect::<String>()
        + "[groups]\nlead = [\"x1\", \"x2\"]\nrest = [\"x3\", \"x4\", \"x5\", \"x6\", \"x7\", \"x8\"]\n";
    let space = Space::from_toml_str(&text, "groups.toml").unwrap();
    assert_eq!(space.group_names(), ["lead", "rest"]);
    let data = evaluate_design(&design(&space, 1 << 14, 3, false), &space, |x| {
        g_function(x, &G_A)
    });
    let est = sobol_indices(&[data], &boot(200)).unwrap();
    let vi: Vec<f64> = G_A
        .iter()
        .map(|a| 1.0 / (3.0 * (1.0 + a).powi(2)))
        .collect();
    let prod = |r: std::ops::Range<usize>| vi[r].iter().map(|v| 1.0 + v).product::<f64>();
    let v = prod(0..8) - 1.0;
    let closed = [prod(0..2) - 1.0, prod(2..8) - 1.0];
    for g in 0..2 {
        let s1 = closed[g] / v;
        let st = 1.0 - closed[1 - g] / v;
        eprintln!(
            "group {g}: S1 {s1:.4} est {:.4}, ST {st:.4} est {:.4}",
            est.s1[g], est.st[g]
        );
        assert!((est.s1[g] - s1).abs() < 0.02);
        assert!((est.st[g] - st).abs() < 0.01);
    }
}

#[test]
fn morris_mu_star_on_the_g_function_matches_its_exact_value() {
    let k = 8;
    let levels = 4;
    let r = 2000;
    let members: Vec<Vec<usize>> = (0..k).map(|i| vec![i]).collect();
    let d = MorrisDesign::new(k, members, levels, r, 17, None).unwrap();
    let mut out = MorrisOutputs::new(k, d.delta());
    let mut x = vec![0.0; k];
    for t in 0..r {
        let y: Vec<f64> = (0..=k)
            .map(|s| {
                d.point(t, s, &mut x);
                g_function(&x, &G_A)
            })
            .collect();
        let moves: Vec<(usize, f64)> = (1..=k).map(|s| d.moved(t, s)).collect();
        out.push(&y, &moves);
    }
    let m = morris_indices(&out, 500, 3, 0.95).unwrap();
    let exact = g_function_morris_mu_star(&G_A, levels);
    eprintln!("\nMorris μ* on the G-function, p = {levels}, r = {r}");
    for i in 0..k {
        let err = m.mu_star[i] - exact[i];
        eprintln!(
            "x{} exact {:.5} est {:.5} err {:+.5} ± {:.5}  (μ {:+.4}, σ {:.4})",
            i + 1,
            exact[i],
            m.mu_star[i],
            err,
            m.mu_star_ci[i],
            m.mu[i],
            m.sigma[i]
        );
        // Within the 95 % interval, up to a little slack for 8 checks.
        assert!(
            err.abs() <= 1.5 * m.mu_star_ci[i] + 1e-12,
            "x{}: {err}",
            i + 1
        );
        assert!(err.abs() <= 0.05 * exact[i] + 1e-12, "x{}: {err}", i + 1);
    }
    // The G-function is symmetric about 1/2 in each factor: μ ≈ 0.
    assert!(m.mu[0].abs() < 0.2 * m.mu_star[0]);
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

/// The residuals of least squares of `y` on `xs` and an intercept (normal
/// equations by Gaussian elimination; the test's own, independent code).
fn residuals(xs: &[&Vec<f64>], y: &[f64]) -> Vec<f64> {
    let p = xs.len() + 1;
    let col = |j: usize, i: usize| if j == 0 { 1.0 } else { xs[j - 1][i] };
    let n = y.len();
    let mut m = vec![vec![0.0; p + 1]; p];
    for (r, row) in m.iter_mut().enumerate() {
        for c in 0..p {
            row[c] = (0..n).map(|i| col(r, i) * col(c, i)).sum();
        }
        row[p] = (0..n).map(|i| col(r, i) * y[i]).sum();
    }
    for c in 0..p {
        let piv = (c..p)
            .max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))
            .unwrap();
        m.swap(c, piv);
        for r in 0..p {
            if r != c {
                let f = m[r][c] / m[c][c];
                for k in c..=p {
                    m[r][k] -= f * m[c][k];
                }
            }
        }
    }
    let beta: Vec<f64> = (0..p).map(|j| m[j][p] / m[j][j]).collect();
    (0..n)
        .map(|i| y[i] - (0..p).map(|j| beta[j] * col(j, i)).sum::<f64>())
        .collect()
}

#[test]
fn src_and_prcc_recover_a_linear_model() {
    // y = 1·x1 + 2·x2 − 3·x3 + 0·x4 + ε, x_i uniform on [0, w_i] (Latin
    // hypercube), ε ~ N(0, 0.5²); 20 independent samples of 2000.
    let (n, runs) = (2000u64, 20);
    let b = [1.0, 2.0, -3.0, 0.0];
    let w = [2.0, 1.0, 0.5, 1.0];
    let noise = 0.5;
    let sd: Vec<f64> = w.iter().map(|w| w / 12f64.sqrt()).collect();
    let var_y: f64 = b.iter().zip(&sd).map(|(b, s)| (b * s).powi(2)).sum::<f64>() + noise * noise;
    let src_true: Vec<f64> = (0..4).map(|d| b[d] * sd[d] / var_y.sqrt()).collect();
    // The partial correlation of x_d and y given the others.
    let pcc_true: Vec<f64> = (0..4)
        .map(|d| b[d] * sd[d] / ((b[d] * sd[d]).powi(2) + noise * noise).sqrt())
        .collect();
    let mut src_sum = [0.0; 4];
    let mut prcc_sum = [0.0; 4];
    let mut src_cover = [0; 4];
    let mut prcc_zero_cover = 0;
    let mut prcc_check_max = 0.0f64;
    for run in 0..runs {
        let lhs = PointSet::new(Sampler::Lhs, 4, n, 100 + run).unwrap();
        let philox = Philox::new(900 + run);
        let mut x = vec![Vec::new(); 4];
        let mut y = Vec::new();
        let mut u = [0.0; 4];
        for i in 0..n {
            lhs.point(i, &mut u);
            let mut v = 0.0;
            for d in 0..4 {
                let xd = u[d] * w[d];
                x[d].push(xd);
                v += b[d] * xd;
            }
            y.push(v + chairsim::sampling::dist::normal_quantile(philox.uniform(7, i, 0)) * noise);
        }
        let s = src(&x, &y, 0.95).unwrap();
        let p = prcc(&x, &y, 0.95).unwrap();
        for d in 0..4 {
            src_sum[d] += s.coef[d] / runs as f64;
            prcc_sum[d] += p.coef[d] / runs as f64;
            src_cover[d] += usize::from(s.ci[d].contains(src_true[d]));
        }
        prcc_zero_cover += usize::from(p.ci[3].contains(0.0));
        if run == 0 {
            // The definition, independently: correlate the residuals of the
            // ranks of x_d and of y regressed on the other factors' ranks.
            let rx: Vec<Vec<f64>> = x.iter().map(|c| ranks(c)).collect();
            let ry = ranks(&y);
            for d in 0..4 {
                let others: Vec<&Vec<f64>> = (0..4).filter(|&j| j != d).map(|j| &rx[j]).collect();
                let ex = residuals(&others, &rx[d]);
                let ey = residuals(&others, &ry);
                prcc_check_max = prcc_check_max.max((pearson(&ex, &ey) - p.coef[d]).abs());
            }
        }
    }
    eprintln!("\nSRC and PRCC on a linear model ({runs} LHS samples of {n})");
    for d in 0..4 {
        eprintln!(
            "x{}: SRC true {:+.4} mean est {:+.4} covered {}/{runs}   partial corr. {:+.4} mean PRCC {:+.4}",
            d + 1,
            src_true[d],
            src_sum[d],
            src_cover[d],
            pcc_true[d],
            prcc_sum[d]
        );
        // The mean of 20 has a standard error of about 0.0025.
        assert!((src_sum[d] - src_true[d]).abs() < 0.008, "SRC x{}", d + 1);
        assert!(
            src_cover[d] * 10 >= runs as usize * 8,
            "SRC x{} coverage",
            d + 1
        );
        // PRCC is the partial correlation of the ranks: near the Pearson
        // one here, a little attenuated by the rank transform of y.
        assert!((prcc_sum[d] - pcc_true[d]).abs() < 0.05, "PRCC x{}", d + 1);
    }
    assert!(
        prcc_check_max < 1e-10,
        "PRCC vs residual correlation: {prcc_check_max}"
    );
    assert!(
        prcc_zero_cover * 10 >= runs as usize * 8,
        "PRCC x4 covers 0 in {prcc_zero_cover}/{runs}"
    );
}

#[test]
fn target_ci_doubles_until_every_st_interval_is_narrow() {
    let space = ishigami_space();
    let target = 0.02;
    let opts = boot(200);
    let r = until_target_with_model(
        &space,
        |x| Some(vec![ishigami(x, A, B)]),
        1,
        4,
        1,
        target,
        256,
        1 << 16,
        &opts,
    )
    .unwrap();
    eprintln!(
        "target {target}: history {:?}, N used {}",
        r.history, r.n_used
    );
    assert!(r.reached);
    assert!(r.n_used.is_power_of_two() && r.n_used > 256);
    assert!(r.indices[0].max_st_half_width() <= target);
    assert!(r.history.windows(2).all(|w| w[1].0 == 2 * w[0].0));
    assert!(r.history[r.history.len() - 2].1 > target);
    // Failures drop base rows, never poison the indices.
    let r = until_target_with_model(
        &space,
        |x| (x[0] < 3.0).then(|| vec![ishigami(x, A, B)]),
        1,
        4,
        1,
        1.0,
        512,
        1 << 12,
        &opts,
    )
    .unwrap();
    assert!(r.indices[0].base_rows < 512);
    assert!(r.indices[0].st.iter().all(|v| v.is_finite()));
}

// ---------------------------------------------------------------------------
// The command line

fn chairsim(dir: &Sandbox, args: &[&str]) -> assert_cmd::assert::Assert {
    dir.cmd().args(args).assert()
}

const ISHIGAMI_SPACE: &str = "[vary]\nx1 = { dist = \"uniform\", min = -3.141592653589793, max = 3.141592653589793 }\nx2 = { dist = \"uniform\", min = -3.141592653589793, max = 3.141592653589793 }\nx3 = { dist = \"uniform\", min = -3.141592653589793, max = 3.141592653589793 }\n";

/// Appends output columns computed from the factor columns (`factors`
/// names them in the header) to a sample file: the "model".
fn evaluate_file(
    path: &Path,
    factors: &[&str],
    outputs: &[&str],
    f: impl Fn(&[f64], u64) -> Vec<String>,
) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cols: Vec<usize> = factors
        .iter()
        .map(|n| head.iter().position(|h| h == n).unwrap())
        .collect();
    let mut out = head.join(",") + "," + &outputs.join(",") + "\n";
    for (i, l) in lines.enumerate() {
        let cells: Vec<&str> = l.split(',').collect();
        let x: Vec<f64> = cols.iter().map(|&c| cells[c].parse().unwrap()).collect();
        out += &format!("{l},{}\n", f(&x, i as u64).join(","));
    }
    std::fs::write(path, out).unwrap();
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (head, rows)
}

fn column(head: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let c = head.iter().position(|h| h == name).unwrap();
    rows.iter().map(|r| r[c].parse().unwrap()).collect()
}

#[test]
fn cli_saltelli_sample_then_analyze_round_trip() {
    let dir = Sandbox::new();
    dir.write("space.toml", ISHIGAMI_SPACE);
    chairsim(
        &dir,
        &[
            "sa",
            "sample",
            "--method",
            "saltelli",
            "--space",
            "space.toml",
            "--n",
            "4096",
            "--seed",
            "3",
            "--out",
            "samples.csv",
        ],
    )
    .success();
    let (head, rows) = read_csv(&dir.path("samples.csv"));
    assert_eq!(head, ["base_index", "block", "x1", "x2", "x3"]);
    assert_eq!(rows.len(), 4096 * 5);
    let blocks: Vec<&str> = rows[..5].iter().map(|r| r[1].as_str()).collect();
    assert_eq!(blocks, ["A", "AB1", "AB2", "AB3", "B"]);
    // AB2 = A with x2 from B.
    assert_eq!(
        (&rows[2][2], &rows[2][3], &rows[2][4]),
        (&rows[0][2], &rows[4][3], &rows[0][4])
    );
    // The model: Ishigami, and a status that fails a few scenarios.
    evaluate_file(
        &dir.path("samples.csv"),
        &["x1", "x2", "x3"],
        &["Y", "Z", "status"],
        |x, i| {
            let y = ishigami(x, A, B);
            let status = if i % 997 == 0 { "unstable" } else { "ok" };
            vec![y.to_string(), (2.0 * x[1]).to_string(), status.into()]
        },
    );
    chairsim(
        &dir,
        &[
            "sa",
            "analyze",
            "--method",
            "sobol",
            "--samples",
            "samples.csv",
            "--column",
            "Y",
            "--column",
            "Z",
            "--resamples",
            "200",
            "--out",
            "indices.csv",
        ],
    )
    .success()
    .stderr(predicates::str::contains("bootstrap"))
    .stderr(predicates::str::contains("status"));
    let (head, rows) = read_csv(&dir.path("indices.csv"));
    assert_eq!(
        &head[..7],
        [
            "factor",
            "S1",
            "S1_ci_low",
            "S1_ci_high",
            "ST",
            "ST_ci_low",
            "ST_ci_high"
        ]
    );
    assert_eq!(rows.len(), 6);
    let truth = ishigami_indices(A, B);
    let st = column(&head, &rows, "ST");
    let s1 = column(&head, &rows, "S1");
    for i in 0..3 {
        assert_eq!(rows[i][0], format!("x{}", i + 1));
        assert!((st[i] - truth.st[i]).abs() < 0.02, "{st:?}");
        assert!((s1[i] - truth.s1[i]).abs() < 0.05, "{s1:?}");
    }
    // Z depends on x2 alone.
    assert!((st[4] - 1.0).abs() < 0.02 && st[3].abs() < 1e-12 && st[5].abs() < 1e-12);
    let excl = column(&head, &rows, "excluded");
    // Rows i ≡ 0 mod 997 fail: 21 of 20480, in 21 distinct base rows.
    assert_eq!(excl[0], 21.0);
}

#[test]
fn cli_replicates_and_target_ci() {
    let dir = Sandbox::new();
    dir.write("space.toml", ISHIGAMI_SPACE);
    chairsim(
        &dir,
        &[
            "sa",
            "sample",
            "--method",
            "saltelli",
            "--space",
            "space.toml",
            "--n",
            "2048",
            "--seed",
            "5",
            "--replicates",
            "4",
            "--out",
            "samples.csv",
        ],
    )
    .success();
    let (head, rows) = read_csv(&dir.path("samples.csv"));
    assert_eq!(head[..3], ["replicate", "base_index", "block"]);
    assert_eq!(rows.len(), 4 * 2048 * 5);
    evaluate_file(
        &dir.path("samples.csv"),
        &["x1", "x2", "x3"],
        &["Y"],
        |x, _| vec![ishigami(x, A, B).to_string()],
    );
    chairsim(
        &dir,
        &[
            "sa",
            "analyze",
            "--method",
            "sobol",
            "--samples",
            "samples.csv",
            "--column",
            "Y",
            "--out",
            "indices.csv",
            "--target-ci",
            "0.05",
        ],
    )
    .success()
    .stderr(predicates::str::contains("replicates"))
    .stderr(predicates::str::contains("N used"));
    let (head, rows) = read_csv(&dir.path("indices.csv"));
    let ci = head.iter().position(|h| h == "ci").unwrap();
    assert!(rows.iter().all(|r| r[ci] == "replicates"));
    let lo = column(&head, &rows, "ST_ci_low");
    let hi = column(&head, &rows, "ST_ci_high");
    assert!(lo.iter().zip(&hi).all(|(l, h)| (h - l) / 2.0 <= 0.05));
}

#[test]
fn cli_morris_sample_then_analyze() {
    let dir = Sandbox::new();
    let space: String = "[vary]\n".to_string()
        + &(1..=4)
            .map(|i| format!("x{i} = {{ dist = \"uniform\", min = 0, max = 1 }}\n"))
            .collect::<String>();
    dir.write("space.toml", &space);
    chairsim(
        &dir,
        &[
            "sa",
            "sample",
            "--method",
            "morris",
            "--space",
            "space.toml",
            "--n",
            "200",
            "--levels",
            "4",
            "--seed",
            "1",
            "--out",
            "m.csv",
        ],
    )
    .success();
    let (head, rows) = read_csv(&dir.path("m.csv"));
    assert_eq!(head, ["trajectory", "step", "x1", "x2", "x3", "x4"]);
    assert_eq!(rows.len(), 200 * 5);
    let a = [0.0, 1.0, 4.5, 9.0];
    evaluate_file(
        &dir.path("m.csv"),
        &["x1", "x2", "x3", "x4"],
        &["Y"],
        |x, _| vec![g_function(x, &a).to_string()],
    );
    chairsim(
        &dir,
        &[
            "sa",
            "analyze",
            "--method",
            "morris",
            "--samples",
            "m.csv",
            "--column",
            "Y",
            "--levels",
            "4",
            "--out",
            "mi.csv",
        ],
    )
    .success();
    let (head, rows) = read_csv(&dir.path("mi.csv"));
    assert_eq!(
        &head[..5],
        ["factor", "mu", "mu_star", "sigma", "mu_star_ci"]
    );
    let mu_star = column(&head, &rows, "mu_star");
    let ci = column(&head, &rows, "mu_star_ci");
    let exact = g_function_morris_mu_star(&a, 4);
    for i in 0..4 {
        assert!(
            (mu_star[i] - exact[i]).abs() <= 2.0 * ci[i] + 1e-9,
            "{mu_star:?} vs {exact:?}"
        );
    }
}

#[test]
fn cli_regression_methods() {
    let dir = Sandbox::new();
    dir.write(
        "space.toml",
        "[vary]\na = { dist = \"uniform\", min = 0, max = 1 }\nb = { dist = \"normal\", mean = 0, sd = 2 }\n",
    );
    chairsim(
        &dir,
        &[
            "sa",
            "sample",
            "--method",
            "lhs",
            "--space",
            "space.toml",
            "--n",
            "2000",
            "--seed",
            "4",
            "--out",
            "p.csv",
        ],
    )
    .success();
    evaluate_file(&dir.path("p.csv"), &["a", "b"], &["Y"], |x, _| {
        vec![(3.0 * x[0] + 0.1 * x[1]).to_string()]
    });
    for method in ["src", "prcc"] {
        let out = format!("{method}.csv");
        chairsim(
            &dir,
            &[
                "sa",
                "analyze",
                "--method",
                method,
                "--samples",
                "p.csv",
                "--space",
                "space.toml",
                "--column",
                "Y",
                "--out",
                &out,
            ],
        )
        .success();
        let (head, rows) = read_csv(&dir.path(&out));
        let name = method.to_uppercase();
        assert_eq!(
            &head[..4],
            [
                "factor".to_string(),
                name.clone(),
                format!("{name}_ci_low"),
                format!("{name}_ci_high")
            ]
        );
        let v = column(&head, &rows, &name);
        assert!(v[0] > v[1] && v[1] > 0.0, "{method}: {v:?}");
    }
}

#[test]
fn cli_input_errors_exit_2_naming_file_and_field() {
    let dir = Sandbox::new();
    dir.write(
        "space.toml",
        "[vary]\nx = { dist = \"uniform\", min = 0, max = 1 }\n",
    );
    dir.write(
        "bad.toml",
        "[vary]\nx = { dist = \"unifrom\", min = 0, max = 1 }\n",
    );
    chairsim(
        &dir,
        &[
            "sa", "sample", "--method", "saltelli", "--space", "bad.toml", "--n", "8", "--out",
            "s.csv",
        ],
    )
    .code(2)
    .stderr(predicates::str::contains("bad.toml: field `vary.x.dist`"));
    chairsim(
        &dir,
        &[
            "sa",
            "sample",
            "--method",
            "morris",
            "--space",
            "space.toml",
            "--n",
            "8",
            "--levels",
            "5",
            "--out",
            "s.csv",
        ],
    )
    .code(2)
    .stderr(predicates::str::contains("--levels"));
    dir.write(
        "s.csv",
        "base_index,block,x,Y\n0,A,0.1,1\n0,AB1,0.2,2\n0,B,0.2,3\n1,A,0.3,1\n1,B,0.4,2\n",
    );
    chairsim(
        &dir,
        &[
            "sa",
            "analyze",
            "--method",
            "sobol",
            "--samples",
            "s.csv",
            "--column",
            "Y",
            "--out",
            "i.csv",
        ],
    )
    .code(2)
    .stderr(predicates::str::contains(
        "s.csv: field `block`: line 5: base index 1 has no row for block AB1",
    ));
    chairsim(
        &dir,
        &[
            "sa",
            "analyze",
            "--method",
            "sobol",
            "--samples",
            "s.csv",
            "--column",
            "y",
            "--out",
            "i.csv",
        ],
    )
    .code(2)
    .stderr(predicates::str::contains("did you mean `Y`"));
    assert!(!dir.path("i.csv").exists());
    dir.write("c.csv", "base_index,block,x,Y\n0,A,0.1,1\n0,AB1,0.2,1\n0,B,0.2,1\n1,A,0.3,1\n1,AB1,0.4,1\n1,B,0.4,1\n");
    chairsim(
        &dir,
        &[
            "sa",
            "analyze",
            "--method",
            "sobol",
            "--samples",
            "c.csv",
            "--column",
            "Y",
            "--out",
            "i.csv",
        ],
    )
    .code(2)
    .stderr(predicates::str::contains("constant"));
}

/// The rows of `name` in an indices file: its column `value` by factor.
fn indices_of(path: &Path, output: &str, value: &str) -> Vec<f64> {
    let (head, rows) = read_csv(path);
    let o = head.iter().position(|h| h == "output").unwrap();
    let rows: Vec<Vec<String>> = rows.into_iter().filter(|r| r[o] == output).collect();
    column(&head, &rows, value)
}

#[test]
fn cli_outputs_near_f64_max_are_analysed_as_their_scaled_copy() {
    // Y = 1.5e308·(a − 0.5) + 0.2e308·b + 0.3e308·sin(17ab) reaches ±1.25e308:
    // its sums, squares and differences overflow f64, which gave SRC NaN,
    // Morris inf and Sobol' "variance is 0". Every index is scale-free
    // (Morris's scale with Y), so each must equal that of Yu = Y/1e308. (The
    // sine keeps the residuals of the linear fit above rounding noise, which
    // differs between the two columns.)
    let dir = Sandbox::new();
    dir.write(
        "space.toml",
        "[vary]\na = { dist = \"uniform\", min = 0, max = 1 }\nb = { dist = \"uniform\", min = 0, max = 1 }\n",
    );
    let model = |x: &[f64], _| {
        let y = 1.5e308 * (x[0] - 0.5) + 0.2e308 * x[1] + 0.3e308 * (17.0 * x[0] * x[1]).sin();
        vec![format!("{y:e}"), format!("{:e}", y / 1e308)]
    };
    let sample = |method: &str, n: &str, out: &str| {
        let mut args = vec![
            "sa",
            "sample",
            "--method",
            method,
            "--space",
            "space.toml",
            "--n",
            n,
            "--seed",
            "5",
            "--out",
            out,
        ];
        if method == "morris" {
            args.extend(["--levels", "4"]);
        }
        chairsim(&dir, &args).success();
        evaluate_file(&dir.path(out), &["a", "b"], &["Y", "Yu"], model);
    };
    let analyze = |method: &str, samples: &str, out: &str| {
        let mut args = vec![
            "sa",
            "analyze",
            "--method",
            method,
            "--samples",
            samples,
            "--space",
            "space.toml",
            "--column",
            "Y,Yu",
            "--resamples",
            "200",
            "--out",
            out,
        ];
        if method == "morris" {
            args.extend(["--levels", "4"]);
        }
        chairsim(&dir, &args).success();
    };
    let same = |what: &str, big: &[f64], unit: &[f64], scale: f64| {
        assert_eq!(big.len(), 2, "{what}");
        for (b, u) in big.iter().zip(unit) {
            assert!(b.is_finite(), "{what}: {big:?}");
            assert!(
                (b / scale - u).abs() <= 1e-9 * u.abs().max(1e-3),
                "{what}: {big:?} vs {unit:?}"
            );
        }
    };
    sample("lhs", "500", "p.csv");
    for (method, name) in [("src", "SRC"), ("prcc", "PRCC")] {
        analyze(method, "p.csv", "r.csv");
        for v in [name.to_string(), format!("{name}_ci_low"), "r2".into()] {
            let path = dir.path("r.csv");
            same(
                &v,
                &indices_of(&path, "Y", &v),
                &indices_of(&path, "Yu", &v),
                1.0,
            );
        }
    }
    sample("morris", "60", "m.csv");
    analyze("morris", "m.csv", "mi.csv");
    let path = dir.path("mi.csv");
    for v in ["mu", "mu_star", "mu_star_ci"] {
        same(
            v,
            &indices_of(&path, "Y", v),
            &indices_of(&path, "Yu", v),
            1e308,
        );
    }
    sample("saltelli", "256", "s.csv");
    analyze("sobol", "s.csv", "si.csv");
    let path = dir.path("si.csv");
    for v in ["S1", "ST", "ST_ci_high"] {
        same(
            v,
            &indices_of(&path, "Y", v),
            &indices_of(&path, "Yu", v),
            1.0,
        );
    }
}

#[test]
fn cli_overflowing_cells_and_repeated_columns_exit_2() {
    let dir = Sandbox::new();
    dir.write(
        "space.toml",
        "[vary]\na = { dist = \"uniform\", min = 0, max = 1 }\nb = { dist = \"uniform\", min = 0, max = 1 }\n",
    );
    let mut rows = String::from("index,a,b,Y\n");
    for i in 0..20 {
        let y = if i == 7 {
            "1e309".to_string()
        } else {
            format!("{}", i % 5)
        };
        rows += &format!(
            "{i},{},{},{y}\n",
            (i as f64 + 0.5) / 20.0,
            ((i * 7) % 20) as f64 / 20.0
        );
    }
    dir.write("p.csv", &rows);
    let analyze = |samples: &str| {
        chairsim(
            &dir,
            &[
                "sa",
                "analyze",
                "--method",
                "src",
                "--samples",
                samples,
                "--space",
                "space.toml",
                "--column",
                "Y",
                "--out",
                "r.csv",
            ],
        )
    };
    // 1e309 is beyond f64: the cell is refused, by column and line (the
    // header is line 1, so row index 7 is line 9).
    analyze("p.csv")
        .code(2)
        .stderr(predicates::str::contains("p.csv: field `Y`: line 9"))
        .stderr(predicates::str::contains("`1e309`"));
    // A column named twice: which one is Y? An error, naming it.
    dir.write(
        "d.csv",
        &rows
            .replace("index,a,b,Y", "index,a,Y,Y")
            .replace("1e309", "3"),
    );
    analyze("d.csv")
        .code(2)
        .stderr(predicates::str::contains("d.csv: field `Y`"))
        .stderr(predicates::str::contains("twice (columns 3 and 4)"));
    assert!(!dir.path("r.csv").exists());
}

#[test]
fn cli_extreme_distribution_parameters_sample_correctly_or_exit_2() {
    let dir = Sandbox::new();
    // Before: every u gave 1.7e308, every t 0.45, every w −1.7e308.
    dir.write(
        "ext.toml",
        "[vary]\nu = { dist = \"uniform\", min = -1.7e308, max = 1.7e308 }\nt = { dist = \"truncnormal\", mean = 0.45, sd = 1e300, min = 0.3, max = 0.6 }\nw = { dist = \"triangular\", min = -1.7e308, mode = 0, max = 1.7e308 }\n",
    );
    chairsim(
        &dir,
        &[
            "sa", "sample", "--method", "lhs", "--space", "ext.toml", "--n", "1000", "--seed", "2",
            "--out", "p.csv",
        ],
    )
    .success();
    let (head, rows) = read_csv(&dir.path("p.csv"));
    // A Latin hypercube puts one point in each 1/1000 of every marginal:
    // sorted, point i lies in quantile slice i, which for the uniforms
    // (t is uniform to 1e-600 on an interval 3e-301 sd wide) is known.
    for (name, lo, hi) in [("u", -1.7e308, 1.7e308), ("t", 0.3, 0.6)] {
        let mut v = column(&head, &rows, name);
        v.sort_by(f64::total_cmp);
        for (i, x) in v.iter().enumerate() {
            let (a, b) = (i as f64 / 1000.0, (i + 1) as f64 / 1000.0);
            let slice = |q: f64| lo * (1.0 - q) + hi * q;
            assert!(
                *x >= slice(a) - 1e-12 * hi && *x <= slice(b) + 1e-12 * hi,
                "{name}[{i}] = {x}"
            );
        }
    }
    // The triangle: symmetric, so its median is 0 and its mean is 0.
    let w = column(&head, &rows, "w");
    let mean = w.iter().map(|x| x / 1000.0).sum::<f64>();
    assert!(mean.abs() < 0.01 * 1.7e308, "{mean}");
    for (space, field, message) in [
        (
            "[vary]\nn = { dist = \"normal\", mean = 0, sd = 1e308 }\n",
            "vary.n",
            "sd must be at most",
        ),
        (
            "[vary]\nl = { dist = \"lognormal\", mu_ln = 0, sigma_ln = 200 }\n",
            "vary.l",
            "sigma_ln must be at most",
        ),
    ] {
        dir.write("bad.toml", space);
        chairsim(
            &dir,
            &[
                "sa", "sample", "--method", "lhs", "--space", "bad.toml", "--n", "8", "--out",
                "b.csv",
            ],
        )
        .code(2)
        .stderr(predicates::str::contains(format!(
            "bad.toml: field `{field}"
        )))
        .stderr(predicates::str::contains(message));
    }
}

// ---------------------------------------------------------------------------
// SALib's files (issue 16 item 3)

/// A chairsim sample file's factor columns as SALib writes a sample file
/// (no header, space-separated), and its output column `y` as a SALib
/// result file: the same numbers, SALib's layout.
fn as_salib_files(dir: &Sandbox, samples: &str, lead: usize, factors: usize, y: &str) {
    let (head, rows) = read_csv(&dir.path(samples));
    let c = head.iter().position(|h| h == y).unwrap();
    let x: String = rows
        .iter()
        .map(|r| r[lead..lead + factors].join(" ") + "\n")
        .collect();
    dir.write("X.txt", &x);
    let ys: String = rows.iter().map(|r| r[c].clone() + "\n").collect();
    dir.write("Y.txt", &ys);
}

/// The index columns of an indices file (everything but the output's name).
fn indices_without_output(dir: &Sandbox, name: &str) -> Vec<Vec<String>> {
    let (head, rows) = read_csv(&dir.path(name));
    let out = head.iter().position(|h| h == "output").unwrap();
    rows.into_iter()
        .map(|mut r| {
            r.remove(out);
            r
        })
        .collect()
}

/// A Saltelli design written in SALib's layout (headerless X, a Y file)
/// with SALib's parameter file gives the indices of the same design in
/// chairsim's layout, digit for digit: with BA blocks (SALib's default)
/// and without, told apart by the row count and the layout check.
#[test]
fn salib_saltelli_files_give_chairsims_indices() {
    for second_order in [true, false] {
        let dir = Sandbox::new();
        dir.write("space.toml", ISHIGAMI_SPACE);
        let pi = "3.141592653589793";
        dir.write(
            "problem.txt",
            &format!("x1 -{pi} {pi}\nx2 -{pi} {pi}\nx3 -{pi} {pi}\n"),
        );
        let mut args = vec![
            "sa",
            "sample",
            "--method",
            "saltelli",
            "--space",
            "space.toml",
            "--n",
            "128",
            "--seed",
            "5",
            "--out",
            "s.csv",
        ];
        if second_order {
            args.push("--second-order");
        }
        chairsim(&dir, &args).success();
        evaluate_file(&dir.path("s.csv"), &["x1", "x2", "x3"], &["Y"], |x, _| {
            vec![ishigami(x, A, B).to_string()]
        });
        as_salib_files(&dir, "s.csv", 2, 3, "Y");
        let analyze = |extra: &[&str], out: &str| {
            let mut a = vec!["sa", "analyze", "--method", "sobol", "--resamples", "100"];
            a.extend_from_slice(extra);
            a.extend_from_slice(&["--out", out]);
            chairsim(&dir, &a).success();
        };
        analyze(&["--samples", "s.csv", "--column", "Y"], "ours.csv");
        analyze(
            &[
                "--salib-problem",
                "problem.txt",
                "--samples",
                "X.txt",
                "--results",
                "Y.txt",
                "--column",
                "0",
            ],
            "salib.csv",
        );
        assert_eq!(
            indices_without_output(&dir, "salib.csv"),
            indices_without_output(&dir, "ours.csv"),
            "second order: {second_order}"
        );
        if second_order {
            assert_eq!(dir.read("salib_s2.csv").lines().count(), 4);
        }
    }
}

/// The same for Morris trajectories (SALib's `morris.sample` layout: G + 1
/// rows per trajectory), with the problem dict as JSON.
#[test]
fn salib_morris_files_give_chairsims_indices() {
    let dir = Sandbox::new();
    let space: String = "[vary]\n".to_string()
        + &(1..=4)
            .map(|i| format!("x{i} = {{ dist = \"uniform\", min = 0, max = 1 }}\n"))
            .collect::<String>();
    dir.write("space.toml", &space);
    dir.write(
        "problem.json",
        r#"{"num_vars": 4, "names": ["x1", "x2", "x3", "x4"], "bounds": [[0, 1], [0, 1], [0, 1], [0, 1]]}"#,
    );
    chairsim(
        &dir,
        &[
            "sa",
            "sample",
            "--method",
            "morris",
            "--space",
            "space.toml",
            "--n",
            "40",
            "--levels",
            "4",
            "--seed",
            "1",
            "--out",
            "m.csv",
        ],
    )
    .success();
    let a = [0.0, 1.0, 4.5, 9.0];
    evaluate_file(
        &dir.path("m.csv"),
        &["x1", "x2", "x3", "x4"],
        &["Y"],
        |x, _| vec![g_function(x, &a).to_string()],
    );
    as_salib_files(&dir, "m.csv", 2, 4, "Y");
    let common = ["sa", "analyze", "--method", "morris", "--levels", "4"];
    let mut ours = common.to_vec();
    ours.extend_from_slice(&["--samples", "m.csv", "--column", "Y", "--out", "ours.csv"]);
    chairsim(&dir, &ours).success();
    let mut salib = common.to_vec();
    salib.extend_from_slice(&[
        "--salib-problem",
        "problem.json",
        "--samples",
        "X.txt",
        "--results",
        "Y.txt",
        "--column",
        "0",
        "--out",
        "salib.csv",
    ]);
    chairsim(&dir, &salib).success();
    assert_eq!(
        indices_without_output(&dir, "salib.csv"),
        indices_without_output(&dir, "ours.csv")
    );
}

/// `run --design X.txt --salib-problem P`: a headerless SALib sample file
/// runs as the same design with a header does; `sa export` writes its
/// outputs as SALib reads them (a `#` line naming the columns, booleans
/// 1/0, nan for a missing value and for every output of a scenario whose
/// status is not ok).
#[test]
fn a_salib_sample_file_runs_as_a_design_and_exports_for_salib() {
    let dir = Sandbox::new();
    dir.write("study.toml", "[study]\nname = \"s\"\nmodel = \"crash\"\n");
    dir.write("problem.txt", "mu_seat 0.3 0.6\npulse_peak_g 3 8\n");
    dir.write(
        "X.txt",
        "3.0e-01 4.0e+00\n0.45 5\n\n# a comment\n6.0e-01\t8\n",
    );
    dir.write(
        "X.csv",
        "mu_seat,pulse_peak_g\n3.0e-01,4.0e+00\n0.45,5\n6.0e-01,8\n",
    );
    for (design, out) in [("X.txt", "a"), ("X.csv", "b")] {
        let mut args = vec!["run", "study.toml", "--design", design, "--out", out];
        if design == "X.txt" {
            args.extend_from_slice(&["--salib-problem", "problem.txt"]);
        }
        chairsim(&dir, &args).success();
    }
    assert_eq!(dir.read("a/scenarios.csv"), dir.read("b/scenarios.csv"));
    chairsim(
        &dir,
        &[
            "sa",
            "export",
            "--scenarios",
            "a/scenarios.csv",
            "--column",
            "head_excursion_m",
            "--column",
            "contact",
            "--out",
            "Y.txt",
        ],
    )
    .success();
    let (head, rows) = read_csv(&dir.path("a/scenarios.csv"));
    let at = |name: &str| head.iter().position(|h| h == name).unwrap();
    let mut expected = String::from("# head_excursion_m contact\n");
    for r in &rows {
        let contact = if r[at("contact")] == "true" { "1" } else { "0" };
        expected += &format!("{} {contact}\n", r[at("head_excursion_m")]);
    }
    assert_eq!(dir.read("Y.txt"), expected);
    dir.write("r.csv", "index,y,status\n0,1.5,ok\n1,2.5,unstable\n2,,ok\n");
    chairsim(
        &dir,
        &[
            "sa",
            "export",
            "--scenarios",
            "r.csv",
            "--column",
            "y",
            "--out",
            "y.txt",
        ],
    )
    .success()
    .stderr(predicates::str::contains(
        "1 rows whose status is not ok and 1 missing",
    ));
    assert_eq!(dir.read("y.txt"), "# y\n1.5\nnan\nnan\n");
}

/// What SALib has and chairsim cannot take, or files that do not fit
/// their problem, exit 2 naming the file and what is wrong.
#[test]
fn salib_input_errors_exit_2() {
    let dir = Sandbox::new();
    dir.write("study.toml", "[study]\nname = \"s\"\nmodel = \"crash\"\n");
    dir.write("problem.txt", "mu_seat 0.3 0.6\npulse_peak_g 3 8\n");
    dir.write(
        "weibull.json",
        r#"{"names": ["a"], "bounds": [[1, 2]], "dists": ["weibull"]}"#,
    );
    dir.write("X.txt", "0.3 4\n0.45\n");
    dir.write("X4.txt", "0.1 0.2\n0.1 0.3\n0.2 0.3\n0.2 0.2\n");
    dir.write("X5.txt", "0.1 0.2\n0.1 0.3\n0.2 0.3\n0.2 0.2\n0.3 0.3\n");
    dir.write("Y3.txt", "1\n2\n3\n");
    dir.write("Y5.txt", "1\n2\n3\n4\n5\n");
    let cases: [(&[&str], &str); 4] = [
        (
            &[
                "run",
                "study.toml",
                "--design",
                "X.txt",
                "--salib-problem",
                "problem.txt",
            ],
            "X.txt: field `line 2`: 1 values where the file's rows have 2",
        ),
        (
            &[
                "sa",
                "analyze",
                "--method",
                "sobol",
                "--salib-problem",
                "weibull.json",
                "--samples",
                "X4.txt",
                "--results",
                "Y3.txt",
                "--column",
                "0",
                "--out",
                "o.csv",
            ],
            "SALib's `weibull` has no chairsim twin",
        ),
        (
            &[
                "sa",
                "analyze",
                "--method",
                "sobol",
                "--salib-problem",
                "problem.txt",
                "--samples",
                "X4.txt",
                "--results",
                "Y3.txt",
                "--column",
                "0",
                "--out",
                "o.csv",
            ],
            "4 rows, but the results have 3",
        ),
        (
            &[
                "sa",
                "analyze",
                "--method",
                "sobol",
                "--salib-problem",
                "problem.txt",
                "--samples",
                "X5.txt",
                "--results",
                "Y5.txt",
                "--column",
                "0",
                "--out",
                "o.csv",
            ],
            "5 rows is neither N × (2D + 2) nor N × (D + 2)",
        ),
    ];
    for (args, message) in cases {
        chairsim(&dir, args)
            .code(2)
            .stderr(predicates::str::contains(message));
    }
    assert!(!dir.path("o.csv").exists() && !dir.path("results").exists());
}
