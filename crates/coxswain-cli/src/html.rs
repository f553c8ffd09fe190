//! The one HTML shell and text escaper of every page and figure the CLI writes (the
//! reproduce, compare, sweep and tune reports, and the SVG figures inlined in them).

use std::fmt::Write as _;

/// Opens a self-contained page: the doctype, the head (charset, viewport, an empty icon so
/// that no browser fetches one, the generator with coxswain's `version`, the `title`, given as
/// plain text, and the style sheets `css`, in order) and `<body>`. The page's writer closes it
/// with [`page_end`].
pub(crate) fn page_start(out: &mut String, version: &str, title: &str, css: &[&str]) {
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    out.push_str("<link rel=\"icon\" href=\"data:,\">\n");
    let _ = write!(
        out,
        "<meta name=\"generator\" content=\"coxswain {}\">\n<title>{}</title>\n<style>",
        escape(version),
        escape(title)
    );
    for sheet in css {
        out.push_str(sheet);
    }
    out.push_str("</style>\n</head>\n<body>\n");
}

/// The style of the study reports (sweep, tune): tables of numbers, figures with captions.
pub(crate) const STUDY_CSS: &str = "figure{margin:1.5em 0}figcaption{max-width:760px;margin-top:.4em}body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 7px;text-align:right}th{background:#f3f3f3}td:first-child{text-align:left}";

/// Closes a page [`page_start`] opened.
pub(crate) fn page_end(out: &mut String) {
    out.push_str("</body>\n</html>\n");
}

/// `s` with the five XML special characters escaped (`&`, `<`, `>`, `"`, `'`): safe in HTML
/// and SVG element content and in quoted attribute values.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn every_special_character_is_escaped_once() {
        assert_eq!(
            escape(r#"a<b & "c" 'd'>"#),
            "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;"
        );
        // An entity in the input is text, escaped again: no double-unescaping on display.
        assert_eq!(escape("&amp;"), "&amp;amp;");
        assert_eq!(escape("τ_u ≤ 3·10⁵ N"), "τ_u ≤ 3·10⁵ N");
    }
}
