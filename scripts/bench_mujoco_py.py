#!/usr/bin/env python3
"""The MuJoCo Python peer of `o2a bench env`: same MJCF, same controls, same
frame skip (5), and the same frames: the camera and render size that
`o2a bench env` wrote beside its CSV (`env.render.json`: the thesis scene
renders at its 640x360 viewport), resized to 112x112 with Pillow's bilinear
(triangle) filter as o2a resizes; appends rows to the CSV.

    pip install mujoco==3.17.0 pillow
    o2a env xml --task push --shift I > w.xml
    python3 scripts/bench_mujoco_py.py w.xml results/bench/env.csv [steps] [task] [shift] [render.json]
"""
import os, sys, time
os.environ.setdefault("MUJOCO_GL", "egl")
import numpy as np
import mujoco

import json
from PIL import Image

xml, csv_path = sys.argv[1], sys.argv[2]
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 2000
task = sys.argv[4] if len(sys.argv) > 4 else "push"
shift = sys.argv[5] if len(sys.argv) > 5 else "I"
spec_path = sys.argv[6] if len(sys.argv) > 6 else os.path.splitext(csv_path)[0] + ".render.json"
try:
    spec = json.load(open(spec_path))
except OSError as e:
    sys.exit(f"bench_mujoco_py: cannot read {spec_path} ({e}); run `o2a bench env --out {csv_path}` first, which writes it")
m = mujoco.MjModel.from_xml_string(open(xml).read())
d = mujoco.MjData(m)
cam = mujoco.MjvCamera()
cam.lookat[:] = spec["lookat"]; cam.distance = spec["distance"]
cam.azimuth = spec["azimuth"]; cam.elevation = spec["elevation"]
rw, rh, size = spec["render_width"], spec["render_height"], spec["size"]

def frame(r):
    px = r.render()
    if (rw, rh) == (size, size):
        return px
    return np.asarray(Image.fromarray(px).resize((size, size), Image.BILINEAR))

def act(t):
    return [3.0 * np.sin(0.07 * t + 1.3 * i) for i in range(m.nu)]

def step(t):
    d.ctrl[:] = act(t)
    for _ in range(5):
        mujoco.mj_step(m, d)
    mujoco.mj_kinematics(m, d)

mujoco.mj_resetDataKeyframe(m, d, 0)
t0 = time.perf_counter()
for t in range(steps):
    step(t)
step_us = (time.perf_counter() - t0) * 1e6 / steps
r = mujoco.Renderer(m, rh, rw)
mujoco.mj_resetDataKeyframe(m, d, 0)
r.update_scene(d, cam); frame(r)
t0 = time.perf_counter()
for t in range(steps):
    step(t)
    r.update_scene(d, cam)
    frame(r)
render_us = (time.perf_counter() - t0) * 1e6 / steps
with open(csv_path, "a") as f:
    for case, us in [("step", step_us), ("step+render112", render_us)]:
        f.write(f"mujoco-python-{mujoco.__version__},{task},{shift},{case},{us:.2f},{steps}\n")
        print(f"{case:<16} {us:9.2f} us per environment step (python)")
