//! The page, embedded in the binary: no CDN, no request beyond this server.

/// The HTML; `__TOKEN__` is replaced by the session's token when served.
pub const INDEX: &str = include_str!("page/index.html");
/// The script.
pub const APP: &str = include_str!("page/app.js");
/// The style sheet.
pub const STYLE: &str = include_str!("page/style.css");
