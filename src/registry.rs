//! The registry types: a model's parameters ([`ParamSpec`]) and outputs
//! ([`OutputSpec`]) by name, unit, kind and meaning. Each model fills them
//! in (the crash model's `CRASH_PARAMS` and `CRASH_OUTPUTS`, the ride
//! model's `RIDE_PARAMS` and `RIDE_OUTPUTS`); the study, the engines, the
//! summaries, the report and the command line read any model's registry
//! through these types.
//!
//! A shared leaf: it uses no other module of the crate.

/// What kind of value a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A real number within the spec's `min..=max`.
    Real,
    /// `true` / `false` (stored as 1 / 0).
    Bool,
    /// One of the listed strings (stored as its index).
    Choice(&'static [&'static str]),
    /// A file path, resolved relative to the study file.
    Path,
}

/// One parameter's description.
#[derive(Clone, Copy, Debug)]
pub struct ParamSpec {
    pub name: &'static str,
    /// SI unit, or "-" for dimensionless, "bool", "choice", "path".
    pub unit: &'static str,
    pub kind: Kind,
    /// Default value (booleans 0/1, choices as index). Unused for paths.
    pub default: f64,
    /// Hard validity limits: outside them the model is not meaningful and the
    /// study is rejected.
    pub min: f64,
    pub max: f64,
    /// The range a study would normally sample (from docs/brief.md and the sources
    /// cited in docs/model.md).
    pub typical_min: f64,
    pub typical_max: f64,
    pub doc: &'static str,
}

impl ParamSpec {
    /// The parameter as `chairsim params --json` lists it (and the Python
    /// package's `chairsim.params`): name, unit, meaning, kind, default and,
    /// for a real, the valid and typical ranges; for a choice, its labels.
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::Value;
        let mut m = serde_json::Map::new();
        m.insert("name".into(), self.name.into());
        m.insert("unit".into(), self.unit.into());
        m.insert("doc".into(), self.doc.into());
        match self.kind {
            Kind::Real => {
                m.insert("kind".into(), "real".into());
                m.insert("default".into(), self.default.into());
                m.insert("min".into(), self.min.into());
                m.insert("max".into(), self.max.into());
                m.insert("typical_min".into(), self.typical_min.into());
                m.insert("typical_max".into(), self.typical_max.into());
            }
            Kind::Bool => {
                m.insert("kind".into(), "bool".into());
                m.insert("default".into(), (self.default != 0.0).into());
            }
            Kind::Choice(values) => {
                m.insert("kind".into(), "choice".into());
                m.insert("default".into(), values[self.default as usize].into());
                m.insert("values".into(), values.to_vec().into());
            }
            Kind::Path => {
                m.insert("kind".into(), "path".into());
                m.insert("default".into(), Value::Null);
            }
        }
        Value::Object(m)
    }

    /// The default rendered as a user would write it in a study file.
    pub fn default_text(&self) -> String {
        match self.kind {
            Kind::Real => format_real(self.default),
            Kind::Bool => (self.default != 0.0).to_string(),
            Kind::Choice(values) => format!("\"{}\"", values[self.default as usize]),
            Kind::Path => "\"\"".to_string(),
        }
    }

    /// The allowed values rendered for error messages and `chairsim params`.
    pub fn allowed_text(&self) -> String {
        match self.kind {
            Kind::Real => format!("{} to {}", format_real(self.min), format_real(self.max)),
            Kind::Bool => "true or false".to_string(),
            Kind::Choice(values) => values
                .iter()
                .map(|v| format!("\"{v}\""))
                .collect::<Vec<_>>()
                .join(", "),
            Kind::Path => "a CSV file path".to_string(),
        }
    }

    /// The typical range rendered for `chairsim params`.
    pub fn typical_text(&self) -> String {
        match self.kind {
            Kind::Real => format!(
                "{}–{}",
                format_real(self.typical_min),
                format_real(self.typical_max)
            ),
            _ => self.allowed_text(),
        }
    }
}

fn format_real(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// How an output's value reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OutputKind {
    /// A real number with a unit.
    Real,
    /// A boolean stored as 0 / 1.
    Bool,
    /// A label stored as an index into the listed values.
    Label(&'static [&'static str]),
}

