//! The C header of this FMU's FMI 2.0 interface, generated from the crate's own declarations:
//! the typedefs, enumerations and structs of [`super::types`] and the signatures of
//! [`super::exports::EXPORTS`], all recorded from the Rust tokens the library is compiled
//! with. `src/bin/gen_c_header.rs` writes it to `tests/c/fmi2_abi.h` for the C harnesses;
//! `tests/fmi2_c_header.rs` fails when the committed file is stale.
//!
//! The header is the standard's three (fmi2TypesPlatform.h, fmi2FunctionTypes.h,
//! fmi2Functions.h) in one file, with the standard's names: a `fmi2XxxTYPE` function type
//! per export (for `dlsym`) and the prototype `fmi2XxxTYPE fmi2Xxx;`.
use super::exports::{Export, EXPORTS};
use super::types::{
    fmi2False, fmi2True, Body, Declaration, CALLBACKS, ENUMS, STRUCTS, TYPEDEFS, TYPES_PLATFORM,
    VERSION,
};
use std::fmt::Write;

/// The C spelling of a Rust type's source text (as `stringify!` wrote it). Only the forms
/// the declarations use are known; anything else panics, so a new form fails the header test
/// instead of producing a wrong header.
pub fn c_type(rust: &str) -> String {
    let t = rust.trim();
    if let Some(pointee) = t.strip_prefix('*').map(str::trim_start) {
        if let Some(inner) = pointee.strip_prefix("const ") {
            return format!("const {}*", c_type(inner));
        }
        if let Some(inner) = pointee.strip_prefix("mut ") {
            return format!("{}*", c_type(inner));
        }
    }
    match t {
        "()" => "void".into(),
        "c_void" => "void".into(),
        "c_char" => "char".into(),
        "c_int" => "int".into(),
        "c_uint" => "unsigned int".into(),
        "f64" => "double".into(),
        "usize" => "size_t".into(),
        name if name.starts_with("fmi2") && name.chars().all(|ch| ch.is_ascii_alphanumeric()) => {
            name.into()
        }
        other => panic!("no C spelling for the Rust type `{other}`"),
    }
}

/// `Option<unsafe extern "C" fn(args) -> ret>` as the C declaration of a function pointer
/// named `name`; `None` if `rust` is not of that form.
fn c_function_pointer(name: &str, rust: &str) -> Option<String> {
    let compact: String = rust.split_whitespace().collect::<Vec<_>>().join(" ");
    let compact = compact
        .replace(" <", "<")
        .replace("< ", "<")
        .replace(" >", ">")
        .replace(" (", "(");
    let inner = compact
        .strip_prefix("Option<unsafe extern \"C\" fn(")?
        .strip_suffix('>')?;
    let close = inner.rfind(')')?;
    let (args, rest) = (&inner[..close], inner[close + 1..].trim());
    let ret = rest.strip_prefix("->").map_or("()", str::trim);
    let args: Vec<String> = args
        .split(',')
        .map(str::trim)
        .filter(|a| !a.is_empty())
        .map(|a| if a == "..." { a.to_string() } else { c_type(a) })
        .collect();
    Some(format!("{} (*{name})({})", c_type(ret), args.join(", ")))
}

fn comment(out: &mut String, doc: &str, indent: &str) {
    let lines: Vec<&str> = doc
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    match lines.as_slice() {
        [] => {}
        [one] => {
            let _ = writeln!(out, "{indent}/* {one} */");
        }
        many => {
            let _ = writeln!(out, "{indent}/* {}", many[0]);
            for l in &many[1..] {
                let _ = writeln!(out, "{indent} * {l}");
            }
            let _ = writeln!(out, "{indent} */");
        }
    }
}

