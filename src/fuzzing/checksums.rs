//! Mending the checksums a mutation breaks, so that fuzzing reaches past
//! them: a PNG chunk's CRC-32 (ISO 3309, as the PNG specification gives it).

/// CRC-32 of `bytes` (polynomial 0xEDB88320, reflected), bit by bit: the
/// inputs are at most 64 KiB, so no table is needed.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// `data` with the CRC of every whole chunk recomputed, when it is a PNG
/// and at least one CRC was wrong; `None` otherwise.
pub fn png_with_crcs(data: &[u8]) -> Option<Vec<u8>> {
    const SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";
    if !data.starts_with(SIGNATURE) {
        return None;
    }
    let mut out = data.to_vec();
    let mut at = SIGNATURE.len();
    let mut changed = false;
    while at + 12 <= out.len() {
        let len = u32::from_be_bytes(out[at..at + 4].try_into().ok()?) as usize;
        let Some(end) = (at + 8).checked_add(len).filter(|e| e + 4 <= out.len()) else {
            break;
        };
        let crc = crc32(&out[at + 4..end]).to_be_bytes();
        if out[end..end + 4] != crc {
            out[end..end + 4].copy_from_slice(&crc);
            changed = true;
        }
        at = end + 4;
    }
    changed.then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crc_is_the_pngs_and_broken_ones_are_mended() {
        assert_eq!(crc32(b"IEND"), 0xAE42_6082);
        let mut png = Vec::new();
        image::DynamicImage::new_luma8(3, 2)
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .unwrap();
        assert!(png_with_crcs(&png).is_none(), "already right");
        let mut broken = png.clone();
        broken[29] ^= 1; // IHDR's CRC: 8 signature + 4 length + 4 type + 13 data
        assert_eq!(png_with_crcs(&broken).unwrap(), png);
        broken[17] ^= 1; // and its width, which the mended CRC then covers
        let mended = png_with_crcs(&broken).unwrap();
        assert_eq!(crc32(&mended[12..29]).to_be_bytes(), mended[29..33]);
        assert!(png_with_crcs(b"GIF89a").is_none());
    }
}
