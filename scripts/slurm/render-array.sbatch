#!/usr/bin/env bash
# render-array.sbatch: render a qjulia sequence as a Slurm job array, one shard per array task.
#
#   sbatch --array=0-7 scripts/slurm/render-array.sbatch SCENE.toml 'out/shot/frame_####.exr' [FLAGS]
#
# The array size is the number of shards: task I of N renders every frame f with f mod N = I
# (qjulia reads SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT). Number the
# array from 0 or from 1, but without a step (--array=0-7, not 0-14:2). Every task runs with
# --resume, so a resubmission, a requeue (--requeue, or `scontrol requeue JOBID_TASK`) or a task
# that was killed mid-frame only renders what is missing or stale; finished frames are skipped.
# Output must be on a filesystem every node sees; frames are written atomically there, and the
# manifest (out/shot/frame.manifest.json) is merged under a lock. FLAGS go to `qjulia animate`
# (e.g. --frames 0-239, --spp 4, --set key=value). QJULIA names the binary (default: qjulia on
# PATH). See docs/farm.md.
#
#SBATCH --job-name=qjulia
#SBATCH --cpus-per-task=2
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

if [ $# -lt 2 ]; then
    echo "usage: sbatch --array=0-(N-1) render-array.sbatch SCENE.toml PATTERN [FLAGS...]" >&2
    exit 2
fi
scene=$1
pattern=$2
shift 2
qjulia=${QJULIA:-qjulia}
threads=${SLURM_CPUS_PER_TASK:-$(nproc)}

echo "qjulia shard ${SLURM_ARRAY_TASK_ID:-?} of ${SLURM_ARRAY_TASK_COUNT:-?} on $(hostname)"
exec "$qjulia" animate "$scene" -o "$pattern" --resume --threads "$threads" "$@"
