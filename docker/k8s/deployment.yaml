# dupin-server replicas. Stateless: any pod answers any request; scale with the HPA, evicted one at a
# time (pdb.yaml). Build and push the image first (docker build -f docker/Dockerfile -t
# REGISTRY/dupin-server:0.1.0 .) and set the image below, by digest if you can. Sizing:
# docker/k8s/README.md.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: dupin
  labels: {app: dupin}
spec:
  replicas: 2
  selector:
    matchLabels: {app: dupin}
  strategy:
    type: RollingUpdate
    rollingUpdate: {maxUnavailable: 0, maxSurge: 1}
  template:
    metadata:
      labels: {app: dupin}
      annotations:                         # scraped by Prometheus: the HPA's dupin_queue_depth
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 310   # above the 305 s drain (DUPIN_TIMEOUT_S + 5) after SIGTERM
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}   # the runtime's syscall filter (not Unconfined)
      # One node or zone going down takes only its share of the replicas. ScheduleAnyway: a hard
      # constraint would leave a pod Pending whenever the emptiest node has no room for it.
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app: dupin}
        - maxSkew: 1
          topologyKey: topology.kubernetes.io/zone
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app: dupin}
      containers:
        - name: dupin
          image: dupin-server:0.1.0
          imagePullPolicy: IfNotPresent
          ports:
            - {name: http, containerPort: 8080}
          env:
            - {name: DUPIN_PORT, value: "8080"}
            - {name: DUPIN_WORKERS, value: "2"}       # = CPU limit: one pipeline per core
            - {name: DUPIN_CORES, value: "2"}         # = CPU limit: a lone request's parallel loops use the rest
            - {name: DUPIN_QUEUE, value: "4"}         # small: let the Service spread load, 503 early
            - {name: DUPIN_MAX_BODY_MB, value: "64"}
            - {name: DUPIN_MAX_FACES, value: "1000000"}  # 2 workers x 4 kB/triangle + 100 MB within 8Gi (README.md)
            - {name: DUPIN_TIMEOUT_S, value: "300"}
            - {name: DUPIN_LOG_FORMAT, value: "json"}
          resources:
            requests: {cpu: "2", memory: 4Gi}
            limits: {cpu: "2", memory: 8Gi}
          readinessProbe:                 # not ready while the queue is full or draining
            httpGet: {path: /readyz, port: http}
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:                  # the process answers at all (cheap, never queued)
            httpGet: {path: /livez, port: http}
            initialDelaySeconds: 5
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
