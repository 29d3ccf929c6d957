//! The factor space of a sensitivity analysis: named factors, each with an
//! input distribution, optionally gathered into groups; and the grammar of
//! a `[vary]` entry ([`parse_distribution`]), shared with study files.
//!
//! A space file (SPACE.toml) has the `[vary]` table of a study file, with
//! any factor names (the analysis is of any model's outputs, not only
//! chairsim's), and an optional `[groups]` table:
//!
//! ```toml
//! [vary]                    # factor = distribution, as in study files
//! x1 = { dist = "uniform", min = -3.141592653589793, max = 3.141592653589793 }
//! x2 = { dist = "normal", mean = 0, sd = 1 }
//! seat = { dist = "choice", values = ["bus", "rail"], weights = [1, 3] }
//!
//! [groups]                  # optional: factors varied and ranked together
//! friction = ["x1", "x2"]
//! ```
//!
//! A study file's `[study]` and `[fixed]` sections are accepted and ignored,
//! so a study file is also a space file. Factors keep their `[vary]` order
//! (the sample columns); groups are ordered by their first member, and every
//! factor outside `[groups]` is a group of its own named after it. A
//! factor's value at a unit coordinate `u` is its distribution's quantile
//! ([`Distribution::quantile`]); a choice factor's value is the index of its
//! label, written to sample files as the label itself.
//!
//! Study files read their `[vary]` entries with the same grammar (adding
//! each parameter's own checks) and their `[groups]` with [`Space`]'s
//! parser, so the study comes after this module, and the analyses
//! ([`crate::sensitivity`], the ranking runs) take their factors from it.

use std::path::Path;

use crate::error::{Error, Result, did_you_mean};
use crate::sampling::dist::Distribution;

/// One factor: a column of the sample files.
#[derive(Clone, Debug, PartialEq)]
pub struct Factor {
    pub name: String,
    pub dist: Distribution,
}

impl Factor {
    /// The factor's value at the unit coordinate `u` (a choice: the index of
    /// the label).
    pub fn value(&self, u: f64) -> f64 {
        self.dist.quantile(u)
    }

    /// [`Factor::value`] as sample-file text: numbers in the shortest form
    /// that reads back exactly, choices as their label.
    pub fn text(&self, u: f64) -> String {
        let x = self.value(u);
        match &self.dist {
            Distribution::Choice { values, .. } => {
                values[(x.max(0.0) as usize).min(values.len() - 1)].clone()
            }
            _ => format!("{x}"),
        }
    }
}

/// A group of factors that the designs move together and the estimators
/// rank as one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Group {
    pub name: String,
    /// Indices into [`Space::factors`], increasing.
    pub members: Vec<usize>,
}

/// The factors of an analysis and their groups.
#[derive(Clone, Debug, PartialEq)]
pub struct Space {
    pub factors: Vec<Factor>,
    /// Every factor is in exactly one group; ordered by first member.
    pub groups: Vec<Group>,
    /// Where the space came from (for messages).
    pub source: String,
}

const SECTIONS: &[&str] = &["vary", "groups", "study", "fixed", "report"];

/// A TOML table with its keys in document order (the toml crate's tables
/// are sorted), so factors keep the order they are written in.
#[derive(Debug, Default)]
pub(crate) struct Ordered(pub(crate) Vec<(String, toml::Value)>);

impl<'de> serde::Deserialize<'de> for Ordered {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Ordered;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> std::result::Result<Ordered, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, toml::Value>()? {
                    out.push((k, v));
                }
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(V)
    }
}

/// A space file as parsed; `[study]` and `[fixed]` are read and ignored.
#[derive(Debug, serde::Deserialize)]
struct RawSpace {
    vary: Option<Ordered>,
    groups: Option<Ordered>,
    #[allow(dead_code)]
    study: Option<toml::Value>,
    #[allow(dead_code)]
    fixed: Option<toml::Value>,
    #[allow(dead_code)]
    report: Option<toml::Value>,
    #[serde(flatten)]
    other: Ordered,
}

/// A TOML value in words, for messages (`string "x"`, `integer 3`, …).
pub(crate) fn type_name(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("string \"{}\"", crate::limits::clipped(s.clone(), 80)),
        toml::Value::Integer(i) => format!("integer {i}"),
        toml::Value::Float(f) => format!("number {f}"),
        toml::Value::Boolean(b) => format!("boolean {b}"),
        toml::Value::Datetime(d) => format!("datetime {d}"),
        toml::Value::Array(_) => "an array".to_string(),
        toml::Value::Table(_) => "a table".to_string(),
    }
}

