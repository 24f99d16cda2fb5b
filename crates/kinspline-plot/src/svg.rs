//! An SVG backend for plotters with sub-pixel coordinates.
//!
//! plotters hands backends whole-pixel coordinates, so `plotters-svg` writes every point rounded
//! to a pixel (staircase curves). This backend is given a canvas [`SUBDIVISION`] times larger
//! than the picture and writes each coordinate divided by it: positions, stroke widths, radii and
//! font sizes keep 1/[`SUBDIVISION`] of a pixel. Its output otherwise follows `plotters-svg`
//! (the same elements and text anchors), with round line joins for the curves.

use std::fmt::Write as _;

use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind, FontStyle,
    FontTransform,
};

/// Backend pixels per picture pixel: coordinates keep 1/20 px (two decimals).
pub const SUBDIVISION: u32 = 20;

/// Writes SVG into a string; the canvas is `SUBDIVISION` × the picture's size.
pub struct FineSvg<'a> {
    out: &'a mut String,
    size: (u32, u32),
    open: bool,
}

#[derive(Debug)]
/// The error of [`FineSvg`], which writes into a string and cannot fail.
pub struct Never;

impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SVG writing cannot fail")
    }
}

impl std::error::Error for Never {}

type R = Result<(), DrawingErrorKind<Never>>;

/// A coordinate in picture pixels, with no needless decimals.
fn c(v: i32) -> String {
    num(v as f64 / SUBDIVISION as f64)
}

