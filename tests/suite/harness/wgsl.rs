//! naga reflection of the WGSL kernels, to hold their host-shared structs
//! and constants to the Rust side's (no adapter needed).

use chairsim::gpu::shaders::{RustValue, ShaderFile, module_source};

/// The parsed module, or a panic with naga's message.
pub fn parse(source: &str) -> naga::Module {
    naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)))
}

/// Validates a module with every check and no optional capability.
pub fn validate(what: &str, source: &str, module: &naga::Module) {
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(module)
    .unwrap_or_else(|e| panic!("{what}: {}", e.emit_to_string(source)));
}

/// (member name, offset) of a WGSL struct, and its size.
pub fn wgsl_struct(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
    for (_, ty) in module.types.iter() {
        if ty.name.as_deref() != Some(name) {
            continue;
        }
        if let naga::TypeInner::Struct { members, span } = &ty.inner {
            let m = members
                .iter()
                .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                .collect();
            return (m, *span);
        }
    }
    panic!("no WGSL struct `{name}`");
}

/// Checks a WGSL struct against (name, offset) pairs and a size from Rust.
pub fn check_struct(module: &naga::Module, name: &str, rust: &[(&str, usize)], rust_size: usize) {
    let (members, span) = wgsl_struct(module, name);
    let wgsl: Vec<(&str, usize)> = members
        .iter()
        .map(|(n, o)| (n.as_str(), *o as usize))
        .collect();
    assert_eq!(
        wgsl.iter().map(|m| m.0).collect::<Vec<_>>(),
        rust.iter().map(|m| m.0).collect::<Vec<_>>(),
        "{name}: WGSL member names and order differ from Rust"
    );
    for (w, r) in wgsl.iter().zip(rust) {
        assert_eq!(
            w.1, r.1,
            "{name}.{}: WGSL offset {} vs Rust {}",
            w.0, w.1, r.1
        );
    }
    assert_eq!(
        span as usize, rust_size,
        "{name}: WGSL size {span} vs Rust {rust_size}"
    );
}

/// (field name, offset) of each named field of a `#[repr(C)]` type:
/// `fields!(Type; a, b, c)`.
macro_rules! fields {
    ($t:ty; $($f:ident),* $(,)?) => {
        vec![$((stringify!($f), std::mem::offset_of!($t, $f))),*]
    };
}
pub(crate) use fields;

/// The names of (name, offset) rows.
pub fn names(rows: &[(&str, usize)]) -> Vec<String> {
    rows.iter().map(|r| r.0.to_string()).collect()
}

/// Top-level field names of a `#[derive(Debug)]` struct value, in
/// declaration order (the derive prints them so).
pub fn debug_field_names(text: &str) -> Vec<String> {
    let body = &text[text.find('{').expect("a struct") + 1..text.rfind('}').unwrap()];
    let mut names = Vec::new();
    let mut depth = 0;
    let mut start = 0;
    for (i, ch) in body.char_indices() {
        match ch {
            '[' | '{' | '(' => depth += 1,
            ']' | '}' | ')' => depth -= 1,
            ':' if depth == 0 => {
                let name = body[start..i].trim().trim_start_matches(',').trim();
                names.push(name.to_string());
            }
            ',' if depth == 0 => start = i,
            _ => {}
        }
    }
    names
}

/// The module-scope `const` declarations of a WGSL file, by name (a line
/// that starts with `const`; comments stripped).
pub fn declared_constants(source: &str) -> Vec<String> {
    source
        .lines()
        .filter_map(|line| {
            let code = line.split("//").next().unwrap();
            let rest = code.strip_prefix("const ")?;
            Some(
                rest.trim_start()
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect(),
            )
        })
        .collect()
}

/// A WGSL constant's value.
#[derive(Debug)]
pub enum WgslValue {
    Int(i64),
    F32(f32),
    /// An abstract constant (a literal or a constant expression), which
    /// naga folds in f64 and leaves out of the module: read back through a
    /// typed f64 constant.
    Abstract(f64),
    F32s(Vec<f32>),
}

