"""``python -m ppadrc.figures reproduce|report ...``: the ``ppadrc reproduce`` / ``ppadrc report``
commands without the main CLI (same arguments, JSON output; errors as JSON on stderr, exit 2)."""

from __future__ import annotations

import argparse
import sys

from ..errors import PPADRCError
from ..io import dumps
from .cli import add_parser


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m ppadrc.figures")
    sub = p.add_subparsers(dest="command", required=True)
    add_parser(sub)
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        out = args.func(args)
    except PPADRCError as exc:
        print(dumps(exc.to_json()), file=sys.stderr)
        return 2
    print(dumps(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
