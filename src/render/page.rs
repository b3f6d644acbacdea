//! Physical size: where the drawing's pixel canvas lies on a page in mm,
//! from `--page A4|A3|A5|letter|WxHmm` (fitted inside the margin) or
//! `--width 120mm`. Without either, one canvas pixel is 1/96 inch.

use crate::{Error, Result};

/// Millimetres per inch.
pub const MM_PER_INCH: f64 = 25.4;

/// What physical size was asked for.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum PhysicalSize {
    /// None: 96 canvas pixels per inch, page = canvas.
    #[default]
    Pixels,
    /// The drawing this many mm wide; the page is the drawing.
    Width(f64),
    /// A page of this width × height in mm; the drawing is fitted inside the
    /// margin and centred.
    Page(f64, f64),
    /// This many mm per canvas pixel (a drawing to scale); the page is the
    /// drawing.
    Scale(f64),
    /// A page of this width × height in mm with the drawing at this many mm
    /// per canvas pixel, centred; it must fit inside the margin.
    PageAtScale(f64, f64, f64),
}

impl PhysicalSize {
    /// Parses `A4`, `A3`, `A5`, `letter` or `210x297mm` (case-insensitive).
    pub fn parse_page(text: &str) -> Result<PhysicalSize> {
        let t = text.trim().to_ascii_lowercase();
        let (w, h) = match t.as_str() {
            "a3" => (297.0, 420.0),
            "a4" => (210.0, 297.0),
            "a5" => (148.0, 210.0),
            "letter" => (215.9, 279.4),
            _ => {
                let body = t.strip_suffix("mm").ok_or_else(|| bad_page(text))?;
                let (a, b) = body.split_once('x').ok_or_else(|| bad_page(text))?;
                (
                    length(a).ok_or_else(|| bad_page(text))?,
                    length(b).ok_or_else(|| bad_page(text))?,
                )
            }
        };
        Ok(PhysicalSize::Page(w, h))
    }

    /// Parses a width `120mm`, `12cm` or `4.5in`.
    pub fn parse_width(text: &str) -> Result<PhysicalSize> {
        let t = text.trim().to_ascii_lowercase();
        let (body, factor) = if let Some(b) = t.strip_suffix("mm") {
            (b, 1.0)
        } else if let Some(b) = t.strip_suffix("cm") {
            (b, 10.0)
        } else if let Some(b) = t.strip_suffix("in") {
            (b, MM_PER_INCH)
        } else {
            (t.as_str(), f64::NAN)
        };
        length(body)
            .map(|v| v * factor)
            .filter(|v| v.is_finite())
            .map(PhysicalSize::Width)
            .ok_or_else(|| {
                Error::BadParameter(format!(
                    "--width `{text}`: expected a length such as 120mm, 12cm or 4.5in"
                ))
            })
    }
}

fn length(text: &str) -> Option<f64> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0 && *v <= 100_000.0)
}

fn bad_page(text: &str) -> Error {
    Error::BadParameter(format!(
        "--page `{text}`: use A4, A3, A5, letter or WxHmm (e.g. 200x150mm)"
    ))
}

/// The canvas placed on a page.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Page width in mm.
    pub page_width: f64,
    /// Page height in mm.
    pub page_height: f64,
    /// Left edge of the canvas on the page, mm.
    pub left: f64,
    /// Top edge of the canvas on the page, mm.
    pub top: f64,
    /// Millimetres per canvas pixel.
    pub mm_per_px: f64,
    /// True when a physical size was asked for (the SVG then says mm).
    pub physical: bool,
}

impl Placement {
    /// Places a `width`×`height` px canvas for `size` with `margin` mm.
    pub fn new(width: u32, height: u32, size: PhysicalSize, margin: f64) -> Result<Placement> {
        let (w, h) = (f64::from(width.max(1)), f64::from(height.max(1)));
        Ok(match size {
            PhysicalSize::Pixels => {
                let s = MM_PER_INCH / 96.0;
                Placement {
                    page_width: w * s,
                    page_height: h * s,
                    left: 0.0,
                    top: 0.0,
                    mm_per_px: s,
                    physical: false,
                }
            }
            PhysicalSize::Width(mm) => Placement {
                page_width: mm,
                page_height: h * mm / w,
                left: 0.0,
                top: 0.0,
                mm_per_px: mm / w,
                physical: true,
            },
            PhysicalSize::Page(pw, ph) => {
                let (aw, ah) = (pw - 2.0 * margin, ph - 2.0 * margin);
                if !(margin >= 0.0 && aw > 0.0 && ah > 0.0) {
                    return Err(Error::BadParameter(format!(
                        "--margin {margin} mm leaves no room on a {pw}×{ph} mm page"
                    )));
                }
                let s = (aw / w).min(ah / h);
                centred(pw, ph, w, h, s)
            }
            PhysicalSize::Scale(s) => {
                check_scale(s)?;
                Placement {
                    page_width: w * s,
                    page_height: h * s,
                    left: 0.0,
                    top: 0.0,
                    mm_per_px: s,
                    physical: true,
                }
            }
            PhysicalSize::PageAtScale(pw, ph, s) => {
                check_scale(s)?;
                let (dw, dh) = (w * s, h * s);
                if !(margin >= 0.0
                    && dw <= pw - 2.0 * margin + 1e-9
                    && dh <= ph - 2.0 * margin + 1e-9)
                {
                    return Err(Error::BadParameter(format!(
                        "at this --model-scale the drawing is {dw:.1}×{dh:.1} mm, larger than the \
                         {pw}×{ph} mm page inside its {margin} mm margin (a smaller --size or scale fits)"
                    )));
                }
                centred(pw, ph, w, h, s)
            }
        })
    }

