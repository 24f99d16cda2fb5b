//! The page of `kinspline view`: the viewer's HTML, CSS and JavaScript (the workspace's
//! `viewer/` folder, embedded at build time) with the data injected as data only.
//!
//! The data go into `<script type="application/json">` as JSON whose every `<`, `>` and `&` is
//! written `\u003c`, `\u003e`, `\u0026`: the HTML parser cannot see a tag or the end of the
//! script inside it, whatever the input's text (body names, labels, file names), and
//! `JSON.parse` gives the text back unchanged. Numbers travel as little-endian
//! `Float32Array` / `Float64Array` bytes, regrouped into byte planes (byte k of column c of
//! every record together: the sign, exponent and high mantissa bytes of smooth data repeat),
//! all arrays one after the other in one stream, deflated (raw deflate, which the browser's
//! `DecompressionStream` inflates) and base64 encoded, not inside the JSON but in
//! `<script type="application/octet-stream" class="kinspline-blob">` elements of at most
//! [`BLOB_CHUNK_CHARS`] characters each, in order (base64 has no `<`, so it cannot end them).
//! The JSON's `packed` is `{"bytes": n, "deflated": m}` and names an array as
//! `{"offset": o, "bytes": n, "word": 4 or 8, "columns": c}` (its planes' place in the stream).

use std::io::Write as _;

use base64::Engine;
use flate2::write::DeflateEncoder;
use flate2::Compression;
use serde_json::{json, Value};

/// The viewer's page with its three placeholders (see `viewer/README.md`).
const TEMPLATE: &str = include_str!("../../../viewer/index.html");
/// The viewer's style sheet, inlined at `/*KINSPLINE_CSS*/`.
const CSS: &str = include_str!("../../../viewer/viewer.css");
/// The viewer's script, inlined at `/*KINSPLINE_JS*/`.
const JS: &str = include_str!("../../../viewer/viewer.js");

/// Placeholders of the template, in the order they appear in it.
const CSS_SLOT: &str = "/*KINSPLINE_CSS*/";
const DATA_SLOT: &str = "KINSPLINE_DATA";
const BLOBS_SLOT: &str = "<!--KINSPLINE_BLOBS-->";
const JS_SLOT: &str = "/*KINSPLINE_JS*/";

/// The page's size budget (bytes), as if deflate gained nothing: 50 bodies × 10⁴ frames of 11
/// floats (44 bytes, 58.7 as base64) fit; headless Chromium with software WebGL opens the load
/// benchmark's such page in 1.8 s (median, `viewer/README.md`). Larger pages open slowly and
/// strain a browser tab's memory.
pub const MAX_PAGE_BYTES: usize = 30 * 1024 * 1024;

/// Bytes of the page without its data: the template, style sheet and script.
pub fn shell_bytes() -> usize {
    TEMPLATE.len() + CSS.len() + JS.len()
}

/// Base64 characters per blob element (a multiple of 4, so every element but a blob's last
/// decodes on its own). Chromium's HTML parser appends a script element's text piece by piece
/// as the file arrives, copying what it has each time: one 30 MB element cost ≈ 0.6 s more to
/// parse than the same text in elements of this size (`viewer/README.md`, "Open time").
pub const BLOB_CHUNK_CHARS: usize = 256 * 1024;
/// Bytes of one blob element's tags and line break (for the size budget).
const BLOB_TAG_BYTES: usize = 64;

/// Deflate's worst case beyond the input: a stored block's 5-byte header per 16 KiB (miniz's
/// smallest stored block) and a few bytes of end, for data that do not compress at all.
fn deflated_bound(n: usize) -> usize {
    n + 5 * n.div_ceil(16 * 1024) + 16
}

/// Bytes in the page of a blob of `n` bytes at most (if deflate gains nothing): its base64
/// text and its elements' tags.
pub fn blob_page_bytes(n: usize) -> usize {
    let chars = deflated_bound(n).div_ceil(3) * 4;
    chars + chars.div_ceil(BLOB_CHUNK_CHARS).max(1) * BLOB_TAG_BYTES
}

