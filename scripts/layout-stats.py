#!/usr/bin/env python3
"""The layout in numbers: C++ files and lines of each part (each src/<library>, app/ and
benchmarks/; tests left out), each part's share of the lines, and every source file of src/
or app/ over 600 lines (docs/architecture.md).

    python3 scripts/layout-stats.py [ROOT]
"""
import pathlib
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent)
parts = [p for p in sorted((root / "src").iterdir()) if p.is_dir()] + [root / "app",
                                                                       root / "benchmarks"]
rows = []
long_files = []
for part in parts:
    files = sorted(f for f in part.rglob("*") if f.suffix in (".cpp", ".hpp", ".in"))
    lines = 0
    for f in files:
        n = len(f.read_text(errors="replace").splitlines())
        lines += n
        if n > 600 and part.name != "benchmarks":
            long_files.append((n, f.relative_to(root)))
    rows.append((str(part.relative_to(root)) + "/", len(files), lines))
total = sum(r[2] for r in rows)
print(f"| part | files | lines | share |\n|---|---|---|---|")
for name, files, lines in sorted(rows, key=lambda r: -r[2]):
    print(f"| `{name}` | {files} | {lines} | {100.0 * lines / total:.1f} % |")
print(f"| all | {sum(r[1] for r in rows)} | {total} | 100 % |")
print()
if long_files:
    print("source files over 600 lines:")
    for n, f in sorted(long_files, reverse=True):
        print(f"  {f}: {n}")
else:
    print("no source file of src/ or app/ over 600 lines")
