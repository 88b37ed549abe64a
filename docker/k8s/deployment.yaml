# dupin-server replicas. Stateless: any pod answers any request; scale with the HPA.
# Build and push the image first (docker build -f docker/Dockerfile -t REGISTRY/dupin-server:0.1.0 .)
# and set the image below. Sizing: see docker/k8s/README.md.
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
    spec:
      terminationGracePeriodSeconds: 310   # DUPIN_TIMEOUT_S + drain margin
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: dupin
          image: dupin-server:0.1.0
          imagePullPolicy: IfNotPresent
          ports:
            - {name: http, containerPort: 8080}
          env:
            - {name: DUPIN_PORT, value: "8080"}
            - {name: DUPIN_WORKERS, value: "2"}       # = CPU limit: one pipeline per core
            - {name: DUPIN_QUEUE, value: "4"}         # small: let the Service spread load, 503 early
            - {name: DUPIN_MAX_BODY_MB, value: "64"}
            - {name: DUPIN_MAX_FACES, value: "1000000"}  # 2 workers x 4 kB/triangle within 8Gi (README.md)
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
