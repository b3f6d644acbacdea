//! Limits on untrusted mesh files (`fewlines mesh --max-triangles`,
//! `--max-line-bytes`): checked on the text before a parser allocates for
//! it, and on what a reader found before it is welded, so an oversized
//! mesh is refused with one line instead of exhausting memory.

use crate::{Error, Result};
use rayon::prelude::*;
use std::path::Path;

/// The default of `--max-triangles`: 20 million triangles (a 1 GiB binary
/// STL holds 21 million).
pub const DEFAULT_MAX_TRIANGLES: u64 = 20_000_000;

/// The default of `--max-line-bytes`: 1 MiB (an OBJ line is rarely over
/// 100 bytes; a polygon of 50 000 corners fits).
pub const DEFAULT_MAX_LINE_BYTES: u64 = 1 << 20;

/// How large a mesh file may be, beyond the file-size limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoadLimits {
    /// Most triangles, counted after polygons are split into fans.
    pub max_triangles: u64,
    /// Longest line of a text format (OBJ, ASCII STL), in bytes.
    pub max_line_bytes: u64,
}

impl Default for LoadLimits {
    fn default() -> Self {
        LoadLimits {
            max_triangles: DEFAULT_MAX_TRIANGLES,
            max_line_bytes: DEFAULT_MAX_LINE_BYTES,
        }
    }
}

impl LoadLimits {
    /// Refuses `count` triangles over the limit.
    pub fn check_triangles(&self, path: &Path, count: u64) -> Result<()> {
        if count > self.max_triangles {
            return Err(Error::bad_input(
                path,
                format!(
                    "{count} triangles, over the limit of {} (see --max-triangles)",
                    self.max_triangles
                ),
            ));
        }
        Ok(())
    }

    /// Refuses a line of text `bytes` longer than the limit and, with
    /// `obj_faces`, a file whose `f` lines make more triangles than the
    /// limit (a polygon of n corners makes n − 2). Chunks of lines are
    /// measured in parallel; only a file over a limit is scanned again,
    /// line by line, for the line to name.
    pub fn check_text(&self, path: &Path, bytes: &[u8], obj_faces: bool) -> Result<()> {
        let (longest, triangles) = super::lines::chunks(bytes)
            .par_iter()
            .map(|chunk| {
                chunk
                    .split(|&b| b == b'\n')
                    .fold((0u64, 0u64), |(l, t), line| {
                        let faces = if obj_faces { face_triangles(line) } else { 0 };
                        (l.max(line.len() as u64), t + faces)
                    })
            })
            .reduce(|| (0, 0), |a, b| (a.0.max(b.0), a.1 + b.1));
        if longest <= self.max_line_bytes && triangles <= self.max_triangles {
            return Ok(());
        }
        self.first_violation(path, bytes, obj_faces)
    }

    /// The error for the first line of `bytes` that breaks a limit of
    /// [`LoadLimits::check_text`], found line by line.
    fn first_violation(&self, path: &Path, bytes: &[u8], obj_faces: bool) -> Result<()> {
        let mut triangles = 0u64;
        for (n, line) in bytes.split(|&b| b == b'\n').enumerate() {
            if line.len() as u64 > self.max_line_bytes {
                return Err(Error::bad_input(
                    path,
                    format!(
                        "line {} is {} bytes long, over the limit of {} (see --max-line-bytes)",
                        n + 1,
                        line.len(),
                        self.max_line_bytes
                    ),
                ));
            }
            if obj_faces {
                triangles += face_triangles(line);
                if triangles > self.max_triangles {
                    return Err(Error::bad_input(
                        path,
                        format!(
                            "over the limit of {} triangles by line {} (see --max-triangles)",
                            self.max_triangles,
                            n + 1
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The triangles an OBJ `f` line makes: its corners less two.
fn face_triangles(line: &[u8]) -> u64 {
    let mut words = line
        .split(|b| b.is_ascii_whitespace())
        .filter(|w| !w.is_empty());
    if words.next() != Some(b"f") {
        return 0;
    }
    (words.count() as u64).saturating_sub(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_lines_and_too_many_faces_are_refused_with_the_line() {
        let p = Path::new("m.obj");
        let limits = LoadLimits {
            max_triangles: 2,
            max_line_bytes: 20,
        };
        let ok = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3 4\n";
        assert!(limits.check_text(p, ok, true).is_ok());
        let e = limits
            .check_text(p, b"v 0 0 0\nv 0.000000000000001 0 0\n", true)
            .unwrap_err();
        assert!(e.is_bad_input(), "{e}");
        let e = e.to_string();
        assert!(
            e.starts_with("m.obj: line 2 is 23 bytes long") && e.contains("--max-line-bytes"),
            "{e}"
        );
        let three = b"f 1 2 3 4\nf 1 2 3\n";
        let e = limits.check_text(p, three, true).unwrap_err().to_string();
        assert!(e.contains("over the limit of 2 triangles by line 2"), "{e}");
        assert!(limits.check_text(p, three, false).is_ok());
        let e = limits.check_triangles(p, 3).unwrap_err().to_string();
        assert_eq!(
            e,
            "m.obj: 3 triangles, over the limit of 2 (see --max-triangles)"
        );
        assert!(limits.check_triangles(p, 2).is_ok());
    }

    #[test]
    fn limits_hold_across_the_chunks_a_large_file_is_measured_in() {
        // 200 000 triangles over many chunks; the limit is crossed in the
        // last face line, and a long line sits in the middle.
        let mut text = String::new();
        for _ in 0..100_000 {
            text.push_str("f 1 2 3 4\n");
        }
        let p = Path::new("big.obj");
        let fits = LoadLimits {
            max_triangles: 200_000,
            max_line_bytes: 20,
        };
        assert!(super::super::lines::chunks(text.as_bytes()).len() > 1);
        assert!(fits.check_text(p, text.as_bytes(), true).is_ok());
        let one_less = LoadLimits {
            max_triangles: 199_999,
            ..fits
        };
        let e = one_less.check_text(p, text.as_bytes(), true).unwrap_err();
        assert!(e.to_string().contains("by line 100000"), "{e}");
        let mut long = text.clone();
        long.insert_str(500_000, &"#".repeat(30));
        let e = fits.check_text(p, long.as_bytes(), true).unwrap_err();
        assert!(e.to_string().contains("line 50001 is 39 bytes long"), "{e}");
    }
}