    /// Canvas pixels per mm.
    pub fn px_per_mm(&self) -> f64 {
        1.0 / self.mm_per_px
    }

    /// The whole page in canvas pixels as (x, y, width, height), the canvas
    /// at the origin: the SVG's viewBox and the paper layer's rect.
    pub fn page_in_canvas(&self) -> [f64; 4] {
        let px = |mm: f64| mm / self.mm_per_px;
        [
            px(-self.left),
            px(-self.top),
            px(self.page_width),
            px(self.page_height),
        ]
    }
}

/// A `w`×`h` px canvas at `s` mm a pixel, centred on a `pw`×`ph` mm page.
fn centred(pw: f64, ph: f64, w: f64, h: f64, s: f64) -> Placement {
    Placement {
        page_width: pw,
        page_height: ph,
        left: (pw - w * s) / 2.0,
        top: (ph - h * s) / 2.0,
        mm_per_px: s,
        physical: true,
    }
}

/// A scale must be positive and finite.
fn check_scale(s: f64) -> Result<()> {
    if s.is_finite() && s > 0.0 {
        Ok(())
    } else {
        Err(Error::BadParameter(format!(
            "a drawing scale of {s} mm per pixel is out of range"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pages_parse_and_fit_inside_the_margin() {
        assert_eq!(
            PhysicalSize::parse_page("A4").unwrap(),
            PhysicalSize::Page(210.0, 297.0)
        );
        assert_eq!(
            PhysicalSize::parse_page("200x150mm").unwrap(),
            PhysicalSize::Page(200.0, 150.0)
        );
        assert!(PhysicalSize::parse_page("B7").is_err());
        let p = Placement::new(100, 100, PhysicalSize::Page(210.0, 297.0), 10.0).unwrap();
        assert!((p.mm_per_px - 1.9).abs() < 1e-12);
        assert!((p.left - 10.0).abs() < 1e-12 && (p.top - 53.5).abs() < 1e-12);
        assert!(Placement::new(1, 1, PhysicalSize::Page(10.0, 10.0), 5.0).is_err());
    }

    #[test]
    fn a_scale_sets_the_page_or_is_centred_on_one_it_fits() {
        let p = Placement::new(200, 100, PhysicalSize::Scale(0.5), 10.0).unwrap();
        assert_eq!(
            (p.page_width, p.page_height, p.mm_per_px),
            (100.0, 50.0, 0.5)
        );
        let p =
            Placement::new(200, 100, PhysicalSize::PageAtScale(210.0, 297.0, 0.5), 10.0).unwrap();
        assert_eq!((p.left, p.top, p.mm_per_px), (55.0, 123.5, 0.5));
        let e = Placement::new(200, 100, PhysicalSize::PageAtScale(100.0, 100.0, 0.5), 10.0);
        assert!(e.unwrap_err().to_string().contains("--model-scale"));
        assert!(Placement::new(1, 1, PhysicalSize::Scale(f64::NAN), 0.0).is_err());
    }

    #[test]
    fn widths_parse_in_several_units() {
        assert_eq!(
            PhysicalSize::parse_width("120mm").unwrap(),
            PhysicalSize::Width(120.0)
        );
        assert_eq!(
            PhysicalSize::parse_width("2in").unwrap(),
            PhysicalSize::Width(50.8)
        );
        assert!(PhysicalSize::parse_width("120").is_err());
        let p = Placement::new(200, 100, PhysicalSize::Width(120.0), 10.0).unwrap();
        assert_eq!(
            (p.page_width, p.page_height, p.mm_per_px),
            (120.0, 60.0, 0.6)
        );
    }
}
