//! XML text escaping, shared by the documentation page and the SSP writer.

/// `s` as XML character data or an attribute value (`&`, `<`, `>` and `"` escaped).
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
