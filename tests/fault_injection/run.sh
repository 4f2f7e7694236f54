#!/usr/bin/env bash
# Fault injection over the real executable (issue 29): strace makes one write, rename or openat of
# `cipg run`, `cipg sweep`, `cipg sweep merge` and `cipg reproduce --profile tiny` fail (ENOSPC,
# EIO, EACCES), at points spread over each command's calls. After every injected run no STATUS may
# say "running"; then the same command with --resume (merge: the same merge again) must succeed
# and give results byte-identical to an uninjected run, with no temporary left behind.
#
#   tests/fault_injection/run.sh [CIPG] [POINTS]
# CIPG defaults to build/bin/cipg; POINTS (default 4) injections per system call and command.
# Needs strace. Prints one line per injection and a summary; exits 1 on the first broken promise.
set -euo pipefail
cipg=$(realpath "${1:-build/bin/cipg}")
points=${2:-4}
command -v strace > /dev/null || { echo "fault injection: strace is not installed (apt-get install strace)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
start=$(date +%s)
injections=0

cat > sweep.toml <<'TOML'
env = "chain"
algorithm = "c-pg"
runs = 2
iterations = 2
seed = 4
samples_per_iteration = 200

[sweep.grid]
critic_xi = [1e-4, 1e-2]
TOML

# The files whose bytes must not depend on faults and resumes (records, runs.csv and table1.csv hold CPU times,
# REPORT.md the date; their numbers are in these).
compared_files() {
  (cd "$1" && find . -type f \( -name raw.csv -o -name summary.csv -o -name cells.csv \
      -o -name config.toml -o -name sweep.toml -o -path '*/policies/*.json' \) | LC_ALL=C sort)
}

# A file as compared: CSV columns of CPU time (train_cpu_s, eval_cpu_s: measured, not computed) left out.
normalized() {
  case "$1" in
    *.csv) awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = ($i !~ /_cpu_s$/) }
                    { line = ""; for (i = 1; i <= NF; i++) if (keep[i]) line = line (line == "" ? "" : ",") $i; print line }' "$1" ;;
    *) cat "$1" ;;
  esac
}

check_same() {  # check_same REF OUT WHAT
  local ref=$1 out=$2 what=$3
  if ! diff <(compared_files "$ref") <(compared_files "$out") > /dev/null; then
    echo "FAIL $what: the resumed folder holds other files than the uninjected one"
    diff <(compared_files "$ref") <(compared_files "$out") | head -20
    exit 1
  fi
  while read -r f; do
    cmp -s <(normalized "$ref/$f") <(normalized "$out/$f") ||
      { echo "FAIL $what: $f differs from the uninjected run"; diff "$ref/$f" "$out/$f" | head -5; exit 1; }
  done < <(compared_files "$ref")
  if find "$out" -name '.*.tmp.*' | grep -q .; then
    echo "FAIL $what: temporaries left: $(find "$out" -name '.*.tmp.*' | head -3)"
    exit 1
  fi
}

check_final_status() {  # check_final_status OUT WHAT
  local out=$1 what=$2
  [ -d "$out" ] || return 0
  while read -r s; do
    if [ "$(cat "$s")" = "running" ]; then echo "FAIL $what: $s still says running"; exit 1; fi
  done < <(find "$out" -name STATUS)
}

# calls SYSCALL COMMAND...: how many times the command (with its children) makes SYSCALL; strace stops
# only at the traced call (--seccomp-bpf: a traced reproduce tiny takes 10 s, not 34)
calls() {
  local syscall=$1
  shift
  rm -rf count.out
  strace -f --seccomp-bpf -c -o count.txt -e trace="$syscall" "$@" > /dev/null 2>&1 || true
  awk -v s="$syscall" '$NF == s { print $4; found = 1 } END { if (!found) print 0 }' count.txt |
    head -1
}

# scenario NAME RESUME_FLAG -- COMMAND... (with OUT where the output folder goes)
scenario() {
  local name=$1 resume=$2
  shift 3
  local ref="$work/ref-$name"
  "${@//OUT/$ref}" > /dev/null 2>&1 || { echo "FAIL $name: the uninjected command failed"; exit 1; }
  for syscall in write rename openat; do
    local count
    count=$(calls "$syscall" "${@//OUT/$work/count-$name}")
    rm -rf "$work/count-$name"
    [ "$count" -gt 0 ] || continue
    local errno=ENOSPC
    [ "$syscall" = openat ] && errno=EACCES
    [ "$syscall" = rename ] && errno=EIO
    for ((k = 1; k <= points; k++)); do
      local when=$(( (count * k + points) / (points + 1) ))
      [ "$when" -ge 1 ] || when=1
      local out="$work/out-$name-$syscall-$when"
      local code=0
      strace -f --seccomp-bpf -o /dev/null -e trace="$syscall" -e inject="$syscall":error="$errno":when="$when" \
        "${@//OUT/$out}" > /dev/null 2> "$work/err" || code=$?
      check_final_status "$out" "$name, $syscall #$when ($errno)"
      local again=0
      if [ "$resume" = resume ]; then
        "${@//OUT/$out}" --resume > /dev/null 2> "$work/err2" || again=$?
      else
        "${@//OUT/$out}" > /dev/null 2> "$work/err2" || again=$?
      fi
      if [ "$again" -ne 0 ]; then
        echo "FAIL $name, $syscall #$when ($errno, exit $code): the resume exited $again: $(tail -2 "$work/err2")"
        exit 1
      fi
      check_same "$ref" "$out" "$name, $syscall #$when ($errno)"
      injections=$((injections + 1))
      echo "ok   $name: $syscall #$when of $count ($errno): exit $code, resumed to identical results"
      rm -rf "$out"
    done
  done
}

q=(-q)
scenario run resume -- "$cipg" run --env chain --algorithm c-pg --runs 2 -s iterations=2 -j 1 "${q[@]}" -o OUT
scenario sweep resume -- "$cipg" sweep sweep.toml -j 1 "${q[@]}" -o OUT
for i in 0 1; do "$cipg" sweep sweep.toml --shard $i/2 -j 1 -q --no-figures -o "part$i" > /dev/null 2>&1; done
scenario merge again -- "$cipg" sweep merge -q OUT "$work/part0" "$work/part1"
scenario reproduce resume -- "$cipg" reproduce --profile tiny --no-videos -j 1 "${q[@]}" -o OUT

echo "fault injection: $injections injections, every one resumed to identical results ($(( $(date +%s) - start )) s)"
