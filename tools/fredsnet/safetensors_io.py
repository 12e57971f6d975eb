# SPDX-License-Identifier: Apache-2.0
"""Minimal safetensors writer and reader (numpy arrays), no third-party package.

Layout: u64 little-endian header length N, N bytes of JSON, then the raw little-endian
data. The header is padded with spaces so that the data block starts 8-byte aligned for
an mmap reader. Tensors follow each other without gaps, as the reference safetensors
validator requires, so each is aligned to its element size (F32: 4 bytes).
"""

import json
import struct
from typing import Dict, Optional, Tuple

import numpy as np

_DTYPES = {"F64": "<f8", "F32": "<f4", "F16": "<f2", "I64": "<i8", "I32": "<i4",
           "I16": "<i2", "I8": "i1", "U8": "u1", "BOOL": "?"}
_NAMES = {np.dtype(v): k for k, v in _DTYPES.items()}


def _align(n: int) -> int:
    return (n + 7) // 8 * 8


def save(path: str, tensors: Dict[str, np.ndarray],
         metadata: Optional[Dict[str, str]] = None) -> None:
    """Writes tensors in the given order."""
    header, blobs, offset = {}, [], 0
    if metadata:
        if not all(isinstance(v, str) for v in metadata.values()):
            raise TypeError("safetensors metadata values must be strings")
        header["__metadata__"] = dict(metadata)
    for name, arr in tensors.items():
        arr = np.asarray(arr)
        dt = arr.dtype.newbyteorder("<") if arr.dtype.byteorder == ">" else arr.dtype
        if dt not in _NAMES:
            raise TypeError("tensor %r: unsupported dtype %s" % (name, arr.dtype))
        data = arr.astype(dt, copy=False).tobytes()
        header[name] = {"dtype": _NAMES[dt], "shape": list(arr.shape),
                        "data_offsets": [offset, offset + len(data)]}
        blobs.append(data)
        offset += len(data)
    text = json.dumps(header, separators=(",", ":")).encode("utf-8")
    text += b" " * (_align(len(text)) - len(text))
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(text)))
        f.write(text)
        for b in blobs:
            f.write(b)


def load(path: str) -> Tuple[Dict[str, np.ndarray], Dict[str, str]]:
    """Returns (tensors in file order, metadata)."""
    with open(path, "rb") as f:
        raw = f.read()
    if len(raw) < 8:
        raise ValueError("%s: too short for a safetensors file" % path)
    (n,) = struct.unpack("<Q", raw[:8])
    if 8 + n > len(raw):
        raise ValueError("%s: header length %d past end of file" % (path, n))
    header = json.loads(raw[8:8 + n].decode("utf-8"))
    metadata = header.pop("__metadata__", {}) or {}
    data = memoryview(raw)[8 + n:]
    spans = sorted(tuple(info["data_offsets"]) for info in header.values())
    expected = 0
    for begin, end in spans:
        if begin != expected:
            raise ValueError("%s: data block has a gap or overlap at byte %d" % (path, begin))
        expected = end
    if expected != len(data):
        raise ValueError("%s: %d bytes of data, tensors cover %d" % (path, len(data), expected))
    tensors = {}
    for name, info in header.items():
        begin, end = info["data_offsets"]
        dt = np.dtype(_DTYPES[info["dtype"]])
        shape = tuple(info["shape"])
        count = int(np.prod(shape)) if shape else 1
        if not 0 <= begin <= end <= len(data) or end - begin != count * dt.itemsize:
            raise ValueError("%s: tensor %r has bad data_offsets %r" % (path, name, [begin, end]))
        tensors[name] = np.frombuffer(data[begin:end], dtype=dt).reshape(shape).copy()
    return tensors, metadata


def data_start(path: str) -> int:
    """Byte offset of the data block (8 + header length)."""
    with open(path, "rb") as f:
        (n,) = struct.unpack("<Q", f.read(8))
    return 8 + n
