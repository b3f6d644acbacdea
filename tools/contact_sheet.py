#!/usr/bin/env python3
"""A contact sheet: each photograph beside its default drawing, two pairs a row.

    python3 tools/contact_sheet.py FEWLINES OUT.png IMAGE... [-- fewlines options]

Each IMAGE is drawn with `FEWLINES image IMAGE -o DRAWING.png` (the textured
PNG preview at the photograph's size) and scaled with it to a common height.
Needs Pillow (`pip install pillow`; tools/quality.sh's venv has it).

docs/img/contact-sheet.png is this script on the public-domain photographs
of ../shared/data/images (see README.md). The BSDS500 validation photographs
are for research use and are not copied into the repository: make their
sheet locally with, e.g.,
    python3 tools/contact_sheet.py target/release/fewlines /tmp/bsds-sheet.png \\
        ../shared/data/bsds-val/images/{12003,35070,41004,42049,69020,101085}.jpg
"""
import os
import subprocess
import sys
import tempfile

from PIL import Image, ImageDraw

HEIGHT = int(os.environ.get("SHEET_HEIGHT", "240"))
GAP = 8


def main(argv):
    if "--" in argv:
        cut = argv.index("--")
        argv, extra = argv[:cut], argv[cut + 1:]
    else:
        extra = []
    if len(argv) < 3:
        raise SystemExit(__doc__)
    binary, out, images = argv[0], argv[1], argv[2:]
    pairs = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, path in enumerate(images):
            drawing = os.path.join(tmp, "%d.png" % k)
            subprocess.run([binary, "image", path, "-o", drawing] + extra, check=True,
                           stdout=subprocess.DEVNULL)
            photo = Image.open(path).convert("RGB")
            lines = Image.open(drawing).convert("RGB")
            width = round(photo.width * HEIGHT / photo.height)
            pairs.append((photo.resize((width, HEIGHT), Image.LANCZOS),
                          lines.resize((width, HEIGHT), Image.LANCZOS)))
    rows = [pairs[i:i + 2] for i in range(0, len(pairs), 2)]
    row_width = [sum(2 * p.width + GAP for p, _ in row) + GAP * (len(row) + 1) for row in rows]
    sheet = Image.new("RGB", (max(row_width), len(rows) * (HEIGHT + GAP) + GAP), "white")
    y = GAP
    for row in rows:
        x = GAP
        for photo, lines in row:
            sheet.paste(photo, (x, y))
            sheet.paste(lines, (x + photo.width + GAP, y))
            ImageDraw.Draw(sheet).rectangle(
                [x + photo.width + GAP, y, x + 2 * photo.width + GAP - 1, y + HEIGHT - 1],
                outline=(200, 200, 200))
            x += 2 * photo.width + 2 * GAP
        y += HEIGHT + GAP
    sheet.save(out, optimize=True)


if __name__ == "__main__":
    main(sys.argv[1:])
