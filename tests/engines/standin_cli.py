#!/usr/bin/python3
"""A stand-in for `lenswave plan`, `build-task PLAN I` and `merge PLAN`
(the distcore branch), made of the commands that exist today: `build
--slices A-B` and `merge RANGE.lws... -o STORE`. The engine tests use it only
while the real commands are missing (`lenswave plan --help` fails); every
other command goes to the real CLI (LENSWAVE_REAL_CLI).

Its plan has two stages, so the engines' chaining is exercised: stage 0
builds a slice range per task, stage 1 merges two ranges into one part, and
`merge PLAN` joins the parts. A task whose inputs are missing fails with one
line, as the real build-task does. Only --raw WxHxD inputs (D slices) are
understood, which is all the tests use.

    standin_cli.py plan INPUT... -o STORE --tasks N [--plan PLAN] [build options]   (default STORE.plan.json)
"""
import json
import os
import subprocess
import sys

REAL = os.environ["LENSWAVE_REAL_CLI"]


def fail(command, message):
    print(f"lenswave: {command}: {message}", file=sys.stderr)
    sys.exit(1)


def plan(args):
    rest, store, tasks, path = [], None, None, None
    it = iter(args)
    for a in it:
        if a == "-o":
            store = next(it)
        elif a == "--plan":
            path = next(it)
        elif a == "--tasks":
            tasks = int(next(it))
        else:
            rest.append(a)
    raw = rest[rest.index("--raw") + 1]
    depth = int(raw.split(":")[0].split("x")[2])
    tasks = min(tasks, depth)
    store = os.path.abspath(store)
    parts = store + ".parts"
    os.makedirs(parts, exist_ok=True)
    ranges = [(k * depth // tasks, (k + 1) * depth // tasks - 1) for k in range(tasks)]
    plan = {"store": store, "build_args": rest, "tasks": []}
    for k, (a, b) in enumerate(ranges):
        plan["tasks"].append({"stage": 0, "id": k, "slices": [a, b],
                              "part_file": f"{parts}/slices_{a}-{b}.lws", "needs": []})
    slice_tasks = list(plan["tasks"])
    for j in range(0, len(slice_tasks), 2):
        group = slice_tasks[j:j + 2]
        plan["tasks"].append({"stage": 1, "id": len(plan["tasks"]),
                              "part_file": f"{parts}/join_{j // 2}.lws", "needs": [t["id"] for t in group]})
    path = path or store + ".plan.json"
    with open(path + ".tmp", "w") as f:
        json.dump(plan, f, indent=1)
    os.replace(path + ".tmp", path)
    print(f"{path}: {len(plan['tasks'])} task(s) in 2 stage(s)", file=sys.stderr)


def build_task(path, i):
    with open(path) as f:
        p = json.load(f)
    task = p["tasks"][int(i)]
    if os.path.exists(task["part_file"]):
        return  # idempotent: done before
    by_id = {t["id"]: t for t in p["tasks"]}
    missing = [by_id[n]["part_file"] for n in task["needs"] if not os.path.exists(by_id[n]["part_file"])]
    if missing:
        fail("build-task", f"{path}: task {i} needs {missing[0]}, which is not there yet")
    tmp = task["part_file"] + f".{os.getpid()}.tmp.lws"
    if task["stage"] == 0:
        a, b = task["slices"]
        cmd = [REAL, "build", *p["build_args"], "--slices", f"{a}-{b}", "--quiet", "-o", tmp]
    else:
        cmd = [REAL, "merge", *[by_id[n]["part_file"] for n in task["needs"]], "-o", tmp]
    r = subprocess.run(cmd)
    if r.returncode != 0:
        sys.exit(r.returncode)
    os.replace(tmp, task["part_file"])


def merge(path):
    with open(path) as f:
        p = json.load(f)
    parts = [t["part_file"] for t in p["tasks"] if t["stage"] == 1]
    missing = [f for f in parts if not os.path.exists(f)]
    if missing:
        fail("merge", f"{path}: {missing[0]} is not there yet")
    os.execv(REAL, [REAL, "merge", *parts, "-o", p["store"]])


def main():
    command, args = sys.argv[1], sys.argv[2:]
    if command == "plan":
        plan(args)
    elif command == "build-task":
        build_task(*args)
    elif command == "merge" and len(args) == 1 and args[0].endswith(".json"):
        merge(args[0])
    else:
        os.execv(REAL, [REAL, *sys.argv[1:]])


if __name__ == "__main__":
    main()