fn num(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

fn colour(c: BackendColor) -> String {
    let (r, g, b) = c.rgb;
    format!("#{r:02X}{g:02X}{b:02X}")
}

fn escape(buf: &mut String, value: &str) {
    for ch in value.chars() {
        match ch {
            '<' => buf.push_str("&lt;"),
            '>' => buf.push_str("&gt;"),
            '&' => buf.push_str("&amp;"),
            '"' => buf.push_str("&quot;"),
            '\'' => buf.push_str("&apos;"),
            other => buf.push(other),
        }
    }
}

impl<'a> FineSvg<'a> {
    /// A picture of `size` pixels; `physical` is its width and height as written in the
    /// `<svg>` element (e.g. `4in`), or `None` for pixels.
    pub fn new(out: &'a mut String, size: (u32, u32), physical: Option<(String, String)>) -> Self {
        let (w, h) = physical.unwrap_or_else(|| (size.0.to_string(), size.1.to_string()));
        writeln!(
            out,
            "<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {} {}\" xmlns=\"http://www.w3.org/2000/svg\">",
            size.0, size.1
        )
        .ok();
        FineSvg { out, size: (size.0 * SUBDIVISION, size.1 * SUBDIVISION), open: true }
    }

    fn element(&mut self, tag: &str, attrs: &[(&str, String)]) {
        self.out.push('<');
        self.out.push_str(tag);
        for (k, v) in attrs {
            self.out.push(' ');
            self.out.push_str(k);
            self.out.push_str("=\"");
            escape(self.out, v);
            self.out.push('"');
        }
        self.out.push_str("/>\n");
    }

    fn points(path: impl IntoIterator<Item = BackendCoord>) -> String {
        let mut s = String::new();
        for (x, y) in path {
            if !s.is_empty() {
                s.push(' ');
            }
            write!(s, "{},{}", c(x), c(y)).ok();
        }
        s
    }
}

fn opacity(c: BackendColor) -> String {
    num(c.alpha)
}

impl DrawingBackend for FineSvg<'_> {
    type ErrorType = Never;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> R {
        Ok(())
    }

    fn present(&mut self) -> R {
        if self.open {
            self.out.push_str("</svg>\n");
            self.open = false;
        }
        Ok(())
    }

    fn draw_pixel(&mut self, p: BackendCoord, col: BackendColor) -> R {
        if col.alpha == 0.0 {
            return Ok(());
        }
        let one = c(1);
        self.element(
            "rect",
            &[
                ("x", c(p.0)),
                ("y", c(p.1)),
                ("width", one.clone()),
                ("height", one),
                ("stroke", "none".into()),
                ("opacity", opacity(col)),
                ("fill", colour(col)),
            ],
        );
        Ok(())
    }

    fn draw_line<S: BackendStyle>(&mut self, from: BackendCoord, to: BackendCoord, style: &S) -> R {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        self.element(
            "line",
            &[
                ("opacity", opacity(style.color())),
                ("stroke", colour(style.color())),
                ("stroke-width", c(style.stroke_width() as i32)),
                ("x1", c(from.0)),
                ("y1", c(from.1)),
                ("x2", c(to.0)),
                ("y2", c(to.1)),
            ],
        );
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(&mut self, ul: BackendCoord, br: BackendCoord, style: &S, fill: bool) -> R {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (f, s) = if fill { (colour(style.color()), "none".into()) } else { ("none".into(), colour(style.color())) };
        let mut attrs = vec![
            ("x", c(ul.0)),
            ("y", c(ul.1)),
            ("width", c(br.0 - ul.0)),
            ("height", c(br.1 - ul.1)),
            ("opacity", opacity(style.color())),
            ("fill", f),
            ("stroke", s),
        ];
        if !fill {
            attrs.push(("stroke-width", c(style.stroke_width() as i32)));
        }
        self.element("rect", &attrs);
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(&mut self, path: I, style: &S) -> R {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        self.element(
            "polyline",
            &[
                ("fill", "none".into()),
                ("opacity", opacity(style.color())),
                ("stroke", colour(style.color())),
                ("stroke-width", c(style.stroke_width() as i32)),
                ("stroke-linejoin", "round".into()),
                ("points", Self::points(path)),
            ],
        );
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(&mut self, path: I, style: &S) -> R {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        self.element(
            "polygon",
            &[("opacity", opacity(style.color())), ("fill", colour(style.color())), ("points", Self::points(path))],
        );
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(&mut self, centre: BackendCoord, radius: u32, style: &S, fill: bool) -> R {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (s, f) = if fill { ("none".into(), colour(style.color())) } else { (colour(style.color()), "none".into()) };
        self.element(
            "circle",
            &[
                ("cx", c(centre.0)),
                ("cy", c(centre.1)),
                ("r", c(radius as i32)),
                ("opacity", opacity(style.color())),
                ("fill", f),
                ("stroke", s),
                ("stroke-width", c(style.stroke_width() as i32)),
            ],
        );
        Ok(())
    }

    fn draw_text<S: BackendTextStyle>(&mut self, text: &str, style: &S, pos: BackendCoord) -> R {
        let col = style.color();
        if col.alpha == 0.0 {
            return Ok(());
        }
        let anchor = match style.anchor().h_pos {
            HPos::Left => "start",
            HPos::Right => "end",
            HPos::Center => "middle",
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => "0.76em",
            VPos::Center => "0.5ex",
            VPos::Bottom => "-0.5ex",
        };
        let (x, y) = (c(pos.0), c(pos.1));
        let mut attrs = vec![
            ("x", x.clone()),
            ("y", y.clone()),
            ("dy", dy.to_string()),
            ("text-anchor", anchor.to_string()),
            ("font-family", crate::font::svg_family()),
            // plotters' sizes are 1.24 em (as plotters-svg writes them).
            ("font-size", num(style.size() / 1.24 / SUBDIVISION as f64)),
            ("opacity", opacity(col)),
            ("fill", colour(col)),
        ];
        match style.style() {
            FontStyle::Normal => {}
            FontStyle::Bold => attrs.push(("font-weight", "bold".into())),
            other => attrs.push(("font-style", other.as_str().into())),
        }
        let angle = match style.transform() {
            FontTransform::Rotate90 => Some(90),
            FontTransform::Rotate180 => Some(180),
            FontTransform::Rotate270 => Some(270),
            _ => None,
        };
        if let Some(a) = angle {
            attrs.push(("transform", format!("rotate({a}, {x}, {y})")));
        }
        self.out.push_str("<text");
        for (k, v) in &attrs {
            self.out.push(' ');
            self.out.push_str(k);
            self.out.push_str("=\"");
            escape(self.out, v);
            self.out.push('"');
        }
        self.out.push_str(">\n");
        escape(self.out, text);
        self.out.push_str("\n</text>\n");
        Ok(())
    }
}
