//! Which buffer URIs a glTF file may use: base64 `data:` URIs, and
//! relative paths to files in the glTF's own folder or below it. Nothing is
//! downloaded and nothing outside that folder is read; the check looks at
//! the text of the URI only, so a refused file is never opened
//! (docs/ARCHITECTURE.md, "Mesh input").

use base64::Engine;
use std::path::PathBuf;

/// Where an accepted buffer URI's bytes are.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BufferUri {
    /// The bytes of a `data:…;base64,` URI.
    Data(Vec<u8>),
    /// A path relative to the glTF's folder, with no `..` and not absolute.
    File(PathBuf),
}

/// Accepts or refuses `uri`; the error says why in a few words.
pub fn check(uri: &str) -> Result<BufferUri, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let Some((_, data)) = rest.split_once(";base64,") else {
            return Err("only base64 `data:` URIs are read".into());
        };
        return base64::engine::general_purpose::STANDARD
            .decode(data.trim())
            .map(BufferUri::Data)
            .map_err(|e| format!("bad base64 in a data URI ({e})"));
    }
    let scheme_end = uri.find(':');
    let first_slash = uri.find(['/', '\\']);
    if scheme_end.is_some_and(|c| first_slash.is_none_or(|s| c < s)) {
        return Err(format!(
            "`{}` is not a file beside the glTF (nothing is downloaded)",
            shorten(uri)
        ));
    }
    let path = crate::percent::decode(uri)
        .ok_or_else(|| format!("`{}` is not a valid URI", shorten(uri)))?;
    if path.is_empty() || path.contains('\0') {
        return Err("an empty buffer URI".into());
    }
    if path.starts_with(['/', '\\']) {
        return Err(format!(
            "`{}` is an absolute path, not a file beside the glTF",
            shorten(uri)
        ));
    }
    let parts: Vec<&str> = path.split(['/', '\\']).collect();
    if parts.contains(&"..") {
        return Err(format!(
            "`{}` leads outside the glTF's folder",
            shorten(uri)
        ));
    }
    Ok(BufferUri::File(
        parts
            .iter()
            .filter(|p| !p.is_empty() && **p != ".")
            .collect(),
    ))
}

/// At most 80 characters of `uri`, for a one-line message.
fn shorten(uri: &str) -> String {
    match uri.char_indices().nth(80) {
        Some((at, _)) => format!("{}…", &uri[..at]),
        None => uri.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_data_and_files_in_the_folder_pass() {
        assert_eq!(
            check("data:application/octet-stream;base64,AAEC").unwrap(),
            BufferUri::Data(vec![0, 1, 2])
        );
        assert_eq!(
            check("bufs/a%20b.bin").unwrap(),
            BufferUri::File(PathBuf::from("bufs/a b.bin"))
        );
        for bad in [
            "../secret.bin",
            "a/../../x.bin",
            "%2e%2e/x.bin",
            "http://example.com/a.bin",
            "file:///etc/passwd",
            "C:\\x.bin",
            "/etc/passwd",
            "..\\x.bin",
            "data:text/plain,hello",
            "",
        ] {
            assert!(check(bad).is_err(), "{bad}");
        }
    }
}
