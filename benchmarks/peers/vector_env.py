#!/usr/bin/python3
"""cipg.VectorEnv beside Gymnasium's NumPy CartPoleVectorEnv and beside cipg's C++ batch step, in
one run, per CPU second (time.process_time: the figures hold under load on a shared machine).

  - steps per CPU second of cipg.VectorEnv("cartpole", B) and of Gymnasium's CartPoleVectorEnv(B)
    (gymnasium.envs.classic_control.cartpole, NumPy), B = 1, 64, 1024, 4096, next-step autoreset,
    actions drawn beforehand so the timed loop is step() alone;
  - cipg.VectorEnv of the analytic car and pendulum beside the C++ batch step of the same B
    (cipg_bench BM_Batch_Step, run by this script);
  - the resident memory of cipg.VectorEnv("mountain_car", 4096, backend="box2d") after reset and
    10 steps (RSS growth of this process).
Gymnasium comes from its source checkout when --gymnasium-src is given (or on PYTHONPATH); its
rows are left out when it is not importable. Prints a Markdown table and, with --json, the figures.
This is a benchmark, not a test: nothing is asserted.

    PYTHONPATH=build/python:/path/to/gymnasium-src /usr/bin/python3 benchmarks/peers/vector_env.py
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIZES = (1, 64, 1024, 4096)


def cpu_rate(run, seconds):
    """Steps per CPU second of run(k) (k rounds, returns the steps), the best of three timings of
    at least `seconds` CPU seconds each."""
    rounds = 1
    while True:
        t0 = time.process_time()
        steps = run(rounds)
        used = time.process_time() - t0
        if used >= seconds:
            break
        rounds = max(rounds * 2, int(rounds * seconds / max(used, 1e-6) * 1.2))
    best = steps / used
    for _ in range(2):
        t0 = time.process_time()
        steps = run(rounds)
        best = max(best, steps / (time.process_time() - t0))
    return best


def vector_rate(venv, num_actions, n, seconds):
    venv.reset(seed=0)
    actions = np.random.default_rng(0).integers(num_actions, size=(64, n))

    def run(rounds):
        for k in range(rounds):
            venv.step(actions[k % 64])
        return rounds * n

    return cpu_rate(run, seconds)


def rss_bytes():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    return 0


def cpp_batch_rates(build, seconds):
    """steps/s per CPU second of BM_Batch_Step/<env>/<B> (cipg_bench, the C++ batch step)."""
    exe = os.path.join(build, "bin", "cipg_bench")
    if not os.path.exists(exe):
        return {}, None
    cmd = [exe, "--benchmark_filter=BM_Batch_Step/", f"--benchmark_min_time={seconds}", "--benchmark_format=json"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    rates = {}
    for b in json.loads(out)["benchmarks"]:
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        lanes = int(b["name"].split("/")[2])
        rates[b["name"]] = lanes / (b["cpu_time"] * scale)  # lane steps per CPU second
    return rates, " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd)


def fmt(rate):
    return f"{rate:.3g}" if rate == rate else "n/a"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=1.0, help="CPU seconds per timing (best of 3)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--gymnasium-src", default=None, help="a Gymnasium source checkout to import from")
    ap.add_argument("--json", action="store_true", help="also print the figures as JSON")
    args = ap.parse_args()
    if args.gymnasium_src:
        sys.path.insert(0, args.gymnasium_src)
    sys.path.insert(0, os.path.join(args.build, "python"))
    import cipg  # noqa: E402

    try:
        from gymnasium.envs.classic_control.cartpole import CartPoleVectorEnv
    except ImportError:
        CartPoleVectorEnv = None

    figures = {}
    rows = []
    for n in SIZES:
        ours = vector_rate(cipg.VectorEnv("cartpole", n), 2, n, args.seconds)
        theirs = vector_rate(CartPoleVectorEnv(num_envs=n), 2, n, args.seconds) if CartPoleVectorEnv else float("nan")
        figures[f"cartpole/{n}"] = {"cipg": ours, "gymnasium": theirs}
        rows.append((f"cartpole, B = {n}", ours, "Gymnasium CartPoleVectorEnv", theirs))

    cpp, cpp_cmd = cpp_batch_rates(args.build, max(0.2, args.seconds / 2))
    for env in ("mountain_car", "pendulum", "cartpole"):
        for n in (1024, 4096):
            ours = vector_rate(cipg.VectorEnv(env, n), 3 if env != "cartpole" else 2, n, args.seconds)
            ref = cpp.get(f"BM_Batch_Step/{env}/{n}", float("nan"))
            figures[f"{env}/{n}/vs_cpp"] = {"cipg": ours, "cpp_batch_step": ref}
            rows.append((f"{env}, B = {n}", ours, "C++ batch step (BM_Batch_Step)", ref))

    before = rss_bytes()
    box = cipg.VectorEnv("mountain_car", 4096, backend="box2d")
    box.reset(seed=0)
    actions = np.random.default_rng(0).integers(3, size=4096)
    for _ in range(10):
        box.step(actions)
    box2d_mb = (rss_bytes() - before) / 1e6
    figures["box2d_4096_rss_MB"] = box2d_mb

    load = os.getloadavg()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} logical CPUs; load average "
          f"{load[0]:.1f} (1 min) at the end; steps per CPU second, best of 3 timings of >= {args.seconds} CPU s")
    pythonpath = os.environ.get("PYTHONPATH", "")
    print(f"command: {'PYTHONPATH=' + pythonpath + ' ' if pythonpath else ''}/usr/bin/python3 benchmarks/peers/vector_env.py"
          + (f" --gymnasium-src {args.gymnasium_src}" if args.gymnasium_src else "")
          + f" (cipg from {os.path.join(args.build, 'python')}; Gymnasium "
          + ("importable" if CartPoleVectorEnv else "not importable: its rows are n/a") + ")")
    if cpp_cmd:
        print(f"C++ reference: {cpp_cmd}")
    print()
    print("| cipg.VectorEnv | steps / CPU s | beside | steps / CPU s | ratio |")
    print("|---|---|---|---|---|")
    for name, ours, other, theirs in rows:
        ratio = ours / theirs if theirs == theirs and theirs > 0 else float("nan")
        print(f"| {name} | {fmt(ours)} | {other} | {fmt(theirs)} | {f'{ratio:.2f}x' if ratio == ratio else 'n/a'} |")
    print(f"\nresident memory of cipg.VectorEnv(\"mountain_car\", 4096, backend=\"box2d\") after reset and 10 steps: "
          f"{box2d_mb:.1f} MB ({box2d_mb * 1e6 / 4096:.0f} bytes per lane)")
    if args.json:
        print(json.dumps(figures, indent=1))


if __name__ == "__main__":
    main()
