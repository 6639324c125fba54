#!/usr/bin/env python3
"""Small pickles for o2a-model's numpy-only pickle reader (src/numpy_pickle.rs),
written as hex into crates/o2a-model/tests/fixtures/. Needs numpy:

    /tmp/flaxenv/bin/python scripts/make_pickle_fixtures.py

The hostile one is built from a class whose __reduce__ names os.system; it is
only pickled here, never loaded.
"""
import os
import pickle

import numpy as np

OUT = os.path.join(os.path.dirname(__file__), "..", "crates", "o2a-model", "tests", "fixtures")


class Hostile:
    def __reduce__(self):
        return (os.system, ("echo this must never run",))


def write(name, data):
    with open(os.path.join(OUT, name), "w") as f:
        h = data.hex()
        f.write("\n".join(h[i : i + 64] for i in range(0, len(h), 64)) + "\n")


write("numpy_nested_p4.hex", pickle.dumps({"a": {"b": np.array([[1.5, -2.0, 3.25]], np.float32)}}, protocol=4))
write("hostile_os_system_p4.hex", pickle.dumps({"a": Hostile()}, protocol=4))
write("numpy_f64_p4.hex", pickle.dumps({"x": np.arange(6, dtype=np.float64).reshape(2, 3)}, protocol=4))
