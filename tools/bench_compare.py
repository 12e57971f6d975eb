#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""panonav fp32, panonav int8 and the PyTorch reference in one run, same configuration and threads.

Writes a random-weight model of the configuration (speed does not depend on the values); for
int8 also its int8 file (`panonav calibrate` on a few scenegen frames, then tools/quantize.py
--range mean --depth-head float, as docs/QUANTISATION.md makes the demo's). Then runs
`panonav bench --json --peak` on each file and tools/bench_torch.py --json one after the
other, and prints Markdown tables: the figures with TARGETS.md's anchors and whether each
target is met, and the time per operator kind of each engine.

    /usr/bin/python3 tools/bench_compare.py --config published --threads 2 --frames 3
    /usr/bin/python3 tools/bench_compare.py --config published --precision both --frames 3
    /usr/bin/python3 tools/bench_compare.py --config lite --precision both --skip-torch --frames 30
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)

from fredsnet import configs  # noqa: E402

# TARGETS.md ("Where panonav must get to"), measured on this machine kind, 2 threads.
ANCHORS = {
    "published": {"torch_ms_2t": 5050.0, "fp32_ms_2t": 1300.0, "fp32_peak_pct": 60.0,
                  "int8_ms_2t": 350.0, "int8_peak_pct": 50.0},
    # ">= 30 FPS at 512 x 256" is a frame time of at most 1000 / 30 ms.
    "lite": {"int8_ms_2t": 1000.0 / 30.0},
}
# The frames `panonav calibrate` reads when no --calib is given: the repository's own scenes.
DEFAULT_CALIB = os.path.join(REPO, "data", "scenes")


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    if out.stderr.strip():
        print(out.stderr.strip(), file=sys.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


def calib_dir(calib, panonav, frames, width, height, tmp):
    """A folder of scenegen frames to calibrate on: `calib` if it exists, else the repository's
    data/scenes, else `frames` frames made with the scenegen next to the panonav binary."""
    def has_frames(d):
        return os.path.isdir(d) and any(n.endswith("_rgb.png") for n in os.listdir(d))

    if calib:
        if not has_frames(calib):
            raise SystemExit("bench_compare: no *_rgb.png scenes in %s" % calib)
        return calib
    if has_frames(DEFAULT_CALIB):
        return DEFAULT_CALIB
    scenegen = os.path.join(os.path.dirname(panonav), "tools", "scenegen", "panonav-scenegen")
    out = os.path.join(tmp, "calib")
    subprocess.run([scenegen, "--seed", "0", "--count", str(frames), "--width", str(width),
                    "--height", str(height), "--out", out], check=True, capture_output=True)
    return out


def quantize_cmd(fp32_path, ranges_path, int8_path):
    """tools/quantize.py as docs/QUANTISATION.md makes the demo's int8 file."""
    return [sys.executable, os.path.join(HERE, "quantize.py"), fp32_path, "--ranges",
            ranges_path, "--out", int8_path, "--range", "mean", "--depth-head", "float"]


def make_int8(panonav, fp32_path, calib, frames, threads, tmp):
    ranges = os.path.join(tmp, "ranges.json")
    int8_path = os.path.join(tmp, "model-int8.safetensors")
    subprocess.run([panonav, "calibrate", fp32_path, calib, "--out", ranges, "--limit",
                    str(frames), "--threads", str(threads)], check=True, capture_output=True)
    subprocess.run(quantize_cmd(fp32_path, ranges, int8_path), check=True, capture_output=True)
    return int8_path


def bench_cmd(panonav, model, threads, frames):
    return [panonav, "bench", model, "--threads", str(threads), "--frames", str(frames),
            "--json", "--peak"]


def fps(ms):
    return 1000.0 / ms if ms > 0 else 0.0


def verdict(ok):
    return "**met**" if ok else "**not met**"


def targets(config, threads, fp32=None, int8=None):
    """TARGETS.md's targets that this run measures: (what, target, measured, verdict) rows.
    Only 2-thread runs are compared: the targets are for 2 threads."""
    a = ANCHORS.get(config, {})
    rows = []
    if threads != 2:
        return rows
    if fp32 is not None and "fp32_ms_2t" in a:
        ms = fp32["ms_per_frame"]
        rows.append(("fp32 frame time", "<= %.0f ms" % a["fp32_ms_2t"], "%.1f ms" % ms,
                     verdict(ms <= a["fp32_ms_2t"])))
        if "percent_of_peak" in fp32:
            p = fp32["percent_of_peak"]
            rows.append(("fp32 fraction of FMA peak", ">= %.0f %%" % a["fp32_peak_pct"],
                         "%.1f %%" % p, verdict(p >= a["fp32_peak_pct"])))
    if int8 is not None and "int8_ms_2t" in a:
        ms = int8["ms_per_frame"]
        want = ("<= %.0f ms" % a["int8_ms_2t"] if config != "lite" else
                ">= 30 FPS (<= %.1f ms)" % a["int8_ms_2t"])
        rows.append(("int8 frame time", want, "%.1f ms (%.1f FPS)" % (ms, fps(ms)),
                     verdict(ms <= a["int8_ms_2t"])))
        if "int8_peak_pct" in a and "percent_of_int8_peak" in int8:
            p = int8["percent_of_int8_peak"]
            rows.append(("int8 fraction of int8 dot-product peak",
                         ">= %.0f %%" % a["int8_peak_pct"], "%.1f %%" % p,
                         verdict(p >= a["int8_peak_pct"])))
    return rows


def figure_rows(config, threads, fp32=None, int8=None, torch_ms=None, torch_version=""):
    """(figure, value) rows of the run."""
    rows = []
    ref = fp32 or int8
    if fp32 is not None:
        rows.append(("panonav fp32 (%s), ms/frame (best)" % fp32["isa"],
                     "%.1f (%.1f)" % (fp32["ms_per_frame"], fp32["ms_min"])))
    if int8 is not None:
        rows.append(("panonav int8 (%s), ms/frame (best)" % int8["isa"],
                     "%.1f (%.1f)" % (int8["ms_per_frame"], int8["ms_min"])))
    if fp32 is not None and int8 is not None:
        rows.append(("int8 speed-up over fp32", "%.2fx" % (fp32["ms_per_frame"] /
                                                           int8["ms_per_frame"])))
    if torch_ms is not None:
        rows.append(("PyTorch %s fp32, same run, ms/frame" % torch_version, "%.0f" % torch_ms))
        for name, r in (("fp32", fp32), ("int8", int8)):
            if r is not None:
                rows.append(("panonav %s speed-up over PyTorch" % name,
                             "%.2fx" % (torch_ms / r["ms_per_frame"])))
    rows.append(("conv GMAC/frame (of it int8)", "%.3f (%.3f)" % (
        ref["gmac_per_frame"], (int8 or {}).get("s8conv_gmac_per_frame", 0.0))))
    if "peak_gmac_per_s" in ref:
        rows.append(("fp32 FMA peak (%s, %d threads), same run, GMAC/s" % (ref["peak_isa"],
                                                                          threads),
                     "%.1f" % ref["peak_gmac_per_s"]))
    if "int8_peak_gmac_per_s" in ref:
        rows.append(("int8 peak (%s, %d threads), same run, GMAC/s" % (
            ref["int8_peak_instruction"], threads), "%.1f" % ref["int8_peak_gmac_per_s"]))
    if fp32 is not None and "percent_of_peak" in fp32:
        rows.append(("fp32: conv GMAC/s, % of FMA peak", "%.1f, %.1f %%" % (
            fp32["gmac_per_s"], fp32["percent_of_peak"])))
    if int8 is not None and "percent_of_int8_peak" in int8:
        s8 = int8["s8conv_gmac_per_frame"] / (int8["ms_per_frame"] * 1e-3)
        rows.append(("int8: int8 conv GMAC/s, % of int8 peak", "%.1f, %.1f %%" % (
            s8, int8["percent_of_int8_peak"])))
    for name, r in (("fp32", fp32), ("int8", int8)):
        if r is not None:
            rows.append(("%s arena bytes (lower bound), packed weight bytes" % name,
                         "%d (%d), %d" % (r["arena_bytes"], r["arena_lower_bound_bytes"],
                                          r["weight_bytes"])))
    a = ANCHORS.get(config, {})
    if "torch_ms_2t" in a and threads == 2:
        rows.append(("TARGETS.md anchor: PyTorch fp32, ms/frame", "%.0f" % a["torch_ms_2t"]))
    return rows


def kinds_table(fp32=None, int8=None):
    """(kind, fp32 'count: ms', int8 'count: ms') rows, slowest first (by the larger time)."""
    kinds = set((fp32 or {}).get("kinds", {})) | set((int8 or {}).get("kinds", {}))

    def cell(r, k):
        if r is None or k not in r["kinds"]:
            return "-"
        return "%d: %.2f" % (r["kinds"][k]["count"], r["kinds"][k]["ms"])

    def key(k):
        return -max((r or {}).get("kinds", {}).get(k, {}).get("ms", 0.0) for r in (fp32, int8))

    return [(k, cell(fp32, k), cell(int8, k)) for k in sorted(kinds, key=lambda k: (key(k), k))]


def markdown(header, rows):
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="published", choices=configs.NAMES)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--precision", default="fp32", choices=("fp32", "int8", "both"))
    ap.add_argument("--panonav", default=os.path.join(REPO, "build", "bin", "panonav"))
    ap.add_argument("--model", help="an existing fp32 model file of the configuration")
    ap.add_argument("--int8-model", help="an existing int8 model file (skips calibration)")
    ap.add_argument("--calib", help="scenegen folder to calibrate the int8 file on "
                    "(default: data/scenes, else frames made with panonav-scenegen)")
    ap.add_argument("--calib-frames", type=int, default=3,
                    help="frames to calibrate on (speed does not depend on the ranges)")
    ap.add_argument("--skip-torch", action="store_true")
    a = ap.parse_args(argv)
    want_fp32 = a.precision in ("fp32", "both")
    want_int8 = a.precision in ("int8", "both")

    cfg = configs.get(a.config)
    fp32 = int8 = None
    with tempfile.TemporaryDirectory() as tmp:
        model_path = a.model
        if model_path is None and (want_fp32 or not a.int8_model):
            import torch
            from fredsnet.export import export
            from fredsnet.model import FreDSNet
            torch.manual_seed(0)
            model_path = os.path.join(tmp, "model.safetensors")
            export(FreDSNet(cfg).eval(), model_path)
        int8_path = a.int8_model
        if want_int8 and int8_path is None:
            calib = calib_dir(a.calib, a.panonav, a.calib_frames, cfg.input_w, cfg.input_h, tmp)
            int8_path = make_int8(a.panonav, model_path, calib, a.calib_frames, a.threads, tmp)
        if want_fp32:
            fp32 = run_json(bench_cmd(a.panonav, model_path, a.threads, a.frames))
        if want_int8:
            int8 = run_json(bench_cmd(a.panonav, int8_path, a.threads, a.frames))
    torch_ms, torch_version = None, ""
    if not a.skip_torch:
        theirs = run_json([sys.executable, os.path.join(HERE, "bench_torch.py"), "--config",
                           a.config, "--threads", str(a.threads), "--frames", str(a.frames),
                           "--json"])
        import torch
        torch_ms, torch_version = theirs["ms_per_frame"], torch.__version__

    print(markdown(("%s, %d threads, %d frames (median)" % (a.config, a.threads, a.frames),
                    "value"),
                   figure_rows(a.config, a.threads, fp32, int8, torch_ms, torch_version)))
    t = targets(a.config, a.threads, fp32, int8)
    if t:
        print()
        print(markdown(("TARGETS.md", "target", "measured", "verdict"), t))
    print()
    print(markdown(("operator kind", "fp32 layers: ms/frame", "int8 layers: ms/frame"),
                   kinds_table(fp32, int8)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
