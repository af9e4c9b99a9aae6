#!/usr/bin/env bash
# Two probes of the machine behind the throughput figures of docs/benchmarks.md: the cost of an
# OpenMP fork/join and of a barrier (two threads), and one core's streaming bandwidth (a triad on
# CPU ${CPU:-1}). Needs g++ with OpenMP; builds into a temporary directory.
#   bash bench/machine_probes.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
g++ -O2 -fopenmp "$here/probes/omp_overhead.cpp" -o "$work/omp_overhead"
g++ -O3 -march=native "$here/probes/stream_triad.cpp" -o "$work/stream_triad"
OMP_NUM_THREADS=2 "$work/omp_overhead"
taskset -c "${CPU:-1}" "$work/stream_triad" | tail -1
