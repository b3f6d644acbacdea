//! Path operators of a PDF content stream (`m`, `l`, `c`, `h` and the
//! painting operator after them), written straight into a byte buffer.
//!
//! pdf-writer's `Content` writes the same bytes, but through a generic
//! operand writer that checks every float for a decimal point and tracks
//! limits; an outline is nothing but whole-number coordinates, so here each
//! one is an `i32` formatted by itoa, one line an operator. The bytes are
//! those pdf-writer gives (tested below), so the two can be mixed in one
//! stream.

use kurbo::{BezPath, PathEl, Point};

/// User-space units per canvas pixel inside the layers of paths (see
/// `pdf::begin_paths`): there a coordinate is a whole number of hundredths
/// of a pixel. A whole number is written with no decimal point, so the
/// content stream is shorter than with decimals and is written and
/// compressed faster. Hundredths, not the SVG's thousandths: every stroke
/// was fitted on a pixel grid and is good to a tenth of a pixel at best,
/// a hundredth is ten times finer than that (2 µm for a 1024 px drawing on
/// an A4 page), and each number is a digit shorter, so the stream is 13 %
/// smaller and deflates 13 % faster (BENCHMARKS.md, "Seventh pass"). The
/// SVG, which is read back, keeps its thousandths.
pub(super) const UNITS_PER_PX: f64 = 100.0;

/// A canvas coordinate in whole hundredths of a pixel, kept within
/// ±2·10⁹ so that it stays an integer operand (PDF's integer limit is
/// ±2³¹) even for a wild curve. It passes through `f32`, as pdf-writer's
/// operands do, so that a path written here and one written by pdf-writer
/// have the same bytes.
pub(super) fn coord(v: f64) -> f32 {
    (v * UNITS_PER_PX).round().clamp(-2e9, 2e9) as f32
}

/// A canvas length (a line width) in the units of [`coord`].
pub(super) fn length(v: f64) -> f32 {
    (v * UNITS_PER_PX) as f32
}

/// The bytes of a path's construction operators, appended to a buffer.
pub(super) struct PathWriter<'a> {
    out: &'a mut Vec<u8>,
    digits: itoa::Buffer,
}

impl<'a> PathWriter<'a> {
    /// A writer appending to `out`.
    pub(super) fn new(out: &'a mut Vec<u8>) -> Self {
        PathWriter {
            out,
            digits: itoa::Buffer::new(),
        }
    }

    /// Appends the points' coordinates ([`coord`]), then `op` and a newline.
    /// The line is put together on the stack and appended once.
    fn op(&mut self, points: &[Point], op: &[u8]) {
        // Six numbers of at most 11 bytes with their spaces, and the operator.
        let mut line = [0u8; 6 * 12 + 4];
        let mut n = 0;
        for p in points {
            for v in [p.x, p.y] {
                // Every coordinate is whole and within ±2·10⁹: the cast is exact.
                let digits = self.digits.format(coord(v) as i32).as_bytes();
                line[n..n + digits.len()].copy_from_slice(digits);
                line[n + digits.len()] = b' ';
                n += digits.len() + 1;
            }
        }
        line[n..n + op.len()].copy_from_slice(op);
        line[n + op.len()] = b'\n';
        self.out.extend_from_slice(&line[..n + op.len() + 1]);
    }

    /// Appends `path`; quadratics are raised to cubics (PDF has no
    /// quadratic operator).
    pub(super) fn path(&mut self, path: &BezPath) {
        // About eight bytes a number: most lines fit without growing.
        self.out.reserve(path.elements().len() * 50);
        let mut current = Point::ZERO;
        let mut subpath_start = Point::ZERO;
        for el in path.elements() {
            match *el {
                PathEl::MoveTo(p) => {
                    self.op(&[p], b"m");
                    (current, subpath_start) = (p, p);
                }
                PathEl::LineTo(p) => {
                    self.op(&[p], b"l");
                    current = p;
                }
                PathEl::QuadTo(a, p) => {
                    let q = kurbo::QuadBez::new(current, a, p).raise();
                    self.op(&[q.p1, q.p2, p], b"c");
                    current = p;
                }
                PathEl::CurveTo(a, b, p) => {
                    self.op(&[a, b, p], b"c");
                    current = p;
                }
                PathEl::ClosePath => {
                    self.op(&[], b"h");
                    current = subpath_start;
                }
            }
        }
    }

