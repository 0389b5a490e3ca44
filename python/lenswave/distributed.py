"""Builds a store on a Dask cluster (dask.distributed).

    import lenswave.distributed
    from distributed import Client
    client = Client("tcp://scheduler:8786")
    s = lenswave.distributed.build(["scan/"], "scan.lws", client, tasks=64, levels=5)

The plan is written on this machine (`lenswave plan`, to STORE.plan.json
unless plan= says where); each stage of it is
one `client.map` of `lenswave build-task PLAN ID` over the stage's tasks
(pure=False: a task is run, never taken from a cache; retries=2: a task that
fails is run again, twice at most), each stage waiting for the previous one;
`lenswave merge PLAN` runs last, on a worker too. Tasks run the command line
as a subprocess, so a worker's Python holds no GIL while a task builds, and a
worker that dies takes its subprocess with it (the scheduler then runs the
task elsewhere; build-task is idempotent and writes through a temporary).

The inputs, the store's folder and the command line must be the same paths
on every worker (a shared file system), and every worker must be able to
`import lenswave.distributed` (the task function lives here).
"""
import ctypes
import json
import os
import resource
import shutil
import signal
import socket
import subprocess
import time

import lenswave

__all__ = ["build", "cli_options"]


def build(inputs, store, client, tasks, *, cli=None, retries=2, timings=None, **options):
    """Builds STORE from INPUTS on the workers of CLIENT in about TASKS tasks
    per stage, as `lenswave plan INPUTS -o STORE --tasks TASKS [options]`
    then every task, then the merge. Returns the store opened
    (lenswave.open).

    inputs   a path or a list of paths (files, folders, quoted globs), as `lenswave build INPUT...`
    options  `lenswave plan`'s options (the build options it takes) as keywords
             (levels=5, tile_size=64, raw="512x512x8:uint8", threads=1, plan="x.json", ...;
             see cli_options); the plan goes to `plan`, default STORE.plan.json
    cli      the lenswave program on the workers (default: $LENSWAVE_CLI, else
             lenswave on this machine's PATH, made absolute)
    retries  how often a failed task is run again (client.map's retries)
    timings  a list, or None: one dict is appended per task, then one for the
             merge: {"task": id or "merge", "stage": S (the merge: stages),
             "worker": "host:pid", "start": time.time() at its start,
             "wall_s": seconds, "cpu_s": the command's user + system CPU}

    A task that still fails raises lenswave.Error with the command's one-line
    message; the stages after it are not started."""
    if isinstance(inputs, (str, os.PathLike)):
        inputs = [inputs]
    if not isinstance(tasks, int) or isinstance(tasks, bool) or tasks < 1:
        raise ValueError(f"tasks wants a positive integer, got {tasks!r}")
    cli = _resolve_cli(cli)
    store = os.path.abspath(os.fspath(store))
    plan_path = os.path.abspath(options["plan"]) if options.get("plan") else store + ".plan.json"
    try:
        _run([cli, "plan", *map(os.fspath, inputs), "-o", store, "--tasks", str(tasks), *cli_options(options)])
        with open(plan_path) as f:
            plan = json.load(f)
        stages = _stages(plan)
        for stage, ids in stages:
            futures = client.map(_timed_run, [[cli, "build-task", plan_path, str(i)] for i in ids],
                                 key=[f"lenswave-stage{stage}-task{i}-{os.urandom(4).hex()}" for i in ids],
                                 pure=False, retries=retries)
            try:
                done = client.gather(futures)
            except BaseException:
                client.cancel(futures)  # the rest of a failed stage is of no use
                raise
            if timings is not None:
                timings += [dict(task=i, stage=stage, **t) for i, t in zip(ids, done)]
        merged = client.submit(_timed_run, [cli, "merge", plan_path], key=f"lenswave-merge-{os.urandom(4).hex()}",
                               pure=False, retries=retries).result()
        if timings is not None:
            timings.append(dict(task="merge", stage=len(stages), **merged))
    except TaskFailed as e:
        raise lenswave.Error(str(e)) from None
    return lenswave.open(store)


def cli_options(options):
    """Keyword options as command-line flags: tile_size=64 -> --tile-size 64,
    allow_nonfinite=True -> --allow-nonfinite (False and None: left out), spacing=(1, 1, 2) -> --spacing 1,1,2."""
    flags = []
    for name, value in options.items():
        flag = "--" + name.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            flags.append(flag)
        elif isinstance(value, (list, tuple)):
            flags += [flag, ",".join(map(str, value))]
        else:
            flags += [flag, str(value)]
    return flags


class TaskFailed(RuntimeError):
    """A command that failed on a worker; its text is the command's last line
    of stderr (Lenswave's one-line message). Plain RuntimeError so that a
    worker needs nothing but this module to raise it."""


def _run(command):
    """Runs COMMAND (a list), returns its stdout; TaskFailed on a non-zero exit.
    The subprocess is killed if the worker dies (PR_SET_PDEATHSIG), so a lost
    worker leaves no build running that its retry could race."""
    p = subprocess.run(command, capture_output=True, text=True, preexec_fn=_die_with_parent)
    if p.returncode != 0:
        lines = p.stderr.strip().splitlines()
        why = lines[-1] if lines else f"exit status {p.returncode}"
        raise TaskFailed(why)
    return p.stdout


def _timed_run(command):
    """_run, and what it cost: {"worker", "start", "wall_s", "cpu_s"}. The
    CPU is the children's rusage before and after: a worker's tasks run one
    at a time on its thread (--nthreads 1); with more threads it counts theirs too."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start, t0 = time.time(), time.monotonic()
    _run(command)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"worker": f"{socket.gethostname()}:{os.getpid()}", "start": start, "wall_s": wall, "cpu_s": cpu}


# Looked up here, not in the child: between fork and exec (where the worker's
# other threads may hold locks) the child only calls it.
_prctl = ctypes.CDLL(None).prctl
_PR_SET_PDEATHSIG = 1


def _die_with_parent():
    # The signal follows the death of the forking thread, which waits in
    # subprocess.run for the whole task.
    _prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL))


def _resolve_cli(cli):
    cli = cli or os.environ.get("LENSWAVE_CLI") or shutil.which("lenswave")
    if not cli:
        raise lenswave.Error("lenswave: not found on PATH (pass cli= or set LENSWAVE_CLI)")
    return os.path.abspath(cli) if os.sep in cli else (shutil.which(cli) or cli)


def _stages(plan):
    """[(stage, [task ids])] in the order stages first appear in the plan; a
    task may need only tasks of earlier stages (each stage waits for the
    whole previous one and nothing else)."""
    order, stage_of = {}, {}
    for t in plan["tasks"]:
        order.setdefault(t["stage"], []).append(t["id"])
        stage_of[t["id"]] = t["stage"]
    rank = {s: k for k, s in enumerate(order)}
    for t in plan["tasks"]:
        for n in t.get("needs", []):
            if n not in stage_of or rank[stage_of[n]] >= rank[t["stage"]]:
                raise lenswave.Error(f"plan: task {t['id']} of stage {t['stage']} needs task {n!r}, "
                                     "which is not in an earlier stage")
    return list(order.items())
