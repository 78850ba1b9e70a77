# SPDX-License-Identifier: Apache-2.0
"""The plot scripts' shared ending: write a figure to a PNG file and close it, a write error
reported on stderr with the script's name (exit status 1) instead of a traceback."""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save_png(fig, path, prog):
    """Write fig to path at 90 dpi and close it; 0 on success, 1 (message on stderr) if it cannot be written."""
    try:
        fig.savefig(path, dpi=90)
    except OSError as e:
        print(f"{prog}: cannot write '{path}': {e}", file=sys.stderr)
        return 1
    finally:
        plt.close(fig)
    print(f"wrote {path}", file=sys.stderr)
    return 0
