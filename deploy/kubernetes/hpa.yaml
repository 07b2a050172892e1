# Scales on CPU: the work is CPU-bound (each uncached trajectory is a few hundred µs of one
# core); memory is bounded by the cache size and does not track load.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: accel-profiles
  labels:
    app.kubernetes.io/name: accel-profiles
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: accel-profiles
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