/// `"a", "b", "c"`.
pub(crate) fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A TOML integer or float as a number.
pub(crate) fn as_number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(f) => Some(*f),
        _ => None,
    }
}

/// Names become CSV column headers: keep them plain.
fn name_ok(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

/// Column names of the sample layouts, which no factor may take.
pub const RESERVED_COLUMNS: &[&str] = &[
    "replicate",
    "base_index",
    "block",
    "trajectory",
    "step",
    "index",
];

impl Space {
    /// A space of ungrouped factors (each its own group).
    pub fn new(factors: Vec<Factor>) -> Self {
        let groups = factors
            .iter()
            .enumerate()
            .map(|(i, f)| Group {
                name: f.name.clone(),
                members: vec![i],
            })
            .collect();
        Space {
            factors,
            groups,
            source: "built in".to_string(),
        }
    }

    /// `k` independent uniform(0, 1) factors named `x1..xk` (the test
    /// functions' space).
    pub fn unit(k: usize) -> Self {
        Space::new(
            (1..=k)
                .map(|i| Factor {
                    name: format!("x{i}"),
                    dist: Distribution::Uniform { min: 0.0, max: 1.0 },
                })
                .collect(),
        )
    }

    /// The number of factors (sample columns).
    pub fn k(&self) -> usize {
        self.factors.len()
    }

    /// Whether some group has more than one factor.
    pub fn is_grouped(&self) -> bool {
        self.groups.len() < self.factors.len()
    }

    /// The group memberships, as the designs take them.
    pub fn group_members(&self) -> Vec<Vec<usize>> {
        self.groups.iter().map(|g| g.members.clone()).collect()
    }

    /// The group names, in group order.
    pub fn group_names(&self) -> Vec<String> {
        self.groups.iter().map(|g| g.name.clone()).collect()
    }

    /// Reads and validates a space file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::limits::read_input_text(path)?;
        Space::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates a space file's text; `source` names it in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self> {
        let err = |field: &str, message: String| Error::input(source, field, message);
        let doc: RawSpace = toml::from_str(text).map_err(|e| Error::Toml {
            path: source.into(),
            source: e,
        })?;
        if let Some((key, _)) = doc.other.0.first() {
            return Err(err(
                key,
                format!(
                    "unknown section; allowed [vary], [groups] (and a study file's [study], [fixed], [report], which are ignored){}",
                    did_you_mean(key, SECTIONS.iter().copied())
                ),
            ));
        }
        let Some(vary) = doc.vary else {
            return Err(err(
                "vary",
                "missing; a space file needs a [vary] table of factors, e.g. x1 = { dist = \"uniform\", min = 0, max = 1 }".to_string(),
            ));
        };
        let mut factors = Vec::new();
        for (name, v) in &vary.0 {
            let field = format!("vary.{name}");
            if !name_ok(name) {
                return Err(err(
                    &field,
                    format!(
                        "\"{name}\" is not a usable factor name: use letters, digits, '_', '-' and '.'"
                    ),
                ));
            }
            if RESERVED_COLUMNS.contains(&name.as_str()) {
                return Err(err(
                    &field,
                    format!(
                        "\"{name}\" is a column of the sample layouts; reserved names: {}",
                        quoted(RESERVED_COLUMNS)
                    ),
                ));
            }
            let dist = parse_distribution(source, &field, v)?;
            factors.push(Factor {
                name: name.clone(),
                dist,
            });
        }
        if factors.is_empty() {
            return Err(err("vary", "no factors; add at least one".to_string()));
        }
        let names: Vec<&str> = factors.iter().map(|f| f.name.as_str()).collect();
        let mut group_of: Vec<Option<usize>> = vec![None; factors.len()];
        let mut named: Vec<(String, Vec<usize>)> = Vec::new();
        if let Some(groups) = doc.groups {
            for (gname, members) in &groups.0 {
                let field = format!("groups.{gname}");
                if !name_ok(gname) || RESERVED_COLUMNS.contains(&gname.as_str()) {
                    return Err(err(
                        &field,
                        format!(
                            "\"{gname}\" is not a usable group name: use letters, digits, '_', '-' and '.', and none of {}",
                            quoted(RESERVED_COLUMNS)
                        ),
                    ));
                }
                let list = members.as_array().filter(|a| !a.is_empty());
                let Some(list) = list else {
                    return Err(err(
                        &field,
                        format!(
                            "expected a non-empty array of factor names, found {}",
                            type_name(members)
                        ),
                    ));
                };
                let mut idx = Vec::new();
                for (j, m) in list.iter().enumerate() {
                    let f = format!("{field}[{j}]");
                    let Some(m) = m.as_str() else {
                        return Err(err(
                            &f,
                            format!("expected a factor name, found {}", type_name(m)),
                        ));
                    };
                    let Some(i) = names.iter().position(|n| *n == m) else {
                        return Err(err(
                            &f,
                            format!(
                                "unknown factor `{m}`; factors are those of [vary]: {}{}",
                                quoted(&names),
                                did_you_mean(m, names.iter().copied())
                            ),
                        ));
                    };
                    if group_of[i] == Some(named.len()) {
                        return Err(err(&f, format!("`{m}` is listed twice in group `{gname}`")));
                    }
                    if let Some(other) = group_of[i] {
                        return Err(err(
                            &f,
                            format!(
                                "`{m}` is already in group `{}`; a factor belongs to one group",
                                named[other].0
                            ),
                        ));
                    }
                    group_of[i] = Some(named.len());
                    idx.push(i);
                }
                if names
                    .iter()
                    .enumerate()
                    .any(|(i, n)| *n == gname && !idx.contains(&i))
                {
                    return Err(err(
                        &field,
                        format!(
                            "`{gname}` is the name of a factor outside this group; name the group otherwise"
                        ),
                    ));
                }
                idx.sort_unstable();
                named.push((gname.clone(), idx));
            }
        }
        let mut groups = Vec::new();
        let mut done = vec![false; named.len()];
        for (i, f) in factors.iter().enumerate() {
            match group_of[i] {
                None => groups.push(Group {
                    name: f.name.clone(),
                    members: vec![i],
                }),
                Some(g) if !done[g] => {
                    done[g] = true;
                    groups.push(Group {
                        name: named[g].0.clone(),
                        members: named[g].1.clone(),
                    });
                }
                Some(_) => {}
            }
        }
        Ok(Space {
            factors,
            groups,
            source: source.to_string(),
        })
    }
}

