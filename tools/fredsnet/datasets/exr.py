# SPDX-License-Identifier: Apache-2.0
"""A minimal OpenEXR reader for depth maps (3D60's *_depth_*.exr), numpy and zlib only.

Debian bookworm has no Python OpenEXR binding (python3-openexr does not exist there) and its
python3-imageio reads EXR only through a FreeImage plugin it does not ship, so this reads the
part of the format that single-channel float depth maps use:

- single-part scanline files (no tiles, no deep data, no multi-part);
- compression NONE, RLE, ZIPS and ZIP (the lossless, zlib-family ones); PIZ, PXR24, B44 and
  DWA are refused with a message saying so;
- HALF, FLOAT and UINT channels without subsampling.

Layout (OpenEXR's file layout document): magic 20000630 (76 2f 31 01), a version word whose
low byte is 2 and whose bits 9-12 flag tiles, long names, deep data and multi-part; then
attributes `name\\0 type\\0 int32 size, value` up to an empty name; then one uint64 offset per
chunk; each chunk is `int32 y, int32 size, data` holding a block of scanlines (1 line for
NONE/RLE/ZIPS, 16 for ZIP), each line all channels in header (alphabetical) order, little
endian. Compressed blocks went through two byte-level steps before zlib/RLE: the bytes were
split into even and odd positions (two halves), then delta-coded with a +128 bias; the
reader undoes both. A block whose packed size is not smaller than its raw size is stored raw.
"""

import struct
import zlib
from typing import Dict, Tuple

import numpy as np

from .common import DataError

MAGIC = 20000630
_COMPRESSION = {0: "NONE", 1: "RLE", 2: "ZIPS", 3: "ZIP", 4: "PIZ", 5: "PXR24", 6: "B44",
                7: "B44A", 8: "DWAA", 9: "DWAB"}
_LINES_PER_BLOCK = {0: 1, 1: 1, 2: 1, 3: 16}
_PIXEL_TYPES = {0: np.dtype("<u4"), 1: np.dtype("<f2"), 2: np.dtype("<f4")}
# Channels a depth map is stored under, in order of preference: Y (OpenCV's single-channel
# writer), Z (renderers' depth pass), then R of an RGB image whose channels are equal.
DEPTH_CHANNELS = ("Y", "Z", "depth", "R")


class ExrError(DataError):
    pass


def _cstring(buf: bytes, pos: int, path: str) -> Tuple[str, int]:
    end = buf.find(b"\0", pos)
    if end < 0:
        raise ExrError("%s: truncated EXR header" % path)
    return buf[pos:end].decode("latin-1"), end + 1


def read_header(buf: bytes, path: str = "<bytes>") -> Tuple[Dict[str, Tuple[str, bytes]], int]:
    """Attributes {name: (type, raw value)} and the offset just past the header."""
    if len(buf) < 8 or struct.unpack_from("<i", buf, 0)[0] != MAGIC:
        raise ExrError("%s: not an OpenEXR file (bad magic number)" % path)
    version = struct.unpack_from("<I", buf, 4)[0]
    if version & 0xFF != 2:
        raise ExrError("%s: EXR format version %d, only version 2 is read" % (path, version & 0xFF))
    if version & 0x200:
        raise ExrError("%s: tiled EXR files are not supported (scanline only)" % path)
    if version & 0x800:
        raise ExrError("%s: deep-data EXR files are not supported" % path)
    if version & 0x1000:
        raise ExrError("%s: multi-part EXR files are not supported" % path)
    attrs = {}
    pos = 8
    while True:
        name, pos = _cstring(buf, pos, path)
        if not name:
            return attrs, pos
        typ, pos = _cstring(buf, pos, path)
        if pos + 4 > len(buf):
            raise ExrError("%s: truncated EXR header" % path)
        size = struct.unpack_from("<i", buf, pos)[0]
        pos += 4
        if size < 0 or pos + size > len(buf):
            raise ExrError("%s: EXR attribute %r has a bad size %d" % (path, name, size))
        attrs[name] = (typ, buf[pos:pos + size])
        pos += size


