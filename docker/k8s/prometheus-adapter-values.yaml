# Values for the prometheus-adapter Helm chart: serves each pod's dupin_queue_depth gauge (scraped
# by Prometheus through the pod annotations in deployment.yaml) as the custom metric hpa.yaml reads.
#   helm repo add prometheus-community https://prometheus-community.github.io/helm-charts
#   helm install prometheus-adapter prometheus-community/prometheus-adapter -n monitoring \
#     -f docker/k8s/prometheus-adapter-values.yaml
# Not a manifest: kubectl apply does not take it.
prometheus:
  url: http://prometheus-server.monitoring.svc   # where your Prometheus answers
  port: 80
rules:
  default: false
  custom:
    - seriesQuery: 'dupin_queue_depth{namespace!="",pod!=""}'
      resources:
        overrides:
          namespace: {resource: namespace}
          pod: {resource: pod}
      name:
        matches: "^dupin_queue_depth$"
        as: "dupin_queue_depth"
      # One value per pod, averaged over a minute so one burst does not scale out by itself.
      metricsQuery: 'sum(avg_over_time(<<.Series>>{<<.LabelMatchers>>}[1m])) by (<<.GroupBy>>)'
