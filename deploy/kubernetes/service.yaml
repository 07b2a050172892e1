apiVersion: v1
kind: Service
metadata:
  name: accel-profiles
  labels:
    app.kubernetes.io/name: accel-profiles
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: accel-profiles
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
