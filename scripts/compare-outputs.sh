#!/usr/bin/env bash
# Proves that two pmbc builds write the same outputs (e.g. before and after a refactor):
# writes both output sets with scripts/outputs.sh and compares every file byte for byte,
# except the provenance fields below.
#   bash scripts/compare-outputs.sh BASE_PMBC NEW_PMBC   two executables: outputs written into a
#                                                       temporary folder (kept, and named, when
#                                                       something differs)
#   bash scripts/compare-outputs.sh BASE_DIR NEW_DIR     two folders already written by outputs.sh
# Prints one line per file (same / DIFFERS / ONLY IN ...) and, for the first differing text
# files, a `diff | head`. Exit 0 when every file is the same, 1 otherwise, 2 on a usage error
# or when outputs.sh fails (a command exiting non-zero).
# JSON files (*.json) are compared after dropping the provenance keys at any depth (python3's
# json module, key order kept, every number compared as written), and their layout is checked
# too (the raw text with the provenance members cut out). In every other text file (Markdown,
# CSV, console output) the values of the provenance keys that the folder's own build printed
# in console/version.stdout (`pmbc --version`: "revision: 0e28a2a", ...) read <revision> etc.
# (a value "unknown" or "none" is not masked); the rest is compared byte for byte.
# Needs python3 (Debian's /usr/bin/python3 or $PMBC_PYTHON), as outputs.sh does.
set -euo pipefail

# The provenance fields: which build wrote a file, not what it computed. The one list of
# this script; it must equal io::kProvenanceKeys (src/io/provenance.hpp), which a test checks
# (Provenance.CompareOutputsScriptListsTheSameKeys).
PROVENANCE_KEYS=(pmbc_version revision build_type compiler)
# Files not compared (globs relative to the folder), with the reason.
SKIP=(
  'batch.sqlite'      # wall times (timings table), thread-order page layout: compared as batch-*.json
  'batch.sqlite-*'    # -wal/-shm (left by the box plot's read-only open before issue 20)
)
DIFFS_SHOWN=3         # how many differing text files get a diff
DIFF_LINES=20         # lines of each diff

usage() { echo "usage: bash scripts/compare-outputs.sh BASE_PMBC NEW_PMBC | BASE_DIR NEW_DIR" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
PYTHON=${PMBC_PYTHON:-/usr/bin/python3}

if [[ -d $1 && -d $2 ]]; then
  base=$1 new=$2
elif [[ -f $1 && -x $1 && -f $2 && -x $2 ]]; then
  work=$(mktemp -d "${TMPDIR:-/tmp}/pmbc-compare.XXXXXX")
  base=$work/base new=$work/new
  echo "compare-outputs.sh: writing $base ($1)"
  bash "$HERE/outputs.sh" "$1" "$base" || { echo "compare-outputs.sh: outputs.sh failed for $1 (kept: $work)" >&2; exit 2; }
  echo "compare-outputs.sh: writing $new ($2)"
  bash "$HERE/outputs.sh" "$2" "$new" || { echo "compare-outputs.sh: outputs.sh failed for $2 (kept: $work)" >&2; exit 2; }
else
  usage
fi

rc=0
"$PYTHON" - "$base" "$new" "$DIFFS_SHOWN" "$DIFF_LINES" "${PROVENANCE_KEYS[*]}" "${SKIP[@]}" <<'EOF' || rc=$?
import difflib, fnmatch, json, os, re, sys

base, new, shown, lines, keys = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5].split()
skip = sys.argv[6:]
BINARY = (".png", ".sqlite")


class Lit(str):
    """A number or constant exactly as written in the file."""


class Obj(list):
    """A JSON object: its (key, value) pairs in the file's order."""


def load(text):
    return json.loads(text, object_pairs_hook=Obj, parse_float=Lit, parse_int=Lit, parse_constant=Lit)


def drop(v):
    """The value without the provenance keys, at any depth."""
    if isinstance(v, Obj):
        return Obj((k, drop(x)) for k, x in v if k not in keys)
    if isinstance(v, list):
        return [drop(x) for x in v]
    return v


def canon(v, ind=""):
    """The value serialized with its literals as written, one member a line."""
    if isinstance(v, Lit):
        return str(v)
    if isinstance(v, str) or v is None or isinstance(v, bool):
        return json.dumps(v)
    if isinstance(v, Obj):
        items = [json.dumps(k) + ": " + canon(x, ind + "  ") for k, x in v]
        o, c = "{", "}"
    else:
        items = [canon(x, ind + "  ") for x in v]
        o, c = "[", "]"
    if not items:
        return o + c
    return o + "\n" + ",\n".join(ind + "  " + i for i in items) + "\n" + ind + c


