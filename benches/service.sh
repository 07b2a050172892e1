# Sourced by the load benchmarks: start_service PORT LOG starts the service on 127.0.0.1:PORT
# (ACCEL_BIN=path: that build, to compare two side by side; else the release build, built
# first), sets $svc to its pid and waits up to 10 s for its readiness.
start_service() {
  local port=$1 log=$2 bin=${ACCEL_BIN:-}
  if [ -z "$bin" ]; then
    cargo build --release --locked -q
    bin=./target/release/accel-profiles
  fi
  "$bin" --bind "127.0.0.1:$port" > "$log" 2>&1 &
  svc=$!
  for _ in $(seq 1 100); do curl -fs "http://127.0.0.1:$port/readyz" > /dev/null 2>&1 && return; sleep 0.1; done
}