/// The value of every `const` declared in `files` (one kernel): typed ones
/// from naga's IR, abstract ones (which naga drops) through an f64 constant
/// appended to the source for each.
pub fn wgsl_constants(files: &[ShaderFile]) -> std::collections::BTreeMap<String, WgslValue> {
    use naga::{Expression, Literal};
    let source = module_source(files);
    let module = parse(&source);
    let scalar = |e: &Expression| -> Option<WgslValue> {
        Some(match *e {
            Expression::Literal(Literal::U32(v)) => WgslValue::Int(v.into()),
            Expression::Literal(Literal::I32(v)) => WgslValue::Int(v.into()),
            Expression::Literal(Literal::F32(v)) => WgslValue::F32(v),
            _ => return None,
        })
    };
    let mut values = std::collections::BTreeMap::new();
    for (_, c) in module.constants.iter() {
        let name = c.name.clone().expect("named constants");
        let init = &module.global_expressions[c.init];
        let value = match init {
            Expression::Compose { components, .. } => WgslValue::F32s(
                components
                    .iter()
                    .map(|&h| match scalar(&module.global_expressions[h]) {
                        Some(WgslValue::F32(v)) => v,
                        other => panic!("{name}: element {other:?}"),
                    })
                    .collect(),
            ),
            e => scalar(e).unwrap_or_else(|| panic!("{name}: unexpected initialiser {e:?}")),
        };
        values.insert(name, value);
    }
    let declared: Vec<String> = files
        .iter()
        .flat_map(|f| declared_constants(f.source))
        .collect();
    for name in values.keys() {
        assert!(
            declared.contains(name),
            "WGSL constant `{name}` not declared at the start of a line"
        );
    }
    let mut probe = source.clone();
    for name in declared.iter().filter(|n| !values.contains_key(*n)) {
        probe.push_str(&format!("const VALUE_OF_{name}: f64 = {name};\n"));
    }
    let probe_module = parse(&probe);
    for (_, c) in probe_module.constants.iter() {
        let Some(name) = c.name.as_deref().and_then(|n| n.strip_prefix("VALUE_OF_")) else {
            continue;
        };
        match probe_module.global_expressions[c.init] {
            Expression::Literal(Literal::F64(v)) => {
                values.insert(name.into(), WgslValue::Abstract(v))
            }
            ref e => panic!("{name}: unexpected value {e:?}"),
        };
    }
    values
}

/// Whether a WGSL value equals its Rust counterpart, as [`RustValue`] says.
pub fn equal(wgsl: &WgslValue, rust: &RustValue) -> bool {
    match (wgsl, rust) {
        (WgslValue::Int(w), RustValue::Int(r)) => w == r,
        (WgslValue::Abstract(w), RustValue::Int(r)) => *w == *r as f64,
        (WgslValue::Abstract(w), RustValue::Float(r)) => w == r,
        (WgslValue::F32(w), RustValue::Float(r) | RustValue::F32(r)) => *w == *r as f32,
        (WgslValue::Abstract(w), RustValue::F32(r)) => *w as f32 == *r as f32,
        (WgslValue::F32s(w), RustValue::F32s(r)) => {
            w.len() == r.len() && w.iter().zip(r).all(|(w, r)| *w == *r as f32)
        }
        _ => false,
    }
}

/// What is wrong with the constants of a kernel's files: a `const` without
/// a Rust counterpart in its file's table (`ShaderFile::constants`), a
/// counterpart of no `const`, or a value that differs.
pub fn constant_mismatches(files: &[ShaderFile]) -> Vec<String> {
    let values = wgsl_constants(files);
    let mut wrong = Vec::new();
    for f in files {
        let declared = declared_constants(f.source);
        let table = (f.constants)();
        for name in &declared {
            if !table.iter().any(|(n, _)| n == name) {
                wrong.push(format!(
                    "shaders/{}: `{name}` has no Rust counterpart",
                    f.name
                ));
            }
        }
        for (name, rust) in &table {
            if !declared.iter().any(|n| n == name) {
                wrong.push(format!("shaders/{}: declares no `{name}`", f.name));
            } else if !equal(&values[*name], rust) {
                wrong.push(format!(
                    "shaders/{}: {name} = {:?} in WGSL, {rust:?} in Rust",
                    f.name, values[*name]
                ));
            }
        }
    }
    wrong
}
