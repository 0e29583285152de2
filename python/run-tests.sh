#!/usr/bin/env bash
# Builds the Python package into a virtual environment of its own and runs
# its tests against the command line built from the same tree.
#
#   python/run-tests.sh            # a debug build (quick; the values are the same)
#   PROFILE=release python/run-tests.sh
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
venv=${TRACKPREP_PACKAGE_VENV:-$root/target/python-package-venv}
profile=${PROFILE:-dev}

# A system Python may refuse `pip install` outside a virtual environment.
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r python/tests/requirements.txt
# The package as a user installs it (`pip install ./python`), built in the
# workspace's target folder so it shares the compiled dependencies.
# A debug build (line tables only, as the tests): the values are those of a release build.
PATH="$venv/bin:$PATH" MATURIN_PEP517_ARGS="--profile $profile" CARGO_TARGET_DIR="$root/target" \
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    --no-build-isolation --force-reinstall --no-deps ./python
# The CLI to compare with: TRACKPREP_BIN (CI passes the one `cargo test` built), or built here.
if [ -z "${TRACKPREP_BIN:-}" ]; then
    cargo build --locked --profile "$profile" --bin trackprep
    if [ "$profile" = dev ]; then bin=debug; else bin=$profile; fi
    TRACKPREP_BIN="$root/target/$bin/trackprep"
fi
export TRACKPREP_BIN
# From outside the source folder, so `import trackprep` finds the installed package.
cd "$root/python/tests"
TRACKPREP_DATA="$root/data" \
    "$venv/bin/python" -m pytest -q -p no:cacheprovider "$@"
