#!/usr/bin/env bash
# The soak test with faults (tests/soak/soak.py): the release binary under a mixed load of
# every endpoint, valid and not, with slow, oversized and disconnecting clients, a SIGTERM and
# a restart half-way. 60 s in the test command; `bash tests/soak.sh 600` for ten minutes.
#   bash tests/soak.sh [SECONDS] [PORT]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked --quiet
python3 tests/soak/soak.py target/release/accel-profiles "${1:-60}" "${2:-8181}"
