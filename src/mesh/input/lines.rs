//! Text cut into chunks of whole lines, for reading a file on every core:
//! the OBJ reader ([`crate::mesh::obj`]) and the line limits
//! ([`super::limits`]) both cut here.

/// Chunks are at least this many bytes: below it a chunk's set-up costs
/// more than reading it on another thread saves.
const MIN_CHUNK_BYTES: usize = 1 << 16;

/// Chunks per thread, so that one slow chunk does not hold up the rest.
const CHUNKS_PER_THREAD: usize = 4;

/// The ends of the chunks `text` is cut into: after a line end, about
/// `CHUNKS_PER_THREAD` per thread of the pool and none shorter than
/// `MIN_CHUNK_BYTES` (but the last). Chunk k is `text[ends[k-1]..ends[k]]`
/// (from 0 for the first); an empty text has no chunks. Every end but the
/// last follows a `\n`, so a cut never splits a line or a UTF-8 character.
pub fn chunk_ends(text: &[u8]) -> Vec<usize> {
    let pieces = rayon::current_num_threads() * CHUNKS_PER_THREAD;
    let target = text.len().div_ceil(pieces.max(1)).max(MIN_CHUNK_BYTES);
    let mut ends = Vec::new();
    let mut start = 0;
    while start < text.len() {
        let end = match text.get(start + target..) {
            None => text.len(),
            Some(tail) => tail
                .iter()
                .position(|&b| b == b'\n')
                .map_or(text.len(), |i| start + target + i + 1),
        };
        ends.push(end);
        start = end;
    }
    ends
}

/// The chunks of `text` at [`chunk_ends`].
pub fn chunks(text: &[u8]) -> Vec<&[u8]> {
    let mut start = 0;
    chunk_ends(text)
        .into_iter()
        .map(|end| {
            let c = &text[start..end];
            start = end;
            c
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_are_whole_lines_and_cover_the_text() {
        let line = "v 1.5 2.5 3.5\n";
        let text = line.repeat(50_000);
        let parts = chunks(text.as_bytes());
        assert!(parts.len() > 1, "{} chunks", parts.len());
        assert_eq!(parts.concat(), text.as_bytes());
        for p in &parts {
            assert!(p.ends_with(b"\n") && p.len() % line.len() == 0);
        }
        assert!(parts[..parts.len() - 1]
            .iter()
            .all(|p| p.len() >= MIN_CHUNK_BYTES));
        // A short text is one chunk; an empty one none; no line end at all
        // keeps the text whole.
        assert_eq!(chunks(b"f 1 2 3").len(), 1);
        assert!(chunks(b"").is_empty());
        let long = "x".repeat(3 * MIN_CHUNK_BYTES);
        assert_eq!(chunks(long.as_bytes()).len(), 1);
    }
}
