//! The font for labels: a TrueType font found on the machine (no font is bundled). The first
//! existing file of `KINSPLINE_FONT` and [`CANDIDATES`] is registered for plotters'
//! `sans-serif` family; `.ci/run` installs Debian's `fonts-dejavu-core` so CI always has one.

use std::sync::OnceLock;

use crate::PlotError;

/// Where common sans-serif fonts live on Linux, macOS and Windows.
pub const CANDIDATES: [&str; 8] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/truetype/freefont/FreeSans.ttf",
    "/usr/share/fonts/noto/NotoSans-Regular.ttf",
    "/System/Library/Fonts/Supplemental/Arial.ttf",
    "C:\\Windows\\Fonts\\arial.ttf",
];

static REGISTERED: OnceLock<Result<String, String>> = OnceLock::new();

/// The `font-family` written into SVG files: the registered font's family when it is one of
/// [`CANDIDATES`] (so a viewer with that font draws the text as it was measured), then the
/// generic `sans-serif`.
pub fn svg_family() -> String {
    let known = [
        ("DejaVuSans", "DejaVu Sans"),
        ("LiberationSans", "Liberation Sans"),
        ("FreeSans", "FreeSans"),
        ("NotoSans", "Noto Sans"),
        ("Arial", "Arial"),
        ("arial", "Arial"),
    ];
    let path = REGISTERED.get().and_then(|r| r.as_ref().ok()).map(String::as_str).unwrap_or("");
    let stem = std::path::Path::new(path).file_stem().and_then(|s| s.to_str()).unwrap_or("");
    match known.iter().find(|(k, _)| stem.starts_with(k)) {
        Some((_, family)) => format!("{family}, sans-serif"),
        None => "sans-serif".into(),
    }
}

/// Registers the font once; the error says how to provide one.
pub fn ensure_registered() -> Result<(), PlotError> {
    let r = REGISTERED.get_or_init(|| {
        let env = std::env::var("KINSPLINE_FONT").ok();
        for path in env.iter().map(String::as_str).chain(CANDIDATES) {
            if let Ok(bytes) = std::fs::read(path) {
                // plotters keeps a 'static reference to the font data.
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                for style in [plotters::style::FontStyle::Normal, plotters::style::FontStyle::Bold] {
                    if plotters::style::register_font("sans-serif", style, bytes).is_err() {
                        return Err(format!("{path}: not a usable TrueType font"));
                    }
                }
                return Ok(path.to_string());
            }
        }
        Err(format!(
            "no TrueType font found (looked at {}); install one (e.g. Debian's fonts-dejavu-core) or set KINSPLINE_FONT=/path/to/font.ttf",
            CANDIDATES[0]
        ))
    });
    r.as_ref().map(|_| ()).map_err(|e| PlotError::Font(e.clone()))
}
