#!/usr/bin/env bash
# The build bench at an earlier commit and at the working tree, one right
# after the other on the same machine, so their figures compare.
#   bench/before_after.sh BASE [bench arguments, e.g. --km 100 --runs 3]
# BASE is checked out into a temporary worktree; both use target/before-after.
set -euo pipefail
cd "$(dirname "$0")/.."
base=${1:?usage: bench/before_after.sh BASE [bench arguments]}
shift
tree=$(mktemp -d)
trap 'git worktree remove --force "$tree" >/dev/null 2>&1 || true' EXIT
git worktree add --detach "$tree" "$base" >/dev/null
export CARGO_TARGET_DIR="$PWD/target/before-after"
echo "== before: $(git log -1 --format='%h %s' "$base")"
(cd "$tree" && cargo bench --locked --bench build -- "$@")
echo "== after: $(git log -1 --format='%h %s') (+ working tree changes, if any)"
cargo bench --locked --bench build -- "$@"
