//! A seeded generator and a byte mutator for the randomized tests of
//! `tests/hostile_fuzz.rs`: xorshift64* (written here rather than taken
//! from a crate so the sequence can never change under us) and the
//! mutations libFuzzer's are made of, bit flips, truncations, insertions,
//! deletions, splices of two inputs, repeated chunks and replaced numbers.
#![allow(dead_code)] // each test file uses a part

/// xorshift64* (Vigna 2016): a fixed, seeded sequence of 64-bit words.
pub struct XorShift(u64);

impl XorShift {
    /// The generator of `seed` (any value; 0 is mapped to a non-zero state).
    pub fn new(seed: u64) -> XorShift {
        XorShift(seed ^ 0x9E37_79B9_7F4A_7C15 | 1)
    }

    /// The next word.
    pub fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A number in `0..n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }

    /// `n` random bytes.
    pub fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

/// Bytes that often sit on a parser's edge.
const BYTES: [u8; 12] = [
    0, 1, 0x7f, 0x80, 0xff, b'-', b'9', b'.', b'e', b'\n', b'<', b'"',
];

/// Numbers that often sit on a parser's edge, to put in place of one.
const NUMBERS: [&str; 12] = [
    "0",
    "-1",
    "-0",
    "4294967296",
    "18446744073709551615",
    "99999999999999999999",
    "1e39",
    "1e308",
    "1e-45",
    "nan",
    "inf",
    "-2147483648",
];

/// `input` with one to four random mutations, some taking text from
/// `corpus` or `words`, cut to `max_len` bytes.
pub fn mutate(
    rng: &mut XorShift,
    input: &[u8],
    corpus: &[Vec<u8>],
    words: &[&str],
    max_len: usize,
) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(v.len() + 1);
        match rng.below(9) {
            0 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] ^= 1 << rng.below(8);
            }
            1 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] = BYTES[rng.below(BYTES.len())];
            }
            2 => v.truncate(at),
            3 => {
                let n = 1 + rng.below(16);
                let b = rng.bytes(n);
                v.splice(at..at, b);
            }
            4 => {
                let end = (at + 1 + rng.below(64)).min(v.len());
                v.drain(at.min(end)..end);
            }
            5 if !corpus.is_empty() => {
                let other = &corpus[rng.below(corpus.len())];
                let from = rng.below(other.len() + 1);
                v.truncate(at);
                v.extend_from_slice(&other[from..]);
            }
            6 if !v.is_empty() => {
                let start = rng.below(v.len());
                let end = (start + 1 + rng.below(256)).min(v.len());
                let chunk = v[start..end].to_vec();
                for _ in 0..1 + rng.below(8) {
                    v.splice(at..at, chunk.iter().copied());
                }
            }
            7 => replace_number(rng, &mut v),
            _ if !words.is_empty() => {
                let w = words[rng.below(words.len())].as_bytes();
                v.splice(at..at, w.iter().copied());
            }
            _ => {}
        }
    }
    v.truncate(max_len);
    v
}

/// Replaces one run of ASCII digits (with its sign and point) by an edge
/// number.
fn replace_number(rng: &mut XorShift, v: &mut Vec<u8>) {
    let digits: Vec<usize> = (0..v.len()).filter(|&i| v[i].is_ascii_digit()).collect();
    if digits.is_empty() {
        return;
    }
    let mut start = digits[rng.below(digits.len())];
    let num = |b: u8| b.is_ascii_digit() || b == b'.' || b == b'-' || b == b'e';
    while start > 0 && num(v[start - 1]) {
        start -= 1;
    }
    let mut end = start;
    while end < v.len() && num(v[end]) {
        end += 1;
    }
    let n = NUMBERS[rng.below(NUMBERS.len())].as_bytes();
    v.splice(start..end, n.iter().copied());
}