/// The byte planes of `bytes`, records of `columns` words of `word` bytes: byte k of column c
/// of record i goes to `(k·columns + c)·records + i`.
fn byte_planes(bytes: &[u8], word: usize, columns: usize) -> Vec<u8> {
    let records = bytes.len() / (word * columns);
    let mut out = Vec::with_capacity(bytes.len());
    for k in 0..word {
        for c in 0..columns {
            out.extend((0..records).map(|i| bytes[(i * columns + c) * word + k]));
        }
    }
    out
}

/// The page's numeric arrays, gathered as byte planes into one stream (one inflate in the
/// browser: Chromium's `DecompressionStream` took 0.9 s for 150 streams where one of the same
/// bytes takes 0.4 s).
#[derive(Default)]
pub struct Blobs {
    planes: Vec<u8>,
}

/// The arrays' stream deflated and as base64: its JSON description and its text.
pub struct Packed {
    pub json: Value,
    text: String,
}

impl Blobs {
    /// `values` as `f32` (display precision: 7 digits), records of `columns` values; returns
    /// the JSON reference to them.
    pub fn f32(&mut self, values: &[f64], columns: usize) -> Value {
        self.push(values.iter().flat_map(|&v| (v as f32).to_le_bytes()).collect(), 4, columns)
    }

    /// `values` as `f64` (exact: key parameters), one column; returns the JSON reference.
    pub fn f64(&mut self, values: &[f64]) -> Value {
        self.push(values.iter().flat_map(|v| v.to_le_bytes()).collect(), 8, 1)
    }

    fn push(&mut self, bytes: Vec<u8>, word: usize, columns: usize) -> Value {
        assert_eq!(bytes.len() % (word * columns), 0, "whole records only");
        let reference = json!({ "offset": self.planes.len(), "bytes": bytes.len(), "word": word, "columns": columns });
        self.planes.extend(byte_planes(&bytes, word, columns));
        reference
    }

    /// The stream deflated, as base64.
    pub fn finish(self) -> Packed {
        let mut deflate = DeflateEncoder::new(Vec::with_capacity(self.planes.len() / 2), Compression::default());
        deflate.write_all(&self.planes).expect("writing to memory");
        let deflated = deflate.finish().expect("writing to memory");
        Packed {
            json: json!({ "bytes": self.planes.len(), "deflated": deflated.len() }),
            text: base64::engine::general_purpose::STANDARD.encode(deflated),
        }
    }
}

