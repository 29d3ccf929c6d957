//! chairsim: reduced-DoF crash and ride simulation of wheelchair occupants in
//! rail vehicles, run as large Monte Carlo studies, with the factors ranked by
//! global sensitivity analysis.
//!
//! The top-level modules are the stages, in data-flow order: study file →
//! validated [`study::Study`] → sampled points ([`sampling`]) → the one
//! runner ([`run`]: point sources, CPU engine, GPU batches, fold, shards,
//! checkpoints) → summaries ([`stats`]) → sensitivity indices
//! ([`sensitivity`]) and rankings ([`ranking`]) → report ([`report`]). Each
//! model is a folder of [`models`] (`crash`, `ride`) behind the
//! [`models::Model`] trait; [`gpu`] is the model-generic WGSL host. Shared
//! leaves: [`error`], [`html`] (escaping, numbers for people), [`num`] (the
//! number trait, vec2), [`registry`]. The modules depend on each other one
//! way, and a stage names no concrete model: the `architecture` test below
//! checks both.

pub mod bench;
pub mod comfort;
pub mod error;
pub mod gpu;
pub mod html;
pub mod limits;
pub mod models;
pub mod num;
pub mod plot;
pub mod ranking;
pub mod registry;
pub mod report;
pub mod run;
pub mod sampling;
pub mod sensitivity;
pub mod stats;
pub mod study;

/// The module graph (issue 10): the top-level modules of `src/` depend on
/// each other one way only, with no cycle: shared leaves (the error types,
/// the number trait, the registry types, the generator) at the bottom, the
/// binary's command line on top, and ranking's results apart from the
/// report that shows them.
///
/// The graph is read from the source text, not the compiler: every
/// `crate::NAME` (and the binary's `chairsim::NAME`), every first name in a
/// `crate::{…}` group and every `super::` path that climbs to the crate root
/// is an edge from the file's top-level module to `NAME`. Comments and
/// string literals are skipped, so a doc link is not a dependency; test
/// code counts.
#[cfg(test)]
mod architecture {
    use std::collections::{BTreeMap, BTreeSet};
    use std::path::{Path, PathBuf};

    type Graph = BTreeMap<String, BTreeSet<String>>;