/// One output's description.
#[derive(Clone, Copy, Debug)]
pub struct OutputSpec {
    pub name: &'static str,
    pub unit: &'static str,
    pub kind: OutputKind,
    pub doc: &'static str,
    /// Whether the summaries show it first and a ranking study ranks it
    /// by default.
    pub headline: Headline,
    /// The boolean output of the same registry whose event this output
    /// measures (the impact speed measures a `contact`): where that event
    /// did not happen the value does not exist. It is NaN in the outcome,
    /// empty in scenarios.csv, counted apart from the defined values in
    /// summary.json (`n_defined`) and never averaged.
    pub defined_when: Option<&'static str>,
}

impl OutputSpec {
    /// Which summaries show it first: "quantiles", "probability" or none.
    pub fn headline_name(&self) -> Option<&'static str> {
        match self.headline.show {
            Show::No => None,
            Show::Quantiles(_) => Some("quantiles"),
            Show::Probability(_) => Some("probability"),
        }
    }

    /// Its kind as the listings name it: "real", "bool" or "label".
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            OutputKind::Real => "real",
            OutputKind::Bool => "bool",
            OutputKind::Label(_) => "label",
        }
    }

    /// The output as `chairsim outputs --json` lists it (and the Python
    /// package's `chairsim.outputs`).
    pub fn to_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        m.insert("name".into(), self.name.into());
        m.insert("unit".into(), self.unit.into());
        m.insert("doc".into(), self.doc.into());
        m.insert("headline".into(), self.headline_name().into());
        m.insert(
            "ranked_by_default".into(),
            self.headline.rank.is_some().into(),
        );
        m.insert("defined_when".into(), self.defined_when.into());
        m.insert("kind".into(), self.kind_name().into());
        if let OutputKind::Label(values) = self.kind {
            m.insert("values".into(), values.to_vec().into());
        }
        serde_json::Value::Object(m)
    }

    /// The index in `specs` of the event output whose zero makes output `j`
    /// undefined ([`OutputSpec::defined_when`]), if it has one. Found by
    /// name, so callers find it once and test rows with
    /// [`OutputSpec::is_defined`].
    pub fn event_index(specs: &[OutputSpec], j: usize) -> Option<usize> {
        specs[j]
            .defined_when
            .and_then(|event| specs.iter().position(|s| s.name == event))
    }

    /// Whether an output exists in the scenario whose values (in registry
    /// order) are `values`, given its [`OutputSpec::event_index`]: it does
    /// unless its event did not happen (is 0).
    pub fn is_defined(event: Option<usize>, values: &[f64]) -> bool {
        event.is_none_or(|e| values[e] != 0.0)
    }

    /// Why `estimator` (a design's: Sobol' indices, Morris elementary
    /// effects) cannot rank this output, when it exists only given an event:
    /// a design's estimator needs every scenario of its unit, and dropping
    /// the units with a missing value would leave a subset no longer
    /// balanced by the design (and in practice almost none).
    pub fn design_rank_refusal(&self, estimator: &str) -> Option<String> {
        self.defined_when.map(|event| {
            format!(
                "`{name}` exists only given `{event}` (it is missing in scenarios without one), and {estimator} need every scenario of the design: rank the event `{event}` instead, or rank `{name}` over the scenarios where it is defined with `chairsim rank DIR --method prcc` (or src)",
                name = self.name
            )
        })
    }
}

/// How the summaries (the one-screen summary of `run`, report.html) show
/// an output beside its summary.json entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Show {
    /// Only in summary.json and the report's distributions.
    No,
    /// A row of quantiles, at this position among the model's.
    Quantiles(u8),
    /// An event's probability with its interval, at this position among
    /// the model's.
    Probability(u8),
}

/// An output's headline role: how the summaries show it and whether a
/// ranking study ranks it unless `rank_outputs` says otherwise (at this
/// position among the model's defaults). Set in each model's output
/// registry; read by [`headlines`] and [`default_rank_outputs`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Headline {
    pub show: Show,
    pub rank: Option<u8>,
}

impl Headline {
    /// Not a headline output.
    pub const NO: Headline = Headline {
        show: Show::No,
        rank: None,
    };

    /// Shown as quantiles, at position `at`.
    pub const fn quantiles(at: u8) -> Self {
        Headline {
            show: Show::Quantiles(at),
            rank: None,
        }
    }

    /// Shown as an event probability, at position `at`.
    pub const fn probability(at: u8) -> Self {
        Headline {
            show: Show::Probability(at),
            rank: None,
        }
    }

    /// The one headline given, or [`Headline::NO`] (for the output
    /// registries' macros, where it is optional).
    pub const fn given(h: &[Headline]) -> Self {
        match h {
            [h] => *h,
            _ => Headline::NO,
        }
    }