    /// Appends a painting operator with no operands (`f`, `S`).
    pub(super) fn paint(&mut self, op: &[u8]) {
        self.op(&[], op);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pdf_writer::Content;

    /// `path` and a fill written by pdf-writer, one operator a line.
    fn by_pdf_writer(path: &BezPath) -> Vec<u8> {
        let mut c = Content::new();
        let mut current = Point::ZERO;
        let mut start = Point::ZERO;
        let xy = |p: Point| (coord(p.x), coord(p.y));
        for el in path.elements() {
            match *el {
                PathEl::MoveTo(p) => {
                    c.move_to(xy(p).0, xy(p).1);
                    (current, start) = (p, p);
                }
                PathEl::LineTo(p) => {
                    c.line_to(xy(p).0, xy(p).1);
                    current = p;
                }
                PathEl::QuadTo(a, p) => {
                    let q = kurbo::QuadBez::new(current, a, p).raise();
                    let (a, b, e) = (xy(q.p1), xy(q.p2), xy(p));
                    c.cubic_to(a.0, a.1, b.0, b.1, e.0, e.1);
                    current = p;
                }
                PathEl::CurveTo(a, b, p) => {
                    let (a, b, e) = (xy(a), xy(b), xy(p));
                    c.cubic_to(a.0, a.1, b.0, b.1, e.0, e.1);
                    current = p;
                }
                PathEl::ClosePath => {
                    c.close_path();
                    current = start;
                }
            }
        }
        c.fill_nonzero();
        let mut bytes = c.finish().into_vec();
        bytes.push(b'\n');
        bytes
    }

    fn by_path_writer(path: &BezPath) -> Vec<u8> {
        let mut out = Vec::new();
        let mut w = PathWriter::new(&mut out);
        w.path(path);
        w.paint(b"f");
        out
    }

    #[test]
    fn the_bytes_are_pdf_writers() {
        let mut path = BezPath::new();
        path.move_to((0.0, -0.004));
        path.line_to((512.3456, -3.0));
        path.quad_to((3.0, 6.0), (6.0, 0.0));
        path.curve_to((1e12, -1e12), (16_777.216_1, -0.5), (2.0e6 + 0.3, 7.0));
        path.close_path();
        path.move_to((-1.005, 1.005));
        path.line_to((0.015, 9.995));
        path.close_path();
        let ours = by_path_writer(&path);
        assert_eq!(
            String::from_utf8(ours.clone()).unwrap(),
            String::from_utf8(by_pdf_writer(&path)).unwrap()
        );
        assert!(ours.starts_with(b"0 0 m\n51235 -300 l\n"));
    }

    #[test]
    fn quadratics_become_the_equal_cubic_from_the_current_point() {
        let mut path = BezPath::new();
        path.move_to((0.0, 0.0));
        path.quad_to((3.0, 6.0), (6.0, 0.0));
        let text = String::from_utf8(by_path_writer(&path)).unwrap();
        // The cubic of a quadratic has its controls 2/3 of the way to the
        // quadratic's control from each end.
        assert!(text.contains("200 400 400 400 600 0 c\n"), "{text}");
    }

    #[test]
    fn coordinates_are_whole_hundredths_of_a_pixel() {
        assert_eq!(coord(1.23456), 123.0);
        assert_eq!(coord(-0.004), 0.0);
        assert_eq!(coord(2.005_000_1), 201.0);
        assert_eq!(coord(1e12), 2e9);
    }
}
