#!/bin/sh
# Runs every `sh` code block of README.md, in order, exactly as written, from the repository
# root, in one shell with `set -eu`: the README's examples must work on a fresh clone. Blocks
# fenced as `sh setup` (the set-up commands, which .ci/run runs itself) and `text` (synopses,
# output) are skipped. `wristcross` is found where `cargo install` puts it
# (${CARGO_HOME:-~/.cargo}/bin), as in a shell that rustup has set up.
# Usage: scripts/check-readme.sh [README.md]
set -eu
cd "$(dirname "$0")/.."
readme=${1:-README.md}
script=$(mktemp "${TMPDIR:-/tmp}/wristcross-readme.XXXXXX")
trap 'rm -f "$script"' EXIT
{
  echo 'set -eu'
  echo 'PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"'
  awk '
    /^```/ { if (inblock) { inblock = 0; next } ; inblock = ($0 == "```sh") ; if (inblock) { n++; print "echo \"== README block " n "\"" } ; next }
    inblock { print }
  ' "$readme"
} > "$script"
sh "$script"
echo "README: every sh block ran"
