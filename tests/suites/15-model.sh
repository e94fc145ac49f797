#!/usr/bin/env bash
# 15-model: the engine against bench/scipy_model.py, an independent model of the paper's Eqs. 1-13
# in scipy (tests/model): every figure of the 6.71 m/s crash and the transmissibility at three
# frequencies, for each suspension, within the tolerances the README states. No DDS.
set -u
. "$(dirname "$0")/lib.bash"
require_build "the CLI" -p seat_testbed --bin seat-testbed
run_pytest -v -s tests/model
