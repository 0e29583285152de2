#!/usr/bin/env bash
# Peak memory and time of the commands that handle joints, for two release
# binaries run one after the other, on tables of N joints of alternating
# curves (examples/alternating.rs), built at 5 m.
#   bench/joints_memory.sh BEFORE_BINARY AFTER_BINARY N...
# Each line: binary, N, command, seconds, peak RSS in KB (/usr/bin/time).
set -uo pipefail
before=$(realpath "${1:?usage: bench/joints_memory.sh BEFORE AFTER N...}")
after=$(realpath "${2:?usage: bench/joints_memory.sh BEFORE AFTER N...}")
shift 2
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo build --release --quiet --example alternating
for n in "$@"; do
  table="$work/alt$n.csv"
  target/release/examples/alternating "$n" > "$table"
  for v in before after; do
    bin=${!v}
    out="$work/out-$v"
    run() { /usr/bin/time -f "$v $n $1: %e s %M KB" "${@:2}" > /dev/null 2> "$work/err"; tail -1 "$work/err"; }
    for f in csv parquet mcap; do
      rm -rf "$out"
      run "build --format $f" "$bin" build "$table" --spacing 5 --format "$f" -q -o "$out"
    done
    rm -rf "$out"
    run "build --rails" "$bin" build "$table" --spacing 5 --rails -q -o "$out"
    run "check --speed 120" "$bin" check "$table" --speed 120
    run "diff report report" "$bin" diff "$out/alt$n.joints.csv" "$out/alt$n.joints.csv"
    run "diff table report" "$bin" diff "$table" "$out/alt$n.joints.csv"
  done
  rm -rf "$work"/out-*
done
