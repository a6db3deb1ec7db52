"""A PNG's structure checked before Pillow decodes it.

Walks the chunks (every CRC), reads the header and inflates the image data just far
enough to know it holds exactly the rows the header promises: Pillow skips those CRCs
and fills missing rows with zeros. It never inflates more than that plus one byte.
"""

from __future__ import annotations

import struct
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}
_DEPTHS = {0: (1, 2, 4, 8, 16), 2: (8, 16), 3: (1, 2, 4, 8), 4: (8, 16), 6: (8, 16)}
_ADAM7 = ((0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
          (0, 1, 1, 2))


def filtered_size(width: int, height: int, depth: int, color: int, interlace: int) -> int:
    """Bytes of filtered scanlines the IDAT stream must inflate to."""
    bits = depth * _CHANNELS[color]

    def rows(w: int, h: int) -> int:
        return 0 if w == 0 or h == 0 else h * (1 + (w * bits + 7) // 8)

    if not interlace:
        return rows(width, height)
    return sum(rows((width - x0 + dx - 1) // dx if width > x0 else 0,
                    (height - y0 + dy - 1) // dy if height > y0 else 0)
               for x0, y0, dx, dy in _ADAM7)


def check_png(data: bytes) -> str | None:
    """What is wrong with this PNG's structure, or None when it is sound."""
    if not data.startswith(PNG_SIGNATURE):
        return "no PNG signature"
    pos, n = len(PNG_SIGNATURE), len(data)
    header = None
    inflater = zlib.decompressobj()
    expected = inflated = 0
    seen_idat = ended = False
    while pos < n:
        if pos + 8 > n:
            return f"truncated chunk header at byte {pos}"
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        if length > 0x7FFFFFFF or pos + 12 + length > n:
            return f"chunk {kind!r} at byte {pos} runs past the end of the file"
        body = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) != crc:
            return f"CRC mismatch in chunk {kind.decode('latin-1')!r} at byte {pos}"
        pos += 12 + length
        if header is None:
            if kind != b"IHDR" or length != 13:
                return "the first chunk is not a 13-byte IHDR"
            w, h, depth, color, comp, filt, interlace = struct.unpack(">IIBBBBB", body)
            if depth not in _DEPTHS.get(color, ()) or comp or filt or interlace > 1:
                return f"unsupported IHDR (depth {depth}, colour type {color})"
            if not (0 < w < 2**31 and 0 < h < 2**31):
                return f"bad size {w}x{h}"
            header = (w, h, depth, color, interlace)
            expected = filtered_size(w, h, depth, color, interlace)
        elif kind == b"IDAT":
            seen_idat = True
            try:
                out = inflater.decompress(body, max(expected + 1 - inflated, 1))
            except zlib.error as exc:
                return f"image data does not inflate ({exc})"
            inflated += len(out)
            if inflated > expected:
                return "image data holds more rows than the header says"
        elif kind == b"IEND":
            ended = True
            break
    if header is None:
        return "no IHDR chunk"
    if not seen_idat:
        return "no image data (IDAT)"
    if inflated < expected:
        try:
            inflated += len(inflater.flush())
        except zlib.error:
            pass
    if inflated < expected:
        return f"image data ends after {inflated} of {expected} bytes (rows are missing)"
    if not inflater.eof:
        return "image data stream is cut off"
    if not ended:
        return "no IEND chunk (the file is truncated)"
    return None
