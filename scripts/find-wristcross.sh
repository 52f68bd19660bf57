# Sourced by the other scripts (POSIX sh): sets $WX to the wristcross binary to run.
#   1. $WRISTCROSS, if set (a path to a binary);
#   2. `wristcross` on the PATH (after `cargo install --path .`);
#   3. otherwise this checkout's release build, built with cargo if it is missing.
# $here must be the repository root.
if [ -n "${WRISTCROSS:-}" ]; then
  WX=$WRISTCROSS
elif command -v wristcross >/dev/null 2>&1; then
  WX=$(command -v wristcross)
else
  WX=$here/target/release/wristcross
  if [ ! -x "$WX" ]; then
    echo "wristcross is not installed (cargo install --path .); building it with cargo" >&2
    cargo build --release --quiet --manifest-path "$here/Cargo.toml"
  fi
fi
