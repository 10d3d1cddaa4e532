#!/usr/bin/python3
"""h5py opens a store made by the farm (sgf-mc-fake, 1 rank) and reads N_U and campaign_yaml.

usage: h5py_reads_store.py SGF_MC_FAKE
"""
import math
import os
import subprocess
import sys
import tempfile

import h5py

CAMPAIGN = """schema: 1
campaign: {name: fake, seed: 7}
sample: {cov: [0, 0.05, 0.1], realizations: 4, particles: 100}
test: {csa_percent: [0.1, 0.2], max_cycles: 12}
checkpoint: {interval_s: 0}
"""


def main():
    fake = sys.argv[1]
    with tempfile.TemporaryDirectory(prefix="sgf-mc-h5py-") as d:
        with open(os.path.join(d, "fake.yaml"), "w") as f:
            f.write(CAMPAIGN)
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        subprocess.run([fake, "fake.yaml", "--output", "fake.h5"], cwd=d, env=env, check=True,
                       stdout=subprocess.DEVNULL, timeout=300)
        with h5py.File(os.path.join(d, "fake.h5"), "r") as h:
            text = h.attrs["campaign_yaml"]
            text = text.decode() if isinstance(text, bytes) else str(text)
            assert text == CAMPAIGN, repr(text)
            nu = h["tests/nu"][...]
            assert nu.shape == (12, 2), nu.shape
            assert all(math.isfinite(v) for v in nu.flat), nu
            assert h["tests/nu"].attrs["units"] in (b"cycles", "cycles")
            status = h["tasks/status"][...]
            assert list(status) == [1] * 12, status
            q = h["cycles/q_max"]
            assert q.shape == (12, 2, 12)
            assert h["tasks/reason"].dtype.kind == "S"
    print("h5py read the store: N_U", nu.shape, "and campaign_yaml (%d bytes)" % len(text))


if __name__ == "__main__":
    main()
