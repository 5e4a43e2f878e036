"""Just enough PNG for the golden tests (no PIL on the build machines): read an
8-bit, non-interlaced greyscale, RGB or RGBA PNG into RGBA rows, and compare
two images the way src/golden/compare.cpp counts differing pixels."""
import struct
import zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour]
    if depth != 8 or interlace:
        raise ValueError(f"{path}: only 8-bit non-interlaced PNGs")
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        filt = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if filt == 1:
                line[i] = (line[i] + a) & 255
            elif filt == 2:
                line[i] = (line[i] + b) & 255
            elif filt == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif filt == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        previous = line
        if channels == 4:
            rows.append(bytes(line))
        else:
            out = bytearray()
            for x in range(width):
                px = line[x * channels:(x + 1) * channels]
                if channels == 3:
                    out += px + b"\xff"
                elif channels == 1:
                    out += bytes([px[0]] * 3) + b"\xff"
                else:
                    out += bytes([px[0]] * 3) + bytes([px[1]])
            rows.append(bytes(out))
    return width, height, rows


def differing(a, b, threshold):
    """(fraction of pixels with a channel past threshold, largest channel difference)."""
    wa, ha, ra = a
    wb, hb, rb = b
    if (wa, ha) != (wb, hb):
        raise ValueError("sizes differ")
    count, worst = 0, 0
    for la, lb in zip(ra, rb):
        if la == lb:
            continue
        for x in range(wa):
            d = max(abs(la[4 * x + k] - lb[4 * x + k]) for k in range(4))
            worst = max(worst, d)
            count += d > threshold
    return count / (wa * ha), worst
