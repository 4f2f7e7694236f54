#!/usr/bin/env bash
# Measures `cipg sweep` on this machine: scaling of a fixed sweep (local threads 1 vs 2, MPI ranks
# 1 vs 2) and the per-cell overhead of the local and MPI drivers (many tiny cells: wall time minus
# the runs' CPU time). Prints one Markdown row per figure (for BENCHMARKS.md, section "Sweeps").
#   scripts/bench_sweep.sh [build/bin/cipg] [repetitions]
# Each figure is the median of the repetitions (default 3). Note the load average it prints:
# on a shared machine the other processes' load inflates every time.
set -euo pipefail
cipg="$(realpath "${1:-build/bin/cipg}")"
reps="${2:-3}"
work="$(mktemp -d /tmp/cipg-bench-sweep.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cd "$work"
mpirun=(mpirun --allow-run-as-root)

# 8 equal cells x 4 runs of CIPG on the chain: about 0.1 s of CPU per run
cat > fixed.toml <<'EOF'
env = "chain"
algorithm = "cipg-rrc"
runs = 4
iterations = 4
seed = 3
samples_per_iteration = 12000
eval_episodes = 0
[sweep.grid]
algorithm = ["cipg-rrc", "cipg-frrc"]
critic_xi = [1e-4, 1e-3, 1e-2, 1e-1]
EOF
# 400 cells x 1 run doing almost nothing: what remains is the drivers' cost per cell
cat > tiny.toml <<'EOF'
env = "chain"
algorithm = "c-pg"
runs = 1
iterations = 1
seed = 3
samples_per_iteration = 10
eval_episodes = 0
[sweep.random]
samples = 400
seed = 1
[sweep.random.uniform]
beta0 = [0.05, 0.5]
EOF

# median wall time (s) of a command writing into ./out
time_median() {
  local times=()
  for _ in $(seq "$reps"); do
    rm -rf out
    local t0 t1
    t0=$(date +%s.%N)
    "$@" -o out --no-figures --no-progress > /dev/null 2>&1
    t1=$(date +%s.%N)
    times+=("$(echo "$t1 - $t0" | bc -l)")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'
}
# total CPU seconds of the runs in ./out (train + eval, from every cell's runs.csv)
compute_seconds() {
  cat out/cell_*/runs.csv | awk -F, '$1 != "run" {s += $(NF-1) + $NF} END {printf "%.4f", s}'
}

machine="$(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
day="$(date +%F)"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| figure | value | unit | command | machine | date |"
echo "|---|---|---|---|---|---|"
row() { echo "| $1 | $(printf '%.3g' "$2") | $3 | \`$4\` | $machine; load $(cut -d' ' -f1 /proc/loadavg) | $day |"; }

t1=$(time_median "$cipg" sweep fixed.toml -j 1)
t2=$(time_median "$cipg" sweep fixed.toml -j 2)
row "fixed sweep (8 cells x 4 runs), local, 1 thread" "$t1" s "cipg sweep fixed.toml -j 1"
row "same, local, 2 threads" "$t2" s "cipg sweep fixed.toml -j 2"
row "local speed-up 1 -> 2 threads" "$(echo "$t1 / $t2" | bc -l)" x "ratio of the two above"
r1=$(time_median "${mpirun[@]}" -n 1 "$cipg" sweep fixed.toml -j 1)
r2=$(time_median "${mpirun[@]}" -n 2 "$cipg" sweep fixed.toml)
row "same, MPI, 1 rank x 1 thread" "$r1" s "mpirun -n 1 cipg sweep fixed.toml -j 1"
row "same, MPI, 2 ranks x 1 thread" "$r2" s "mpirun -n 2 cipg sweep fixed.toml"
row "MPI speed-up 1 -> 2 ranks" "$(echo "$r1 / $r2" | bc -l)" x "ratio of the two above"

# fixed costs (start-up, resolving the 400 cells' plan, one run) from a 1/400 shard of the same sweep
l0=$(time_median "$cipg" sweep tiny.toml -j 1 --shard 0/400)
lt=$(time_median "$cipg" sweep tiny.toml -j 1)
lc=$(compute_seconds)
m0=$(time_median "${mpirun[@]}" -n 2 "$cipg" sweep tiny.toml --shard 0/400)
mt=$(time_median "${mpirun[@]}" -n 2 "$cipg" sweep tiny.toml)
mc=$(compute_seconds)
row "tiny sweep (400 cells x 1 run of 10 samples), local, 1 thread" "$lt" s "cipg sweep tiny.toml -j 1"
row "local fixed cost (start-up, plan of 400 cells, 1 run)" "$l0" s "cipg sweep tiny.toml -j 1 --shard 0/400"
row "local cost per cell: (wall - fixed - compute) / 400" "$(echo "($lt - $l0 - $lc) * 1000 / 400" | bc -l)" ms "the two above"
row "tiny sweep, MPI, 2 ranks x 1 thread" "$mt" s "mpirun -n 2 cipg sweep tiny.toml"
row "MPI fixed cost (mpirun, MPI_Init, plan, broadcast, finalize)" "$m0" s "mpirun -n 2 cipg sweep tiny.toml --shard 0/400"
row "MPI cost per cell: (wall - fixed - compute / 2) / 400" "$(echo "($mt - $m0 - $mc / 2) * 1000 / 400" | bc -l)" ms "the two above"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
