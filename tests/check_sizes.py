#!/usr/bin/env python3
"""House rule check (DESIGN.md §2, issue 10): no file in libthinwall/src over 500 lines, no
function over 120 lines unless the comment above it says why (a line containing "long:").

Functions are found by shape: a line at column 0 (or one indent inside a namespace-free struct)
that ends with "{" and is not a namespace, struct, class or extern block, up to the matching "}"
at the same column. Prints each offender and exits 1 if there is any."""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent / "libthinwall" / "src"
MAX_FILE, MAX_FUNCTION = 500, 120
NOT_A_FUNCTION = re.compile(r"^\s*(namespace|struct|class|extern|enum|union)\b|=\s*\{$")


def offenders():
    for path in sorted(ROOT.rglob("*")):
        if path.suffix not in {".cpp", ".hpp", ".h"}:
            continue
        lines = path.read_text().splitlines()
        rel = path.relative_to(ROOT.parent.parent)
        if len(lines) > MAX_FILE:
            yield f"{rel}: {len(lines)} lines (max {MAX_FILE})"
        start = None
        for i, line in enumerate(lines):
            if start is None:
                if line and not line[0].isspace() and line.rstrip().endswith("{") and not NOT_A_FUNCTION.search(line):
                    start = i
                    # a signature may span lines: look back to its first line for the comment
                    first = i
                    while first > 0 and lines[first - 1] and not lines[first - 1].startswith(("//", "}")) \
                            and lines[first - 1][0].isspace():
                        first -= 1
                    head = first
            elif line.startswith("}"):
                length = i - head + 1
                comment = lines[head - 1] if head > 0 else ""
                if length > MAX_FUNCTION and "long:" not in comment:
                    yield f"{rel}:{head + 1}: function of {length} lines (max {MAX_FUNCTION}): {lines[head].strip()[:70]}"
                start = None


if __name__ == "__main__":
    found = list(offenders())
    for item in found:
        print(item)
    print(f"{len(found)} over the limits")
    sys.exit(1 if found else 0)
