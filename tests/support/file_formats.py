"""Readers for what vkinsitu writes (PNG, .npy) and a directory listing, shared by the
command-line tests. Python 3 standard library only."""
import ast
import os
import struct
import zlib


def npy_header(data, path=".npy"):
    """(header dict, offset of the array data) of a .npy file's bytes."""
    assert data[:6] == b"\x93NUMPY", "%s: bad .npy magic" % path
    if data[6] == 1:
        (hlen,) = struct.unpack("<H", data[8:10])
        start = 10
    else:
        (hlen,) = struct.unpack("<I", data[8:12])
        start = 12
    return ast.literal_eval(data[start:start + hlen].decode("latin1")), start + hlen


def parse_png(data, path="PNG"):
    """(width, height, channels, rows): rows is a list of `height` bytes objects, unfiltered."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "%s: bad PNG signature" % path
    at, idat, header = 8, [], None
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        (crc,) = struct.unpack(">I", data[at + 8 + length:at + 12 + length])
        assert zlib.crc32(kind + body) == crc, "%s: bad CRC in %r" % (path, kind)
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        at += 12 + length
    assert header, "%s: no IHDR" % path
    width, height, depth, color_type, _, _, interlace = header
    assert depth == 8 and interlace == 0, "%s: depth %d interlace %d" % (path, depth, interlace)
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[color_type]
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    assert len(raw) == height * (stride + 1), "%s: %d bytes of image data" % (path, len(raw))
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = previous[x]
            c = previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
            else:
                assert kind == 0, "%s: filter type %d" % (path, kind)
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows


def read_png(path):
    return parse_png(read_bytes(path), path)


def parse_npy(data, path=".npy"):
    """(header dict, data bytes)."""
    header, start = npy_header(data, path)
    return header, data[start:]


def read_npy(path):
    return parse_npy(read_bytes(path), path)


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def tree(directory):
    """Relative paths of everything under directory (directories end in '/')."""
    found = set()
    for root, dirs, files in os.walk(directory):
        rel = os.path.relpath(root, directory)
        for name in dirs:
            found.add(os.path.normpath(os.path.join(rel, name)) + "/")
        for name in files:
            found.add(os.path.normpath(os.path.join(rel, name)))
    return found
