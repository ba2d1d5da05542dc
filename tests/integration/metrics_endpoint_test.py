#!/usr/bin/python3
"""graspd's Prometheus endpoint, scraped from a real graspd after a few RPCs.

The exposition text is parsed by Debian's python3-prometheus-client (an independent reader of
the format), and the counters must move by exactly what the test did: calls per method and
status code, latency histogram counts, one trial outcome per outcome event streamed. Also: only
/metrics answers, and a non-loopback metrics address is refused without metrics_allow_remote.

Usage: metrics_endpoint_test.py GRASPD_BINARY PLUGIN_DIR STUB_DIR
"""
import json
import math
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

graspd_binary, plugin_dir, stub_dir = sys.argv[1:4]
sys.path.insert(0, stub_dir)

import grpc  # noqa: E402
from prometheus_client.parser import text_string_to_metric_families  # noqa: E402
from grpc_health.v1 import health_pb2, health_pb2_grpc  # noqa: E402
from graspd.v1 import grasp_service_pb2 as gs  # noqa: E402
from graspd.v1 import grasp_service_pb2_grpc as gs_grpc  # noqa: E402
from graspd.v1 import types_pb2 as t  # noqa: E402

SERVICE = "graspd.v1.GraspService"


def start_server(log):
    process = subprocess.Popen(
        [graspd_binary, "--listen", "127.0.0.1:0", "--plugin-dir", plugin_dir, "--workers", "2",
         "--metrics-listen", "127.0.0.1:0"],
        stdout=subprocess.PIPE, stderr=log, text=True)
    line = process.stdout.readline().strip()
    if not line.startswith("graspd listening on "):
        process.kill()
        raise SystemExit(f"graspd did not start: {line!r}")
    # The metrics address (port 0 picked one) is in the structured log, written before serving.
    log.flush()
    metrics = None
    with open(log.name) as lines:
        for entry in lines:
            record = json.loads(entry)
            if record.get("msg") == "metrics serving":
                metrics = record["address"]
    assert metrics, "no 'metrics serving' log line"
    return process, line.rsplit(" ", 1)[1], metrics


def scrape(address, path="/metrics"):
    with urllib.request.urlopen(f"http://{address}{path}", timeout=10) as response:
        assert response.status == 200
        content_type = response.headers["Content-Type"]
        assert content_type.startswith("text/plain; version=0.0.4"), content_type
        return response.read().decode()


def samples(text):
    """{(sample name, frozenset of labels): value} of every sample, and {family: type}."""
    values, types = {}, {}
    for family in text_string_to_metric_families(text):
        types[family.name] = family.type
        for sample in family.samples:
            values[(sample.name, frozenset(sample.labels.items()))] = sample.value
    return values, types


def value(values, name, **labels):
    return values.get((name, frozenset(labels.items())), 0.0)


def expect_http_error(address, path, code, method="GET"):
    request = urllib.request.Request(f"http://{address}{path}", method=method)
    try:
        urllib.request.urlopen(request, timeout=10)
    except urllib.error.HTTPError as error:
        assert error.code == code, (path, method, error.code)
        return
    raise AssertionError(f"{method} {path}: expected HTTP {code}")


