//! The page's content stream, planned as runs in drawing order and then
//! written and compressed in chunks, all chunks at once.
//!
//! Planning is cheap and serial: the layers, the colour and opacity changes
//! and the order of the outlines depend only on the drawing. What costs is
//! the outlines' geometry, their numbers and deflate; those happen inside
//! the chunks, in parallel, each chunk into one buffer that is compressed
//! and dropped by the thread that made it, so nothing image-sized is copied
//! or freed on one thread.

use super::pdf::{alpha_index, AlphaName, Colours};
use super::pdf_path::{length, PathWriter};
use super::svg::mark_outline;
use crate::style::Mark;
use crate::Stroke;
use kurbo::BezPath;
use pdf_writer::{Content, Name};
use rayon::prelude::*;

/// Uncompressed bytes a chunk aims at: each is its own deflate stream
/// (`/Contents` is an array, read as the streams' concatenation), so a
/// chunk loses only the first 32 kB window of history at its start.
const CHUNK: usize = 1 << 18;

/// One run of the content stream.
enum Run<'a> {
    /// Operators written while planning: layers, states, the paper.
    Bytes(Vec<u8>),
    /// A mark's filled outline.
    Fill(&'a Mark),
    /// A stroke's centre line in its first mark's opacity (without the
    /// texture factor), colour and width, as in the SVG.
    Centre(&'a Stroke, &'a Mark),
    /// A path stroked with the current state (a pen's path).
    Stroke(&'a BezPath),
}

impl Run<'_> {
    /// About how many bytes the run writes (about 40 an element of a
    /// path, an outline having two sides), to cut chunks of even size.
    fn estimate(&self) -> usize {
        match self {
            Run::Bytes(b) => b.len(),
            Run::Fill(m) => 8 + 80 * m.pieces.iter().map(|p| p.elements().len()).sum::<usize>(),
            Run::Centre(st, _) => 48 + 40 * st.curve.elements().len(),
            Run::Stroke(path) => 8 + 40 * path.elements().len(),
        }
    }

    fn write(&self, out: &mut Vec<u8>, colours: Colours) {
        match self {
            Run::Bytes(b) => out.extend_from_slice(b),
            Run::Fill(m) => {
                let mut writer = PathWriter::new(out);
                writer.path(&mark_outline(m));
                writer.paint(b"f");
            }
            Run::Centre(st, m) => {
                out.extend(ops(|c| {
                    c.set_parameters(Name(AlphaName::new(alpha_index(m.opacity)).as_bytes()));
                    colours.stroke(c, m.colour);
                    c.set_line_width(length(m.width));
                }));
                let mut writer = PathWriter::new(out);
                writer.path(&st.curve);
                writer.paint(b"S");
            }
            Run::Stroke(path) => {
                let mut writer = PathWriter::new(out);
                writer.path(path);
                writer.paint(b"S");
            }
        }
    }
}

/// The content stream as runs, in order.
pub(super) struct PageContent<'a> {
    runs: Vec<Run<'a>>,
    colours: Colours,
}

impl<'a> PageContent<'a> {
    /// No content yet; colours will be written as `colours` says.
    pub(super) fn new(colours: Colours) -> Self {
        PageContent {
            runs: Vec::new(),
            colours,
        }
    }

    /// Appends the operators that `write` adds to a fresh content stream.
    /// Consecutive operators share one run.
    pub(super) fn ops(&mut self, write: impl FnOnce(&mut Content)) {
        let bytes = ops(write);
        if let Some(Run::Bytes(last)) = self.runs.last_mut() {
            last.extend_from_slice(&bytes);
        } else {
            self.runs.push(Run::Bytes(bytes));
        }
    }

    /// Appends a mark's outline, filled with the current colour.
    pub(super) fn fill(&mut self, mark: &'a Mark) {
        self.runs.push(Run::Fill(mark));
    }

    /// Appends a stroke's centre line with the opacity, colour and width
    /// of `first`, its first mark.
    pub(super) fn centre(&mut self, stroke: &'a Stroke, first: &'a Mark) {
        self.runs.push(Run::Centre(stroke, first));
    }

    /// Appends `path`, stroked with the current state.
    pub(super) fn stroke(&mut self, path: &'a BezPath) {
        self.runs.push(Run::Stroke(path));
    }

