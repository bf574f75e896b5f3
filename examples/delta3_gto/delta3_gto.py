"""The Delta III-like launch benchmark of delta3_gto.toml (next to this script), solved from
Python: a core stage with six ground-lit and three air-lit strap-on boosters and an upper
stage, from 28.5 deg N into a geostationary transfer orbit given by its five classical
elements; maximum final mass, compared with the published optimum (7529.712 kg, Patterson and
Rao, GPOPS-II, ACM TOMS 2014; Betts, 2010, section 6.15). The same solve as
``launchtraj solve examples/delta3_gto/delta3_gto.toml``; the script is examples/tsto_3d's
with this mission file, plus the comparison.

    python examples/delta3_gto/delta3_gto.py               # results into out/delta3_gto/
    python examples/delta3_gto/delta3_gto.py --out DIR     # results into DIR
    python examples/delta3_gto/delta3_gto.py --write-docs  # also copy histories.png to
                                                           # docs/results/delta3_gto.png
"""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

MISSION_FILE = Path(__file__).with_name("delta3_gto.toml")
DEFAULT_OUT = Path("out") / "delta3_gto"
PUBLISHED_FINAL_MASS_KG = 7529.712412
"""Optimum final mass of the benchmark (GPOPS-II, 2014; Betts 2010: 7529.7 kg)."""
_TSTO_3D = runpy.run_path(str(Path(__file__).parents[1] / "tsto_3d" / "tsto_3d.py"))


def main(out=None) -> dict:
    """``tsto_3d.main`` on this mission file, with the published optimum for comparison."""
    s = _TSTO_3D["main"](out, MISSION_FILE, DEFAULT_OUT)
    s["published_final_mass_kg"] = PUBLISHED_FINAL_MASS_KG
    return s


if __name__ == "__main__":
    code = _TSTO_3D["cli"](None, MISSION_FILE, DEFAULT_OUT, "delta3_gto.png")
    print(f"published optimum final mass {PUBLISHED_FINAL_MASS_KG:.3f} kg")
    sys.exit(code)
