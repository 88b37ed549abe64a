# Voluntary disruptions (node drains, cluster upgrades) evict one dupin pod at a time: the others
# keep answering while the evicted one finishes its in-flight requests (up to 310 s).
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: dupin
  labels: {app: dupin}
spec:
  maxUnavailable: 1
  selector:
    matchLabels: {app: dupin}
