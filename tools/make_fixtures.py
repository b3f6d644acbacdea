"""Makes the small synthetic image fixtures in fixtures/images and fixtures/bad.

Run once from the repository root: python3 tools/make_fixtures.py
Needs Pillow and numpy. The outputs are committed; this script documents how.
"""
import numpy as np
from PIL import Image

rng = np.random.default_rng(7)
yy, xx = np.mgrid[0:96, 0:96]

# A dark disk of radius 30 on light grey, centred at (48, 48) in pixel-centre
# coordinates (pixel (i, j) has centre (i + 0.5, j + 0.5)), 4x supersampled.
sub = 4
ys, xs = np.mgrid[0:96 * sub, 0:96 * sub]
inside = ((xs + 0.5) / sub - 48.0) ** 2 + ((ys + 0.5) / sub - 48.0) ** 2 < 30.0 ** 2
disk = np.where(inside, 40.0, 220.0).reshape(96, sub, 96, sub).mean(axis=(1, 3))
Image.fromarray(disk.round().astype(np.uint8), "L").save("fixtures/images/disk.png")

# The same disk in every kind of encoding a user may bring.
rgb = np.stack([disk, disk * 0.9, disk * 0.8], axis=-1).round().astype(np.uint8)
Image.fromarray(rgb, "RGB").save("fixtures/images/disk.jpg", quality=95)
Image.fromarray(rgb, "RGB").convert("CMYK").save("fixtures/images/disk-cmyk.jpg", quality=95)
Image.fromarray((disk * 257).round().astype(np.uint16)).save("fixtures/images/disk-16bit.png")
Image.fromarray(rgb, "RGB").convert("P", palette=Image.ADAPTIVE, colors=16).save("fixtures/images/disk-palette.png")
# Black disk drawn only through alpha: transparent elsewhere, so it must be
# composited on white to show an edge.
alpha = np.where(disk < 128, 255, 0).astype(np.uint8)
la = np.stack([np.zeros_like(alpha), alpha], axis=-1)
Image.fromarray(la, "LA").save("fixtures/images/disk-alpha.png")
Image.fromarray(rgb, "RGB").save("fixtures/images/disk.webp", lossless=True)
Image.fromarray(rgb, "RGB").save("fixtures/images/disk.tiff")
Image.fromarray(rgb, "RGB").convert("P", palette=Image.ADAPTIVE, colors=64, dither=Image.Dither.NONE).save("fixtures/images/disk.gif")

# Bad inputs.
open("fixtures/bad/empty.png", "wb").close()
with open("fixtures/bad/not-an-image.png", "w") as f:
    f.write("this is a text file, not an image\n")
data = open("fixtures/images/disk.png", "rb").read()
open("fixtures/bad/truncated.png", "wb").write(data[: len(data) // 2])
# A valid header claiming 20000 x 20000 pixels, with no pixel data after it.
import struct, zlib
def chunk(kind, payload):
    return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload))
ihdr = struct.pack(">IIBBBBB", 20000, 20000, 8, 0, 0, 0, 0)
open("fixtures/bad/huge-header.png", "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\x00" * 64)) + chunk(b"IEND", b""))
# A flat image and a single pixel: valid, but nothing to draw.
Image.fromarray(np.full((40, 50), 128, np.uint8), "L").save("fixtures/images/flat.png")
Image.fromarray(np.full((1, 1), 0, np.uint8), "L").save("fixtures/images/one-pixel.png")
