#!/usr/bin/env python3
"""The dependency rule of pmbc's libraries (docs/architecture.md), checked.

    python3 scripts/check-layers.py [ROOT]

ROOT is the repository (default: the folder above this script). Every #include "x/y.hpp"
of a file under src/<library>/ must name a library that <library> may use; nothing under
src/ (nor the Python module, python/src/) may include CLI11 (<CLI/...>) or a header of app/; every pmbc_* library a
src/<library>/CMakeLists.txt links must be one it may use. Prints each crossing as
FILE:LINE: what crosses which rule, and exits 1 when there is one (0 when there is none).
"""
import pathlib
import re
import sys

# Which libraries each may include (besides itself), lowest first. common is header-only
# (the enum name tables); chemistry is below model (general speciation, a later issue).
ALLOWED = {
    "common": [],
    "chemistry": ["common"],
    "model": ["common", "chemistry"],
    "estimation": ["common", "chemistry", "model"],
    "control": ["common", "chemistry", "model", "estimation"],
    "io": ["common"],
    "scenario": ["common", "chemistry", "model", "estimation", "control", "io"],
    "batch": ["common", "chemistry", "model", "estimation", "control", "io", "scenario"],
    "reproduction": ["common", "chemistry", "model", "estimation", "control", "io", "scenario",
                     "batch"],
}
# app/ (the command line) and python/src/ (the Python module, a second front end beside the
# command line) may include every library; neither includes the other.
ALLOWED["app"] = list(ALLOWED)
ALLOWED["python"] = [lib for lib in ALLOWED if lib != "app"]

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
LINK = re.compile(r'\bpmbc_(\w+)\b')


def check(root: pathlib.Path) -> list[str]:
    problems = []
    src = root / "src"
    app_headers = {p.name for p in (root / "app").glob("*.hpp")}
    libraries = sorted(p.name for p in src.iterdir() if p.is_dir())
    for lib in libraries:
        if lib not in ALLOWED:
            problems.append(f"src/{lib}/: a library the rule does not know: add it to ALLOWED in "
                            f"scripts/check-layers.py and to docs/architecture.md")
    front_ends = [(root / "app", "app"), (root / "python" / "src", "python")]
    for folder, lib in [(src / lib, lib) for lib in libraries] + front_ends:
        if not folder.is_dir():
            continue
        allowed = set(ALLOWED.get(lib, [])) | {lib}
        for path in sorted(folder.rglob("*")):
            if path.suffix not in (".hpp", ".cpp", ".h", ".in"):
                continue
            rel = path.relative_to(root)
            for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                bracket, name = m.groups()
                where = f"{rel}:{number}"
                if bracket == "<":
                    if lib != "app" and name.startswith("CLI/"):
                        problems.append(f"{where}: {lib} may not include CLI11 (<{name}>): only "
                                        f"app/ is the command line")
                    continue
                head = name.split("/", 1)[0] if "/" in name else None
                if head is None:
                    if lib not in ("app", "python"):
                        what = "a header of app/" if name in app_headers else "a header"
                        problems.append(f"{where}: {lib} includes {what} \"{name}\" without its "
                                        f"library folder: write \"{lib}/{name}\" (src/ may not "
                                        f"include app/)")
                    continue
                if head == "app" and lib != "app":
                    problems.append(f"{where}: {lib} may not include app/ (\"{name}\")")
                elif head in ALLOWED and head not in allowed:
                    problems.append(f"{where}: {lib} may not include {head} (\"{name}\"): "
                                    f"{lib} may use {', '.join(ALLOWED[lib]) or 'no other library'}")
    for lib in libraries:
        cmake = src / lib / "CMakeLists.txt"
        if not cmake.exists() or lib not in ALLOWED:
            continue
        text = cmake.read_text()
        for m in re.finditer(r"target_link_libraries\(([^)]*)\)", text):
            number = text.count("\n", 0, m.start()) + 1
            targets = LINK.findall(m.group(1))
            for dep in targets[1:]:  # the first is the library being linked
                if dep != lib and dep not in ALLOWED[lib]:
                    problems.append(f"src/{lib}/CMakeLists.txt:{number}: pmbc_{lib} may not link "
                                    f"pmbc_{dep}")
    return problems


def main() -> int:
    root = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent
    problems = check(root.resolve())
    for p in problems:
        print(p)
    if problems:
        print(f"check-layers: {len(problems)} crossing(s) of the dependency rule "
              f"(docs/architecture.md)")
        return 1
    print("check-layers: every include and link follows the dependency rule")
    return 0


if __name__ == "__main__":
    sys.exit(main())
