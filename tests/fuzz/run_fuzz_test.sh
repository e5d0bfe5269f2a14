#!/bin/sh
# CTest's run of one fuzz target (tests/fuzz/CMakeLists.txt):
#   run_fuzz_test.sh WORK_DIR FUZZER [libFuzzer arguments...]
# Empties WORK_DIR and makes WORK_DIR/corpus (the run's own corpus, which the
# arguments name first), then runs FUZZER without address-space randomisation
# where setarch allows it, so that a run of a fixed number of inputs from a
# fixed seed tries the same inputs on every machine.
set -eu
work=${1:?work directory}
shift
rm -rf "$work"
mkdir -p "$work/corpus"
if setarch -R true 2>/dev/null; then exec setarch -R "$@"; fi
exec "$@"
