#!/usr/bin/env python3
"""Reference values for o2a-analysis's Student-t intervals over a few seeds,
from scipy: stats.t.interval(level, n - 1, loc=mean, scale=stats.sem(v))
(sample std, ddof=1), and the fewest values n >= 2 at which the interval of
the same mean and sample std would exclude the null,
t.ppf((1 + level) / 2, n - 1) * sd / sqrt(n) < |mean - null|.

    python3 scripts/make_t_interval_fixtures.py > crates/o2a-analysis/tests/fixtures/t_interval.json

Needs numpy and scipy (pip install numpy scipy)."""
import json

import numpy as np
import scipy
from scipy import stats


def to_separate(mean, sd, null, level, cap):
    gap = abs(mean - null)
    if gap == 0:
        return None
    for n in range(2, cap + 1):
        if stats.t.ppf((1 + level) / 2, n - 1) * sd / np.sqrt(n) < gap:
            return n
    return None


rng = np.random.default_rng(20261225)
cases = []
# Three seeds, as the committed runs have, then more; the first is a
# §4.3.5 gap of the report (reach V pool5, generic - narrow per seed).
samples = [
    [0.33 + 0.65, -1.33 + 0.15, -1.54 - 0.02],
    rng.normal(0.4, 0.2, 3).tolist(),
    rng.normal(-0.1, 0.5, 4).tolist(),
    rng.normal(1.0, 0.3, 10).tolist(),
    [0.5, 0.7],
]
for v in samples:
    for level in [0.95, 0.9]:
        v = np.asarray(v, dtype=float)
        n = len(v)
        mean = float(v.mean())
        sd = float(v.std(ddof=1))
        lo, hi = stats.t.interval(level, n - 1, loc=mean, scale=stats.sem(v))
        cases.append(
            {
                "values": v.tolist(),
                "level": level,
                "lo": float(lo),
                "hi": float(hi),
                "t": float(stats.t.ppf((1 + level) / 2, n - 1)),
                "mean": mean,
                "sd": sd,
                "to_separate_0": to_separate(mean, sd, 0.0, level, 1000),
                "to_separate_0.5": to_separate(mean, sd, 0.5, level, 1000),
            }
        )
print(json.dumps({"scipy": scipy.__version__, "cases": cases}, indent=1))
