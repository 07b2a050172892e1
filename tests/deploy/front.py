"""nginx (deploy/nginx/nginx.conf, its ports rewritten) in front of replicas of the service on
this machine, for tests/deploy/replicas.py and rolling_soak.py: a working folder nginx can use
when started as root, and replicas started and waited for."""

import os
import pathlib
import re
import subprocess
import tempfile
import time
import urllib.request

ROOT = pathlib.Path(__file__).resolve().parents[2]


def workdir(prefix, front, ports):
    """A folder with nginx.conf for nginx on `front` and the upstreams on `ports` (at most the
    three of the shipped file; the others' lines dropped), and its logs, cache and tmp."""
    work = pathlib.Path(tempfile.mkdtemp(prefix=prefix))
    for d in ("logs", "cache", "tmp"):
        (work / d).mkdir()
    # Started as root (as CI is), nginx runs its workers as an unprivileged user: they must
    # reach the cache and the temporary files.
    work.chmod(0o755)
    for d in ("cache", "tmp"):
        (work / d).chmod(0o777)
    conf = (ROOT / "deploy/nginx/nginx.conf").read_text()
    for i in range(len(ports), 3):
        conf = re.sub(rf"\n\s*server 127\.0\.0\.1:{8081 + i}[^\n]*;", "", conf)
    for old, new in [("127.0.0.1:8080", front)] + [(f"127.0.0.1:{8081 + i}", p) for i, p in enumerate(ports)]:
        assert old in conf, old
        conf = conf.replace(old, f"127.0.0.1:{new}")
    (work / "nginx.conf").write_text(conf)
    return work


def start_replica(binary, port, work, replicas):
    """The service on `port` (its log in `work`), kept in `replicas`, once it is ready."""
    log = open(work / f"logs/replica-{port}.log", "a")
    env = dict(os.environ, ACCEL_BIND=f"127.0.0.1:{port}")
    replicas[port] = subprocess.Popen([binary], env=env, stdout=log, stderr=subprocess.STDOUT)
    for _ in range(400):
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{port}/readyz", timeout=1)
            return
        except Exception:
            time.sleep(0.05)
    raise RuntimeError(f"replica {port} did not start")


def start_nginx(work, front):
    """nginx on `front`, once it answers."""
    nginx = subprocess.Popen(["nginx", "-p", str(work), "-c", str(work / "nginx.conf"), "-g", "daemon off;"])
    for _ in range(100):
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{front}/healthz", timeout=1)
            break
        except Exception:
            time.sleep(0.05)
    return nginx