def main():
    checks = 0
    with tempfile.NamedTemporaryFile("w+", suffix=".log") as log:
        process, address, metrics = start_server(log)
        try:
            channel = grpc.insecure_channel(address)
            grpc.channel_ready_future(channel).result(timeout=10)
            stub = gs_grpc.GraspServiceStub(channel)

            before, types = samples(scrape(metrics))
            # The families are declared with the right types before any call.
            assert types["graspd_grpc_server_handled"] == "counter", types
            assert types["graspd_grpc_server_handling_seconds"] == "histogram", types
            assert types["graspd_trial_outcomes"] == "counter", types
            assert types["graspd_worker_queue_depth"] == "gauge", types
            assert value(before, "graspd_workers") == 2.0
            checks += 1

            for _ in range(3):
                stub.ListPlugins(gs.ListPluginsRequest())
            try:
                stub.GetHandKinematics(gs.GetHandKinematicsRequest(
                    joints=t.JointState(spread_rad=math.nan)))
                raise AssertionError("NaN spread was accepted")
            except grpc.RpcError as error:
                assert error.code() == grpc.StatusCode.INVALID_ARGUMENT
            health = health_pb2_grpc.HealthStub(channel)
            health.Check(health_pb2.HealthCheckRequest(service=""))
            cylinder = t.ObjectSpec(primitive=t.Primitive(
                cylinder=t.CylinderPrimitive(radius_m=0.035, height_m=0.15)), mass_kg=0.3,
                name="can")
            events = list(stub.EvaluateGrasps(gs.EvaluateGraspsRequest(
                object=cylinder,
                styles=[t.StyleSelection(plugin="graspd.style.three_point", max_candidates=2)],
                protocol=t.TrialProtocol(lift=t.LiftProtocol()), seed=5), timeout=120))
            streamed = {}
            for event in events:
                if event.WhichOneof("event") == "outcome":
                    name = t.Outcome.Name(event.outcome.trial.outcome).removeprefix("OUTCOME_")
                    streamed[name] = streamed.get(name, 0) + 1
            assert streamed, "the evaluation streamed no outcome"

            after, _ = samples(scrape(metrics))

            def delta(name, **labels):
                return value(after, name, **labels) - value(before, name, **labels)

            handled = "graspd_grpc_server_handled_total"
            assert delta(handled, grpc_service=SERVICE, grpc_method="ListPlugins",
                         grpc_code="OK") == 3
            assert delta(handled, grpc_service=SERVICE, grpc_method="GetHandKinematics",
                         grpc_code="INVALID_ARGUMENT") == 1
            assert delta(handled, grpc_service=SERVICE, grpc_method="EvaluateGrasps",
                         grpc_code="OK") == 1
            assert delta(handled, grpc_service="grpc.health.v1.Health", grpc_method="Check",
                         grpc_code="OK") == 1
            checks += 1

            latency = "graspd_grpc_server_handling_seconds"
            assert delta(latency + "_count", grpc_service=SERVICE, grpc_method="ListPlugins") == 3
            assert delta(latency + "_bucket", grpc_service=SERVICE, grpc_method="ListPlugins",
                         le="+Inf") == 3
            assert delta(latency + "_count", grpc_service=SERVICE,
                         grpc_method="EvaluateGrasps") == 1
            assert delta(latency + "_sum", grpc_service=SERVICE, grpc_method="EvaluateGrasps") > 0
            # Buckets are cumulative: never decreasing in le.
            buckets = sorted(
                (float(dict(labels)["le"]), v) for (name, labels), v in after.items()
                if name == latency + "_bucket" and dict(labels)["grpc_method"] == "EvaluateGrasps")
            assert all(a[1] <= b[1] for a, b in zip(buckets, buckets[1:])), buckets
            checks += 1

            for outcome, count in streamed.items():
                assert delta("graspd_trial_outcomes_total", outcome=outcome) == count, \
                    (outcome, count, delta("graspd_trial_outcomes_total", outcome=outcome))
            total = sum(v for (name, _), v in after.items()
                        if name == "graspd_trial_outcomes_total")
            assert total == sum(streamed.values()), (total, streamed)
            # Nothing runs now: the gauges come back to rest. (A worker counts as busy until its
            # job returns, a moment after the call's status reached the client: poll.)
            deadline = time.monotonic() + 30
            rest = after
            while value(rest, "graspd_workers_busy") != 0 and time.monotonic() < deadline:
                time.sleep(0.05)
                rest, _ = samples(scrape(metrics))
            assert value(rest, "graspd_workers_busy") == 0
            assert value(rest, "graspd_trials_in_flight") == 0
            assert value(rest, "graspd_worker_queue_depth") == 0
            checks += 1

            expect_http_error(metrics, "/", 404)
            expect_http_error(metrics, "/metrics/../etc/passwd", 404)
            expect_http_error(metrics, "/metrics", 405, method="POST")
            checks += 1
        finally:
            process.terminate()
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
        assert process.returncode == 0, f"graspd exited {process.returncode} after SIGTERM"

    # A metrics address beyond loopback is refused (exit 2, the key and the way out named).
    refused = subprocess.run(
        [graspd_binary, "--listen", "127.0.0.1:0", "--plugin-dir", plugin_dir,
         "--metrics-listen", "0.0.0.0:0"], capture_output=True, text=True, timeout=30)
    assert refused.returncode == 2, refused
    assert "metrics_listen" in refused.stderr and "metrics_allow_remote" in refused.stderr, \
        refused.stderr
    checks += 1
    print(f"{checks} passed, 0 failed")


if __name__ == "__main__":
    main()
