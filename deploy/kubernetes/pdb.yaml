apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: accel-profiles
  labels:
    app.kubernetes.io/name: accel-profiles
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: accel-profiles
