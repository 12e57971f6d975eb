# SPDX-License-Identifier: Apache-2.0
"""safetensors writer/reader: round trip, and the byte layout read by hand."""

import json
import os
import struct
import tempfile
import unittest

import numpy as np

from fredsnet import safetensors_io


class SafetensorsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.tmp.name, "t.safetensors")

    def tearDown(self):
        self.tmp.cleanup()

    def read(self) -> bytes:
        with open(self.path, "rb") as f:
            return f.read()

    def sample(self):
        rng = np.random.default_rng(0)
        return {
            "w": rng.standard_normal((3, 5, 1, 1)).astype(np.float32),
            "odd": rng.standard_normal(7).astype(np.float32),  # 28 bytes: next one not 8-aligned
            "scalar": np.array(2.5, dtype=np.float32),
            "half": rng.standard_normal((2, 3)).astype(np.float16),
            "ids": np.arange(5, dtype=np.int64),
            "labels": np.array([[0, 255], [7, 1]], dtype=np.uint8),
            "empty": np.zeros((0, 4), dtype=np.float32),
        }

    def test_round_trip_keeps_order_values_dtypes_and_metadata(self):
        tensors = self.sample()
        safetensors_io.save(self.path, tensors, {"panonav": '{"a": 1}', "x": "y"})
        back, meta = safetensors_io.load(self.path)
        self.assertEqual(list(back), list(tensors))
        for k, v in tensors.items():
            self.assertEqual(back[k].dtype, v.dtype, k)
            self.assertEqual(back[k].shape, v.shape, k)
            np.testing.assert_array_equal(back[k], v)
        self.assertEqual(meta, {"panonav": '{"a": 1}', "x": "y"})

    def test_layout_read_by_hand(self):
        tensors = self.sample()
        safetensors_io.save(self.path, tensors, {"k": "v"})
        raw = self.read()
        (n,) = struct.unpack("<Q", raw[:8])
        self.assertEqual((8 + n) % 8, 0, "data block must start 8-byte aligned")
        self.assertEqual(safetensors_io.data_start(self.path), 8 + n)
        header_text = raw[8:8 + n].decode("utf-8")
        self.assertTrue(header_text.startswith("{"))
        self.assertEqual(json.loads(header_text.rstrip(" ")), json.loads(header_text),
                         "padding must be trailing spaces only")
        header = json.loads(header_text)
        self.assertEqual(header.pop("__metadata__"), {"k": "v"})
        self.assertEqual(header["w"]["dtype"], "F32")
        self.assertEqual(header["half"]["dtype"], "F16")
        self.assertEqual(header["ids"]["dtype"], "I64")
        self.assertEqual(header["labels"]["dtype"], "U8")
        self.assertEqual(header["scalar"]["shape"], [])
        # Contiguous, no gaps, covering the whole data block (reference validator rules).
        spans = sorted(tuple(h["data_offsets"]) for h in header.values())
        self.assertEqual(spans[0][0], 0)
        for (_, end), (begin, _) in zip(spans, spans[1:]):
            self.assertEqual(end, begin)
        self.assertEqual(spans[-1][1], len(raw) - 8 - n)
        b, e = header["odd"]["data_offsets"]
        np.testing.assert_array_equal(np.frombuffer(raw[8 + n + b:8 + n + e], "<f4"), tensors["odd"])

    def test_rejects_bad_offsets_and_truncation(self):
        safetensors_io.save(self.path, {"a": np.ones(4, np.float32)})
        raw = self.read()
        with open(self.path, "wb") as f:
            f.write(raw[:-4])
        with self.assertRaises(ValueError):
            safetensors_io.load(self.path)
        with open(self.path, "wb") as f:
            f.write(raw[:6])
        with self.assertRaises(ValueError):
            safetensors_io.load(self.path)

    def test_rejects_non_string_metadata_and_object_arrays(self):
        with self.assertRaises(TypeError):
            safetensors_io.save(self.path, {"a": np.ones(1, np.float32)}, {"n": 3})
        with self.assertRaises(TypeError):
            safetensors_io.save(self.path, {"a": np.array(["s"], dtype=object)})


if __name__ == "__main__":
    unittest.main()
