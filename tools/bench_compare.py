#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""panonav against the PyTorch reference in one run, on the same configuration and threads.

Writes a random-weight model of the configuration (speed does not depend on the values),
then runs `panonav bench --json --peak` and tools/bench_torch.py --json one after the other,
and prints a Markdown table with the anchors of TARGETS.md beside the measured figures.

    /usr/bin/python3 tools/bench_compare.py --config published --threads 2 --frames 3
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from fredsnet import configs  # noqa: E402
from fredsnet.export import export  # noqa: E402
from fredsnet.model import FreDSNet  # noqa: E402

# TARGETS.md, measured on this machine kind.
ANCHORS = {
    "published": {"torch_ms_2t": 5050.0, "target_ms_2t": 1300.0},
}


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    if out.stderr.strip():
        print(out.stderr.strip(), file=sys.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="published", choices=configs.NAMES)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--panonav", default=os.path.join(HERE, "..", "build", "panonav"))
    ap.add_argument("--model", help="an existing model file of the configuration")
    ap.add_argument("--skip-torch", action="store_true")
    a = ap.parse_args(argv)

    with tempfile.TemporaryDirectory() as tmp:
        model_path = a.model
        if model_path is None:
            torch.manual_seed(0)
            model_path = os.path.join(tmp, "model.safetensors")
            export(FreDSNet(configs.get(a.config)).eval(), model_path)
        ours = run_json([a.panonav, "bench", model_path, "--threads", str(a.threads),
                         "--frames", str(a.frames), "--json", "--peak"])
    theirs = None
    if not a.skip_torch:
        theirs = run_json([sys.executable, os.path.join(HERE, "bench_torch.py"), "--config",
                           a.config, "--threads", str(a.threads), "--frames", str(a.frames),
                           "--json"])

    anchor = ANCHORS.get(a.config, {})
    rows = [
        ("panonav fp32 (%s), ms/frame" % ours["isa"], "%.0f" % ours["ms_per_frame"]),
        ("panonav GMAC/s", "%.1f" % ours["gmac_per_s"]),
        ("fp32 FMA peak, same run, GMAC/s", "%.1f" % ours["peak_gmac_per_s"]),
        ("panonav % of peak", "%.1f %%" % ours["percent_of_peak"]),
        ("conv GMAC/frame", "%.2f" % ours["gmac_per_frame"]),
        ("arena bytes (lower bound)", "%d (%d)" % (ours["arena_bytes"],
                                                   ours["arena_lower_bound_bytes"])),
        ("packed weight bytes", "%d" % ours["weight_bytes"]),
    ]
    if theirs is not None:
        rows.insert(1, ("PyTorch %s fp32, same run, ms/frame" % torch.__version__,
                        "%.0f" % theirs["ms_per_frame"]))
        rows.insert(2, ("speed-up over PyTorch", "%.2fx" % (theirs["ms_per_frame"] /
                                                           ours["ms_per_frame"])))
    if "torch_ms_2t" in anchor and a.threads == 2:
        rows.append(("TARGETS.md anchor: PyTorch, ms/frame", "%.0f" % anchor["torch_ms_2t"]))
        rows.append(("TARGETS.md target: panonav, ms/frame", "%.0f" % anchor["target_ms_2t"]))
    print("| %s, %d threads, %d frames | value |" % (a.config, a.threads, a.frames))
    print("| --- | --- |")
    for k, v in rows:
        print("| %s | %s |" % (k, v))
    print()
    print("| operator kind | ms/frame | GMAC |")
    print("| --- | --- | --- |")
    for kind, k in sorted(ours["kinds"].items(), key=lambda kv: -kv[1]["ms"]):
        print("| %s (%d) | %.1f | %.2f |" % (kind, k["count"], k["ms"], k["gmac"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