// ---------------------------------------------------------------------------
// The `[vary]` entry grammar, shared by space files and study files

const DISTS: &[&str] = &[
    "uniform",
    "normal",
    "truncnormal",
    "lognormal",
    "triangular",
    "bernoulli",
    "choice",
];

/// The keys each distribution takes (all required except choice `weights`).
fn dist_keys(dist: &str) -> &'static [&'static str] {
    match dist {
        "uniform" => &["min", "max"],
        "normal" => &["mean", "sd"],
        "truncnormal" => &["mean", "sd", "min", "max"],
        "lognormal" => &["mu_ln", "sigma_ln"],
        "triangular" => &["min", "mode", "max"],
        "bernoulli" => &["p"],
        "choice" => &["values", "weights"],
        _ => &[],
    }
}

/// A `[vary]` entry, `{ dist = "...", <that distribution's keys> }` (the
/// grammar of docs/brief.md §4), as a validated [`Distribution`], for any factor
/// name: what space files ([`Space`]) and the `varied` list of a run's
/// summary.json are read with. A choice takes any labels (a
/// non-empty string without commas or quotes) and optional weights.
/// Errors name `source` and `field` (e.g. `vary.mu_seat`).
pub fn parse_distribution(source: &str, field: &str, v: &toml::Value) -> Result<Distribution> {
    parse_vary_entry(source, field, v, &|_| None, &|table| {
        generic_choice(source, field, table)
    })
}

