//! `file:` URIs, which the protocol names documents by, to and from paths
//! (percent-encoded bytes, RFC 3986 and 8089). A URI of another scheme
//! (an editor's unsaved `untitled:` buffer) has no path.

use std::path::{Path, PathBuf};

use lsp_types::Uri;

/// The path a `file:` URI names (its authority empty or `localhost`).
pub fn to_path(uri: &Uri) -> Option<PathBuf> {
    let rest = uri.as_str().strip_prefix("file://")?;
    let (authority, path) = rest.split_at(rest.find('/')?);
    if !authority.is_empty() && !authority.eq_ignore_ascii_case("localhost") {
        return None;
    }
    let path = path.split(['?', '#']).next()?;
    let bytes = decode(path)?;
    platform_path(bytes)
}

/// The `file:` URI of an absolute path.
pub fn from_path(path: &Path) -> Option<Uri> {
    let text = path.to_str()?.replace(std::path::MAIN_SEPARATOR, "/");
    // A Windows path `C:/x` is the URI path `/C:/x`.
    let text = if text.starts_with('/') {
        text
    } else {
        format!("/{text}")
    };
    let mut uri = String::from("file://");
    for &b in text.as_bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/!$&'()*+,;=:@".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri.parse().ok()
}

/// The bytes a percent-encoded string stands for; `None` for a bad escape.
fn decode(text: &str) -> Option<Vec<u8>> {
    let mut out = Vec::with_capacity(text.len());
    let mut bytes = text.bytes();
    while let Some(b) = bytes.next() {
        if b == b'%' {
            let hex = [bytes.next()?, bytes.next()?];
            out.push(u8::from_str_radix(std::str::from_utf8(&hex).ok()?, 16).ok()?);
        } else {
            out.push(b);
        }
    }
    Some(out)
}

#[cfg(unix)]
fn platform_path(bytes: Vec<u8>) -> Option<PathBuf> {
    use std::os::unix::ffi::OsStringExt;
    Some(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn platform_path(bytes: Vec<u8>) -> Option<PathBuf> {
    let text = String::from_utf8(bytes).ok()?;
    // `/C:/x` is the Windows path `C:/x`.
    let drive = text.len() > 2 && text.as_bytes()[2] == b':';
    Some(PathBuf::from(if drive { &text[1..] } else { &text[..] }))
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn editors_uris_name_paths() {
        let uri = |s: &str| s.parse::<Uri>().unwrap();
        let path = to_path(&uri("file:///home/r%C3%A9/my%20rules.srm"));
        assert_eq!(path, Some(PathBuf::from("/home/ré/my rules.srm")));
        assert_eq!(
            to_path(&uri("file://localhost/a.srm")),
            Some(PathBuf::from("/a.srm"))
        );
        assert_eq!(to_path(&uri("untitled:Untitled-1")), None);
        assert_eq!(to_path(&uri("file://server/a.srm")), None);
        let back = from_path(Path::new("/home/ré/my rules#1.srm")).unwrap();
        assert_eq!(back.as_str(), "file:///home/r%C3%A9/my%20rules%231.srm");
    }

    proptest! {
        /// Every absolute path goes to a URI and back.
        #[test]
        fn paths_round_trip(parts in proptest::collection::vec("[a-zA-Z0-9 é%#?:@+,;=~_.-]{1,8}", 1..5)) {
            let path = PathBuf::from(format!("/{}", parts.join("/")));
            let uri = from_path(&path).expect("a valid URI");
            prop_assert_eq!(to_path(&uri), Some(path));
        }
    }
}
