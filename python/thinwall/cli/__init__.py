"""The ``thinwall`` command. Each module of this package is one subcommand of its name, added by
``_common.add_subcommand``; errors become one line on stderr and a non-zero exit code."""
from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from ..errors import ThinwallError
from ._common import add_subcommand


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand module of this package registered (modules
    whose name starts with "_" hold shared helpers, not subcommands)."""
    from .. import __version__
    parser = argparse.ArgumentParser(
        prog="thinwall", description="Grasp planning for thin-walled deformable objects.")
    parser.add_argument("--version", action="version", version=f"thinwall {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_")):
        add_subcommand(subparsers, module, importlib.import_module(f"{__name__}.{module}"))
    return parser


def main(argv=None) -> int:
    """Entry point of the console script; returns the process exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(args.run(args) or 0)
    except ThinwallError as exc:
        print(f"thinwall {args.command}: error: {exc}", file=sys.stderr)
        return 1
    except (OSError, ValueError) as exc:
        print(f"thinwall {args.command}: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"thinwall {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
