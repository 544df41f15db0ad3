"""The layout of bench/results/*.json that the capture scripts write: one line per record of a
list and per entry of a dict at the top level, so that a new capture diffs by line."""
import json


def dumps(data):
    parts = []
    for key, value in data.items():
        if isinstance(value, list):
            body = ",\n".join("  " + json.dumps(v) for v in value)
            parts.append(" %s: [\n%s\n ]" % (json.dumps(key), body))
        elif isinstance(value, dict):
            body = ",\n".join("  %s: %s" % (json.dumps(k), json.dumps(v)) for k, v in value.items())
            parts.append(" %s: {\n%s\n }" % (json.dumps(key), body))
        else:
            parts.append(" %s: %s" % (json.dumps(key), json.dumps(value)))
    return "{\n" + ",\n".join(parts) + "\n}\n"
