# Scale on CPU and on waiting jobs. CPU: a busy pod runs DUPIN_WORKERS pipelines flat out. Queue
# depth: a job waiting for a worker means the pod is saturated now, before a CPU average shows it,
# and a full queue answers 503. dupin_queue_depth is each pod's /metrics gauge, served to the HPA
# as a custom metric by the Prometheus adapter (README.md, prometheus-adapter-values.yaml).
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
    - type: Pods
      pods:
        metric: {name: dupin_queue_depth}
        target: {type: AverageValue, averageValue: "1"}   # one waiting job per pod on average
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300   # requests last minutes: don't flap
