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
    python examples/delta3_gto/delta3_gto.py --cartesian   # delta3_gto_cartesian.toml: every
                                                           # phase Cartesian from the pad
"""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

MISSION_FILE = Path(__file__).with_name("delta3_gto.toml")
CARTESIAN_FILE = Path(__file__).with_name("delta3_gto_cartesian.toml")
DEFAULT_OUT = Path("out") / "delta3_gto"
PUBLISHED_FINAL_MASS_KG = 7529.712412
"""Optimum final mass of the benchmark (GPOPS-II, 2014; Betts 2010: 7529.7 kg)."""
_TSTO_3D = runpy.run_path(str(Path(__file__).parents[1] / "tsto_3d" / "tsto_3d.py"))


def main(out=None, cartesian: bool = False) -> dict:
    """``tsto_3d.main`` on this mission file (``cartesian``: its Cartesian version), with the
    published optimum for comparison."""
    path, name = (CARTESIAN_FILE, "delta3_gto_cartesian") if cartesian else \
        (MISSION_FILE, "delta3_gto")
    s = _TSTO_3D["main"](out, path, Path("out") / name)
    s["published_final_mass_kg"] = PUBLISHED_FINAL_MASS_KG
    return s


def cli(argv=None) -> int:
    import argparse
    import shutil

    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--out", type=Path, default=None,
                    help="directory for summary.json, report.txt, histories.png")
    ap.add_argument("--cartesian", action="store_true",
                    help="solve delta3_gto_cartesian.toml (every phase Cartesian from the pad)")
    ap.add_argument("--write-docs", action="store_true",
                    help="also copy histories.png to docs/results/<mission>.png")
    args = ap.parse_args(argv)
    s = main(args.out, args.cartesian)
    _TSTO_3D["print_table"](s)
    final = s["objective"]["value"]
    print(f"final mass {final:.3f} kg; published optimum {PUBLISHED_FINAL_MASS_KG:.3f} kg "
          f"({(final - PUBLISHED_FINAL_MASS_KG) / PUBLISHED_FINAL_MASS_KG:+.3%})")
    if args.write_docs:
        name = "delta3_gto_cartesian" if args.cartesian else "delta3_gto"
        results = _TSTO_3D["RESULTS"]
        shutil.copyfile(Path(s["out_dir"]) / "histories.png", results / f"{name}.png")
        print(f"copied histories.png to {results / f'{name}.png'}")
    return 0 if s["converged"] else 1


if __name__ == "__main__":
    sys.exit(cli())