/// The parser behind [`parse_distribution`] and study files' `[vary]`:
/// `fit` may reject a distribution for the parameter (its message goes on
/// `<field>.dist`, after the keys are checked and before their values);
/// `choice` reads a choice's values and weights.
pub(crate) fn parse_vary_entry(
    source: &str,
    field: &str,
    v: &toml::Value,
    fit: &dyn Fn(&str) -> Option<String>,
    choice: &dyn Fn(&toml::Table) -> Result<Distribution>,
) -> Result<Distribution> {
    let err = |field: &str, message: String| Error::input(source, field, message);
    let example = "a distribution such as { dist = \"uniform\", min = 0.3, max = 0.6 }";
    let Some(table) = v.as_table() else {
        return Err(err(
            field,
            format!("expected {example}, found {}", type_name(v)),
        ));
    };
    let dist_field = format!("{field}.dist");
    let Some(dist_value) = table.get("dist") else {
        return Err(err(
            &dist_field,
            format!("missing; expected {example} (dist = {})", quoted(DISTS)),
        ));
    };
    let Some(dist) = dist_value.as_str() else {
        return Err(err(
            &dist_field,
            format!(
                "expected a distribution name ({}), found {}",
                quoted(DISTS),
                type_name(dist_value)
            ),
        ));
    };
    if !DISTS.contains(&dist) {
        return Err(err(
            &dist_field,
            format!(
                "unknown distribution \"{dist}\"; allowed {}{}",
                quoted(DISTS),
                did_you_mean(dist, DISTS.iter().copied())
            ),
        ));
    }
    let keys = dist_keys(dist);
    for key in table.keys() {
        if key != "dist" && !keys.contains(&key.as_str()) {
            let mut allowed = vec!["dist"];
            allowed.extend_from_slice(keys);
            let list = allowed
                .iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ");
            return Err(err(
                &format!("{field}.{key}"),
                format!(
                    "unknown key; allowed {list}{}",
                    did_you_mean(key, allowed.iter().copied())
                ),
            ));
        }
    }
    if let Some(m) = fit(dist) {
        return Err(err(&dist_field, m));
    }
    let num = |key: &str| -> Result<f64> {
        let f = format!("{field}.{key}");
        let Some(v) = table.get(key) else {
            return Err(err(
                &f,
                format!("missing; {dist} needs {}", keys.join(", ")),
            ));
        };
        match as_number(v) {
            Some(x) if x.is_finite() => Ok(x),
            Some(x) => Err(err(&f, format!("must be finite, found {x}"))),
            None => Err(err(
                &f,
                format!("expected a number, found {}", type_name(v)),
            )),
        }
    };
    let d = match dist {
        "uniform" => Distribution::Uniform {
            min: num("min")?,
            max: num("max")?,
        },
        "normal" => Distribution::Normal {
            mean: num("mean")?,
            sd: num("sd")?,
        },
        "truncnormal" => Distribution::TruncNormal {
            mean: num("mean")?,
            sd: num("sd")?,
            min: num("min")?,
            max: num("max")?,
        },
        "lognormal" => Distribution::LogNormal {
            mu_ln: num("mu_ln")?,
            sigma_ln: num("sigma_ln")?,
        },
        "triangular" => Distribution::Triangular {
            min: num("min")?,
            mode: num("mode")?,
            max: num("max")?,
        },
        "bernoulli" => Distribution::Bernoulli { p: num("p")? },
        "choice" => choice(table)?,
        _ => unreachable!("distribution name checked above"),
    };
    d.validate()
        .map_err(|m| err(field, format!("{dist}: {m}")))?;
    Ok(d)
}

