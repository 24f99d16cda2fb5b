//! Colours: one per configuration, the same in every figure.

use plotters::style::RGBColor;

/// The colour of a configuration by name (an `auto:` choice takes the colour of `auto`).
pub fn colour_of(name: &str) -> RGBColor {
    let key = name.split([':', ' ', '(']).next().unwrap_or(name);
    match key {
        "paper" => RGBColor(214, 39, 40),
        "time-aware" => RGBColor(31, 119, 180),
        "time-aware-helical" => RGBColor(148, 103, 189),
        "c2" => RGBColor(44, 160, 44),
        "c2-natural" => RGBColor(23, 190, 207),
        "time-aware+cubic" => RGBColor(140, 86, 75),
        "screw" => RGBColor(255, 127, 14),
        "auto" | "default" => RGBColor(0, 0, 0),
        "gold" => RGBColor(90, 90, 90),
        _ => {
            // Any other name: a stable colour from its bytes.
            let h = name.bytes().fold(7u32, |h, b| h.wrapping_mul(31).wrapping_add(b as u32));
            RGBColor((h & 0x7f) as u8 + 40, ((h >> 8) & 0x7f) as u8 + 40, ((h >> 16) & 0x7f) as u8 + 40)
        }
    }
}

/// Colours of the x, y and z components (and body axes): red, green, blue.
pub const XYZ: [RGBColor; 3] = [RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(31, 119, 180)];

/// Grey of interpolated poses (as the paper's Fig. 2).
pub const INTERPOLATED: RGBColor = RGBColor(160, 160, 160);
