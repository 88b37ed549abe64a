# ClusterIP service over every ready dupin pod; put an Ingress or a LoadBalancer in front as usual
# (ingress-nginx: set proxy-body-size 64m and proxy-read-timeout 330).
apiVersion: v1
kind: Service
metadata:
  name: dupin
  labels: {app: dupin}
spec:
  selector: {app: dupin}
  ports:
    - {name: http, port: 80, targetPort: http}
