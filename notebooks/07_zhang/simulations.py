"""Regenerate simulations.npz: the larger run behind chapter 07's Figures 1-3 and its model-imprecision study.

Run from the repository root:  .venv/bin/python solutions/07_zhang/simulations.py [n_trials]
It builds the reference calibration from the solution notebook (autograder.reference), then runs the
notebook's own simulation cells (the cells with ids "helpers" and "sim-setup", executed as they are,
so the setup has a single source) with n_trials trials per point (default 100, as in the report;
40 beyond 8 planes, where a trial costs about n^2), and writes the per-trial errors. It takes about
five minutes on two cores. Students' copies of this file cannot run it (no reference there); the
notebook reads the committed .npz.
"""
import json
import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent.parent))

from autograder import reference  # noqa: E402


def main(n_trials=100, n_trials_many=40):
    ns = dict(vars(reference.load("07_zhang")))
    cells = {c["id"]: "".join(c["source"]) for c in json.loads((HERE / "07_zhang.ipynb").read_text())["cells"]}
    for cell_id in ("helpers", "sim-setup"):
        exec(compile(cells[cell_id], "07_zhang.ipynb[%s]" % cell_id, "exec"), ns)
    t0 = time.perf_counter()
    out = ns["run_simulations"](n_trials, seed=2024, n_trials_many=n_trials_many)
    np.savez_compressed(HERE / "simulations.npz", n_trials=n_trials, n_trials_many=n_trials_many,
                        **{k: v.astype(np.float32) for k, v in out.items()})
    print("simulations.npz: %d trials per point (%d beyond 8 planes), %.0f s" % (n_trials, n_trials_many, time.perf_counter() - t0))


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:]))
