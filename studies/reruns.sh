#!/usr/bin/env bash
# The science issue's reruns of the paper under today's defaults (item 4), one after another
# on both cores. Each resumes from its checkpoint, so the same command carries on where the
# last session stopped, and a finished experiment is only reported again.
#
#   nohup bash studies/reruns.sh >> results/reruns.log 2>&1 &     # start or resume
#   pkill -INT -f "grasp.py --exp .* --out results"                # stop: the last finished
#                                                                   # generation is kept
#
# The pattern matches only runs that write under results/, not the tests' own grasp.py runs
# (they write to temporary folders). Stop the runs before a test run all the same: on 2 cores
# each slows the other.
#
# §4.1 is the screening's baseline (a), the shared draw, continued from its generation 20 to the
# paper's 50 (its first 20 generations are the screening's table); it is finished, so it is only
# reported. §4.2 and §4.3 run 5 replications each first (the issue's minimum), then 5 more each
# (10 is the goal). All of them write where the reported runs live, results/4.1-4.3; the runs
# they replace (made before 2026-12-17 with 50 solver iterations) are
# results/variants/solver-iterations-50.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python}

"$PYTHON" grasp.py --exp 4.1 --replications 10 --generations 50 --workers 2 --out results
"$PYTHON" grasp.py --exp 4.2 --replications 5 --workers 2 --out results
"$PYTHON" grasp.py --exp 4.3 --replications 5 --workers 2 --out results

# Then toward the issue's goal of 10 replications each: seeds 6-10 of §4.2, then of §4.3 (the
# finished seeds 1-5 are only reported).
"$PYTHON" grasp.py --exp 4.2 --replications 10 --workers 2 --out results
"$PYTHON" grasp.py --exp 4.3 --replications 10 --workers 2 --out results
