"""The aerobif Python package for the thin plot scripts of this folder.

`aerobif` puts the package's directory first on PYTHONPATH when it runs a script; run by hand from
the source tree, the scripts fall back to the tree's python/. Exit code 4 when the package or
numpy/pandas/matplotlib cannot be imported (the run's data are written already).
"""
import os
import sys

try:
    from aerobif import cli
except ImportError:
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
    try:
        from aerobif import cli
    except ImportError as e:
        print(f"{e} (Debian: apt-get install python3-numpy python3-pandas python3-matplotlib)", file=sys.stderr)
        sys.exit(4)
