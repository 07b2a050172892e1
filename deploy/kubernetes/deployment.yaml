# accel-profiles: stateless; every replica serves the built-in catalogue and keeps its own
# cache. Probes: /readyz turns 503 on SIGTERM (the pod leaves the Service's endpoints while it
# finishes what it has), /healthz answers while the process serves.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: accel-profiles
  labels:
    app.kubernetes.io/name: accel-profiles
spec:
  replicas: 2
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: accel-profiles
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: accel-profiles
    spec:
      # Drain: preStop 5 s (endpoints removed before the listener closes), then in-flight
      # requests finish within ACCEL_REQUEST_TIMEOUT_MS (10 s): 15 s < 30 s.
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: accel-profiles
          image: ghcr.io/accel-profiles/accel-profiles:0.1.0
          imagePullPolicy: IfNotPresent
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
          env:
            - name: ACCEL_BIND
              value: "0.0.0.0:8080"
            - name: ACCEL_LOG_FORMAT
              value: json
            - name: ACCEL_CACHE_BYTES
              value: "41943040" # 40 MiB, the default; counted in the memory request below
            - name: ACCEL_REQUEST_TIMEOUT_MS
              value: "10000"
            # Request bodies and spooled answers held at once (96 MiB, the default): with the
            # cache and the rest, the peak stays well under the limit below
            # (tests/contract/memory.py: 106 MiB under six near-limit tables, four
            # 100 000-item batches and 32 trajectory clients at once).
            - name: ACCEL_MEMORY_BUDGET_BYTES
              value: "100663296"
          # Measured (benches/load.sh 5 on 2026-12-16, 64 connections, full cache, then a
          # 100 000-item batch): peak RSS 130.5 MB; 101 MB without the batch.
          resources:
            requests:
              cpu: 500m
              memory: 128Mi
            limits:
              memory: 256Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 1
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            initialDelaySeconds: 5
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          startupProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 1
            failureThreshold: 30
          lifecycle:
            preStop:
              sleep:
                seconds: 5
          volumeMounts:
            # The root filesystem is read-only: a batch's answer spools to TMPDIR (/tmp)
            # while its client is still sending (at most ACCEL_BATCH_SPOOL_BYTES a batch).
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 1Gi
