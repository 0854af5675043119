//! `file:` URIs (RFC 8089) to paths: the `fmuResourceLocation` of `fmi2Instantiate` and
//! absolute `road.profileFile` values.
//!
//! Accepted forms: `file:/p`, `file:///p`, `file:////p` (extra leading slashes collapse),
//! `file://localhost/p` (host case-insensitive), a case-insensitive scheme, and
//! percent-encoded bytes anywhere in the path (`%20`, UTF-8 sequences such as `%C3%A9`).
//! A query or fragment (`?`, `#`) ends the path. On Windows a drive path `file:///C:/x`
//! becomes `C:/x`. Other hosts (`file://server/share`) are rejected on Unix.
use super::error::ModelError;
use std::path::{Path, PathBuf};

fn bad(uri: &str, reason: &'static str) -> ModelError {
    ModelError::BadUri {
        uri: uri.to_string(),
        reason,
    }
}

fn hex(b: u8) -> Option<u8> {
    match b {
        b'0'..=b'9' => Some(b - b'0'),
        b'a'..=b'f' => Some(b - b'a' + 10),
        b'A'..=b'F' => Some(b - b'A' + 10),
        _ => None,
    }
}

/// Decodes `%XX` escapes into bytes.
pub fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hi = hex(*bytes.get(i + 1)?)?;
            let lo = hex(*bytes.get(i + 2)?)?;
            out.push(hi << 4 | lo);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(out)
}

#[cfg(unix)]
fn bytes_to_path(bytes: Vec<u8>) -> Option<PathBuf> {
    use std::os::unix::ffi::OsStringExt;
    Some(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn bytes_to_path(bytes: Vec<u8>) -> Option<PathBuf> {
    String::from_utf8(bytes).ok().map(PathBuf::from)
}

/// Whether `s` starts with the `file:` scheme (case-insensitive).
pub fn is_file_uri(s: &str) -> bool {
    // `get`, not `s[..5]`: a multi-byte character within the first five bytes must not panic
    // (found by fuzz/fuzz_targets/parameters.rs; tests/regression_fuzz.rs).
    s.get(..5).is_some_and(|p| p.eq_ignore_ascii_case("file:"))
}

/// Converts a `file:` URI to a local path.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, ModelError> {
    if !is_file_uri(uri) {
        return Err(bad(uri, "not a file: URI"));
    }
    let rest = &uri[5..];
    let rest = rest.split(['?', '#']).next().unwrap_or("");
    let path = if let Some(after) = rest.strip_prefix("//") {
        if after.starts_with('/') {
            after
        } else {
            // An authority: "localhost" or empty is the local machine.
            let (host, path) = after.find('/').map_or((after, ""), |i| after.split_at(i));
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(bad(
                    uri,
                    "only local files (no host or localhost) are supported",
                ));
            }
            path
        }
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(bad(uri, "the path must be absolute"));
    }
    let collapsed = format!("/{}", path.trim_start_matches('/'));
    let mut bytes = percent_decode(&collapsed).ok_or_else(|| bad(uri, "malformed %-escape"))?;
    if cfg!(windows) && bytes.len() >= 3 && bytes[2] == b':' && bytes[1].is_ascii_alphabetic() {
        bytes.remove(0);
    }
    if bytes.contains(&0) {
        return Err(bad(uri, "the path contains a NUL byte"));
    }
    bytes_to_path(bytes).ok_or_else(|| bad(uri, "the path is not valid UTF-8"))
}

/// Locates the file that variable `variable` names (a road profile, a vehicle file): an
/// absolute `file:` URI, an absolute path, or a name relative to the resources folder.
pub fn resolve_resource(
    variable: &str,
    name: &str,
    resources: Option<&Path>,
) -> Result<PathBuf, ModelError> {
    if is_file_uri(name) {
        return file_uri_to_path(name).map_err(|e| ModelError::Resource {
            reason: format!("{variable}: {e}"),
        });
    }
    let as_path = Path::new(name);
    if as_path.is_absolute() {
        return Ok(as_path.to_path_buf());
    }
    match resources {
        Some(dir) => Ok(dir.join(as_path)),
        None => Err(ModelError::Resource {
            reason: format!(
                "{variable} = \"{name}\" is relative, but the instance got no usable resource location (fmuResourceLocation)"
            ),
        }),
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    fn p(uri: &str) -> PathBuf {
        file_uri_to_path(uri).unwrap()
    }

    #[test]
    fn slash_variants() {
        assert_eq!(
            p("file:/tmp/fmu/resources"),
            PathBuf::from("/tmp/fmu/resources")
        );
        assert_eq!(
            p("file:///tmp/fmu/resources/"),
            PathBuf::from("/tmp/fmu/resources/")
        );
        assert_eq!(p("file:////tmp/fmu"), PathBuf::from("/tmp/fmu"));
        assert_eq!(p("file://localhost/tmp/fmu"), PathBuf::from("/tmp/fmu"));
        assert_eq!(p("FILE://LocalHost/tmp"), PathBuf::from("/tmp"));
    }

    #[test]
    fn percent_encoding() {
        assert_eq!(
            p("file:///tmp/my%20fmu/res"),
            PathBuf::from("/tmp/my fmu/res")
        );
        assert_eq!(p("file:///tmp/caf%C3%A9"), PathBuf::from("/tmp/café"));
        assert_eq!(p("file:///tmp/a%2fb"), PathBuf::from("/tmp/a/b"));
        assert_eq!(p("file:///tmp/x?query#frag"), PathBuf::from("/tmp/x"));
    }

    #[test]
    fn rejected() {
        for uri in [
            "http://x/y",
            "file://server/share",
            "file:relative/path",
            "file:///tmp/%zz",
            "file:///tmp/%2",
            "file:///tmp/%00x",
            "",
        ] {
            assert!(file_uri_to_path(uri).is_err(), "{uri}");
        }
    }

    #[test]
    fn resources() {
        let dir = Path::new("/r");
        assert_eq!(
            resolve_resource("road.profileFile", "a b.csv", Some(dir)).unwrap(),
            PathBuf::from("/r/a b.csv")
        );
        assert_eq!(
            resolve_resource("road.profileFile", "file:///x/y.csv", None).unwrap(),
            PathBuf::from("/x/y.csv")
        );
        assert!(resolve_resource("road.profileFile", "y.csv", None).is_err());
    }
}