K = "|".join(re.escape(k) for k in keys) or "(?!)"
VAL = r'(?:"(?:[^"\\]|\\.)*"|-?[0-9][0-9.eE+-]*|true|false|null)'
CUT = [(re.compile(rf'"(?:{K})"\s*:\s*{VAL}\s*,\s*'), ""),          # a member with a comma after it
       (re.compile(rf',\s*"(?:{K})"\s*:\s*{VAL}(?=\s*\}})'), ""),  # the last member
       (re.compile(rf'\{{\s*"(?:{K})"\s*:\s*{VAL}\s*\}}'), "{}")]  # the only member


def layout(text):
    for rx, repl in CUT:
        text = rx.sub(repl, text)
    return text


def read(path):
    with open(path, "rb") as f:
        return f.read()


def provenance_values(root):
    """{value: <key>} of the provenance printed by the folder's `pmbc --version` (lines
    "key: value"); values too common to mask are left out."""
    path = os.path.join(root, "console", "version.stdout")
    values = {}
    if os.path.exists(path):
        for line in read(path).decode("utf-8", "replace").splitlines():
            k, sep, v = line.partition(": ")
            if sep and k in keys and v.strip() and v.strip() not in ("unknown", "none"):
                values[v.strip()] = f"<{k}>"
    return values


MASKS = {}


def mask(root, text):
    """`text` of a file of `root` with its build's provenance values masked."""
    for value, repl in MASKS[root].items():
        text = re.sub(r"(?<![\w.-])" + re.escape(value) + r"(?![\w-])", repl, text)
    return text


def files(root):
    out = set()
    for d, _, fs in os.walk(root):
        for f in fs:
            rel = os.path.relpath(os.path.join(d, f), root)
            if not any(fnmatch.fnmatch(rel, g) for g in skip):
                out.add(rel)
    return out


def compare(rel):
    """(same?, note, base text, new text) for one file present in both."""
    a, b = read(os.path.join(base, rel)), read(os.path.join(new, rel))
    if a == b:
        return True, "", None, None
    if rel.endswith(BINARY):
        return False, "", None, None
    ta, tb = a.decode("utf-8", "replace"), b.decode("utf-8", "replace")
    if rel.endswith(".json"):
        try:
            ca, cb = canon(drop(load(ta))), canon(drop(load(tb)))
        except ValueError as e:
            return False, f"(not JSON: {e})", ta, tb
        if ca != cb:
            return False, "", ca + "\n", cb + "\n"
        if layout(ta) != layout(tb):
            return False, "(layout only)", layout(ta), layout(tb)
        return True, "(provenance differs)", None, None
    ma, mb = mask(base, ta), mask(new, tb)  # Markdown, CSV, console output
    if ma == mb:
        return True, "(provenance differs)", None, None
    return False, "", ma, mb


MASKS[base], MASKS[new] = provenance_values(base), provenance_values(new)
fa, fb = files(base), files(new)
differs, diffs = 0, []
for rel in sorted(fa | fb):
    if rel not in fb:
        print(f"ONLY IN BASE  {rel}")
        differs += 1
        continue
    if rel not in fa:
        print(f"ONLY IN NEW   {rel}")
        differs += 1
        continue
    same, note, ta, tb = compare(rel)
    print(f"{'same' if same else 'DIFFERS':<13} {rel}" + (f"  {note}" if note else ""))
    if not same:
        differs += 1
        if ta is not None and len(diffs) < shown:
            diffs.append((rel, ta, tb))
for rel, ta, tb in diffs:
    print(f"\n--- diff {rel} (base vs new, provenance {'dropped' if rel.endswith('.json') else 'masked'}):")
    d = difflib.unified_diff(ta.splitlines(), tb.splitlines(), "base/" + rel, "new/" + rel, lineterm="", n=1)
    for i, line in enumerate(d):
        if i >= lines:
            print("...")
            break
        print(line[:300])
total = len(fa | fb)
print(f"\ncompare-outputs.sh: {total - differs} of {total} files the same"
      + (f", {differs} differ" if differs else "; provenance ignored: " + ", ".join(keys)))
sys.exit(1 if differs else 0)
EOF
if [[ $rc -ne 0 && -n ${work:-} ]]; then
  echo "compare-outputs.sh: outputs kept in $work"
elif [[ -n ${work:-} ]]; then
  rm -rf -- "$work"
fi
exit "$rc"
