//! The page of `kinspline view`: the viewer's HTML, CSS and JavaScript (the workspace's
//! `viewer/` folder, embedded at build time) with the data injected as data only.
//!
//! The data go into `<script type="application/json">` as JSON whose every `<`, `>` and `&` is
//! written `\u003c`, `\u003e`, `\u0026`: the HTML parser cannot see a tag or the end of the
//! script inside it, whatever the input's text (body names, labels, file names), and
//! `JSON.parse` gives the text back unchanged. Numbers travel as base64 of little-endian
//! `Float32Array` / `Float64Array` bytes (4/3 of their size in the file).

use base64::Engine;

/// The viewer's page with its three placeholders (see `viewer/README.md`).
const TEMPLATE: &str = include_str!("../../../viewer/index.html");
/// The viewer's style sheet, inlined at `/*KINSPLINE_CSS*/`.
const CSS: &str = include_str!("../../../viewer/viewer.css");
/// The viewer's script, inlined at `/*KINSPLINE_JS*/`.
const JS: &str = include_str!("../../../viewer/viewer.js");

/// Placeholders of the template, in the order they appear in it.
const CSS_SLOT: &str = "/*KINSPLINE_CSS*/";
const DATA_SLOT: &str = "KINSPLINE_DATA";
const JS_SLOT: &str = "/*KINSPLINE_JS*/";

/// The page's size budget (bytes): 50 bodies × 10⁴ frames of 11 floats (44 bytes, 58.7 as
/// base64) fit, and Chromium parses and decodes such a page in well under 2 s
/// (`viewer/tests/bench-load.mjs`). Larger pages open slowly and strain a browser tab's memory.
pub const MAX_PAGE_BYTES: usize = 30 * 1024 * 1024;

/// Bytes of the page without its data: the template, style sheet and script.
pub fn shell_bytes() -> usize {
    TEMPLATE.len() + CSS.len() + JS.len()
}

/// Length of the base64 text of `n` bytes.
pub fn base64_len(n: usize) -> usize {
    n.div_ceil(3) * 4
}

/// Base64 of the little-endian bytes of `values` as `f32` (display precision: 7 digits).
pub fn f32_base64(values: &[f64]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|&v| (v as f32).to_le_bytes()).collect();
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// Base64 of the little-endian bytes of `values` as `f64` (exact: key parameters).
pub fn f64_base64(values: &[f64]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// JSON text safe inside a `<script>` element: `<`, `>` and `&` as JSON escapes (they can only
/// occur inside strings of serde_json's output, where the escapes mean the same characters).
pub fn script_safe_json(value: &serde_json::Value) -> String {
    let text = value.to_string();
    let mut out = String::with_capacity(text.len() + 16);
    for c in text.chars() {
        match c {
            '<' => out.push_str("\\u003c"),
            '>' => out.push_str("\\u003e"),
            '&' => out.push_str("\\u0026"),
            c => out.push(c),
        }
    }
    out
}

/// The whole page: the template with the style sheet, the data and the script in their places.
/// The template is split at its own placeholders only, so text inside the inserted parts is
/// never taken for a placeholder.
pub fn page(data: &serde_json::Value) -> String {
    let (head, rest) = TEMPLATE.split_once(CSS_SLOT).expect("viewer/index.html has the CSS placeholder");
    let (middle, rest) = rest.split_once(DATA_SLOT).expect("viewer/index.html has the data placeholder");
    let (before_js, tail) = rest.split_once(JS_SLOT).expect("viewer/index.html has the script placeholder");
    let json = script_safe_json(data);
    let mut out = String::with_capacity(shell_bytes() + json.len());
    for part in [head, CSS, middle, &json, before_js, JS, tail] {
        out.push_str(part);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn script_and_style_cannot_end_their_element_early() {
        // The inlined sources must not contain the end tag of the element they are put in.
        // `<!--` and `<script` inside a script element switch the HTML parser's script states.
        for bad in ["</script", "<!--", "<script"] {
            assert!(!JS.to_ascii_lowercase().contains(bad), "viewer.js contains {bad}");
        }
        assert!(!CSS.to_ascii_lowercase().contains("</style"), "viewer.css contains </style");
    }

    #[test]
    fn hostile_text_stays_inside_the_json() {
        let name = "</script><img src=x onerror=alert(1)> & <!--";
        let html = page(&serde_json::json!({ "bodies": [{ "name": name }] }));
        assert!(!html.contains("<img"), "an element was injected");
        assert!(!html.contains("<!--"), "a comment was opened");
        // The JSON still decodes to the same text.
        let start = html.find(r#"id="kinspline-data">"#).unwrap() + r#"id="kinspline-data">"#.len();
        let end = start + html[start..].find("</script>").unwrap();
        let v: serde_json::Value = serde_json::from_str(&html[start..end]).unwrap();
        assert_eq!(v["bodies"][0]["name"], name);
    }

    #[test]
    fn placeholders_inside_the_data_are_left_alone() {
        let html = page(&serde_json::json!({ "title": "/*KINSPLINE_JS*/ KINSPLINE_DATA" }));
        assert!(html.contains("/*KINSPLINE_JS*/ KINSPLINE_DATA"));
        assert_eq!(html.matches("function").count(), JS.matches("function").count());
    }

    #[test]
    fn floats_round_trip_through_base64() {
        let v = [0.0, -1.5, 1e-3, 12345.678];
        let bytes = base64::engine::general_purpose::STANDARD.decode(f64_base64(&v)).unwrap();
        let back: Vec<f64> = bytes.chunks(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
        assert_eq!(back, v);
        assert_eq!(f32_base64(&v).len(), base64_len(v.len() * 4));
    }
}