    /// Also ranked by default, at position `at`.
    pub const fn ranked(self, at: u8) -> Self {
        Headline {
            rank: Some(at),
            ..self
        }
    }
}

/// What the summaries show as a model's headline outputs, each list in its
/// positions' order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Headlines {
    /// Outputs shown as rows of quantiles.
    pub quantiles: Vec<&'static str>,
    /// Events shown with their probability.
    pub events: Vec<&'static str>,
}

/// The headline outputs of a model's output registry.
pub fn headlines(outputs: &'static [OutputSpec]) -> Headlines {
    let ordered = |at: fn(&OutputSpec) -> Option<u8>| {
        let mut v: Vec<(u8, &'static str)> = outputs
            .iter()
            .filter_map(|o| at(o).map(|k| (k, o.name)))
            .collect();
        v.sort_by_key(|&(k, _)| k);
        v.into_iter().map(|(_, n)| n).collect()
    };
    Headlines {
        quantiles: ordered(|o| match o.headline.show {
            Show::Quantiles(k) => Some(k),
            _ => None,
        }),
        events: ordered(|o| match o.headline.show {
            Show::Probability(k) => Some(k),
            _ => None,
        }),
    }
}

/// The one name given, or `None` (for the output registries' macros,
/// where `given` is optional).
pub const fn first(names: &[&'static str]) -> Option<&'static str> {
    match names {
        [n] => Some(*n),
        _ => None,
    }
}

/// The outputs of a model's output registry that a ranking study ranks
/// unless `rank_outputs` says otherwise, in their order.
pub fn default_rank_outputs(outputs: &'static [OutputSpec]) -> Vec<&'static str> {
    let mut v: Vec<(u8, &'static str)> = outputs
        .iter()
        .filter_map(|o| o.headline.rank.map(|k| (k, o.name)))
        .collect();
    v.sort_by_key(|&(k, _)| k);
    v.into_iter().map(|(_, n)| n).collect()
}

/// The registered name nearest to `name` (for "did you mean" messages).
pub fn nearest_name<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    // Registered names are short: a long one cannot be a misspelling of
    // any (and comparing it would cost time in its length).
    if name.len() > 64 {
        return None;
    }
    candidates
        .map(|c| (strsim::jaro_winkler(name, c), c))
        .filter(|(score, _)| *score > 0.75)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c)
}

/// Checks a parameter registry against its defaults: every default within
/// its valid range, every typical range inside the valid one, and every
/// choice's range matching its labels. Shared by the crash and ride tests.
#[cfg(test)]
pub(crate) fn assert_defaults_in_range(specs: &[ParamSpec], default: impl Fn(&str) -> Option<f64>) {
    for spec in specs {
        let v = default(spec.name).unwrap();
        assert!(v >= spec.min && v <= spec.max, "{} = {v}", spec.name);
        assert!(
            spec.typical_min >= spec.min && spec.typical_max <= spec.max,
            "{}",
            spec.name
        );
        if let Kind::Choice(values) = spec.kind {
            assert_eq!(spec.max as usize, values.len() - 1, "{}", spec.name);
        }
    }
}

/// A model's parameter registry and its per-scenario struct, from one table:
/// `$params` (`&[ParamSpec]`, struct order) and the `#[repr(C)]` struct
/// `$name<T>` (one `T` per parameter, so no padding: the WGSL kernel mirrors
/// it field for field), with `defaults`, `get`, `set`, `cast`, `to_f64`,
/// `code` and the `bytemuck::Pod` impls.
/// Each row: `field: kind, "unit", default, [min, max], [typical_min,
/// typical_max], "doc";`.
macro_rules! param_registry {
    (
        $(#[$smeta:meta])* struct $name:ident;
        $(#[$cmeta:meta])* const $params:ident;
        $( $field:ident : $kind:expr, $unit:literal, $default:expr, [$min:expr, $max:expr], [$tmin:expr, $tmax:expr], $doc:literal; )*
    ) => {
        $(#[$smeta])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $name<T> {
            $( #[doc = $doc] pub $field: T, )*
        }

        $(#[$cmeta])*
        pub const $params: &[$crate::registry::ParamSpec] = &[
            $( $crate::registry::ParamSpec {
                name: stringify!($field),
                unit: $unit,
                kind: $kind,
                default: $default as f64,
                min: $min as f64,
                max: $max as f64,
                typical_min: $tmin as f64,
                typical_max: $tmax as f64,
                doc: $doc,
            }, )*
        ];

        impl $name<f64> {
            /// Every parameter at its default.
            pub fn defaults() -> Self {
                Self { $( $field: $default as f64, )* }
            }

            /// The value of the named parameter.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $( stringify!($field) => Some(self.$field), )*
                    _ => None,
                }
            }

            /// Sets the named parameter; `false` when no such parameter exists.
            pub fn set(&mut self, name: &str, value: f64) -> bool {
                match name {
                    $( stringify!($field) => { self.$field = value; true } )*
                    _ => false,
                }
            }

            /// Converts to the engine's float type (f64 reference or f32 GPU).
            pub fn cast<T: $crate::num::real::Real>(&self) -> $name<T> {
                $name { $( $field: T::of(self.$field), )* }
            }
        }

        impl<T: $crate::num::real::Real> $name<T> {
            /// Back to f64, for reporting.
            pub fn to_f64(&self) -> $name<f64> {
                $name { $( $field: self.$field.f64(), )* }
            }

            /// Choice or boolean field as an index.
            #[inline(always)]
            pub fn code(v: T) -> u32 {
                v.f64().round() as u32
            }
        }

        // SAFETY: `#[repr(C)]` and every field is `T`, so there is no
        // padding; for `T = f32 | f64` every bit pattern is valid.
        unsafe impl bytemuck::Zeroable for $name<f32> {}
        unsafe impl bytemuck::Pod for $name<f32> {}
        unsafe impl bytemuck::Zeroable for $name<f64> {}
        unsafe impl bytemuck::Pod for $name<f64> {}
    };
}
pub(crate) use param_registry;

/// A model's output registry and its per-scenario outcome struct, from one
/// table: `$outputs` (`&[OutputSpec]`, struct order) and the `#[repr(C)]`
/// struct `$name<T>` (every field `T`: booleans 0/1, labels as codes; no
/// padding, mirrored field for field in WGSL), with `values`,
/// `mark_undefined` and the `bytemuck::Pod` impls. Each row:
/// `field: kind, "unit", "doc";`, with `given event` after the doc for an
/// output that exists only where the boolean output `event` is true
/// ([`OutputSpec::defined_when`]), and `=> headline` last for an output the
/// summaries show or ranking ranks by default ([`Headline`]).
macro_rules! output_registry {
    (
        $(#[$smeta:meta])* struct $name:ident;
        $(#[$cmeta:meta])* const $outputs:ident;
        $( $field:ident : $kind:expr, $unit:literal, $doc:literal $(given $event:ident)? $(=> $headline:expr)?; )*
    ) => {
        $(#[$smeta])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct $name<T> {
            $( #[doc = $doc] pub $field: T, )*
        }

        $(#[$cmeta])*
        pub const $outputs: &[$crate::registry::OutputSpec] = &[
            $( $crate::registry::OutputSpec {
                name: stringify!($field),
                unit: $unit,
                kind: $kind,
                doc: $doc,
                headline: $crate::registry::Headline::given(&[$( $headline )?]),
                defined_when: $crate::registry::first(&[$( stringify!($event) )?]),
            }, )*
        ];

        impl<T: $crate::num::real::Real> $name<T> {
            /// The outcome as f64 values in registry order.
            pub fn values(&self) -> [f64; $outputs.len()] {
                [ $( self.$field.f64(), )* ]
            }

            /// Sets every output whose event did not happen to NaN
            /// ([`OutputSpec::defined_when`](crate::registry::OutputSpec::defined_when)).
            /// Both engines call it on each outcome they return: the GPU
            /// kernel writes such an output as 0.
            pub fn mark_undefined(&mut self) {
                $( $( if self.$event == T::zero() {
                    self.$field = T::nan();
                } )? )*
            }
        }

        impl<T: $crate::num::real::LaneCopy> $crate::num::real::LaneCopy for $name<T> {
            #[inline]
            fn with_lane(self, l: usize, from: Self) -> Self {
                $name { $( $field: self.$field.with_lane(l, from.$field), )* }
            }
        }

        // SAFETY: `#[repr(C)]` and every field is `T`, so there is no
        // padding; for `T = f32 | f64` every bit pattern is valid.
        unsafe impl bytemuck::Zeroable for $name<f32> {}
        unsafe impl bytemuck::Pod for $name<f32> {}
        unsafe impl bytemuck::Zeroable for $name<f64> {}
        unsafe impl bytemuck::Pod for $name<f64> {}
    };
}
pub(crate) use output_registry;
