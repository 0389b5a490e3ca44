"""lenswave.distributed.build on a real Dask cluster (Debian's
python3-distributed): `dask scheduler` and two `dask worker --nthreads 1
--no-nanny` processes on 127.0.0.1, started here and stopped after.

Asserts: the store equals the input exactly and has the one-machine build's
header; a worker killed (SIGKILL) while a task runs on it takes the task's
process with it and the build still completes, correctly, on the other; a
task failing once is retried (retries=2); a task that always fails raises
lenswave.Error with the command's message and writes no store; the store is
byte-identical (SHA-256) to the one-machine build.
"""
import hashlib
import json
import os
import pathlib
import signal
import socket
import subprocess
import time

import numpy as np
import pytest

from conftest import CLI, run_cli

from distributed import Client  # python3-distributed (tools/install_deps.sh); missing: the tests fail

W, H, D = 512, 512, 2  # with tasks=4 `lenswave plan` cuts each slice into bands, in two stages
RAW = f"{W}x{H}x{D}:uint8"
# min_task_samples=0: a small volume still splits into bands (plan's default
# gives small work one task).
OPTIONS = dict(raw=RAW, threads=1, min_task_samples=0)


@pytest.fixture(scope="module")
def cli():
    """The CLI the tasks run; $LENSWAVE_INNER tells the test wrappers (the
    workers inherit it)."""
    out = subprocess.run([CLI, "--help"], capture_output=True, text=True).stdout
    assert any(line.startswith("  plan ") for line in out.splitlines()), f"{CLI} has no 'plan' command"
    os.environ["LENSWAVE_INNER"] = CLI
    return CLI


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Cluster:
    """A scheduler and N single-threaded workers (no nanny: a killed worker stays dead)."""

    def __init__(self, folder, workers):
        self.folder = folder
        port = free_port()
        self.address = f"tcp://127.0.0.1:{port}"
        self.scheduler = self._start(["scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                                     "scheduler")
        self.workers = [self._start(["worker", self.address, "--nthreads", "1", "--nworkers", "1", "--no-nanny",
                                     "--no-dashboard", "--local-directory", str(folder / f"worker{k}")],
                                    f"worker{k}") for k in range(workers)]
        self.client = Client(self.address, timeout=60)
        self.client.wait_for_workers(workers, timeout=60)

    def _start(self, args, name):
        log = open(self.folder / f"{name}.log", "w")
        return subprocess.Popen(["dask", *args], stdout=log, stderr=subprocess.STDOUT)

    def close(self):
        # Nothing to keep: killed, not shut down gracefully (which waits for
        # timeouts when the scheduler goes first).
        self.client.close()
        for p in self.workers + [self.scheduler]:
            if p.poll() is None:
                p.kill()
            p.wait()


@pytest.fixture(scope="module")
def cluster(tmp_path_factory, cli):
    """Two workers, shared (starting them costs seconds); the last test kills one."""
    c = Cluster(tmp_path_factory.mktemp("cluster"), 2)
    yield c
    c.close()


@pytest.fixture(scope="module")
def volume(tmp_path_factory):
    """An 8-bit raw volume (smooth, a little texture) and its one-machine build."""
    tmp_path = tmp_path_factory.mktemp("volume")
    z, y, x = np.mgrid[0:D, 0:H, 0:W]
    a = (127 + 100 * np.sin(x / 7 + z) * np.cos(y / 11)).astype(np.uint8) + (x * y * (z + 1) % 7).astype(np.uint8)
    raw = tmp_path / "volume.raw"
    raw.write_bytes(a.tobytes())
    run_cli("build", raw, "--raw", RAW, "--threads", 1, "--quiet", "-o", tmp_path / "reference.lws")
    return raw, a, tmp_path / "reference.lws"


def info(path):
    d = json.loads(run_cli("info", "--json", path).stdout)
    d.pop("file")
    return d


def check_store(lenswave, path, volume):
    """Every slice equals the input; the header is the one-machine build's."""
    _, a, reference = volume
    store = lenswave.open(path)
    assert store.slices == D
    for k in range(D):
        np.testing.assert_array_equal(store.reconstruct(0, k), a[k])
    assert info(path) == info(reference)


def sha256(path):
    return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()


def wrapper(folder, name, body):
    """A shell script that runs BODY, then the tasks' CLI ($LENSWAVE_INNER, set on the workers)."""
    path = folder / name
    path.write_text("#!/usr/bin/env bash\n" + body + '\nexec "$LENSWAVE_INNER" "$@"\n')
    path.chmod(0o755)
    return str(path)


def children(pid):
    """Processes whose parent is PID (from /proc; no psutil needed)."""
    out = []
    for entry in pathlib.Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            if int(stat[stat.rindex(")") + 2:].split()[1]) == pid:
                out.append(int(entry.name))
    return out


def cmdline(pid):
    try:
        return pathlib.Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
    except OSError:
        return []


def test_build_equals_the_input_and_the_one_machine_build(lenswave, tmp_path, cluster, cli, volume):
    import lenswave.distributed
    timings = []
    store = lenswave.distributed.build(volume[0], tmp_path / "store.lws", cluster.client, tasks=4,
                                       cli=cli, timings=timings, **OPTIONS)
    assert store.slices == D  # returned opened
    check_store(lenswave, tmp_path / "store.lws", volume)
    assert sha256(tmp_path / "store.lws") == sha256(volume[2]), "differs from the one-machine build (SHA-256)"
    # One record a task of the plan, in stage order, then the merge; each
    # ran on a worker (not here) and took CPU.
    with open(str(tmp_path / "store.lws") + ".plan.json") as f:
        plan = json.load(f)
    assert [t["task"] for t in timings] == [t["id"] for t in plan["tasks"]] + ["merge"]
    assert [t["stage"] for t in timings] == [t["stage"] for t in plan["tasks"]] + [plan["stages"]]
    for t in timings:
        assert 0 < t["cpu_s"] and 0 < t["wall_s"], t
        assert t["worker"].split(":")[1] != str(os.getpid()), t


def test_a_task_failing_once_is_retried(lenswave, tmp_path, cluster, cli, volume):
    import lenswave.distributed
    marker = tmp_path / "failed_once"
    flaky = wrapper(tmp_path, "flaky_cli.sh",
                    f'if [ "$1" = build-task ] && [ "$3" = 0 ] && [ ! -e {marker} ]; then\n'
                    f'  touch {marker}; echo "lenswave: build-task: injected failure" >&2; exit 1\nfi')
    store = lenswave.distributed.build(volume[0], tmp_path / "store.lws", cluster.client, tasks=2, cli=flaky,
                                       **OPTIONS)
    assert marker.exists() and store.slices == D
    check_store(lenswave, tmp_path / "store.lws", volume)


def test_a_task_that_always_fails_raises_its_message(lenswave, tmp_path, cluster, cli, volume):
    import lenswave.distributed
    count = tmp_path / "attempts"
    failing = wrapper(tmp_path, "failing_cli.sh",
                      f'if [ "$1" = build-task ] && [ "$3" = 1 ]; then\n'
                      f'  echo x >> {count}; echo "lenswave: build-task: injected failure" >&2; exit 1\nfi')
    with pytest.raises(lenswave.Error, match="^lenswave: build-task: injected failure$"):
        lenswave.distributed.build(volume[0], tmp_path / "store.lws", cluster.client, tasks=2, cli=failing,
                                   **OPTIONS)
    assert len(count.read_text().splitlines()) == 3  # the first run and retries=2
    assert not (tmp_path / "store.lws").exists()


def test_cli_options_are_build_flags():
    import lenswave.distributed
    assert lenswave.distributed.cli_options(dict(tile_size=32, allow_nonfinite=True, levels=None,
                                                 spacing=(1, 1, 2.5), raw=RAW, plan="p.json")) == [
        "--tile-size", "32", "--allow-nonfinite", "--spacing", "1,1,2.5", "--raw", RAW, "--plan", "p.json"]


def test_a_worker_killed_during_a_task_does_not_stop_the_build(lenswave, tmp_path, cluster, cli, volume):
    """Last: it leaves the shared cluster one worker."""
    import threading

    import lenswave.distributed
    # Every build-task first sleeps 1 s, so there is a running task to kill.
    slow = wrapper(tmp_path, "slow_cli.sh", '[ "$1" = build-task ] && sleep 1')
    result = {}

    def run():
        try:
            result["store"] = lenswave.distributed.build(volume[0], tmp_path / "store.lws", cluster.client, tasks=2,
                                                         cli=slow, **OPTIONS)
        except BaseException as e:  # noqa: BLE001 (reported by the test thread)
            result["error"] = e

    builder = threading.Thread(target=run)
    builder.start()
    victim, task = None, None
    deadline = time.monotonic() + 60
    while victim is None and time.monotonic() < deadline and builder.is_alive():
        for w in cluster.workers:
            running = [c for c in children(w.pid) if b"build-task" in cmdline(c)]
            if running:
                victim, task = w, running[0]
                break
        time.sleep(0.05)
    assert victim is not None, f"no task was seen running on a worker ({result.get('error')})"
    victim.send_signal(signal.SIGKILL)
    victim.wait()
    builder.join(timeout=120)
    assert not builder.is_alive(), "the build did not finish after a worker was killed"
    # The killed worker's task process died with it (PR_SET_PDEATHSIG)...
    for _ in range(100):
        if not os.path.exists(f"/proc/{task}") or b"build-task" not in cmdline(task):
            break
        time.sleep(0.05)
    assert b"build-task" not in cmdline(task), "the killed worker's task kept running"
    # ...and the other worker did the rest.
    assert "error" not in result, result.get("error")
    assert len(cluster.client.scheduler_info()["workers"]) == 1
    check_store(lenswave, tmp_path / "store.lws", volume)
