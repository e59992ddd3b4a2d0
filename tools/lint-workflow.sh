#!/usr/bin/env bash
# `snakemake --lint`, tolerating only its "conda environment or container" warning: the
# environment is pip-pinned (environment-pip.txt) and no conda channel is reachable where
# vivnes is tested, so no conda file is shipped untested (README, "Set up and rebuild the paper").
set -uo pipefail
cd "$(dirname "$0")/.."
out=$(snakemake --lint 2>&1)
other=$(printf '%s\n' "$out" | grep -E '^\s+\* ' | grep -v 'Specify a conda environment or container')
if [ -n "$other" ]; then
  printf '%s\n' "$out"
  echo "snakemake --lint: warnings other than the conda/container one:"
  printf '%s\n' "$other"
  exit 1
fi
n=$(printf '%s\n' "$out" | grep -cE '^\s+\* ')
if [ "$n" -eq 0 ] && ! grep -q "your workflow is in a good condition" <<<"$out"; then
  printf '%s\n' "$out"
  echo "snakemake --lint: neither lints nor Snakemake's all-clear (did the lint run?)"
  exit 1
fi
echo "snakemake --lint: clean but for $n 'conda environment or container' warnings (one per rule)"
