#!/bin/sh
# Prints the chain, limits and wrist classification of every shipped robot model (or of the
# URDFs given as arguments).
# Usage: scripts/inspect-robots.sh [ROBOT.urdf ...]
# The binary: $WRISTCROSS, else `wristcross` on the PATH, else this checkout's build.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
. "$here/scripts/find-wristcross.sh"
if [ $# -eq 0 ]; then set -- "$here"/urdf/*.urdf; fi
for f in "$@"; do
  "$WX" inspect "$f"
  echo
done
