#!/usr/bin/python3
"""The deployment files say what the README promises: Dockerfile, compose file, Kubernetes.

- docker/Dockerfile: the build stage installs with scripts/install-deps.sh and builds with the
  release preset, installs the runtime component; the runtime stage runs as a non-root user,
  exposes the gRPC and metrics ports and checks health with `graspctl health`.
- docker/compose.yaml: Debian's docker-compose (scripts/debian-packages.txt) accepts it
  (`docker-compose config`), and the campaign reaches the replicas by DNS with round_robin and
  writes to a volume.
- docker/k8s/*.yaml (python3-yaml): the expected kinds; graspd has gRPC readiness and liveness
  probes and resource limits; the campaign is an Indexed Job whose pods take
  --shard $JOB_COMPLETION_INDEX/N with N equal to its completions; every container has limits
  and runs as non-root; graspd.yaml's plugin_dir is where the runtime install puts plugins.

Usage: deployment_test.py REPO_ROOT
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import yaml

root = sys.argv[1]
docker = os.path.join(root, "docker")
checks = 0


def check(condition, message):
    global checks
    if not condition:
        raise SystemExit(f"FAIL: {message}")
    checks += 1


def dockerfile():
    text = open(os.path.join(docker, "Dockerfile")).read()
    # Continuation lines joined, comments dropped: one instruction per line.
    joined = re.sub(r"\\\n", " ", "\n".join(
        line for line in text.splitlines() if not line.lstrip().startswith("#")))
    stages = re.split(r"^FROM ", joined, flags=re.M)[1:]
    check(len(stages) == 2, f"two stages (build, runtime), found {len(stages)}")
    build, runtime = stages
    check("scripts/install-deps.sh" in build, "the build stage installs with install-deps.sh")
    check(re.search(r"cmake --preset release\b", build), "the build stage uses the release preset")
    check("--component runtime" in build, "the build stage installs the runtime component")
    user = re.findall(r"^USER\s+(\S+)", runtime, flags=re.M)
    check(user and not user[-1].split(":")[0] in ("0", "root"), f"non-root USER, got {user}")
    exposed = " ".join(re.findall(r"^EXPOSE\s+(.*)$", runtime, flags=re.M)).split()
    check("50051" in exposed and "9464" in exposed, f"EXPOSE 50051 and 9464, got {exposed}")
    health = re.findall(r"^HEALTHCHECK\s+(.*)$", runtime, flags=re.M)
    check(health and "graspctl" in health[0] and '"health"' in health[0],
          f"HEALTHCHECK runs graspctl health, got {health}")
    check("runtime-packages.txt" in runtime, "the runtime stage installs runtime-packages.txt")


def compose():
    binary = shutil.which("docker-compose")
    check(binary is not None, "docker-compose is installed (scripts/debian-packages.txt)")
    # The token secret is a file operators create; `config` resolves its path, needs no file.
    result = subprocess.run([binary, "-f", os.path.join(docker, "compose.yaml"), "config"],
                            capture_output=True, text=True, timeout=120,
                            cwd=tempfile.gettempdir())
    check(result.returncode == 0, f"docker-compose config: {result.stderr.strip()}")
    config = yaml.safe_load(result.stdout)
    services = config["services"]
    check(set(services) >= {"graspd", "campaign"}, f"services graspd and campaign: {services}")
    graspd = services["graspd"]
    check("limits" in graspd.get("deploy", {}).get("resources", {}), "graspd has limits")
    check("50051" in [str(p) for p in graspd.get("expose", [])], "graspd exposes 50051")
    check("ports" not in graspd, "graspd publishes no port on the host")
    command = services["campaign"]["command"]
    check("dns:///graspd:50051" in command, f"campaign reaches replicas by DNS: {command}")
    check(any(v.startswith("results:/results") for v in services["campaign"]["volumes"]),
          "campaign writes to the results volume")
    check("graspd_token" in config.get("secrets", {}), "the token secret is declared")


def containers(document):
    spec = document["spec"]
    template = spec["template"] if "template" in spec else spec["jobTemplate"]["spec"]["template"]
    return template["spec"], template["spec"]["containers"]


def kubernetes():
    documents = []
    folder = os.path.join(docker, "k8s")
    for name in sorted(os.listdir(folder)):
        if name.endswith(".yaml"):
            with open(os.path.join(folder, name)) as f:
                documents += [(name, d) for d in yaml.safe_load_all(f) if d]
    kinds = sorted(f"{d['kind']}/{d['metadata']['name']}" for _, d in documents)
    check(kinds == ["Deployment/graspd", "Job/graspd-campaign", "Job/graspd-campaign-merge",
                    "PersistentVolumeClaim/graspd-results", "Service/graspd"], kinds)
    by_kind = {f"{d['kind']}/{d['metadata']['name']}": d for _, d in documents}

    service = by_kind["Service/graspd"]
    check(service["spec"].get("clusterIP") == "None", "the graspd Service is headless")

    for key in ("Deployment/graspd", "Job/graspd-campaign", "Job/graspd-campaign-merge"):
        pod, pod_containers = containers(by_kind[key])
        check(pod.get("securityContext", {}).get("runAsNonRoot") is True, f"{key} runs non-root")
        for container in pod_containers:
            limits = container.get("resources", {}).get("limits", {})
            check("cpu" in limits and "memory" in limits, f"{key}/{container['name']} limits")

    _, (graspd,) = containers(by_kind["Deployment/graspd"])
    for probe in ("readinessProbe", "livenessProbe"):
        check(graspd.get(probe, {}).get("grpc", {}).get("port") == 50051,
              f"graspd has a gRPC {probe} on 50051")
    ports = {p["containerPort"] for p in graspd["ports"]}
    check(ports >= {50051, 9464}, f"graspd declares the gRPC and metrics ports: {ports}")

    job = by_kind["Job/graspd-campaign"]
    check(job["spec"].get("completionMode") == "Indexed", "the campaign is an Indexed Job")
    completions = job["spec"]["completions"]
    _, (campaign,) = containers(job)
    line = " ".join(campaign.get("command", []) + campaign.get("args", []))
    shard = re.search(r'--shard\s+"?\$\{?JOB_COMPLETION_INDEX\}?/(\d+)"?', line)
    check(shard is not None, f"the campaign takes --shard $JOB_COMPLETION_INDEX/N: {line}")
    check(int(shard.group(1)) == completions,
          f"--shard .../{shard.group(1)} matches completions {completions}")
    check("JOB_COMPLETION_INDEX" in line.split("--db", 1)[-1], "each shard has its own database")


def graspd_config():
    config = yaml.safe_load(open(os.path.join(docker, "graspd.yaml")))
    check(config["plugin_dir"] == "/opt/graspd/lib/graspd/plugins",
          "graspd.yaml loads plugins from the runtime install's lib/graspd/plugins")
    check(config.get("auth_token_file"), "graspd.yaml requires a token")
    metrics = config.get("metrics_listen", "")
    check(not metrics or metrics.endswith(":9464"), f"metrics on 9464: {metrics}")


dockerfile()
compose()
kubernetes()
graspd_config()
print(f"{checks} passed, 0 failed")
