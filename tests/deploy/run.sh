#!/usr/bin/env bash
# The Kubernetes manifests of deploy/kubernetes/, offline: kubernetes-validate (schemas
# bundled, strict: unknown fields refused) against the oldest and newest Kubernetes the
# manifests support, then tests/deploy/check.py against the service's own settings.
set -euo pipefail
cd "$(dirname "$0")/../.."
venv=target/venv-deploy
if [ ! -x "$venv/bin/kubernetes-validate" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check kubernetes-validate==1.37.0
fi
manifests=(deploy/kubernetes/deployment.yaml deploy/kubernetes/service.yaml deploy/kubernetes/hpa.yaml deploy/kubernetes/pdb.yaml deploy/kubernetes/ingress.yaml)
# 1.30: the first with the preStop sleep action on by default.
for version in 1.30.0 1.37.0; do
  "$venv/bin/kubernetes-validate" --strict --quiet -k "$version" "${manifests[@]}"
done
"$venv/bin/python" tests/deploy/check.py