    /// The source with comments removed and string and character literals
    /// emptied (their quotes kept), so that only code is scanned.
    fn code_of(src: &str) -> String {
        let c: Vec<char> = src.chars().collect();
        let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
        let mut out = String::with_capacity(src.len());
        let mut i = 0;
        while i < c.len() {
            let prev_ident = i > 0 && ident(c[i - 1]);
            if c[i] == '/' && c.get(i + 1) == Some(&'/') {
                while i < c.len() && c[i] != '\n' {
                    i += 1;
                }
            } else if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                let mut depth = 0;
                while i < c.len() {
                    if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                        depth += 1;
                        i += 2;
                    } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
                out.push(' ');
            } else if c[i] == 'r'
                && !prev_ident
                && matches!(c.get(i + 1), Some('"') | Some('#'))
                && {
                    let mut j = i + 1;
                    while c.get(j) == Some(&'#') {
                        j += 1;
                    }
                    c.get(j) == Some(&'"')
                }
            {
                // A raw string: r"…", r#"…"#, …
                let mut j = i + 1;
                let mut hashes = 0;
                while c[j] == '#' {
                    hashes += 1;
                    j += 1;
                }
                j += 1;
                loop {
                    if j >= c.len() {
                        break;
                    }
                    if c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')) {
                        j += 1 + hashes;
                        break;
                    }
                    j += 1;
                }
                out.push_str("\"\"");
                i = j;
            } else if c[i] == '"' {
                let mut j = i + 1;
                while j < c.len() && c[j] != '"' {
                    j += if c[j] == '\\' { 2 } else { 1 };
                }
                out.push_str("\"\"");
                i = j + 1;
            } else if c[i] == '\'' {
                // A character literal ('x', '\n', '\u{…}') or a lifetime.
                if c.get(i + 1) == Some(&'\\') {
                    let mut j = i + 2;
                    while j < c.len() && c[j] != '\'' {
                        j += 1;
                    }
                    out.push_str("' '");
                    i = j + 1;
                } else if c.get(i + 2) == Some(&'\'') {
                    out.push_str("' '");
                    i += 3;
                } else {
                    out.push('\'');
                    i += 1;
                }
            } else {
                out.push(c[i]);
                i += 1;
            }
        }
        out
    }

    /// The words and punctuation of code, with `::` as one token.
    fn tokens(code: &str) -> Vec<String> {
        let c: Vec<char> = code.chars().collect();
        let mut out = Vec::new();
        let mut i = 0;
        while i < c.len() {
            if c[i].is_alphanumeric() || c[i] == '_' || c[i] == '$' {
                let start = i;
                i += 1;
                while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                    i += 1;
                }
                out.push(c[start..i].iter().collect());
            } else if c[i] == ':' && c.get(i + 1) == Some(&':') {
                out.push("::".to_string());
                i += 2;
            } else if c[i].is_whitespace() {
                i += 1;
            } else {
                out.push(c[i].to_string());
                i += 1;
            }
        }
        out
    }

    fn is_name(t: &str) -> bool {
        t.chars()
            .next()
            .is_some_and(|c| c.is_alphabetic() || c == '_')
    }

    /// The first name of each item of the `{…}` group opening at `t[at]`.
    fn group_heads(t: &[String], at: usize) -> Vec<String> {
        let mut heads = Vec::new();
        let mut depth = 0;
        let mut expect_head = true;
        for tok in &t[at..] {
            match tok.as_str() {
                "{" => {
                    depth += 1;
                    if depth == 1 {
                        expect_head = true;
                    }
                }
                "}" => {
                    depth -= 1;
                    if depth == 0 {
                        break;
                    }
                }
                "," if depth == 1 => expect_head = true,
                _ if depth == 1 && expect_head => {
                    if is_name(tok) {
                        heads.push(tok.clone());
                    }
                    expect_head = false;
                }
                _ => {}
            }
        }
        heads
    }

    /// The top-level module names a file refers to. `depth`: how deep the
    /// file's module is (1 for `src/x.rs` and `src/x/mod.rs`, 2 for
    /// `src/x/y.rs`); inline `mod m { … }` blocks add to it.
    fn references(src: &str, depth: usize) -> BTreeSet<String> {
        let t = tokens(&code_of(src));
        let mut refs = BTreeSet::new();
        // Brace depths at which inline modules were opened.
        let mut inline: Vec<usize> = Vec::new();
        let mut braces = 0usize;
        let mut i = 0;
        while i < t.len() {
            match t[i].as_str() {
                "{" => braces += 1,
                "}" => {
                    braces = braces.saturating_sub(1);
                    if inline.last() == Some(&braces) {
                        inline.pop();
                    }
                }
                "mod" if t.get(i + 2).map(String::as_str) == Some("{") => {
                    inline.push(braces);
                }
                "crate" | "chairsim" if t.get(i + 1).map(String::as_str) == Some("::") => {
                    if i > 0 && t[i - 1] == "$" {
                        i += 1;
                        continue;
                    }
                    match t.get(i + 2).map(String::as_str) {
                        Some("{") => refs.extend(group_heads(&t, i + 2)),
                        Some(name) if is_name(name) => {
                            refs.insert(name.to_string());
                        }
                        _ => {}
                    }
                }
                "super" if i == 0 || t[i - 1] != "::" => {
                    let mut j = i;
                    let mut ups = 0;
                    while t.get(j).map(String::as_str) == Some("super")
                        && t.get(j + 1).map(String::as_str) == Some("::")
                    {
                        ups += 1;
                        j += 2;
                    }
                    if ups >= depth + inline.len() {
                        match t.get(j).map(String::as_str) {
                            Some("{") => refs.extend(group_heads(&t, j)),
                            Some(name) if is_name(name) => {
                                refs.insert(name.to_string());
                            }
                            _ => {}
                        }
                    }
                }
                _ => {}
            }
            i += 1;
        }
        refs
    }

    fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("src/ is readable") {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                rust_files(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }

    /// Top-level module → the top-level modules it uses, over every file
    /// under `src/` (the library's and the binary's; the crate roots
    /// `lib.rs` and `main.rs` only declare modules and are left out).
    fn module_graph() -> Graph {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        files.sort();
        let mut graph = Graph::new();
        let mut refs: Vec<(String, BTreeSet<String>)> = Vec::new();
        for path in &files {
            let rel: Vec<String> = path
                .strip_prefix(&src)
                .unwrap()
                .iter()
                .map(|p| p.to_string_lossy().into_owned())
                .collect();
            if rel == ["lib.rs"] || rel == ["main.rs"] {
                continue;
            }
            let top = rel[0].trim_end_matches(".rs").to_string();
            let depth = if rel.last().unwrap() == "mod.rs" {
                rel.len() - 1
            } else {
                rel.len()
            };
            let text = std::fs::read_to_string(path).unwrap();
            graph.entry(top.clone()).or_default();
            refs.push((top, references(&text, depth)));
        }
        for (top, names) in refs {
            let known: BTreeSet<String> = names
                .into_iter()
                .filter(|n| *n != top && graph.contains_key(n))
                .collect();
            graph.get_mut(&top).unwrap().extend(known);
        }
        graph
    }

    /// A cycle of `graph` (its modules in order, the first repeated at the
    /// end), if it has one.
    fn find_cycle(graph: &Graph) -> Option<Vec<String>> {
        fn visit(
            graph: &Graph,
            node: &str,
            state: &mut BTreeMap<String, u8>,
            path: &mut Vec<String>,
        ) -> Option<Vec<String>> {
            state.insert(node.to_string(), 1);
            path.push(node.to_string());
            for next in &graph[node] {
                match state.get(next).copied().unwrap_or(0) {
                    1 => {
                        let at = path.iter().position(|n| n == next).unwrap();
                        let mut cycle = path[at..].to_vec();
                        cycle.push(next.clone());
                        return Some(cycle);
                    }
                    0 => {
                        if let Some(c) = visit(graph, next, state, path) {
                            return Some(c);
                        }
                    }
                    _ => {}
                }
            }
            path.pop();
            state.insert(node.to_string(), 2);
            None
        }
        let mut state = BTreeMap::new();
        for node in graph.keys() {
            if state.get(node).copied().unwrap_or(0) == 0 {
                let mut path = Vec::new();
                if let Some(c) = visit(graph, node, &mut state, &mut path) {
                    return Some(c);
                }
            }
        }
        None
    }

    fn show(graph: &Graph) -> String {
        graph
            .iter()
            .map(|(m, uses)| {
                let list: Vec<&str> = uses.iter().map(String::as_str).collect();
                format!("  {m} -> {}\n", list.join(" "))
            })
            .collect()
    }

    /// The stages (every top-level module but the models, the binary's
    /// command line and the bench instruments) whose code outside its tests
    /// names a concrete model: (file, model).
    fn concrete_model_uses() -> Vec<(String, String)> {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        files.sort();
        let mut found = Vec::new();
        for path in files {
            let rel = path
                .strip_prefix(&src)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            let top = rel.split('/').next().unwrap().trim_end_matches(".rs");
            if ["models", "cli", "bench", "lib", "main"].contains(&top) {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            // Unit tests sit at the end of a file, in a `#[cfg(test)] mod`.
            let code = code_of(text.split("\n#[cfg(test)]\nmod ").next().unwrap());
            let t = tokens(&code);
            for w in t.windows(3) {
                if w[0] == "models" && w[1] == "::" && (w[2] == "crash" || w[2] == "ride") {
                    found.push((rel.clone(), w[2].clone()));
                }
            }
        }
        found.sort();
        found.dedup();
        found
    }

    #[test]
    fn the_reference_scan_sees_code_only() {
        let text = r##"
            //! [`crate::doc_link`]
            use crate::{alpha, beta::{x, y}, gamma::z as w};
            use super::delta;
            use super::super::epsilon;
            fn f<'a>(s: &'a str) -> char {
                let _ = "crate::in_string";
                let _ = r#"crate::in_raw"#;
                /* crate::in_block */
                crate::zeta::g();
                chairsim::eta::h();
                '"'
            }
            mod tests {
                use super::*;
                use super::super::theta;
            }
        "##;
        let refs = references(text, 1);
        let want = [
            "alpha", "beta", "delta", "epsilon", "eta", "gamma", "theta", "zeta",
        ];
        assert_eq!(refs, want.iter().map(|s| s.to_string()).collect());
        // One level deeper (src/x/y.rs), `super::` stays inside `x`.
        let refs = references(text, 2);
        assert!(
            !refs.contains("delta") && refs.contains("epsilon"),
            "{refs:?}"
        );
        assert!(!refs.contains("theta"), "{refs:?}");
    }

    #[test]
    fn top_level_modules_depend_one_way() {
        let graph = module_graph();
        assert!(graph.contains_key("run") && graph.contains_key("cli"));
        if let Some(cycle) = find_cycle(&graph) {
            panic!(
                "a dependency cycle among the top-level modules: {}\nthe graph:\n{}",
                cycle.join(" -> "),
                show(&graph)
            );
        }
    }

    #[test]
    fn layers_hold() {
        let graph = module_graph();
        let uses = |m: &str, n: &str| graph.get(m).is_some_and(|u| u.contains(n));
        let mut broken = Vec::new();
        let mut forbid = |m: &str, n: &str, why: &str| {
            if uses(m, n) {
                broken.push(format!("{m} uses {n}: {why}"));
            }
        };
        forbid(
            "ranking",
            "report",
            "ranking produces results; report writes report.html",
        );
        for n in ["sensitivity", "ranking", "run", "stats", "report"] {
            forbid(
                "study",
                n,
                "the study comes before the run and the analysis",
            );
        }
        for n in ["run", "stats", "ranking", "report"] {
            forbid("models", n, "a model knows nothing of the stages after it");
            forbid(
                "gpu",
                n,
                "the GPU host knows nothing of the stages after it",
            );
        }
        forbid("gpu", "models", "the GPU host is generic over the model");
        // The shared leaves use nothing of the crate (error: the registry,
        // for its "did you mean" suggestions).
        for (m, allowed) in [
            ("registry", ""),
            ("num", ""),
            ("html", ""),
            ("error", "registry"),
        ] {
            for n in graph.get(m).into_iter().flatten() {
                if n != allowed {
                    broken.push(format!("{m} uses {n}: it is a shared leaf"));
                }
            }
        }
        // The stages are written against the `Model` trait: outside their
        // tests, they name no concrete model (`models::crash`, `models::ride`).
        for (file, model) in concrete_model_uses() {
            broken.push(format!(
                "{file} names models::{model}: a stage sees only the Model trait"
            ));
        }
        assert!(
            broken.is_empty(),
            "{}\nthe graph:\n{}",
            broken.join("\n"),
            show(&graph)
        );
    }
}
