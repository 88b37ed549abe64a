"""The fields docker/k8s's Deployment, Service, PodDisruptionBudget and HorizontalPodAutoscaler
(autoscaling/v2) need, with their types, as the API server would reject them; unknown fields
are errors too (a misspelt `seccompProfle` would otherwise be dropped without a word).

A schema is: a Python type (str, int, bool); a literal string (the value must equal it);
OneOf(...); Quantity / IntOrString; a dict {field: schema} ("field?" = optional); ListOf(schema);
MapOf(schema) (string keys)."""
import re

from deploy_files import K8S_QUANTITY


class OneOf:
    def __init__(self, *values):
        self.values = values


class ListOf:
    def __init__(self, item, min_items=0):
        self.item, self.min_items = item, min_items


class MapOf:
    def __init__(self, value):
        self.value = value


class _Quantity:
    pass


class _IntOrString:
    pass


Quantity = _Quantity()        # "2", 2, "500m", "8Gi"
IntOrString = _IntOrString()  # a port number or name, a count or "25%"


def validate(value, schema, path="", errors=None):
    """Every way `value` breaks `schema`, as "path: what" strings."""
    errors = [] if errors is None else errors
    def bad(what):
        errors.append("%s: %s" % (path or "(top)", what))
    if schema in (str, int, bool):
        # YAML 1.1 reads yes/no as booleans and 8080 as an int: the type must be the one the API takes.
        ok = isinstance(value, schema) and not (schema is int and isinstance(value, bool))
        if not ok:
            bad("expected %s, got %r" % (schema.__name__, value))
    elif isinstance(schema, str):
        if value != schema:
            bad("expected %r, got %r" % (schema, value))
    elif isinstance(schema, OneOf):
        if value not in schema.values:
            bad("expected one of %s, got %r" % (", ".join(map(str, schema.values)), value))
    elif schema is Quantity:
        if isinstance(value, bool) or not (isinstance(value, (int, float)) or
                                            (isinstance(value, str) and K8S_QUANTITY.match(value))):
            bad("expected a quantity (2, \"500m\", \"8Gi\"), got %r" % (value,))
    elif schema is IntOrString:
        if isinstance(value, bool) or not isinstance(value, (int, str)):
            bad("expected an integer or a string, got %r" % (value,))
    elif isinstance(schema, ListOf):
        if not isinstance(value, list):
            bad("expected a list, got %r" % (value,))
        else:
            if len(value) < schema.min_items:
                bad("expected at least %d item(s)" % schema.min_items)
            for i, v in enumerate(value):
                validate(v, schema.item, "%s[%d]" % (path, i), errors)
    elif isinstance(schema, MapOf):
        if not isinstance(value, dict):
            bad("expected a mapping, got %r" % (value,))
        else:
            for k, v in value.items():
                if not isinstance(k, str):
                    bad("key %r is not a string" % (k,))
                validate(v, schema.value, "%s.%s" % (path, k), errors)
    elif isinstance(schema, dict):
        if not isinstance(value, dict):
            bad("expected a mapping, got %r" % (value,))
            return errors
        fields = {k.rstrip("?"): k.endswith("?") for k in schema}
        for k, optional in fields.items():
            if k in value:
                validate(value[k], schema[k + "?" if optional else k], (path + "." if path else "") + k, errors)
            elif not optional:
                bad("missing required field %s" % k)
        for k in value:
            if k not in fields:
                bad("unknown field %s" % k)
    else:
        raise TypeError("bad schema %r" % (schema,))
    return errors


NAME = str
LABELS = MapOf(str)
METADATA = {"name": NAME, "namespace?": str, "labels?": LABELS, "annotations?": MapOf(str)}
LABEL_SELECTOR = {"matchLabels": LABELS}
PORT_NAME = re.compile(r"^[a-z0-9]([-a-z0-9]*[a-z0-9])?$")

