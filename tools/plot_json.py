"""What tools/plot_paper.py and tools/plot_trade.py share: one error line, the JSON a
benchmark wrote (checked for the keys the plot needs) and matplotlib without a display.
Imported from the scripts' own folder (Python puts a script's folder first on its path)."""

import json
import os
import sys


def fail(message):
    """One line naming the script and what is wrong, then exit status 1."""
    print(f"{os.path.basename(sys.argv[0])}: {message}", file=sys.stderr)
    sys.exit(1)


def load(path, required, what):
    """The JSON object at path; fails with one line when it cannot be read or lacks a key of
    `required` (what: the benchmark output it should be, for that line)."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")
    if not isinstance(data, dict) or not set(required) <= data.keys():
        needs = " and ".join(f"'{key}'" for key in required)
        fail(f"{path}: not {what} (needs {needs})")
    return data


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display), or one line saying how to get it."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("needs matplotlib (apt-get install python3-matplotlib; run with /usr/bin/python3)")
    return plt