/// A choice of any labels: `values` (non-empty strings without commas or
/// quotes, so that they are plain CSV cells) and optional `weights`.
fn generic_choice(source: &str, field: &str, table: &toml::Table) -> Result<Distribution> {
    let err = |field: &str, message: String| Error::input(source, field, message);
    let vf = format!("{field}.values");
    let items = table.get("values");
    let Some(items) = items.and_then(|v| v.as_array()).filter(|a| !a.is_empty()) else {
        return Err(err(
            &vf,
            match items {
                None => "missing; choice needs values = [\"a\", \"b\", ...]".to_string(),
                Some(v) => format!(
                    "expected a non-empty array of labels, found {}",
                    type_name(v)
                ),
            },
        ));
    };
    let mut values = Vec::new();
    for (i, item) in items.iter().enumerate() {
        match item.as_str() {
            Some(s) if !s.is_empty() && !s.contains([',', '"', '\n', '\r']) => {
                values.push(s.to_string())
            }
            _ => {
                return Err(err(
                    &format!("{vf}[{i}]"),
                    format!(
                        "expected a label (a non-empty string without commas or quotes), found {}",
                        type_name(item)
                    ),
                ));
            }
        }
    }
    let weights = match table.get("weights") {
        None => Vec::new(),
        Some(w) => {
            let wf = format!("{field}.weights");
            let Some(ws) = w.as_array() else {
                return Err(err(
                    &wf,
                    format!("expected an array of numbers, found {}", type_name(w)),
                ));
            };
            let mut out = Vec::new();
            for (i, x) in ws.iter().enumerate() {
                match as_number(x) {
                    Some(x) => out.push(x),
                    None => {
                        return Err(err(
                            &format!("{wf}[{i}]"),
                            format!("expected a finite number ≥ 0, found {}", type_name(x)),
                        ));
                    }
                }
            }
            out
        }
    };
    Ok(Distribution::Choice { values, weights })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(r: Result<Space>) -> String {
        r.unwrap_err().to_string()
    }

    #[test]
    fn factors_keep_order_and_groups_follow_their_first_member() {
        let s = Space::from_toml_str(
            "[vary]\nb = { dist = \"uniform\", min = 0, max = 2 }\na = { dist = \"normal\", mean = 1, sd = 2 }\nc = { dist = \"choice\", values = [\"p\", \"q\"] }\nd = { dist = \"bernoulli\", p = 0.5 }\n[groups]\ng = [\"d\", \"a\"]\n",
            "s.toml",
        )
        .unwrap();
        let names: Vec<_> = s.factors.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["b", "a", "c", "d"]);
        assert_eq!(s.group_names(), ["b", "g", "c"]);
        assert_eq!(s.group_members(), [vec![0], vec![1, 3], vec![2]]);
        assert!(s.is_grouped());
        assert_eq!(s.factors[0].text(0.25), "0.5");
        assert_eq!(s.factors[2].text(0.75), "q");
        assert!(!Space::unit(3).is_grouped());
    }

    #[test]
    fn errors_name_the_file_the_field_and_the_allowed_values() {
        let m = message(Space::from_toml_str(
            "[vary]\nx = { dist = \"unifrom\", min = 0, max = 1 }\n",
            "s.toml",
        ));
        assert!(
            m.starts_with("s.toml: field `vary.x.dist`: unknown distribution \"unifrom\""),
            "{m}"
        );
        assert!(m.contains("did you mean `uniform`"), "{m}");
        let m = message(Space::from_toml_str(
            "[vary]\nx = { dist = \"uniform\", min = 0 }\n",
            "s.toml",
        ));
        assert!(m.contains("vary.x.max") && m.contains("missing"), "{m}");
        let m = message(Space::from_toml_str(
            "[vary]\nx = { dist = \"uniform\", min = 2, max = 1 }\n",
            "s.toml",
        ));
        assert!(m.contains("field `vary.x`"), "{m}");
        let m = message(Space::from_toml_str(
            "[vary]\nx = { dist = \"uniform\", min = 0, max = 1 }\n[groups]\ng = [\"y\"]\n",
            "s.toml",
        ));
        assert!(
            m.contains("groups.g[0]") && m.contains("unknown factor `y`"),
            "{m}"
        );
        let m = message(Space::from_toml_str(
            "[vary]\nx = { dist = \"uniform\", min = 0, max = 1 }\n[grups]\n",
            "s.toml",
        ));
        assert!(
            m.contains("field `grups`") && m.contains("did you mean `groups`"),
            "{m}"
        );
        let m = message(Space::from_toml_str("[study]\nseed = 1\n", "s.toml"));
        assert!(m.contains("field `vary`: missing"), "{m}");
        let m = message(Space::from_toml_str(
            "[vary]\nblock = { dist = \"uniform\", min = 0, max = 1 }\n",
            "s.toml",
        ));
        assert!(m.contains("reserved"), "{m}");
        let m = message(Space::from_toml_str(
            "[vary]\nx = { dist = \"uniform\", min = 0, max = 1 }\ny = { dist = \"uniform\", min = 0, max = 1 }\n[groups]\ng = [\"x\"]\nh = [\"x\", \"y\"]\n",
            "s.toml",
        ));
        assert!(
            m.contains("groups.h[0]") && m.contains("already in group `g`"),
            "{m}"
        );
        assert!(Space::from_toml_str("[vary]\nx = 1\n", "s.toml").is_err());
        assert!(
            Space::from_toml_str("not toml [", "s.toml")
                .unwrap_err()
                .is_input()
        );
    }

    #[test]
    fn a_study_file_is_a_space_file() {
        let s = Space::from_toml_str(
            "[study]\nsamples = 10\n[fixed]\nmu_seat = 0.4\n[vary]\ntilt_deg = { dist = \"triangular\", min = 0, mode = 5, max = 30 }\n",
            "study.toml",
        )
        .unwrap();
        assert_eq!(s.k(), 1);
        assert_eq!(s.groups[0].name, "tilt_deg");
    }
}
