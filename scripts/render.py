#!/usr/bin/env python3
"""Thin wrapper: ``python scripts/render.py [options]`` is ``vpocket-crb render [options]`` (see --help)."""

import sys

from vpocket_crb.cli import run_subcommand

if __name__ == "__main__":
    sys.exit(run_subcommand("render"))
