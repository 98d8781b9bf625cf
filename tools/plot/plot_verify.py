#!/usr/bin/env python3
"""A verification.

usage: plot_verify.py  history, phase portrait, growth rate (verify.png/.svg):DIR [--measure NAME]
       [--size W,H] [--dpi N] [--format png,pdf,svg] [--xlim LO,HI] [--ylim LO,HI] [--title T] [--out PATH]
Several run directories of one kind: drawn over each other into RUN1/overlay.* (or --out).
A thin caller of the Python package python/aerobif (aerobif.cli.main_verify), which `aerobif` puts on
PYTHONPATH; the source tree's python/ is the fallback. Exit codes: 0 drawn, 2 bad arguments or
data, 4 matplotlib or pandas missing.
"""
import sys

from _package import cli  # the package, or exit 4 naming what is missing

if __name__ == "__main__":
    sys.exit(cli.main_verify())
