#!/bin/sh
# Sweeps the tool deflection for one robot: plans every case and writes summary.csv, one
# trajectory per case, the figures of each case and the sweep figure (sweep.svg) into OUTDIR.
# Usage: scripts/sweep.sh ROBOT.urdf FROM TO STEP [OUTDIR] [EXTRA TASK LINES...]
#   e.g. scripts/sweep.sh urdf/m710ic50e.urdf -16 16 0.5 out/sweep50e 'traversal_rate: 0.08'
# FROM, TO, STEP in degrees; OUTDIR defaults to out/sweep. Extra arguments are appended to the
# generated task file as YAML lines (any task field: tool_length, window, rate_limit, ...).
# The binary: $WRISTCROSS, else `wristcross` on the PATH, else this checkout's build.
# Exit code: that of `wristcross plan` (0 all cases ok, 1 some failed, 2 bad input, 5 a
# trajectory beyond a URDF joint limit).
set -eu
if [ $# -lt 4 ]; then sed -n '2,10p' "$0" >&2; exit 2; fi
here=$(cd "$(dirname "$0")/.." && pwd)
. "$here/scripts/find-wristcross.sh"
robot=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
from=$2 to=$3 step=$4 out=${5:-out/sweep}
if [ $# -ge 5 ]; then shift 5; else shift 4; fi
task=$(mktemp "${TMPDIR:-/tmp}/wristcross-sweep.XXXXXX")
trap 'rm -f "$task"' EXIT
{
  echo "robot: $robot"
  for line in "$@"; do echo "$line"; done
  echo "sweep: {from: $from, to: $to, step: $step}"
} > "$task"
"$WX" plan "$task" --out "$out" --plot
