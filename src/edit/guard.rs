//! Who may talk to the editor's server (docs/ARCHITECTURE.md, "The editor",
//! security model): every request must carry the session's random token,
//! name the loopback server in `Host` (no DNS rebinding), and, when the
//! browser sends an `Origin`, come from the page's own origin (no
//! cross-site requests). Pure functions of the request's parts, so they
//! are tested without a socket.

/// Why a request was refused (each answered 403 by the server).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refusal {
    /// No token, or the wrong one.
    Token,
    /// `Host` is missing or names anything but this server on loopback.
    Host,
    /// `Origin` is present and is not this server's.
    Origin,
}

impl Refusal {
    /// The reason, for the body of the 403 answer.
    pub fn reason(self) -> &'static str {
        match self {
            Refusal::Token => "forbidden: missing or wrong token",
            Refusal::Host => "forbidden: Host is not this editor on 127.0.0.1 or localhost",
            Refusal::Origin => "forbidden: Origin is not this editor's page",
        }
    }
}

/// The session's secret and the port it serves on.
#[derive(Clone, Debug)]
pub struct Guard {
    token: String,
    port: u16,
}

impl Guard {
    /// A guard for `token` (hex) on `port`.
    pub fn new(token: String, port: u16) -> Guard {
        Guard { token, port }
    }

    /// The token, for the page's URL.
    pub fn token(&self) -> &str {
        &self.token
    }

    /// The page's URL, with the token.
    pub fn url(&self) -> String {
        format!("http://127.0.0.1:{}/?token={}", self.port, self.token)
    }

    /// Checks a request: `target` as sent (path and query), the `Host` and
    /// `Origin` headers if any.
    pub fn check(
        &self,
        target: &str,
        host: Option<&str>,
        origin: Option<&str>,
    ) -> Result<(), Refusal> {
        let host = host.ok_or(Refusal::Host)?;
        if !self.own_authority(host) {
            return Err(Refusal::Host);
        }
        if let Some(o) = origin {
            let own = o
                .strip_prefix("http://")
                .is_some_and(|a| self.own_authority(a));
            if !own {
                return Err(Refusal::Origin);
            }
        }
        match query_value(target, "token") {
            Some(t) if same_secret(t.as_bytes(), self.token.as_bytes()) => Ok(()),
            _ => Err(Refusal::Token),
        }
    }

    /// True for `127.0.0.1:PORT` and `localhost:PORT` (case aside).
    fn own_authority(&self, authority: &str) -> bool {
        let a = authority.to_ascii_lowercase();
        let port = self.port.to_string();
        ["127.0.0.1", "localhost"]
            .iter()
            .any(|h| a.strip_prefix(h).and_then(|r| r.strip_prefix(':')) == Some(port.as_str()))
    }
}

/// The value of `key` in the query of `target` (no percent-decoding: the
/// values the page sends are plain).
pub fn query_value<'a>(target: &'a str, key: &str) -> Option<&'a str> {
    let (_, query) = target.split_once('?')?;
    query
        .split('&')
        .filter_map(|pair| pair.split_once('='))
        .find(|(k, _)| *k == key)
        .map(|(_, v)| v)
}

/// Compares two secrets in time that does not depend on where they differ.
fn same_secret(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// A new token: 16 bytes from the operating system's generator, in hex.
pub fn new_token() -> std::io::Result<String> {
    use std::io::Read;
    let mut bytes = [0u8; 16];
    std::fs::File::open("/dev/urandom")?.read_exact(&mut bytes)?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn guard() -> Guard {
        Guard::new("00ff".into(), 8123)
    }

    #[test]
    fn the_token_the_host_and_the_origin_are_all_checked() {
        let g = guard();
        let host = Some("127.0.0.1:8123");
        assert_eq!(g.check("/?token=00ff", host, None), Ok(()));
        assert_eq!(
            g.check("/api/x?a=1&token=00ff", Some("LOCALHOST:8123"), None),
            Ok(())
        );
        assert_eq!(g.check("/", host, None), Err(Refusal::Token));
        assert_eq!(g.check("/?token=00fe", host, None), Err(Refusal::Token));
        assert_eq!(g.check("/?token=00ff0", host, None), Err(Refusal::Token));
        assert_eq!(g.check("/?token=00ff", None, None), Err(Refusal::Host));
        for bad in [
            "evil.example:8123",
            "127.0.0.1:8124",
            "127.0.0.1",
            "localhost.evil:8123",
        ] {
            assert_eq!(
                g.check("/?token=00ff", Some(bad), None),
                Err(Refusal::Host),
                "{bad}"
            );
        }
        let own = Some("http://127.0.0.1:8123");
        assert_eq!(g.check("/?token=00ff", host, own), Ok(()));
        for bad in [
            "http://evil.example",
            "null",
            "https://127.0.0.1:8123",
            "http://127.0.0.1:9",
        ] {
            assert_eq!(
                g.check("/?token=00ff", host, Some(bad)),
                Err(Refusal::Origin),
                "{bad}"
            );
        }
    }

    #[test]
    fn tokens_are_fresh_hex() {
        let (a, b) = (new_token().unwrap(), new_token().unwrap());
        assert_eq!(a.len(), 32);
        assert!(a.bytes().all(|c| c.is_ascii_hexdigit()));
        assert_ne!(a, b);
        assert_eq!(guard().url(), "http://127.0.0.1:8123/?token=00ff");
    }
}
