# The replicas behind ingress-nginx, as deploy/nginx/nginx.conf does on one host: a request
# that fails on one pod (refused, reset, timed out, 502/503/504) is sent to another, POSTs
# included (every endpoint is a pure function of its request), and bodies pass up to the
# service's own limits (a 100 000-item batch fits in 128 MiB; a fleet table is at most 64 MiB).
# The host is yours to set.
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: accel-profiles
  labels:
    app.kubernetes.io/name: accel-profiles
  annotations:
    nginx.ingress.kubernetes.io/proxy-body-size: "128m"
    nginx.ingress.kubernetes.io/proxy-next-upstream: "error timeout http_502 http_503 http_504 non_idempotent"
    nginx.ingress.kubernetes.io/proxy-next-upstream-tries: "3"
    nginx.ingress.kubernetes.io/proxy-connect-timeout: "1"
    nginx.ingress.kubernetes.io/proxy-read-timeout: "60"
    nginx.ingress.kubernetes.io/proxy-send-timeout: "60"
spec:
  ingressClassName: nginx
  rules:
    - host: accel-profiles.example.internal
      http:
        paths:
          - path: /
            pathType: Prefix
            backend:
              service:
                name: accel-profiles
                port:
                  name: http
