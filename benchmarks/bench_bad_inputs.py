"""Count how an installation of railtrack answers the bad inputs of ``tests/bad_inputs.py``.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_bad_inputs.py            # the installation of this python
    OPENBLAS_NUM_THREADS=1 /path/to/other/venv/bin/python benchmarks/bench_bad_inputs.py --skip-device

Each case runs the command line in a subprocess (2 GB address-space limit, 120 s timeout) or the
study function the workflow calls; outcomes: ``clear`` (exit 2 / ModelError with the expected
words, no traceback), ``wrong`` (accepted though bad, refused though good, or a message without
the expected words), ``traceback`` (a Python traceback, a crash, out of memory or a hang), ``lost``
(a file that was there before the command, an earlier result or the input, changed or gone).
Prints one row per category: tried / clear / wrong / traceback / lost.

``--skip-device`` leaves out writing to ``/dev/null``: an installation without the output check
running as root would replace the device node.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
from collections import Counter, defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "tests"))
from bad_inputs import CASES, materialise, snapshot, words_ok  # noqa: E402

LIMIT_BYTES = 2 * 1024**3


def _limit():
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT_BYTES, LIMIT_BYTES))


def run_case(case: str) -> str:
    with tempfile.TemporaryDirectory() as d:
        call, argv, (outcome, words) = materialise(case, Path(d))
        before = snapshot(d)
        if call is not None:
            code = (
                "import sys; sys.path.insert(0, %r); import bad_inputs; "
                "from railtrack.errors import ModelError\n"
                "try:\n    bad_inputs.STUDY_CALLS[%r](%r)\n"
                "except ModelError as e:\n    print('MODELERROR', e); sys.exit(2)\n"
            ) % (str(Path(__file__).parents[1] / "tests"), CASES[case][2], argv[0])
            cmd = [sys.executable, "-c", code]
        else:
            cmd = [sys.executable, "-m", "railtrack.cli", *argv]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=120, preexec_fn=_limit)
        except subprocess.TimeoutExpired:
            return "traceback"
        text = p.stdout + p.stderr
        if {k: v for k, v in snapshot(d).items() if k in before} != before:
            return "lost"
        if "Traceback" in text or p.returncode not in (0, 2):
            return "traceback"
        if outcome in ("ok", "warn"):  # a warning case: runs, and names the key on stderr
            return "clear" if p.returncode == 0 and words_ok(text, words) else "wrong"
        if p.returncode == 0:
            return "wrong"
        return "clear" if words_ok(text, words) else "wrong"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--skip-device", action="store_true")
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args()
    table = defaultdict(Counter)
    for case, (category, *_rest) in CASES.items():
        if args.skip_device and "/dev/null" in CASES[case][2]:
            continue
        result = run_case(case)
        table[category][result] += 1
        if args.verbose:
            print(f"{case:40s} {result}", flush=True)
    print(f"{'category':24s} tried clear wrong traceback lost")
    total = Counter()
    for category, c in table.items():
        total.update(c)
        print(f"{category:24s} {sum(c.values()):5d} {c['clear']:5d} {c['wrong']:5d} {c['traceback']:9d} {c['lost']:4d}")
    print(
        f"{'total':24s} {sum(total.values()):5d} {total['clear']:5d} {total['wrong']:5d} {total['traceback']:9d} "
        f"{total['lost']:4d}"
    )


if __name__ == "__main__":
    main()
