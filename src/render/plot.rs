//! Pen-plotter paths: the visible marks' centre lines, one pen per colour
//! (at the median width of its marks), joined where ends meet and ordered for little pen-up travel
//! (greedy nearest end with reversal, then 2-opt on the worst legs).

use crate::style::Mark;
use crate::Drawing;
use kurbo::{BezPath, PathEl, Point};

/// Ends closer than this many canvas pixels are joined without lifting the pen.
pub const JOIN_TOLERANCE: f64 = 1.0;

/// How many of the longest legs 2-opt tries to shorten, each pass.
const WORST_LEGS: usize = 1024;

/// One joined pen-down path.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotPath {
    /// The centre lines, end to end.
    pub curve: BezPath,
    /// The strokes it draws (indices into `Drawing::strokes`), in order.
    pub strokes: Vec<usize>,
}

/// One pen: its colour and width and its paths in drawing order.
#[derive(Clone, Debug, PartialEq)]
pub struct Pen {
    /// RGB colour.
    pub colour: [u8; 3],
    /// Line width in canvas pixels.
    pub width: f64,
    /// The paths, in the order the plotter draws them.
    pub paths: Vec<PlotPath>,
}

/// Everything a plotter draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// One entry per pen, in order of first use.
    pub pens: Vec<Pen>,
}

/// Pen travel of a plan, in canvas pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlotStats {
    /// Length drawn with the pen down.
    pub pen_down: f64,
    /// Travel with the pen up, from the origin to the last path's start.
    pub pen_up: f64,
    /// Number of pen-down paths.
    pub paths: usize,
    /// Number of pens.
    pub pens: usize,
}

/// One orientable piece to order: its curve and ends.
#[derive(Clone)]
struct Piece {
    curve: BezPath,
    stroke: usize,
    start: Point,
    end: Point,
}

/// A piece in the tour, maybe reversed.
#[derive(Clone, Copy)]
struct Visit {
    piece: usize,
    reversed: bool,
}

impl Visit {
    fn start(self, p: &[Piece]) -> Point {
        if self.reversed {
            p[self.piece].end
        } else {
            p[self.piece].start
        }
    }
    fn end(self, p: &[Piece]) -> Point {
        if self.reversed {
            p[self.piece].start
        } else {
            p[self.piece].end
        }
    }
}

fn ends(curve: &BezPath) -> Option<(Point, Point)> {
    let mut start = None;
    let mut end = None;
    for el in curve.elements() {
        match *el {
            PathEl::MoveTo(p) => {
                start.get_or_insert(p);
                end = Some(p);
            }
            PathEl::LineTo(p) | PathEl::QuadTo(_, p) | PathEl::CurveTo(_, _, p) => end = Some(p),
            PathEl::ClosePath => end = start,
        }
    }
    Some((start?, end?))
}

/// Plans the pen paths of the visible marks (the first pass of each).
pub fn plan(drawing: &Drawing, marks: &[Vec<Mark>], tolerance: f64) -> Plan {
    let mut pens: Vec<Pen> = Vec::new();
    let mut pieces_per_pen: Vec<Vec<Piece>> = Vec::new();
    let mut widths: Vec<Vec<f64>> = Vec::new();
    for ms in marks {
        let Some(m) = ms.first() else { continue };
        if !drawing.strokes[m.stroke].visible || m.opacity <= 0.0 {
            continue;
        }
        let pen = match pens.iter().position(|p| p.colour == m.colour) {
            Some(i) => i,
            None => {
                pens.push(Pen {
                    colour: m.colour,
                    width: m.width,
                    paths: Vec::new(),
                });
                pieces_per_pen.push(Vec::new());
                widths.push(Vec::new());
                pens.len() - 1
            }
        };
        widths[pen].push(m.width);
        for piece in &m.pieces {
            if let Some((start, end)) = ends(piece) {
                pieces_per_pen[pen].push(Piece {
                    curve: piece.clone(),
                    stroke: m.stroke,
                    start,
                    end,
                });
            }
        }
    }
    for ((pen, pieces), mut w) in pens.iter_mut().zip(pieces_per_pen).zip(widths) {
        // One pen per colour; its width is the median of its marks' widths.
        w.sort_by(f64::total_cmp);
        pen.width = w[w.len() / 2];
        let mut tour = greedy(&pieces);
        two_opt(&pieces, &mut tour);
        pen.paths = join(&pieces, &tour, tolerance);
    }
    Plan { pens }
}

/// Greedy nearest end: from the origin, always the closest unused end,
/// entering a piece from whichever end is closer.
fn greedy(pieces: &[Piece]) -> Vec<Visit> {
    let cell = grid_cell(pieces);
    let mut grid = Grid::new(pieces, cell);
    let mut at = Point::ORIGIN;
    let mut tour = Vec::with_capacity(pieces.len());
    while let Some((piece, reversed)) = grid.nearest(at, pieces) {
        grid.remove(piece, pieces);
        let v = Visit { piece, reversed };
        at = v.end(pieces);
        tour.push(v);
    }
    tour
}

