# Sourced by the scripts that write generated parts of the docs (scripts/backend-bench.sh,
# scripts/commonroad-benchmark.sh, scripts/architecture-graph.sh); defines functions only.

# require_program PATH: exits 2 unless PATH is an executable (a dtmpc build, say).
require_program() {
  [[ -x $1 ]] || { echo "no executable at $1 (build it first)" >&2; exit 2; }
}

# splice_generated DOC BEGIN END CONTENT [OUT]: DOC with the lines between the marker lines
# BEGIN and END (each a whole line; both kept) replaced by the file CONTENT, written to OUT
# (default: DOC itself, replaced only once the new text is complete). Exits 2, with DOC
# unchanged, when DOC lacks either marker.
splice_generated() {
  local doc=$1 begin=$2 end=$3 content=$4 out=${5:-$1}
  grep -qxF "$begin" "$doc" && grep -qxF "$end" "$doc" ||
    { echo "$doc: the markers $begin ... $end of its generated part are missing" >&2; exit 2; }
  awk -v begin="$begin" -v end="$end" -v content="$content" '
    $0 == begin { print; while ((getline line < content) > 0) print line; skip = 1; next }
    $0 == end { skip = 0 }
    !skip { print }' "$doc" >"$out.tmp"
  mv "$out.tmp" "$out"
}