fn declaration(out: &mut String, d: &Declaration) {
    comment(out, d.doc, "");
    match d.body {
        Body::Typedef(ty) => {
            let decl = c_function_pointer(d.name, ty)
                .unwrap_or_else(|| format!("{} {}", c_type(ty), d.name));
            let _ = writeln!(out, "typedef {decl};");
        }
        Body::Enum(variants) => {
            let _ = writeln!(out, "typedef enum {{");
            for (k, (v, x)) in variants.iter().enumerate() {
                let comma = if k + 1 < variants.len() { "," } else { "" };
                let _ = writeln!(out, "    {v} = {x}{comma}");
            }
            let _ = writeln!(out, "}} {};", d.name);
        }
        Body::Struct(fields) => {
            let _ = writeln!(out, "typedef struct {{");
            for (f, ty) in fields {
                let decl =
                    c_function_pointer(f, ty).unwrap_or_else(|| format!("{} {f}", c_type(ty)));
                let _ = writeln!(out, "    {decl};");
            }
            let _ = writeln!(out, "}} {};", d.name);
        }
    }
    out.push('\n');
}

fn function(out: &mut String, e: &Export) {
    comment(out, e.doc, "");
    let params: Vec<String> = e
        .params
        .iter()
        .map(|(name, ty)| format!("{} {name}", c_type(ty)))
        .collect();
    let params = if params.is_empty() {
        "void".to_string()
    } else {
        params.join(", ")
    };
    let _ = writeln!(out, "typedef {} {}TYPE({params});", c_type(e.ret), e.name);
    let _ = writeln!(out, "{0}TYPE {0};\n", e.name);
}

/// The header text.
pub fn header() -> String {
    let mut out = String::new();
    out.push_str(
        "/* fmi2_abi.h: the FMI 2.0 C interface of the VehicleBridge FMU (the content of the\n \
         * standard's fmi2TypesPlatform.h, fmi2FunctionTypes.h and fmi2Functions.h, with the\n \
         * standard's names).\n \
         *\n \
         * GENERATED from the crate's declarations (src/fmi2/types.rs, src/fmi2/exports.rs) by\n \
         * `cargo run --bin gen_c_header -- tests/c/fmi2_abi.h`: do not edit.\n \
         * tests/fmi2_c_header.rs fails when this file is stale. */\n\
         #ifndef FMI2_ABI_H\n\
         #define FMI2_ABI_H\n\n\
         #include <stddef.h>\n\n\
         #ifdef __cplusplus\n\
         extern \"C\" {\n\
         #endif\n\n",
    );
    let text = |s: &std::ffi::CStr| s.to_string_lossy().into_owned();
    let _ = writeln!(
        out,
        "#define fmi2TypesPlatform \"{}\"",
        text(TYPES_PLATFORM)
    );
    let _ = writeln!(out, "#define fmi2Version \"{}\"\n", text(VERSION));
    for d in TYPEDEFS {
        declaration(&mut out, d);
    }
    let _ = writeln!(out, "#define fmi2True {fmi2True}");
    let _ = writeln!(out, "#define fmi2False {fmi2False}\n");
    for d in ENUMS.iter().chain(CALLBACKS).chain(STRUCTS) {
        declaration(&mut out, d);
    }
    for e in EXPORTS {
        function(&mut out, e);
    }
    out.push_str(
        "#ifdef __cplusplus\n\
         } /* extern \"C\" */\n\
         #endif\n\n\
         #endif /* FMI2_ABI_H */\n",
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rust_types_in_c() {
        assert_eq!(
            c_type("*const fmi2ValueReference"),
            "const fmi2ValueReference*"
        );
        assert_eq!(c_type("* mut c_void"), "void*");
        assert_eq!(c_type("usize"), "size_t");
        assert_eq!(
            c_function_pointer(
                "f",
                "Option < unsafe extern \"C\" fn(usize, usize) -> * mut c_void >"
            )
            .as_deref(),
            Some("void* (*f)(size_t, size_t)")
        );
    }

    #[test]
    #[should_panic(expected = "no C spelling")]
    fn unknown_types_are_refused() {
        c_type("Vec<u8>");
    }
}
