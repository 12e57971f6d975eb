# SPDX-License-Identifier: Apache-2.0
"""Shared bits of the tools tests."""

import os
import subprocess
import sys

import torch

TOOLS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(TOOLS)
FIXTURES = os.path.join(REPO, "tests", "fixtures", "parity")

torch.set_num_threads(2)


def run_tool(script: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, os.path.join(TOOLS, script)] + list(args),
                          capture_output=True, text=True, cwd=TOOLS)