impl Packed {
    /// The blob elements: the text in pieces of [`BLOB_CHUNK_CHARS`] characters.
    fn write(&self, out: &mut String) {
        // Base64 is ASCII: every byte offset is a character boundary.
        let mut rest = self.text.as_str();
        while !rest.is_empty() {
            let (piece, tail) = rest.split_at(rest.len().min(BLOB_CHUNK_CHARS));
            out.push_str(r#"<script type="application/octet-stream" class="kinspline-blob">"#);
            out.push_str(piece);
            out.push_str("</script>\n");
            rest = tail;
        }
    }

    fn page_bytes(&self) -> usize {
        self.text.len() + self.text.len().div_ceil(BLOB_CHUNK_CHARS) * BLOB_TAG_BYTES
    }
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
pub fn page(data: &Value, blobs: &Packed) -> String {
    let (head, rest) = TEMPLATE.split_once(CSS_SLOT).expect("viewer/index.html has the CSS placeholder");
    let (middle, rest) = rest.split_once(DATA_SLOT).expect("viewer/index.html has the data placeholder");
    let (before_blobs, rest) = rest.split_once(BLOBS_SLOT).expect("viewer/index.html has the blobs placeholder");
    let (before_js, tail) = rest.split_once(JS_SLOT).expect("viewer/index.html has the script placeholder");
    let json = script_safe_json(data);
    let mut out = String::with_capacity(shell_bytes() + json.len() + blobs.page_bytes());
    for part in [head, CSS, middle, &json, before_blobs] {
        out.push_str(part);
    }
    blobs.write(&mut out);
    for part in [before_js, JS, tail] {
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
        let html = page(&json!({ "bodies": [{ "name": name }] }), &Blobs::default().finish());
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
        let html = page(
            &json!({ "title": "/*KINSPLINE_JS*/ KINSPLINE_DATA <!--KINSPLINE_BLOBS-->" }),
            &Blobs::default().finish(),
        );
        assert!(html.contains(r"/*KINSPLINE_JS*/ KINSPLINE_DATA \u003c!--KINSPLINE_BLOBS--\u003e"));
        assert_eq!(html.matches("function").count(), JS.matches("function").count());
    }

    /// The blob elements' texts, in page order.
    fn blob_elements(html: &str) -> Vec<&str> {
        let open = r#"<script type="application/octet-stream" class="kinspline-blob">"#;
        html.match_indices(open).map(|(at, _)| html[at + open.len()..].split_once("</script>").unwrap().0).collect()
    }

    /// The stream of a page's blob elements inflated, and one array's bytes from it with its
    /// byte planes undone (as viewer.js does).
    fn array(html: &str, reference: &Value) -> Vec<u8> {
        let mut deflated = Vec::new();
        for text in blob_elements(html) {
            deflated.extend(base64::engine::general_purpose::STANDARD.decode(text).unwrap());
        }
        let mut stream = Vec::new();
        std::io::Read::read_to_end(&mut flate2::read::DeflateDecoder::new(&deflated[..]), &mut stream).unwrap();
        let field = |k: &str| reference[k].as_u64().unwrap() as usize;
        let (offset, n, word, columns) = (field("offset"), field("bytes"), field("word"), field("columns"));
        let planes = &stream[offset..offset + n];
        let records = n / (word * columns);
        let mut bytes = vec![0; n];
        for (p, &v) in planes.iter().enumerate() {
            let (k, c, i) = (p / (columns * records), p / records % columns, p % records);
            bytes[(i * columns + c) * word + k] = v;
        }
        bytes
    }

    #[test]
    fn floats_round_trip_through_the_blob_elements() {
        let v = [0.0, -1.5, 1e-3, 12345.678, 7.0, -0.25];
        let mut blobs = Blobs::default();
        let r32 = blobs.f32(&v, 3);
        assert_eq!(r32, json!({ "offset": 0, "bytes": 24, "word": 4, "columns": 3 }));
        let r64 = blobs.f64(&v);
        assert_eq!(r64, json!({ "offset": 24, "bytes": 48, "word": 8, "columns": 1 }));
        let packed = blobs.finish();
        assert_eq!(packed.json["bytes"], 72);
        let html = page(&json!({}), &packed);
        assert!(html.len() - page(&json!({}), &Blobs::default().finish()).len() <= blob_page_bytes(72));
        let back: Vec<f64> = array(&html, &r64).chunks(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
        assert_eq!(back, v);
        let back: Vec<f32> = array(&html, &r32).chunks(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
        assert_eq!(back, v.map(|x| x as f32));
    }

    #[test]
    fn a_long_stream_is_split_into_elements_and_incompressible_data_stay_in_the_budget() {
        // Pseudo-random bits (deflate gains nothing) of 2.5 pieces' worth: three elements, the
        // first two exactly BLOB_CHUNK_CHARS long, the whole within blob_page_bytes.
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let values: Vec<f64> = (0..BLOB_CHUNK_CHARS / 4 * 3 * 5 / 2 / 8)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                f64::from_bits(x >> 2)
            })
            .collect();
        let mut blobs = Blobs::default();
        let reference = blobs.f64(&values);
        let html = page(&json!({}), &blobs.finish());
        let elements = blob_elements(&html);
        assert_eq!(elements.len(), 3);
        assert!(elements[..2].iter().all(|e| e.len() == BLOB_CHUNK_CHARS));
        let back: Vec<u64> =
            array(&html, &reference).chunks(8).map(|c| u64::from_le_bytes(c.try_into().unwrap())).collect();
        assert_eq!(back, values.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        let used = html.len() - page(&json!({}), &Blobs::default().finish()).len();
        assert!(used <= blob_page_bytes(values.len() * 8), "{used} > {}", blob_page_bytes(values.len() * 8));
    }
}
