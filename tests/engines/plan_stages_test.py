"""tools/slurm/plan_stages.py: the arrays submit.sh makes of a plan. Over
random plans, expanding each printed line (element K runs task OFFSET + K,
for each K of the --array spec) gives back exactly that stage's task ids, in
the plan's stage order; a plan whose task needs one of its own stage or a
later one is refused with one line."""
import json
import pathlib
import random
import subprocess
import sys

import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "tools" / "slurm" / "plan_stages.py"
sys.path.insert(0, str(SCRIPT.parent))
import plan_stages  # noqa: E402


def expand(spec):
    """An sbatch --array spec ("0-2,5") as its indices."""
    out = []
    for part in spec.split(","):
        a, _, b = part.partition("-")
        out += range(int(a), int(b or a) + 1)
    return out


def run(tmp_path, plan):
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(plan))
    return subprocess.run([sys.executable, str(SCRIPT), str(path)], capture_output=True, text=True)


def random_plan(rng):
    """Stages of random sizes, ids consecutive (as lenswave plan) or shuffled
    and gapped; each task needs some tasks of the stage before."""
    stages = [rng.randint(1, 40) for _ in range(rng.randint(1, 5))]
    ids = list(range(sum(stages) * rng.choice([1, 3])))
    consecutive = rng.random() < 0.5
    if not consecutive:
        rng.shuffle(ids)
    tasks, prev, at = [], [], 0
    for s, n in enumerate(stages):
        mine = sorted(ids[at:at + n]) if consecutive else ids[at:at + n]
        at += n
        for i in mine:
            tasks.append({"id": i, "stage": s, "part_file": f"p{i}",
                          "needs": rng.sample(prev, min(len(prev), rng.randint(0, 3)))})
        prev = mine
    return tasks, stages


@pytest.mark.parametrize("seed", range(200))
def test_arrays_give_back_each_stage(seed):
    rng = random.Random(seed)
    tasks, stages = random_plan(rng)
    lines = plan_stages.array_lines({"tasks": tasks})  # in-process: the script's main only prints them
    assert [int(line.split()[0]) for line in lines] == list(range(len(stages)))
    for line in lines:
        stage, offset, spec = line.split()
        got = sorted(int(offset) + k for k in expand(spec))
        assert got == sorted(t["id"] for t in tasks if t["stage"] == int(stage))
        if got == list(range(got[0], got[0] + len(got))):
            assert spec == f"0-{len(got) - 1}" if len(got) > 1 else spec == "0"  # small arrays


@pytest.mark.parametrize("needs_stage", [0, 1])
def test_a_task_needing_its_own_or_a_later_stage_is_refused(tmp_path, needs_stage):
    tasks = [{"id": 0, "stage": 0, "needs": []}, {"id": 1, "stage": 1, "needs": [0]},
             {"id": 2, "stage": 1, "needs": []}, {"id": 3, "stage": 2, "needs": []}]
    tasks[2]["needs"] = [1] if needs_stage == 0 else [3]
    p = run(tmp_path, {"tasks": tasks})
    assert p.returncode != 0 and p.stdout == ""
    assert len(p.stderr.splitlines()) == 1 and p.stderr.startswith("submit.sh: ")
    assert "task 2 (stage 1) needs task" in p.stderr


def test_the_script_prints_the_lines(tmp_path):
    tasks = [{"id": 4, "stage": 0, "needs": []}, {"id": 5, "stage": 0, "needs": []}, {"id": 9, "stage": 1, "needs": [4]}]
    p = run(tmp_path, {"tasks": tasks})
    assert p.returncode == 0 and p.stdout == "0 4 0-1\n1 9 0\n", p.stderr


@pytest.mark.parametrize("plan, reason", [
    ({"tasks": []}, "the plan has no tasks"),
    ({"tasks": [{"id": -1, "stage": 0}]}, "not a non-negative integer"),
    ({"tasks": [{"id": 0, "stage": 0, "needs": [7]}]}, "which the plan does not have"),
    ({}, "no 'tasks'"),
])
def test_bad_plans_are_one_line(tmp_path, plan, reason):
    p = run(tmp_path, plan)
    assert p.returncode != 0 and len(p.stderr.splitlines()) == 1 and reason in p.stderr, p.stderr
