"""The Kubernetes manifests against the service they run: the probes name routes of
openapi/openapi.json, the container port is the one ACCEL_BIND listens on, the grace period
outlasts the drain (preStop sleep + request timeout), the memory request covers the cache and
the measured peak, and the HPA, PDB and Service select the Deployment's pods.

    python tests/deploy/check.py   (after kubernetes-validate; tests/deploy/run.sh runs both)
"""

import json
import pathlib
import sys

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
K8S = ROOT / "deploy/kubernetes"
docs = {d["kind"]: d for f in sorted(K8S.glob("*.yaml")) for d in yaml.safe_load_all(f.read_text()) if d}
spec = json.loads((ROOT / "openapi/openapi.json").read_text())
failed = []


def check(name, ok, detail=""):
    if not ok:
        failed.append(f"{name}: {detail}")


MI = {"Mi": 2**20, "Gi": 2**30}
def bytes_of(q):
    return int(q[:-2]) * MI[q[-2:]]


dep = docs["Deployment"]
pod = dep["spec"]["template"]["spec"]
c = pod["containers"][0]
env = {e["name"]: e["value"] for e in c["env"]}
for probe in ("readinessProbe", "livenessProbe", "startupProbe"):
    path = c[probe]["httpGet"]["path"]
    check(f"{probe} path in the OpenAPI document", path in spec["paths"], path)
check("readiness on /readyz, liveness on /healthz",
      c["readinessProbe"]["httpGet"]["path"] == "/readyz" and c["livenessProbe"]["httpGet"]["path"] == "/healthz")
port = int(env["ACCEL_BIND"].rsplit(":", 1)[1])
check("container port is ACCEL_BIND's", c["ports"][0]["containerPort"] == port, (port, c["ports"]))
drain = c["lifecycle"]["preStop"]["sleep"]["seconds"] + int(env["ACCEL_REQUEST_TIMEOUT_MS"]) / 1000
check("grace period outlasts the drain", pod["terminationGracePeriodSeconds"] > drain,
      (pod["terminationGracePeriodSeconds"], drain))
# Peak resident memory measured by benches/load.sh 5 (docs/performance.md, "Measured again"): 130.5 MB.
request = bytes_of(c["resources"]["requests"]["memory"])
check("memory request covers cache and measured peak",
      request >= max(130.5e6, int(env["ACCEL_CACHE_BYTES"]) + 32 * 2**20), request)
check("memory limit above request", bytes_of(c["resources"]["limits"]["memory"]) > request)
sc, psc = c["securityContext"], pod["securityContext"]
check("non-root, read-only root filesystem, no privilege escalation",
      psc["runAsNonRoot"] and psc["runAsUser"] != 0 and sc["readOnlyRootFilesystem"] and not sc["allowPrivilegeEscalation"])
labels = dep["spec"]["template"]["metadata"]["labels"]
for kind in ("Service", "PodDisruptionBudget"):
    sel = docs[kind]["spec"]["selector"]
    sel = sel.get("matchLabels", sel)
    check(f"{kind} selects the pods", all(labels.get(k) == v for k, v in sel.items()), sel)
check("HPA scales the Deployment", docs["HorizontalPodAutoscaler"]["spec"]["scaleTargetRef"]["name"] == dep["metadata"]["name"])
check("PDB leaves room for a disruption", docs["PodDisruptionBudget"]["spec"]["minAvailable"]
      < docs["HorizontalPodAutoscaler"]["spec"]["minReplicas"])
mounts = {m["mountPath"]: m["name"] for m in c.get("volumeMounts", [])}
vols = {v["name"]: v for v in pod.get("volumes", [])}
check("a writable /tmp for the batch spool (the root filesystem is read-only)",
      "/tmp" in mounts and "emptyDir" in vols.get(mounts["/tmp"], {}), mounts)
check("memory budget below the limit",
      int(env.get("ACCEL_MEMORY_BUDGET_BYTES", 96 * 2**20)) + int(env["ACCEL_CACHE_BYTES"])
      < bytes_of(c["resources"]["limits"]["memory"]) * 0.6)
ing = docs["Ingress"]["spec"]["rules"][0]["http"]["paths"][0]["backend"]["service"]
check("Ingress sends to the Service's port", ing["name"] == docs["Service"]["metadata"]["name"]
      and ing["port"]["name"] == docs["Service"]["spec"]["ports"][0]["name"], ing)
notes = docs["Ingress"]["metadata"]["annotations"]
check("Ingress retries on another pod, POSTs included",
      "non_idempotent" in notes["nginx.ingress.kubernetes.io/proxy-next-upstream"], notes)
body = notes["nginx.ingress.kubernetes.io/proxy-body-size"]
check("Ingress passes the largest bodies the service takes (a fleet table: 64 MiB)",
      body.endswith("m") and int(body[:-1]) * 2**20 >= 64 * 2**20, body)
check("Service targets the named port", docs["Service"]["spec"]["ports"][0]["targetPort"] == c["ports"][0]["name"])

for f in failed:
    print("FAIL", f, file=sys.stderr)
print(f"deploy: {len(failed)} failed")
sys.exit(1 if failed else 0)
