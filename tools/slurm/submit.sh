#!/usr/bin/env bash
# Builds a store on a Slurm cluster: writes the plan with `lenswave plan`,
# then submits one sbatch array per stage of the plan (element K runs
# `lenswave build-task PLAN ID`, ID the stage's K-th task id), every array
# chained to the previous one with --dependency=afterok, and `lenswave merge
# PLAN` last.
#
# Usage: tools/slurm/submit.sh INPUT... -o STORE --tasks N [build options]
#   The arguments are those of `lenswave plan` (the options of `lenswave build`).
#   Prints one line per submitted job, "stageS JOBID" (S: the plan's stage), then
#   "merge JOBID", and exits;
#   the store appears when the merge job has finished (squeue shows the rest).
#
# The folder of STORE and the inputs must be on a file system every node sees
# (the plan, the part files and the store are written there). Environment:
#   LENSWAVE          the lenswave program, on every node (default: lenswave on PATH)
#   SBATCH_PARTITION, SBATCH_ACCOUNT, SBATCH_TIMELIMIT, ...   read by sbatch itself
#   LENSWAVE_SBATCH_ARGS   more sbatch options for every job, split on spaces
#                          (e.g. "--cpus-per-task=4 --mem=4G")
# Job logs: STORE.slurm/lenswave-stageS_<job id>_<K>.out, lenswave-merge_<job id>.out
# If a task fails, the arrays after it and the merge are cancelled by Slurm
# (--kill-on-invalid-dep=yes) instead of waiting for ever.
set -euo pipefail

lenswave=${LENSWAVE:-lenswave}
die() { echo "submit.sh: $*" >&2; exit 1; }
# A path relative to here means nothing on a node.
case "$lenswave" in */*) lenswave=$(realpath "$lenswave") ;; esac

store=
plan=
prev=
for a in "$@"; do
  case "$prev" in -o|--output) store=$a ;; --plan) plan=$a ;; esac
  case "$a" in --output=*) store=${a#--output=} ;; --plan=*) plan=${a#--plan=} ;; esac
  prev=$a
done
[ -n "$store" ] || die "no -o STORE (usage: tools/slurm/submit.sh INPUT... -o STORE --tasks N [build options])"
command -v sbatch >/dev/null || die "sbatch not found (is this a Slurm login node?)"
command -v "$lenswave" >/dev/null || die "$lenswave: not found (set LENSWAVE to the lenswave program)"
command -v python3 >/dev/null || die "python3 not found (it reads the plan's JSON)"

# The plan goes to --plan, else STORE.plan.json. Relative paths would depend
# on the folder each job starts in, so the path handed to the jobs is absolute.
"$lenswave" plan "$@"
plan=$(realpath "${plan:-$store.plan.json}")
[ -f "$plan" ] || die "$plan: lenswave plan wrote no plan there"
logs=$(realpath -m "$store.slurm")
mkdir -p "$logs"

# One line per stage, in the plan's order: "STAGE OFFSET ARRAY_SPEC" (element K: task OFFSET + K).
stages=$(python3 "$(dirname "$0")/plan_stages.py" "$plan")

extra=()
# shellcheck disable=SC2206  # split on spaces on purpose
[ -n "${LENSWAVE_SBATCH_ARGS:-}" ] && extra=($LENSWAVE_SBATCH_ARGS)

submitted=()
after=
submit() {  # NAME OUTPUT_PATTERN COMMAND [sbatch options...]: chained after the last one
  local name=$1 output=$2 command=$3; shift 3
  local id
  if ! id=$(sbatch --parsable --job-name="lenswave-$name" --output="$logs/$output" --kill-on-invalid-dep=yes \
                   ${after:+--dependency=afterok:$after} "${extra[@]}" "$@" --wrap="$command"); then
    # No half-submitted chain left behind.
    [ ${#submitted[@]} -eq 0 ] || scancel "${submitted[@]}" 2>/dev/null || true
    die "sbatch failed for $name (see its message above)${submitted[*]:+; cancelled ${submitted[*]}}"
  fi
  id=${id%%;*}  # "ID;CLUSTER" on federated clusters
  submitted+=("$id")
  echo "$name $id"
  after=$id
}

while read -r stage offset spec; do
  submit "stage$stage" '%x_%A_%a.out' \
         "exec $(printf '%q ' "$lenswave" build-task "$plan")\"\$(($offset + SLURM_ARRAY_TASK_ID))\"" --array="$spec"
done <<< "$stages"
submit merge '%x_%j.out' "exec $(printf '%q ' "$lenswave" merge "$plan")"
