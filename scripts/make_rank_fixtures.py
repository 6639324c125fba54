#!/usr/bin/env python3
"""Reference values for o2a-analysis's rank statistics, from scipy:
Spearman's rho (scipy.stats.spearmanr, average ranks for ties), the ranks
themselves (scipy.stats.rankdata, method="average") and Kendall's tau-a on
tie-free data (from scipy.stats.kendalltau, whose tau-b equals tau-a there),
whose (tau + 1) / 2 is the pairwise ranking accuracy.

    python3 scripts/make_rank_fixtures.py > crates/o2a-analysis/tests/fixtures/ranks.json

Needs numpy and scipy (pip install numpy scipy)."""
import json

import numpy as np
import scipy
from scipy import stats

rng = np.random.default_rng(20261215)
cases = []
for n, ties in [(8, False), (25, False), (40, True), (12, True)]:
    x = rng.normal(size=n)
    y = 0.6 * x + rng.normal(size=n)
    if ties:
        x = np.round(x, 0)
        y = np.round(y * 2, 0) / 2
    case = {
        "x": x.tolist(),
        "y": y.tolist(),
        "ranks_x": stats.rankdata(x, method="average").tolist(),
        "spearman": float(stats.spearmanr(x, y).statistic),
    }
    if not ties:
        case["kendall_tau"] = float(stats.kendalltau(x, y).statistic)
    cases.append(case)
print(json.dumps({"scipy": scipy.__version__, "numpy": np.__version__, "cases": cases}, indent=1))