def _channels(raw: bytes, path: str):
    """[(name, dtype)] in file order from a chlist value."""
    out, pos = [], 0
    while True:
        name, pos = _cstring(raw, pos, path)
        if not name:
            return out
        ptype, _linear, xs, ys = struct.unpack_from("<iB3xii", raw, pos)
        pos += 16
        if ptype not in _PIXEL_TYPES:
            raise ExrError("%s: channel %r has unknown pixel type %d" % (path, name, ptype))
        if xs != 1 or ys != 1:
            raise ExrError("%s: channel %r is subsampled (%d x %d), not supported"
                           % (path, name, xs, ys))
        out.append((name, _PIXEL_TYPES[ptype]))


def _undo_predictor_and_interleave(t: np.ndarray) -> bytes:
    # Delta decoding with the +128 bias is a running sum modulo 256.
    d = t.astype(np.int64)
    d[1:] -= 128
    d = np.cumsum(d) & 0xFF
    d = d.astype(np.uint8)
    n = d.size
    out = np.empty(n, dtype=np.uint8)
    half = (n + 1) // 2
    out[0::2] = d[:half]
    out[1::2] = d[half:]
    return out.tobytes()


def _rle_decode(data: bytes, expected: int, path: str) -> np.ndarray:
    out = bytearray()
    src = np.frombuffer(data, dtype=np.int8)
    i, n = 0, len(src)
    while i < n:
        c = int(src[i])
        if c < 0:  # -c literal bytes follow
            out += data[i + 1:i + 1 - c]
            i += 1 - c
        else:      # the next byte, c + 1 times
            if i + 1 >= n:
                raise ExrError("%s: truncated RLE block" % path)
            out += data[i + 1:i + 2] * (c + 1)
            i += 2
    if len(out) != expected:
        raise ExrError("%s: RLE block decodes to %d bytes, expected %d"
                       % (path, len(out), expected))
    return np.frombuffer(bytes(out), dtype=np.uint8)


def read_exr(path: str) -> Dict[str, np.ndarray]:
    """All channels of a scanline EXR file as float32 (HALF, FLOAT) or uint32 arrays, H x W."""
    with open(path, "rb") as f:
        buf = f.read()
    attrs, pos = read_header(buf, path)
    for need in ("channels", "compression", "dataWindow"):
        if need not in attrs:
            raise ExrError("%s: EXR header lacks the required attribute %r" % (path, need))
    channels = _channels(attrs["channels"][1], path)
    if not channels:
        raise ExrError("%s: EXR file has no channels" % path)
    comp = attrs["compression"][1][0]
    if comp not in _LINES_PER_BLOCK:
        raise ExrError("%s: EXR compression %s is not supported by the built-in reader (NONE, "
                       "RLE, ZIPS, ZIP are); convert the files losslessly to ZIP "
                       "(docs/TRAINING.md, 'Matterport3D through 3D60')"
                       % (path, _COMPRESSION.get(comp, str(comp))))
    x0, y0, x1, y1 = struct.unpack("<iiii", attrs["dataWindow"][1])
    width, height = x1 - x0 + 1, y1 - y0 + 1
    if width <= 0 or height <= 0:
        raise ExrError("%s: empty EXR data window %s" % (path, (x0, y0, x1, y1)))
    lines = _LINES_PER_BLOCK[comp]
    chunks = (height + lines - 1) // lines
    if pos + 8 * chunks > len(buf):
        raise ExrError("%s: truncated EXR offset table" % path)
    offsets = struct.unpack_from("<%dQ" % chunks, buf, pos)
    line_bytes = sum(width * dt.itemsize for _, dt in channels)
    planes = {name: np.empty((height, width), dtype=dt) for name, dt in channels}
    for off in offsets:
        if off + 8 > len(buf):
            raise ExrError("%s: EXR chunk offset %d is past the end of the file" % (path, off))
        y, size = struct.unpack_from("<ii", buf, off)
        row = y - y0
        if not 0 <= row < height or (row % lines):
            raise ExrError("%s: EXR chunk at line %d is outside the data window" % (path, y))
        if size < 0 or off + 8 + size > len(buf):
            raise ExrError("%s: truncated EXR chunk at line %d" % (path, y))
        n_lines = min(lines, height - row)
        raw_size = n_lines * line_bytes
        data = buf[off + 8:off + 8 + size]
        if comp == 0 or size >= raw_size:
            raw = data
        elif comp == 1:
            raw = _undo_predictor_and_interleave(_rle_decode(data, raw_size, path))
        else:
            try:
                packed = zlib.decompress(data)
            except zlib.error as e:
                raise ExrError("%s: bad zlib data in the EXR chunk at line %d: %s" % (path, y, e))
            if len(packed) != raw_size:
                raise ExrError("%s: EXR chunk at line %d decodes to %d bytes, expected %d"
                               % (path, y, len(packed), raw_size))
            raw = _undo_predictor_and_interleave(np.frombuffer(packed, dtype=np.uint8))
        if len(raw) != raw_size:
            raise ExrError("%s: EXR chunk at line %d holds %d bytes, expected %d"
                           % (path, y, len(raw), raw_size))
        at = 0
        for i in range(n_lines):
            for name, dt in channels:
                n = width * dt.itemsize
                planes[name][row + i] = np.frombuffer(raw, dtype=dt, count=width, offset=at)
                at += n
    return {name: (p.astype(np.float32) if p.dtype.kind == "f" else p)
            for name, p in planes.items()}


