//! One bit a pixel: a flag plane an eighth the size of a `Vec<bool>`, so
//! that the flags of an image read at random (tracing's) stay in the
//! processor's caches where the bytes would not (a 2048² image's flags
//! take 512 kB, not 4 MB).

use rayon::prelude::*;

/// A flag for each of `len` pixels, all clear at first.
#[derive(Clone, Debug)]
pub struct BitPlane {
    words: Vec<u64>,
}

impl BitPlane {
    /// `len` clear flags.
    pub fn new(len: usize) -> BitPlane {
        BitPlane {
            words: vec![0; len.div_ceil(64)],
        }
    }

    /// The flags `set(i)` gives, of `len` pixels (made in parallel).
    pub fn from_fn(len: usize, set: impl Fn(usize) -> bool + Sync) -> BitPlane {
        let words = (0..len.div_ceil(64))
            .into_par_iter()
            .map(|w| {
                let first = w * 64;
                let mut word = 0u64;
                for (bit, i) in (first..len.min(first + 64)).enumerate() {
                    word |= u64::from(set(i)) << bit;
                }
                word
            })
            .collect();
        BitPlane { words }
    }

    /// Whether pixel `i`'s flag is set.
    #[inline]
    pub fn get(&self, i: usize) -> bool {
        self.words[i / 64] >> (i % 64) & 1 == 1
    }

    /// Sets pixel `i`'s flag.
    #[inline]
    pub fn set(&mut self, i: usize) {
        self.words[i / 64] |= 1 << (i % 64);
    }

    /// Clears pixel `i`'s flag.
    #[inline]
    pub fn clear(&mut self, i: usize) {
        self.words[i / 64] &= !(1 << (i % 64));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_are_set_and_cleared_one_pixel_at_a_time() {
        // Across word boundaries, and a last word only partly used.
        let mut plane = BitPlane::new(130);
        for i in [0, 63, 64, 65, 129] {
            assert!(!plane.get(i));
            plane.set(i);
        }
        let set: Vec<usize> = (0..130).filter(|&i| plane.get(i)).collect();
        assert_eq!(set, vec![0, 63, 64, 65, 129]);
        plane.clear(64);
        plane.clear(3); // already clear
        let set: Vec<usize> = (0..130).filter(|&i| plane.get(i)).collect();
        assert_eq!(set, vec![0, 63, 65, 129]);
    }

    #[test]
    fn a_plane_from_a_function_holds_its_flags() {
        let plane = BitPlane::from_fn(200, |i| i % 7 == 3 || i == 199);
        for i in 0..200 {
            assert_eq!(plane.get(i), i % 7 == 3 || i == 199, "{i}");
        }
    }
}