PROBE = {
    "httpGet": {"path": str, "port": IntOrString, "scheme?": OneOf("HTTP", "HTTPS")},
    "initialDelaySeconds?": int, "periodSeconds?": int, "timeoutSeconds?": int,
    "failureThreshold?": int, "successThreshold?": int,
}
SECCOMP = {"type": OneOf("RuntimeDefault", "Localhost", "Unconfined"), "localhostProfile?": str}
CONTAINER = {
    "name": NAME,
    "image": str,
    "imagePullPolicy?": OneOf("Always", "IfNotPresent", "Never"),
    "args?": ListOf(str),
    "ports?": ListOf({"name?": str, "containerPort": int, "protocol?": OneOf("TCP", "UDP", "SCTP")}),
    "env?": ListOf({"name": str, "value": str}),
    "resources": {"requests": {"cpu": Quantity, "memory": Quantity}, "limits": {"cpu": Quantity, "memory": Quantity}},
    "readinessProbe": PROBE,
    "livenessProbe": PROBE,
    "securityContext": {
        "allowPrivilegeEscalation": bool, "readOnlyRootFilesystem": bool, "runAsNonRoot?": bool,
        "capabilities": {"drop": ListOf(str), "add?": ListOf(str)}, "seccompProfile?": SECCOMP,
    },
}
POD_SPEC = {
    "terminationGracePeriodSeconds": int,
    "securityContext": {"runAsNonRoot": bool, "runAsUser?": int, "runAsGroup?": int, "fsGroup?": int,
                        "seccompProfile?": SECCOMP},
    "topologySpreadConstraints?": ListOf({
        "maxSkew": int, "topologyKey": str, "whenUnsatisfiable": OneOf("DoNotSchedule", "ScheduleAnyway"),
        "labelSelector": LABEL_SELECTOR, "minDomains?": int, "matchLabelKeys?": ListOf(str),
    }),
    "containers": ListOf(CONTAINER, min_items=1),
}
DEPLOYMENT = {
    "apiVersion": "apps/v1", "kind": "Deployment", "metadata": METADATA,
    "spec": {
        "replicas?": int,
        "selector": LABEL_SELECTOR,
        "strategy?": {"type": OneOf("RollingUpdate", "Recreate"),
                      "rollingUpdate?": {"maxUnavailable?": IntOrString, "maxSurge?": IntOrString}},
        "template": {"metadata": {"labels": LABELS, "annotations?": MapOf(str)}, "spec": POD_SPEC},
    },
}
SERVICE = {
    "apiVersion": "v1", "kind": "Service", "metadata": METADATA,
    "spec": {
        "type?": OneOf("ClusterIP", "NodePort", "LoadBalancer"),
        "selector": LABELS,
        "ports": ListOf({"name?": str, "port": int, "targetPort?": IntOrString,
                         "protocol?": OneOf("TCP", "UDP", "SCTP")}, min_items=1),
    },
}
PDB = {
    "apiVersion": "policy/v1", "kind": "PodDisruptionBudget", "metadata": METADATA,
    "spec": {"minAvailable?": IntOrString, "maxUnavailable?": IntOrString, "selector": LABEL_SELECTOR,
             "unhealthyPodEvictionPolicy?": OneOf("IfHealthyBudget", "AlwaysAllow")},
}
METRIC_TARGET = {"type": OneOf("Utilization", "Value", "AverageValue"), "averageUtilization?": int,
                 "averageValue?": Quantity, "value?": Quantity}
HPA_METRIC = {
    "type": OneOf("Resource", "Pods", "Object", "External", "ContainerResource"),
    "resource?": {"name": str, "target": METRIC_TARGET},
    "pods?": {"metric": {"name": str, "selector?": LABEL_SELECTOR}, "target": METRIC_TARGET},
}
SCALING_RULES = {"stabilizationWindowSeconds?": int, "selectPolicy?": OneOf("Max", "Min", "Disabled"),
                 "policies?": ListOf({"type": OneOf("Pods", "Percent"), "value": int, "periodSeconds": int})}
HPA = {
    "apiVersion": "autoscaling/v2", "kind": "HorizontalPodAutoscaler", "metadata": METADATA,
    "spec": {
        "scaleTargetRef": {"apiVersion": str, "kind": str, "name": str},
        "minReplicas?": int,
        "maxReplicas": int,
        "metrics": ListOf(HPA_METRIC, min_items=1),
        "behavior?": {"scaleUp?": SCALING_RULES, "scaleDown?": SCALING_RULES},
    },
}
SCHEMAS = {"Deployment": DEPLOYMENT, "Service": SERVICE, "PodDisruptionBudget": PDB, "HorizontalPodAutoscaler": HPA}


def check_object(obj):
    """Schema errors of one manifest, plus the cross-field rules a schema cannot say."""
    kind = obj.get("kind") if isinstance(obj, dict) else None
    if kind not in SCHEMAS:
        return ["kind %r is none of %s" % (kind, ", ".join(SCHEMAS))]
    errors = validate(obj, SCHEMAS[kind])
    spec = obj.get("spec") or {}
    if kind == "PodDisruptionBudget" and ("minAvailable" in spec) == ("maxUnavailable" in spec):
        errors.append("spec: exactly one of minAvailable and maxUnavailable")
    if kind == "HorizontalPodAutoscaler":
        for i, m in enumerate(spec.get("metrics") or []):
            member = {"Resource": "resource", "Pods": "pods"}.get(m.get("type"))
            if member and member not in m:
                errors.append("spec.metrics[%d]: type %s needs its %s field" % (i, m["type"], member))
            t = (m.get(member) or {}).get("target") or {}
            field = {"Utilization": "averageUtilization", "AverageValue": "averageValue", "Value": "value"}.get(t.get("type"))
            if field and field not in t:
                errors.append("spec.metrics[%d]: target type %s needs %s" % (i, t["type"], field))
            if m.get("type") == "Pods" and t.get("type") not in (None, "AverageValue"):
                errors.append("spec.metrics[%d]: a Pods metric takes only an AverageValue target" % i)
    if kind == "Deployment":
        for c in ((spec.get("template") or {}).get("spec") or {}).get("containers") or []:
            for p in c.get("ports") or []:
                if "name" in p and not (isinstance(p["name"], str) and len(p["name"]) <= 15 and PORT_NAME.match(p["name"])):
                    errors.append("container %s: port name %r is not a valid port name" % (c.get("name"), p["name"]))
    return errors
