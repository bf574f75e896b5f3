"""The Ariane 5 ECA-like launcher of ariane5_gto.toml (next to this script) from Kourou into a
250 x 35 943 km transfer orbit at 6 deg, solved from Python: two solid strap-on boosters lit
on the ground beside the cryogenic core and dropped at their burnout, the core alone to its
burnout, the upper stage to the orbit, inserting where it is best along it; maximum payload.
The same solve as ``launchtraj solve examples/ariane5_gto/ariane5_gto.toml``; the script is
examples/tsto_3d's with this mission file.

    python examples/ariane5_gto/ariane5_gto.py               # results into out/ariane5_gto/
    python examples/ariane5_gto/ariane5_gto.py --out DIR     # results into DIR
    python examples/ariane5_gto/ariane5_gto.py --write-docs  # also copy histories.png to
                                                             # docs/results/ariane5_gto.png
"""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

MISSION_FILE = Path(__file__).with_name("ariane5_gto.toml")
DEFAULT_OUT = Path("out") / "ariane5_gto"
_TSTO_3D = runpy.run_path(str(Path(__file__).parents[1] / "tsto_3d" / "tsto_3d.py"))


def main(out=None) -> dict:
    """``tsto_3d.main`` on this mission file."""
    return _TSTO_3D["main"](out, MISSION_FILE, DEFAULT_OUT)


if __name__ == "__main__":
    sys.exit(_TSTO_3D["cli"](None, MISSION_FILE, DEFAULT_OUT, "ariane5_gto.png"))
