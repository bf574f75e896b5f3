"""The ``launchtraj`` command line."""

from __future__ import annotations

import argparse
import sys


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="launchtraj", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("demo", help="evaluate the physical models of the seed SSTO vehicle and "
                                "print a table")
    args = parser.parse_args(argv)
    if args.command == "demo":
        from launchtraj import demo

        return demo.main()
    return 2  # pragma: no cover - argparse rejects unknown commands


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
