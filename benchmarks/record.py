"""Run benchmark scripts and record what they print, for the benchmarks page of the documentation.

Run: ``python benchmarks/record.py`` (every script) or ``python benchmarks/record.py frf stability``;
a script's own options follow its name in one argument (``"stability_modes --quick"``) and are recorded.
Each script runs in a fresh interpreter from the repository root; its
standard output is stored, with the commit, the date, the machine, its load
average when the run started (other work on a shared machine slows every
time, less the ratios) and the wall time of the run, in ``benchmarks/results/<script>.json``. The page
(``docs/benchmarks.rst``) is written from these records when the docs are
built (``docs/generate_pages.py``), so every figure on it is one a script
printed, never one typed by hand; each section says when and where it was
measured. Re-record after a change that affects a benchmark.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
RESULTS = HERE / "results"
#: Modules of this folder that are helpers, not benchmarks.
HELPERS = {"timing", "record"}


def scripts() -> list[str]:
    """The benchmark scripts of this folder, by name (helpers and private scripts left out)."""
    return sorted(p.stem for p in HERE.glob("*.py") if p.stem not in HELPERS and not p.stem.startswith("_"))


def _commit() -> str:
    done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    return done.stdout.strip() or "unknown"


def _machine() -> str:
    return f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, {platform.system()}"


def record(name: str, arguments: tuple[str, ...] = ()) -> Path:
    """Run ``benchmarks/<name>.py`` with ``arguments`` and write its record; a failing script raises with its
    error output."""
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(HERE), os.environ.get("PYTHONPATH", "")]),
           "MPLBACKEND": "Agg"}
    start = time.perf_counter()
    done = subprocess.run([sys.executable, str(HERE / f"{name}.py"), *arguments], cwd=ROOT, env=env,
                          capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"benchmarks/{name}.py failed (exit {done.returncode}):\n{done.stderr[-4000:]}")
    RESULTS.mkdir(exist_ok=True)
    path = RESULTS / f"{name}.json"
    entry = {"script": f"benchmarks/{name}.py", "arguments": list(arguments), "commit": _commit(),
             "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
             "machine": _machine(), "load": None if load is None else round(load, 1), "seconds": round(seconds, 1),
             "output": done.stdout}
    partial = path.with_suffix(".json.part")
    partial.write_text(json.dumps(entry, indent=1) + "\n")
    partial.replace(path)
    return path


def main(argv: list[str]) -> None:
    runs = [item.split() for item in argv] if argv else [[name] for name in scripts()]
    unknown = sorted({run[0] if run else "" for run in runs} - set(scripts()))
    if unknown:
        raise SystemExit(f"record.py: no benchmark script named {', '.join(map(repr, unknown))}; the scripts are "
                         f"{', '.join(scripts())}")
    for name, *arguments in runs:
        print(f"{name}: recorded in {record(name, tuple(arguments)).relative_to(ROOT)}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
