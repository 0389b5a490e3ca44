#!/usr/bin/env python3
"""Prints the stages of a `lenswave plan` as submit.sh submits them: one line
per stage, in the order the stages first appear in the plan's `tasks`,
"STAGE OFFSET ARRAY_SPEC": array element K runs task OFFSET + K. A stage
whose ids are consecutive (distcore's plans) is "FIRST 0-(N-1)", so arrays
stay small whatever the ids (Slurm's MaxArraySize, 1001 by default, bounds
the index); any other is "0 IDS" with the ids as ranges ("0-3,7"). A task
may only need tasks of earlier stages, since each
stage's array waits for the whole previous array (afterok) and nothing else;
a plan that breaks this is refused with one line.

Usage: plan_stages.py PLAN.json
"""
import json
import sys


def array_spec(ids):
    """Sorted ids as ranges: [0, 1, 2, 5] -> "0-2,5"."""
    ids = sorted(ids)
    runs, start = [], ids[0]
    for prev, cur in zip(ids, ids[1:] + [None]):
        if cur != prev + 1:
            runs.append(str(start) if start == prev else f"{start}-{prev}")
            start = cur
    return ",".join(runs)


def stages(plan):
    """[(stage, [ids])] in order of first appearance; checks the ordering."""
    order, ids, stage_of = [], {}, {}
    for t in plan["tasks"]:
        i = t["id"]
        if not isinstance(i, int) or isinstance(i, bool) or i < 0:
            raise ValueError(f"task id {i!r} is not a non-negative integer (an sbatch array index)")
        if t["stage"] not in ids:
            order.append(t["stage"])
            ids[t["stage"]] = []
        ids[t["stage"]].append(i)
        stage_of[i] = t["stage"]
    rank = {s: k for k, s in enumerate(order)}
    for t in plan["tasks"]:
        for n in t.get("needs", []):
            if n not in stage_of:
                raise ValueError(f"task {t['id']} needs task {n!r}, which the plan does not have")
            if rank[stage_of[n]] >= rank[t["stage"]]:
                raise ValueError(f"task {t['id']} (stage {t['stage']}) needs task {n} of stage "
                                 f"{stage_of[n]}, which does not come before it")
    return [(s, ids[s]) for s in order]


def array_lines(plan):
    """The lines main prints: "STAGE OFFSET ARRAY_SPEC" per stage."""
    result = stages(plan)
    if not result:
        raise ValueError("the plan has no tasks")
    lines = []
    for stage, ids in result:
        ids = sorted(ids)
        if ids == list(range(ids[0], ids[0] + len(ids))):
            lines.append(f"{stage} {ids[0]} {array_spec([i - ids[0] for i in ids])}")
        else:
            lines.append(f"{stage} 0 {array_spec(ids)}")
    return lines


def main():
    path = sys.argv[1]
    try:
        with open(path) as f:
            lines = array_lines(json.load(f))
    except (OSError, ValueError, KeyError, TypeError) as e:
        reason = f"no {e}" if isinstance(e, KeyError) else str(e)
        print(f"submit.sh: {path}: {reason}", file=sys.stderr)
        sys.exit(1)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
