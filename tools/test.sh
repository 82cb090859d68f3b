#!/usr/bin/env bash
# The README's test command: set up, build (Release) and run the whole test suite.
# Long validation runs are not here: they are scenarios/ and tests/bench/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
ctest --test-dir "${REGOLITH_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)"
