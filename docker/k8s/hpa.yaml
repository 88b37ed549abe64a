# Scale on CPU: a busy pod runs DUPIN_WORKERS pipelines flat out, so CPU is the load signal.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: dupin
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: dupin
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300   # requests last minutes: don't flap
