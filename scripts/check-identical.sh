#!/usr/bin/env bash
# Runs the shipped tasks and a set of traces with two builds of wristcross and diffs the
# outputs: a refactoring must leave every number unchanged.
#
# Usage: scripts/check-identical.sh BEFORE_BIN AFTER_BIN [WORKDIR]
#
# Compared byte for byte: the stdout of `analyze` on every tasks/*.yaml, its analysis.csv, the
# CSV (stdout) and summary (stderr) of each trace, and the tables of `compare`.
# Excluded, with the reason:
# - the `time_*_ms` columns of analysis.csv: wall-clock times of each stage, which differ from
#   run to run of the same binary;
# - the "## Notes" section that ends `compare`'s output: prose about the comparison, not a
#   result (issue 8 replaced hard-coded findings there by values computed from the tables).
set -euo pipefail
before=$(realpath "$1")
after=$(realpath "$2")
work=${3:-$(mktemp -d)}
cd "$(dirname "$0")/.."

traces=(
  "urdf/ma1400.urdf --deflection -8 --theta9 -30:30"
  "urdf/ma1400.urdf --deflection -1"
  "urdf/ma1400.urdf --deflection 0.1 --theta9 -10:10"
  "urdf/m710ic50e.urdf --deflection 4"
  "urdf/m710ic50e.urdf --deflection 2 --tilt-about pivot"
  "urdf/ma1400.urdf --deflection -8 --path adjusted --ratio 6"
  "urdf/m710ic50e.urdf --deflection 12.2 --path adjusted --ratio -6 --theta9 -20:20"
  "urdf/ma1400.urdf --deflection 2 --tilt-about pivot --pivot 0.4 --order 12"
)

# Drops the columns whose name starts with time_ from a CSV file.
strip_times() {
  python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
keep = [i for i, h in enumerate(rows[0]) if not h.startswith("time_")]
w = csv.writer(sys.stdout, lineterminator="\n")
for r in rows:
    w.writerow([r[i] for i in keep])
PY
}

run_all() {
  local bin=$1 dir=$2
  mkdir -p "$dir"
  for t in tasks/*.yaml; do
    local n
    n=$(basename "$t" .yaml)
    "$bin" analyze "$t" --out "$dir/$n" > "$dir/$n.stdout" 2>/dev/null || echo "exit $?" >> "$dir/$n.stdout"
    strip_times "$dir/$n/analysis.csv" > "$dir/$n.analysis.csv"
    rm -r "${dir:?}/$n"
  done
  local i=0
  for args in "${traces[@]}"; do
    i=$((i + 1))
    # shellcheck disable=SC2086
    "$bin" trace $args > "$dir/trace$i.csv" 2> "$dir/trace$i.summary" || echo "exit $?" >> "$dir/trace$i.summary"
  done
  "$bin" compare tasks/table2_ma1400.yaml tasks/table3_m710ic50e.yaml 2>/dev/null \
    | sed '/^## Notes/,$d' > "$dir/compare.md" || true
}

run_all "$before" "$work/before"
run_all "$after" "$work/after"
if diff -r "$work/before" "$work/after"; then
  echo "identical: $(find "$work/before" -type f | wc -l) outputs in $work"
else
  echo "DIFFERENT (see above; outputs in $work)" >&2
  exit 1
fi