def read_depth(path: str) -> np.ndarray:
    """The depth channel (float32 H x W) of an EXR depth map: Y, Z, depth or R, in that order,
    or the only channel there is."""
    planes = read_exr(path)
    for name in DEPTH_CHANNELS:
        if name in planes:
            return planes[name].astype(np.float32)
    if len(planes) == 1:
        return next(iter(planes.values())).astype(np.float32)
    raise ExrError("%s: no depth channel (looked for %s; the file has %s)"
                   % (path, ", ".join(DEPTH_CHANNELS), ", ".join(sorted(planes))))


def write_exr(path: str, planes: Dict[str, np.ndarray], compression: str = "ZIP",
              half: bool = False) -> None:
    """Writes float planes (same H x W) as a scanline EXR; for test fixtures and tools.

    compression: NONE, ZIPS or ZIP. Channels are written in alphabetical order as the format
    requires.
    """
    codes = {"NONE": 0, "ZIPS": 2, "ZIP": 3}
    if compression not in codes:
        raise ValueError("write_exr: compression must be one of %s" % ", ".join(codes))
    comp = codes[compression]
    names = sorted(planes)
    shape = planes[names[0]].shape
    height, width = shape
    dt = np.dtype("<f2") if half else np.dtype("<f4")
    ptype = 1 if half else 2

    def attr(name, typ, value):
        return name.encode() + b"\0" + typ.encode() + b"\0" + struct.pack("<i", len(value)) + value

    chlist = b"".join(n.encode() + b"\0" + struct.pack("<iB3xii", ptype, 0, 1, 1) for n in names)
    chlist += b"\0"
    window = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = struct.pack("<iI", MAGIC, 2)
    header += attr("channels", "chlist", chlist)
    header += attr("compression", "compression", bytes([comp]))
    header += attr("dataWindow", "box2i", window)
    header += attr("displayWindow", "box2i", window)
    header += attr("lineOrder", "lineOrder", b"\0")
    header += attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
    header += attr("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0))
    header += attr("screenWindowWidth", "float", struct.pack("<f", 1.0))
    header += b"\0"
    lines = _LINES_PER_BLOCK[comp]
    chunks = []
    for row in range(0, height, lines):
        n_lines = min(lines, height - row)
        raw = b"".join(np.ascontiguousarray(planes[n][row + i], dtype=dt).tobytes()
                       for i in range(n_lines) for n in names)
        data = raw
        if comp != 0:
            b = np.frombuffer(raw, dtype=np.uint8)
            inter = np.concatenate([b[0::2], b[1::2]])
            delta = inter.astype(np.int64)
            delta[1:] = inter[1:].astype(np.int64) - inter[:-1].astype(np.int64) + 128
            packed = zlib.compress((delta & 0xFF).astype(np.uint8).tobytes(), 9)
            if len(packed) < len(raw):
                data = packed
        chunks.append(struct.pack("<ii", row, len(data)) + data)
    table_end = len(header) + 8 * len(chunks)
    offsets, at = [], table_end
    for c in chunks:
        offsets.append(at)
        at += len(c)
    with open(path, "wb") as f:
        f.write(header + struct.pack("<%dQ" % len(offsets), *offsets) + b"".join(chunks))
