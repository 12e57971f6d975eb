# SPDX-License-Identifier: Apache-2.0
"""tools/bench_compare.py's logic on hand-made `panonav bench --json` results: which
TARGETS.md targets a run meets (published fp32 and int8, Lite int8 at 30 FPS, 2 threads only),
the figures it prints, the per-kind table, the quantize.py command of the int8 file and the
choice of calibration frames. No timing is asserted."""

import os
import tempfile
import unittest

import bench_compare


def bench(ms, percent=None, int8_percent=None, kinds=None, s8_gmac=0.0):
    r = {"ms_per_frame": ms, "ms_min": ms * 0.9, "isa": "avx512", "gmac_per_frame": 50.25,
         "gmac_per_s": 50.25 / (ms * 1e-3), "arena_bytes": 10, "arena_lower_bound_bytes": 9,
         "weight_bytes": 7, "s8conv_gmac_per_frame": s8_gmac, "kinds": kinds or {}}
    if percent is not None:
        r.update(peak_gmac_per_s=200.0, peak_isa="avx512", percent_of_peak=percent,
                 int8_peak_gmac_per_s=800.0, int8_peak_instruction="vpdpbusd zmm",
                 percent_of_int8_peak=int8_percent)
    return r


class Targets(unittest.TestCase):
    def test_published_int8_needs_time_and_fraction_of_peak(self):
        rows = bench_compare.targets("published", 2, int8=bench(300.0, 40.0, 55.0))
        self.assertEqual([r[0] for r in rows],
                         ["int8 frame time", "int8 fraction of int8 dot-product peak"])
        self.assertEqual([r[3] for r in rows], ["**met**", "**met**"])
        rows = bench_compare.targets("published", 2, int8=bench(351.0, 40.0, 49.9))
        self.assertEqual([r[3] for r in rows], ["**not met**", "**not met**"])
        self.assertEqual(rows[0][1], "<= 350 ms")

    def test_published_fp32(self):
        rows = bench_compare.targets("published", 2, fp32=bench(416.0, 59.3))
        self.assertEqual([(r[0], r[3]) for r in rows],
                         [("fp32 frame time", "**met**"),
                          ("fp32 fraction of FMA peak", "**not met**")])

    def test_lite_is_30_fps(self):
        met = bench_compare.targets("lite", 2, int8=bench(33.3, 1.0, 1.0))
        missed = bench_compare.targets("lite", 2, int8=bench(33.4, 1.0, 1.0))
        self.assertEqual(len(met), 1)  # no fraction-of-peak target for Lite
        self.assertEqual(met[0][3], "**met**")
        self.assertEqual(missed[0][3], "**not met**")
        self.assertIn("29.9 FPS", missed[0][2])

    def test_only_two_threads_and_known_configs(self):
        self.assertEqual(bench_compare.targets("published", 1, int8=bench(1.0, 99, 99)), [])
        self.assertEqual(bench_compare.targets("tiny18", 2, int8=bench(1.0, 99, 99)), [])


class Figures(unittest.TestCase):
    def test_rows_of_a_run_with_both_precisions_and_torch(self):
        rows = dict(bench_compare.figure_rows("published", 2, bench(400.0, 60.0),
                                              bench(200.0, 30.0, 45.0, s8_gmac=48.0),
                                              torch_ms=5000.0, torch_version="1.13"))
        self.assertEqual(rows["int8 speed-up over fp32"], "2.00x")
        self.assertEqual(rows["panonav int8 speed-up over PyTorch"], "25.00x")
        self.assertEqual(rows["panonav fp32 speed-up over PyTorch"], "12.50x")
        self.assertEqual(rows["int8: int8 conv GMAC/s, % of int8 peak"], "240.0, 45.0 %")
        self.assertEqual(rows["conv GMAC/frame (of it int8)"], "50.250 (48.000)")
        self.assertEqual(rows["TARGETS.md anchor: PyTorch fp32, ms/frame"], "5050")

    def test_int8_alone(self):
        rows = dict(bench_compare.figure_rows("lite", 2, None, bench(50.0, 5.0, 3.0)))
        self.assertNotIn("int8 speed-up over fp32", rows)
        self.assertIn("panonav int8 (avx512), ms/frame (best)", rows)


class Kinds(unittest.TestCase):
    def test_union_of_kinds_slowest_first(self):
        k = lambda n, ms: {"count": n, "ms": ms, "gmac": 0.0}
        fp32 = bench(10.0, kinds={"conv": k(126, 9.0), "resize": k(16, 3.0)})
        int8 = bench(10.0, kinds={"s8conv": k(115, 8.0), "resize_sum": k(2, 5.0),
                                  "conv": k(10, 0.2)})
        rows = bench_compare.kinds_table(fp32, int8)
        self.assertEqual([r[0] for r in rows], ["conv", "s8conv", "resize_sum", "resize"])
        self.assertEqual(rows[0], ("conv", "126: 9.00", "10: 0.20"))
        self.assertEqual(rows[3], ("resize", "16: 3.00", "-"))


class Int8File(unittest.TestCase):
    def test_quantize_as_the_demo(self):
        cmd = bench_compare.quantize_cmd("m.safetensors", "r.json", "q.safetensors")
        self.assertTrue(cmd[1].endswith(os.path.join("tools", "quantize.py")))
        self.assertEqual(cmd[2:], ["m.safetensors", "--ranges", "r.json", "--out",
                                   "q.safetensors", "--range", "mean", "--depth-head", "float"])

    def test_calibration_frames(self):
        with tempfile.TemporaryDirectory() as d:
            self.assertEqual(bench_compare.calib_dir(None, "/x/panonav", 3, 512, 256, d),
                             bench_compare.DEFAULT_CALIB)
            scenes = os.path.join(d, "scenes")
            os.mkdir(scenes)
            with self.assertRaises(SystemExit):  # a given folder without frames is an error
                bench_compare.calib_dir(scenes, "/x/panonav", 3, 512, 256, d)
            open(os.path.join(scenes, "000000_rgb.png"), "wb").close()
            self.assertEqual(bench_compare.calib_dir(scenes, "/x/panonav", 3, 512, 256, d),
                             scenes)


if __name__ == "__main__":
    unittest.main()
