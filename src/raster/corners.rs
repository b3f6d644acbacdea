//! Splitting extracted paths where they turn sharply, so that each stroke is
//! one smooth line.
//!
//! The paper takes a cluster's shortest path as "a smooth line stroke"
//! (§4.2.2). In textured regions bridged clusters grow large, and the path
//! between their farthest pair zig-zags through many edges; its mean feature
//! scale and blurriness (§5.2–5.3) then describe none of them, and a strong
//! contour inside it can be dropped with the clutter. Cutting the path at
//! sharp corners gives strokes that each follow one edge and are judged on
//! their own.

/// Half-width, in path points, of the window over which turning is measured.
const WINDOW: usize = 4;

/// One piece of a path cut at its corners: the points `from..=to`, running
/// on past the end of a closed path to its start when `to < from`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Piece {
    /// Index of the piece's first point.
    pub from: usize,
    /// Index of the piece's last point.
    pub to: usize,
}

/// Where a path (its `points`, one per pixel; `closed` for a loop) is cut:
/// at every point where the direction turns by more than `max_turn_deg`
/// between the `WINDOW` points before and after it (a local maximum of the
/// turn). `None` when the path stays whole. A closed path with a corner
/// becomes open pieces starting and ending at corners. Pieces share their
/// corner point. The caller cuts (see [`super::extract`]).
pub fn corner_pieces(points: &[[f32; 2]], closed: bool, max_turn_deg: f32) -> Option<Vec<Piece>> {
    let n = points.len();
    if max_turn_deg >= 180.0 || n < 2 * WINDOW + 2 {
        return None;
    }
    let cos_max = max_turn_deg.to_radians().cos();
    let at = |i: isize| -> Option<[f32; 2]> {
        if closed {
            Some(points[i.rem_euclid(n as isize) as usize])
        } else if i >= 0 && (i as usize) < n {
            Some(points[i as usize])
        } else {
            None
        }
    };
    // cos of the turn at each point (1 = straight); ends of open paths are 1.
    let turn: Vec<f32> = (0..n as isize)
        .map(|i| {
            let (Some(a), Some(b), Some(c)) =
                (at(i - WINDOW as isize), at(i), at(i + WINDOW as isize))
            else {
                return 1.0;
            };
            let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
            let (lu, lv) = (u[0].hypot(u[1]), v[0].hypot(v[1]));
            if lu == 0.0 || lv == 0.0 {
                return 1.0;
            }
            (u[0] * v[0] + u[1] * v[1]) / (lu * lv)
        })
        .collect();
    let is_corner = |i: usize| -> bool {
        if turn[i] >= cos_max {
            return false;
        }
        // The sharpest point of its neighbourhood (the first of equals).
        (1..=WINDOW as isize).all(|d| {
            let before = (i as isize - d).rem_euclid(n as isize) as usize;
            let after = (i as isize + d).rem_euclid(n as isize) as usize;
            let open_skip = |j: isize| !closed && (j < 0 || j >= n as isize);
            (open_skip(i as isize - d) || turn[i] < turn[before])
                && (open_skip(i as isize + d) || turn[i] <= turn[after])
        })
    };
    let corners: Vec<usize> = (0..n).filter(|&i| is_corner(i)).collect();
    if corners.is_empty() {
        return None;
    }
    let mut out = Vec::with_capacity(corners.len() + 1);
    if closed {
        for (k, &c) in corners.iter().enumerate() {
            out.push(Piece {
                from: c,
                to: corners[(k + 1) % corners.len()],
            });
        }
    } else {
        let mut start = 0;
        for &c in &corners {
            out.push(Piece { from: start, to: c });
            start = c;
        }
        out.push(Piece {
            from: start,
            to: n - 1,
        });
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_l_shape_splits_at_its_corner_only() {
        let mut pts: Vec<[f32; 2]> = (0..20).map(|x| [x as f32, 0.0]).collect();
        pts.extend((1..20).map(|y| [19.0, y as f32]));
        let pieces = corner_pieces(&pts, false, 60.0).unwrap();
        assert_eq!(
            pieces,
            vec![Piece { from: 0, to: 19 }, Piece { from: 19, to: 38 }]
        );
    }

    #[test]
    fn a_circle_is_not_split_and_a_square_splits_into_four() {
        let circle: Vec<[f32; 2]> = (0..120)
            .map(|k| {
                let a = k as f32 / 120.0 * std::f32::consts::TAU;
                [30.0 * a.cos(), 30.0 * a.sin()]
            })
            .collect();
        assert_eq!(corner_pieces(&circle, true, 60.0), None);
        let mut square = Vec::new();
        for k in 0..20 {
            square.push([k as f32, 0.0]);
        }
        for k in 0..20 {
            square.push([20.0, k as f32]);
        }
        for k in 0..20 {
            square.push([20.0 - k as f32, 20.0]);
        }
        for k in 0..20 {
            square.push([0.0, 20.0 - k as f32]);
        }
        let pieces = corner_pieces(&square, true, 60.0).unwrap();
        assert_eq!(pieces.len(), 4);
        // The last piece runs past the end of the loop to the first corner.
        assert!(pieces[3].to < pieces[3].from);
        assert_eq!(pieces[3].to, pieces[0].from);
        assert_eq!(corner_pieces(&square, true, 180.0), None);
    }
}
