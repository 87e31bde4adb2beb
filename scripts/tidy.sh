#!/usr/bin/env bash
# clang-tidy (.clang-tidy: bugprone-*, naming) over dtmpc's C++ sources, with the compile
# commands of a configured build (CMAKE_EXPORT_COMPILE_COMMANDS is on in every preset).
#
#   scripts/tidy.sh                 # the sources changed since the merge base with main
#   scripts/tidy.sh --all           # every source of src/ and tests/ (slow: about 20 s of CPU
#                                   # per file, Eigen and Ceres are parsed each time)
#   scripts/tidy.sh FILE...         # these files (a changed header: the sources that include it)
#   DTMPC_TIDY_BUILD=build/debug DTMPC_TIDY_JOBS=4 DTMPC_TIDY_LOG=tidy.log scripts/tidy.sh ...
#
# A changed header is checked through the sources of its area that include it (clang-tidy
# checks headers only as part of a translation unit; .clang-tidy's HeaderFilterRegex selects
# the project's own). Exit code: 0 clean, 1 findings (every check is an error), 2 usage.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
build="${DTMPC_TIDY_BUILD:-build/ci}"
jobs="${DTMPC_TIDY_JOBS:-$(nproc)}"
log="${DTMPC_TIDY_LOG:-$build/tidy.log}"
tidy="$(command -v clang-tidy-14 || command -v clang-tidy || true)"
if [ -z "$tidy" ]; then
  echo "tidy: clang-tidy not found (scripts/install-deps.sh installs it)" >&2
  exit 2
fi
if [ ! -f "$build/compile_commands.json" ]; then
  echo "tidy: $build/compile_commands.json missing: configure first (cmake --preset ci)" >&2
  exit 2
fi

# The translation units of the compile database under src/ and tests/ (not the generated ones).
mapfile -t units < <(python3 - "$build/compile_commands.json" "$root" <<'PY'
import json, os, sys
root = sys.argv[2]
for entry in json.load(open(sys.argv[1])):
    f = os.path.relpath(os.path.join(entry["directory"], entry["file"]), root)
    if f.startswith(("src/", "tests/")):
        print(f)
PY
)

files=()
case "${1:-}" in
  --all) files=("${units[@]}") ;;
  --help|-h) sed -n '2,13p' "$0"; exit 0 ;;
  "")
    base="$(git merge-base HEAD main 2>/dev/null || true)"
    if [ -z "$base" ]; then
      echo "tidy: no merge base with main: name files or use --all" >&2
      exit 2
    fi
    mapfile -t changed < <({ git diff --name-only "$base" -- '*.h' '*.cc'
                             git ls-files --others --exclude-standard -- '*.h' '*.cc'; } | sort -u)
    files=("${changed[@]}") ;;
  *) files=("$@") ;;
esac

# Headers -> the translation units that include them (by file name, as `#include "dtmpc/..."`
# or a local "name.h").
selected=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  case "$f" in
    *.cc) printf '%s\n' "${units[@]}" | grep -qxF "$f" && selected+=("$f") ;;
    *.h)
      name="${f#include/}"
      [ "$name" = "$f" ] && name="$(basename "$f")"
      for u in "${units[@]}"; do
        grep -qF "\"$name\"" "$u" && selected+=("$u")
      done ;;
  esac
done
mapfile -t selected < <(printf '%s\n' "${selected[@]}" | sort -u | sed '/^$/d')
if [ ${#selected[@]} -eq 0 ]; then
  echo "tidy: no translation unit to check"
  exit 0
fi
echo "tidy: ${#selected[@]} translation units, $jobs at a time ($tidy, $build)"
# The compile commands without the precompiled header (cmake/PrecompiledHeaders.cmake): clang
# cannot read GCC's, and each source is checked with the includes it states itself.
database="$(mktemp -d)"
trap 'rm -rf "$database"' EXIT
python3 - "$build/compile_commands.json" "$database/compile_commands.json" <<'PY'
import json, shlex, sys
entries = json.load(open(sys.argv[1]))
for entry in entries:
    args = shlex.split(entry.pop("command")) if "command" in entry else entry["arguments"]
    kept, skip = [], False
    for a in args:
        if skip:
            skip = False
        elif a == "-include":
            skip = True  # its argument is the cmake_pch.hxx
        elif a != "-Winvalid-pch":
            kept.append(a)
    entry["arguments"] = kept
json.dump(entries, open(sys.argv[2], "w"))
PY
# -Wno-unknown-warning-option: the GCC-only warning flags of the compile commands.
printf '%s\n' "${selected[@]}" |
  xargs -P "$jobs" -I{} "$tidy" -p "$database" --quiet --extra-arg=-Wno-unknown-warning-option {} \
  > "$log" 2>&1 && status=0 || status=1
grep -E '(warning|error): ' "$log" | sort -u || true
if [ "$status" -ne 0 ]; then
  echo "tidy: findings (full output in $log)" >&2
  exit 1
fi
echo "tidy: clean"
