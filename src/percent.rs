//! Percent-encoding of file paths in links (`%XX` escapes, RFC 3986): the
//! relative links `--source link` writes and `fewlines guide` follows, and
//! the file URIs of glTF buffers.

/// Encodes the bytes of `text` that an IRI path would not keep: all but
/// `A–Z a–z 0–9 - . _ ~ /`.
pub fn encode(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(char::from(b));
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// Decodes `%XX` escapes (as UTF-8); `None` for a broken escape or bytes
/// that are not UTF-8.
pub fn decode(text: &str) -> Option<String> {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_go_there_and_back() {
        assert_eq!(encode("my photo/ü.png"), "my%20photo/%C3%BC.png");
        for text in ["my photo/ü.png", "../a%b/c d.png", "plain.png"] {
            assert_eq!(decode(&encode(text)).as_deref(), Some(text));
        }
        assert_eq!(decode("bad%2"), None);
        assert_eq!(decode("%FF"), None, "not UTF-8");
    }
}