/// 2-opt on the longest legs: reversing visits i+1..=j replaces legs
/// (e_i → s_{i+1}) and (e_j → s_{j+1}) with (e_i → e_j) and (s_{i+1} → s_{j+1}).
fn two_opt(pieces: &[Piece], tour: &mut [Visit]) {
    let n = tour.len();
    if n < 3 {
        return;
    }
    for _ in 0..30 {
        let leg = |tour: &[Visit], i: usize| -> f64 {
            let from = if i == 0 {
                Point::ORIGIN
            } else {
                tour[i - 1].end(pieces)
            };
            from.distance(tour[i].start(pieces))
        };
        // Legs are named by the visit they lead into.
        let mut legs: Vec<usize> = (1..n).collect();
        legs.sort_by(|&a, &b| leg(tour, b).total_cmp(&leg(tour, a)).then(a.cmp(&b)));
        legs.truncate(WORST_LEGS);
        let mut improved = false;
        for &a in &legs {
            // Reverse a..=b for the b that saves most.
            let ea = tour[a - 1].end(pieces);
            let sa = tour[a].start(pieces);
            let before = ea.distance(sa);
            let mut best = (0.0, 0);
            for b in a..n {
                let eb = tour[b].end(pieces);
                let (old_next, new_next) = if b + 1 < n {
                    let sn = tour[b + 1].start(pieces);
                    (eb.distance(sn), sa.distance(sn))
                } else {
                    (0.0, 0.0)
                };
                let gain = before + old_next - ea.distance(eb) - new_next;
                if gain > best.0 + 1e-9 {
                    best = (gain, b);
                }
            }
            if best.0 > 0.0 {
                let b = best.1;
                tour[a..=b].reverse();
                for v in &mut tour[a..=b] {
                    v.reversed = !v.reversed;
                }
                improved = true;
            }
        }
        if !improved {
            break;
        }
    }
}

/// The tour as paths: consecutive visits whose ends meet within
/// `tolerance` become one path.
fn join(pieces: &[Piece], tour: &[Visit], tolerance: f64) -> Vec<PlotPath> {
    let mut paths: Vec<PlotPath> = Vec::new();
    let mut last_end: Option<Point> = None;
    for &v in tour {
        let p = &pieces[v.piece];
        let curve = if v.reversed {
            p.curve.reverse_subpaths()
        } else {
            p.curve.clone()
        };
        let joins = last_end.is_some_and(|e| e.distance(v.start(pieces)) <= tolerance);
        match paths.last_mut().filter(|_| joins) {
            Some(path) => {
                for el in curve.elements() {
                    match *el {
                        PathEl::MoveTo(q) => path.curve.line_to(q),
                        other => path.curve.push(other),
                    }
                }
                if path.strokes.last() != Some(&p.stroke) {
                    path.strokes.push(p.stroke);
                }
            }
            None => paths.push(PlotPath {
                curve,
                strokes: vec![p.stroke],
            }),
        }
        last_end = Some(v.end(pieces));
    }
    paths
}

impl Plan {
    /// Pen-down and pen-up lengths.
    pub fn stats(&self) -> PlotStats {
        let mut s = PlotStats {
            pens: self.pens.len(),
            ..PlotStats::default()
        };
        for pen in &self.pens {
            let mut at = Point::ORIGIN;
            for path in &pen.paths {
                if let Some((start, end)) = ends(&path.curve) {
                    s.pen_up += at.distance(start);
                    at = end;
                }
                s.pen_down += drawn_length(&path.curve);
                s.paths += 1;
            }
        }
        s
    }

    /// The constant-width, untapered mark a raster preview draws for a pen path.
    pub fn preview_mark(pen: &Pen, path: &PlotPath, template: &Mark) -> Mark {
        Mark {
            stroke: path.strokes.first().copied().unwrap_or(0),
            pass: 0,
            colour: pen.colour,
            opacity: 1.0,
            width: pen.width,
            profile: Vec::new(),
            centre: path.curve.clone(),
            pieces: vec![path.curve.clone()],
            closed: false,
            brush: crate::style::Brush {
                taper: 0.0,
                ..template.brush
            },
        }
    }
}

/// Length of a path including its joining lines (the pen stays down).
fn drawn_length(curve: &BezPath) -> f64 {
    use kurbo::ParamCurveArclen;
    curve.segments().map(|s| s.arclen(1e-2)).sum()
}

fn grid_cell(pieces: &[Piece]) -> f64 {
    let (mut lo, mut hi) = (
        Point::new(f64::MAX, f64::MAX),
        Point::new(f64::MIN, f64::MIN),
    );
    for p in pieces {
        for q in [p.start, p.end] {
            lo = Point::new(lo.x.min(q.x), lo.y.min(q.y));
            hi = Point::new(hi.x.max(q.x), hi.y.max(q.y));
        }
    }
    let area = ((hi.x - lo.x).max(1.0)) * ((hi.y - lo.y).max(1.0));
    (area / pieces.len().max(1) as f64).sqrt().max(1.0)
}

