#!/usr/bin/env bash
# Run by Snakemake inside the new conda environment of railtrack.yaml: install this checkout's railtrack
# package into it, editable (an edit to src/ is used by the next job; the rules list the package files
# they depend on, so the edit reruns them). The dependencies are in railtrack.yaml already.
set -euo pipefail
python -m pip install --no-deps -e "$(cd "$(dirname "$0")/../.." && pwd)"
