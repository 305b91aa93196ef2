"""``thinwall plugins``: every contact plugin found (name, ABI version, file) and every file that
was refused, with the reason."""
from __future__ import annotations

import os
import sys


SUMMARY = "list the contact-patch plugins found and the files refused"
DESCRIPTION = ("Search the build's thinwall-plugins/ folder, TW_BUILD_PLUGIN_DIR and "
               "THINWALL_PLUGIN_PATH (plus any paths given) for contact plugins.")


def add_arguments(parser) -> None:
    """The arguments of ``thinwall plugins``."""
    parser.add_argument("paths", nargs="*", metavar="PATH",
                        help="extra plugin files or folders to examine first")


def run(args) -> int:
    from ..plugins import plugin_folders, plugins
    print("searched: " + (", ".join(plugin_folders()) or "(no plugin folder exists)"))
    records = plugins(args.paths)
    loaded = [r for r in records if r.refusal is None]
    refused = [r for r in records if r.refusal is not None]
    for r in loaded:
        print(f"  {r.name:<12} ABI {r.abi:<5} {r.path}\n{'':16}{r.description}")
    for r in refused:
        print(f"  refused      {r.path}: {r.refusal}")
    print(f"{len(loaded)} plugin(s), {len(refused)} refused")
    # A path the user named that was refused is an error (exit 1), not just a line of the list.
    given = [os.path.abspath(p) for p in args.paths]
    failed = [r for r in refused if any(os.path.abspath(r.path) == g or
                                        os.path.abspath(r.path).startswith(g + os.sep) for g in given)]
    if failed:
        print(f"thinwall plugins: error: {len(failed)} of the given plugin paths refused",
              file=sys.stderr)
        return 1
    return 0
