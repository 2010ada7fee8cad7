#!/usr/bin/env python3
"""Print the number of pixels at which two uncompressed 24-bit TGA images differ.

    count_diff.py a.tga b.tga

Both images must be type 2 (uncompressed true colour), 24 bits per pixel, and
the same size; either origin (descriptor bit 5) is accepted, and pixels are
compared at the same position in the picture.  Exit status 0 when the images
could be compared (whatever the count), 1 otherwise.
"""

import sys


def read_tga(path):
    """(width, height, rows from the top as lists of (b, g, r) bytes objects)."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 18:
        raise ValueError("%s: too short for a TGA header" % path)
    id_length, colormap_type, image_type = data[0], data[1], data[2]
    width = data[12] | (data[13] << 8)
    height = data[14] | (data[15] << 8)
    bpp, descriptor = data[16], data[17]
    if image_type != 2 or colormap_type != 0 or bpp != 24:
        raise ValueError("%s: not an uncompressed 24-bit TGA (type %d, %d bits)"
                         % (path, image_type, bpp))
    start = 18 + id_length
    size = width * height * 3
    pixels = data[start:start + size]
    if len(pixels) != size:
        raise ValueError("%s: truncated pixel data" % path)
    rows = [pixels[y * width * 3:(y + 1) * width * 3] for y in range(height)]
    if not descriptor & 0x20:  # bottom-left origin: stored bottom row first
        rows.reverse()
    if descriptor & 0x10:  # right-to-left columns
        rows = [b"".join(row[x * 3:x * 3 + 3] for x in range(width - 1, -1, -1))
                for row in rows]
    return width, height, rows


def count_differences(a, b):
    wa, ha, rows_a = a
    wb, hb, rows_b = b
    if (wa, ha) != (wb, hb):
        raise ValueError("sizes differ: %dx%d and %dx%d" % (wa, ha, wb, hb))
    count = 0
    for ra, rb in zip(rows_a, rows_b):
        if ra == rb:
            continue
        for x in range(0, wa * 3, 3):
            if ra[x:x + 3] != rb[x:x + 3]:
                count += 1
    return count


def main(argv):
    if len(argv) != 2:
        sys.stderr.write("usage: count_diff.py a.tga b.tga\n")
        return 1
    try:
        print(count_differences(read_tga(argv[0]), read_tga(argv[1])))
    except (OSError, ValueError) as e:
        sys.stderr.write("count_diff: %s\n" % e)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