/// A uniform grid of piece ends for nearest-end queries.
struct Grid {
    cell: f64,
    cells: std::collections::HashMap<(i64, i64), Vec<(usize, bool)>>,
    left: usize,
}

impl Grid {
    fn key(&self, p: Point) -> (i64, i64) {
        (
            (p.x / self.cell).floor() as i64,
            (p.y / self.cell).floor() as i64,
        )
    }

    fn new(pieces: &[Piece], cell: f64) -> Grid {
        let mut g = Grid {
            cell,
            cells: Default::default(),
            left: pieces.len(),
        };
        for (i, p) in pieces.iter().enumerate() {
            let (a, b) = (g.key(p.start), g.key(p.end));
            g.cells.entry(a).or_default().push((i, false));
            g.cells.entry(b).or_default().push((i, true));
        }
        g
    }

    fn remove(&mut self, piece: usize, pieces: &[Piece]) {
        let p = &pieces[piece];
        for q in [p.start, p.end] {
            let k = self.key(q);
            if let Some(v) = self.cells.get_mut(&k) {
                v.retain(|e| e.0 != piece);
            }
        }
        self.left -= 1;
    }

    /// The closest end to `at`: (piece, whether it is entered at its end).
    fn nearest(&self, at: Point, pieces: &[Piece]) -> Option<(usize, bool)> {
        if self.left == 0 {
            return None;
        }
        let (cx, cy) = self.key(at);
        let mut best: Option<(f64, usize, bool)> = None;
        for r in 0i64.. {
            // Ring r of cells around (cx, cy); stop once no closer end can lie beyond.
            if let Some((d, _, _)) = best {
                if d < (r as f64 - 1.0).max(0.0) * self.cell {
                    break;
                }
            }
            for dx in -r..=r {
                for dy in -r..=r {
                    if dx.abs() != r && dy.abs() != r {
                        continue;
                    }
                    let Some(v) = self.cells.get(&(cx + dx, cy + dy)) else {
                        continue;
                    };
                    for &(i, at_end) in v {
                        let q = if at_end {
                            pieces[i].end
                        } else {
                            pieces[i].start
                        };
                        let d = at.distance(q);
                        let better = match best {
                            None => true,
                            Some((bd, bi, be)) => d < bd || (d == bd && (i, at_end) < (bi, be)),
                        };
                        if better {
                            best = Some((d, i, at_end));
                        }
                    }
                }
            }
            if r > 1_000_000 {
                break;
            }
        }
        best.map(|(_, i, at_end)| (i, at_end))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn piece(a: (f64, f64), b: (f64, f64), stroke: usize) -> Piece {
        let mut curve = BezPath::new();
        curve.move_to(a);
        curve.line_to(b);
        Piece {
            curve,
            stroke,
            start: a.into(),
            end: b.into(),
        }
    }

    #[test]
    fn greedy_reverses_pieces_to_follow_a_chain() {
        // A shuffled, partly reversed chain along y = 0: the best order
        // walks it from the origin with no pen-up travel at all.
        let pieces = vec![
            piece((3.0, 0.0), (2.0, 0.0), 0),
            piece((0.0, 0.0), (1.0, 0.0), 1),
            piece((3.0, 0.0), (4.0, 0.0), 2),
            piece((1.0, 0.0), (2.0, 0.0), 3),
        ];
        let mut tour = greedy(&pieces);
        two_opt(&pieces, &mut tour);
        let order: Vec<usize> = tour.iter().map(|v| v.piece).collect();
        assert_eq!(order, vec![1, 3, 0, 2]);
        let paths = join(&pieces, &tour, 1e-6);
        assert_eq!(paths.len(), 1, "one pen-down path");
        assert_eq!(paths[0].strokes, vec![1, 3, 0, 2]);
    }

    #[test]
    fn two_opt_repairs_a_greedy_detour() {
        // Four unit segments at the corners of a row where greedy, taking
        // the nearest end each time, goes back and forth; the best order
        // sweeps left to right.
        let pieces = vec![
            piece((0.0, 0.0), (0.0, 1.0), 0),
            piece((10.0, 1.0), (10.0, 0.0), 1),
            piece((5.0, 0.0), (5.0, 1.0), 2),
            piece((15.0, 1.0), (15.0, 0.0), 3),
        ];
        let mut tour = greedy(&pieces);
        two_opt(&pieces, &mut tour);
        let order: Vec<usize> = tour.iter().map(|v| v.piece).collect();
        assert_eq!(order, vec![0, 2, 1, 3]);
        let up: f64 = (1..tour.len())
            .map(|i| tour[i - 1].end(&pieces).distance(tour[i].start(&pieces)))
            .sum();
        assert!(
            (up - 15.0).abs() < 1e-9,
            "pen-up {up}: the best is three legs of 5"
        );
    }
}
