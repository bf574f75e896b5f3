"""The Falcon 9-like two-stage vehicle of tsto_sso.toml (next to this script) from Kourou
(5.2 deg N) into a 700 km circular sun-synchronous orbit (98.2 deg), solved from Python.

Launched northward (the launch azimuth a design variable, about 348 deg), J2 gravity; the
upper stage inserts into a 200 x 700 km transfer orbit, coasts to its apogee and circularizes
with a second burn. Maximum payload. The same solve as
``launchtraj solve examples/tsto_sso/tsto_sso.toml``; the script is examples/tsto_3d's with
this mission file.

    python examples/tsto_sso/tsto_sso.py               # results into out/tsto_sso/
    python examples/tsto_sso/tsto_sso.py --out DIR     # results into DIR
    python examples/tsto_sso/tsto_sso.py --write-docs  # also copy histories.png to
                                                       # docs/results/tsto_sso.png
"""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

MISSION_FILE = Path(__file__).with_name("tsto_sso.toml")
DEFAULT_OUT = Path("out") / "tsto_sso"
_TSTO_3D = runpy.run_path(str(Path(__file__).parents[1] / "tsto_3d" / "tsto_3d.py"))


def main(out=None) -> dict:
    """``tsto_3d.main`` on this mission file."""
    return _TSTO_3D["main"](out, MISSION_FILE, DEFAULT_OUT)


if __name__ == "__main__":
    sys.exit(_TSTO_3D["cli"](None, MISSION_FILE, DEFAULT_OUT, "tsto_sso.png"))
