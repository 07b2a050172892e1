#!/usr/bin/env bash
# The system packages the test command needs (Debian): curl, jq, nginx, npm (the OpenAPI
# linters), python3-venv, chromium and chromium-driver. Installs the missing ones when it can (as root, or with sudo that needs no
# password); otherwise stops at once with the one command to run. Sourced by tests/run.sh.
need=()
for tool in curl jq nginx; do command -v "$tool" > /dev/null || need+=("$tool"); done
command -v npm > /dev/null || need+=(npm)
[ -x /usr/bin/chromium ] || need+=(chromium)
[ -x /usr/bin/chromedriver ] || need+=(chromium-driver)
python3 -c 'import venv, ensurepip' 2> /dev/null || need+=(python3-venv)
if [ "${#need[@]}" -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then
    sudo=()
  elif command -v sudo > /dev/null && sudo -n true 2> /dev/null; then
    sudo=(sudo)
  else
    echo "the tests need: ${need[*]}; install them with:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y ${need[*]}" >&2
    exit 1
  fi
  echo "installing ${need[*]} (apt-get)"
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" > /dev/null
fi