    /// The runs cut into chunks of about [`CHUNK`] bytes at run
    /// boundaries (so no operator is split), each written and deflated on
    /// its own, in parallel; at least one stream, empty for no content.
    /// The cuts depend on the drawing only, not on the threads.
    pub(super) fn compress(&self) -> Vec<Vec<u8>> {
        let mut chunks: Vec<(&[Run], usize)> = Vec::new();
        let (mut start, mut size) = (0, 0);
        for (i, run) in self.runs.iter().enumerate() {
            size += run.estimate();
            if size >= CHUNK {
                chunks.push((&self.runs[start..=i], size));
                (start, size) = (i + 1, 0);
            }
        }
        if start < self.runs.len() || chunks.is_empty() {
            chunks.push((&self.runs[start..], size));
        }
        chunks
            .par_iter()
            .map(|(runs, size)| {
                let mut raw = Vec::with_capacity(size + size / 4);
                for run in *runs {
                    run.write(&mut raw, self.colours);
                }
                zlib(&raw, 1)
            })
            .collect()
    }
}

/// The bytes of the operators that `write` adds to a fresh content stream,
/// each on its own line (so that pieces concatenate into one stream).
pub(super) fn ops(write: impl FnOnce(&mut Content)) -> Vec<u8> {
    let mut content = Content::with_capacity(256);
    write(&mut content);
    let mut bytes = content.finish().into_vec();
    if !bytes.is_empty() {
        bytes.push(b'\n');
    }
    bytes
}

/// `data` as a zlib stream (FlateDecode) at libdeflate's `level` (1–12).
/// libdeflate, not a pure-Rust deflate: at level 1 it compresses these
/// content streams twice as fast as miniz_oxide at its level 2, and 5 %
/// smaller (BENCHMARKS.md, "CPU speed"). Its output depends only on the
/// input, the level and the library version, not on the CPU.
pub(super) fn zlib(data: &[u8], level: i32) -> Vec<u8> {
    let level = libdeflater::CompressionLvl::new(level)
        .unwrap_or_else(|_| unreachable!("levels here are 1 to 12"));
    let mut compressor = libdeflater::Compressor::new(level);
    let mut out = vec![0; compressor.zlib_compress_bound(data.len())];
    let n = compressor
        .zlib_compress(data, &mut out)
        .unwrap_or_else(|_| unreachable!("the buffer holds the bound"));
    out.truncate(n);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inflate(stream: &[u8]) -> Vec<u8> {
        let mut d = libdeflater::Decompressor::new();
        let mut out = vec![0; 1 << 24];
        let n = d.zlib_decompress(stream, &mut out).expect("a zlib stream");
        out.truncate(n);
        out
    }

    /// A page of the paths stroked, each after a line-width change.
    fn page(paths: &[BezPath]) -> PageContent<'_> {
        let mut content = PageContent::new(Colours { cmyk: false });
        for (i, p) in paths.iter().enumerate() {
            content.ops(|c| {
                c.set_line_width(i as f32);
            });
            content.stroke(p);
        }
        content
    }

    fn lines(n: usize) -> Vec<BezPath> {
        (0..n)
            .map(|i| {
                let mut p = BezPath::new();
                p.move_to((i as f64 * 0.37, 3.0));
                for k in 0..8 {
                    p.curve_to((k as f64, 1.0), (2.0, k as f64 * 1.5), (i as f64, 7.25));
                }
                p
            })
            .collect()
    }

    #[test]
    fn no_content_is_one_empty_stream() {
        let streams = PageContent::new(Colours { cmyk: false }).compress();
        assert_eq!(streams.len(), 1);
        assert!(inflate(&streams[0]).is_empty());
    }

    #[test]
    fn chunks_inflate_to_the_runs_in_order_and_end_at_line_ends() {
        let paths = lines(4000);
        let content = page(&paths);
        let streams = content.compress();
        assert!(streams.len() > 2, "{} streams", streams.len());
        let mut whole = Vec::new();
        for s in &streams {
            let text = inflate(s);
            assert_eq!(text.last(), Some(&b'\n'), "a chunk ends inside an operator");
            whole.extend(text);
        }
        let mut expected = Vec::new();
        for run in &content.runs {
            run.write(&mut expected, content.colours);
        }
        assert_eq!(whole, expected);
        let text = String::from_utf8(whole).unwrap();
        assert!(
            text.starts_with("0 w\n0 300 m\n0 100 200 0 0 725 c\n"),
            "{}",
            &text[..60]
        );
        assert!(text.contains("S\n1 w\n37 300 m\n"));
        assert_eq!(text.matches(" w\n").count(), 4000);
        assert_eq!(text.matches("S\n").count(), 4000);
    }

    #[test]
    fn the_streams_do_not_depend_on_the_thread_count() {
        let paths = lines(3000);
        let content = page(&paths);
        let on = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| content.compress())
        };
        assert_eq!(on(1), on(3));
    }
}
