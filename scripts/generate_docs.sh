#!/bin/sh
# Regenerates docs/generated/: the files every result number in README.md and docs/ is quoted from
# (tests/test_quoted_numbers.cc fails when a quoted number differs from them).
#
#   scripts/generate_docs.sh [BUILD_DIR]      (default: build, the Release build of
#                                              `cmake --workflow --preset build`)
#
# It runs `cipg reproduce` on the paper profile (analytic models, no videos) at master seeds 1 and 2
# and the coverage simulation of the intervals, and copies their numbers into docs/generated/
# (paper-seed1.md, paper-seed2.md, coverage.md); it also runs the extra tasks' learning curves
# (tasks.md). About 15 minutes on 2 quiet cores. Run it on a clean checkout: each file names the
# commit that wrote it. Afterwards scripts/fill_quotes.py rewrites every quoted number from the new
# files and prints those that moved: reread the sentences around them (a verdict may have changed)
# and commit docs/generated/ with the documentation.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
for exe in cipg cipg_stats_coverage; do
  if [ ! -x "$build/bin/$exe" ]; then
    echo "generate_docs: $build/bin/$exe not found; build first (cmake --workflow --preset build)" >&2
    exit 2
  fi
done
if [ -n "$(git -C "$root" status --porcelain --untracked-files=no 2>/dev/null)" ]; then
  echo "generate_docs: warning: the checkout has uncommitted changes; the files will name a -dirty commit" >&2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT INT TERM
for seed in 1 2; do
  "$build/bin/cipg" reproduce --profile paper --no-videos --seed "$seed" -o "$work/seed$seed" -q
  cp "$work/seed$seed/numbers.md" "$root/docs/generated/paper-seed$seed.md"
done
"$build/bin/cipg_stats_coverage" --out "$work/coverage" > /dev/null
# the learning curves of the extra tasks (docs/tasks.md), analytic backend, master seed 1
commit=$("$build/bin/cipg" --version | sed 's/.*(\(.*\))/\1/')
specs=""
for alg in c-pg rlstd-pg cipg-rrc cipg-frrc; do
  "$build/bin/cipg" run --env cartpole --algorithm "$alg" --runs 5 -s eval_episodes=20 -o "$work/cartpole-$alg" -q > /dev/null
  "$build/bin/cipg" run --env acrobot --algorithm "$alg" --runs 10 -o "$work/acrobot-$alg" -q > /dev/null
  specs="$specs cartpole.$alg=$work/cartpole-$alg acrobot.$alg=$work/acrobot-$alg"
done
# shellcheck disable=SC2086
python3 "$root/scripts/summary_numbers.py" "$root/docs/generated/tasks.md" "Learning curves of the extra tasks" \
  "\`cipg run --env cartpole --algorithm A --runs 5 -s eval_episodes=20\` and \`cipg run --env acrobot --algorithm A --runs 10\` (A each of the four algorithms; analytic backend, master seed 1), cipg, commit $commit" $specs
cp "$work/coverage/coverage.md" "$root/docs/generated/coverage.md"
# every quoted number of README.md and docs/ rewritten from the new files
python3 "$root/scripts/fill_quotes.py"
echo "generate_docs: wrote docs/generated/paper-seed1.md, paper-seed2.md, coverage.md and tasks.md and rewrote the quotes" \
     "above; reread the sentences around each changed number, then ctest --test-dir $build -R QuotedNumbers" >&2
