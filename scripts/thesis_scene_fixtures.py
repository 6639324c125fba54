#!/usr/bin/env python3
"""Fixtures of the thesis scene from the thesis author's own MuJoCo files.

Reads `3link_gripper_push_2d_real_exp1.xml` and `..._m4dof.xml` from
`../shared/reference/thesis-sim/assets/` (the thesis's environments, a
specification the project reads but never copies) and, with MuJoCo's Python
bindings, writes to crates/o2a-envs/tests/fixtures/:

- `thesis_scene.json`: each model's `stat.center` (the camera's lookat before
  `pusher3dofreal.py`'s `viewer_setup` moves it), and the arm's joint angles
  after 50, 100, 150 and 200 environment steps (5 physics steps each) of the
  controls u_i(t) = 3 sin(0.07 t + 1.3 i) from `reset_model`'s start pose
  (1.7, 3.0, 1.5; the 4-joint arm's fourth joint at 0.5, see
  `o2a_envs::world::ArmSpec::thesis_four_joint`);
- `thesis_reach_{I,V,M}.png`: the start state rendered as `viewer_setup`
  places the camera (distance 3, azimuth -90, elevation -90 or V's -48,
  lookat = centre - (1.5, 1.7), or - (1.15, 1.7) for the 4-joint model) in
  `mujoco_env.py`'s 640x360 window, then resized to 112x112 with PIL's
  bilinear filter, as the training scripts' `scipy.misc.imresize` did.
  Shadows and multisampling are off, as in o2a's renders.

The files write one colour as "0.14117647 0.17647059 0.0. 0. 0. 1.", which
MuJoCo 3 refuses; it is read as the first three numbers and alpha 1.

    /tmp/flaxenv/bin/pip install mujoco==3.17.0 pillow numpy
    MUJOCO_GL=egl /tmp/flaxenv/bin/python scripts/thesis_scene_fixtures.py \
        ../shared/reference/thesis-sim/assets crates/o2a-envs/tests/fixtures

Tested with mujoco 3.17.0, pillow 12, numpy 2.4 on llvmpipe.
"""
import json
import os
import sys

import mujoco
import numpy as np
from PIL import Image


def load(path):
    xml = open(path).read().replace(
        "0.14117647 0.17647059 0.0. 0. 0. 1.", "0.14117647 0.17647059 0 1"
    )
    m = mujoco.MjModel.from_xml_string(xml)
    m.vis.quality.shadowsize = 0
    m.vis.quality.offsamples = 0
    m.vis.global_.offwidth = 640
    m.vis.global_.offheight = 640
    return m


def start(m, n_arm):
    d = mujoco.MjData(m)
    d.qpos[:3] = [1.7, 3.0, 1.5]
    if n_arm == 4:
        d.qpos[3] = 0.5
    mujoco.mj_forward(m, d)
    return d


def trajectory(m, n_arm):
    d = start(m, n_arm)
    out = []
    for t in range(200):
        d.ctrl[:] = [3.0 * np.sin(0.07 * t + 1.3 * i) for i in range(m.nu)]
        for _ in range(5):
            mujoco.mj_step(m, d)
        if (t + 1) % 50 == 0:
            out.append([float(v) for v in d.qpos[:n_arm]])
    return out


def render(m, n_arm, dx, elevation, path):
    d = start(m, n_arm)
    r = mujoco.Renderer(m, 360, 640)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = m.stat.center
    cam.lookat[0] -= dx
    cam.lookat[1] -= 1.7
    cam.distance = 3.0
    cam.azimuth = -90.0
    cam.elevation = elevation
    r.update_scene(d, cam)
    img = Image.fromarray(r.render())
    img.resize((112, 112), Image.BILINEAR).save(path)
    r.close()


def main():
    src, dst = sys.argv[1], sys.argv[2]
    three = load(os.path.join(src, "3link_gripper_push_2d_real_exp1.xml"))
    four = load(os.path.join(src, "3link_gripper_push_2d_real_exp1_m4dof.xml"))
    facts = {
        "center_3link": [float(v) for v in three.stat.center],
        "center_m4dof": [float(v) for v in four.stat.center],
        "qpos_3link": trajectory(three, 3),
        "qpos_m4dof": trajectory(four, 4),
    }
    with open(os.path.join(dst, "thesis_scene.json"), "w") as f:
        json.dump(facts, f, indent=1)
    render(three, 3, 1.5, -90.0, os.path.join(dst, "thesis_reach_I.png"))
    render(three, 3, 1.5, -48.0, os.path.join(dst, "thesis_reach_V.png"))
    render(four, 4, 1.15, -90.0, os.path.join(dst, "thesis_reach_M.png"))


if __name__ == "__main__":
    main()
