//! The environment, in the Gymnasium spirit: `reset(seed)`, `step(action)`,
//! `render(...)`, with the task completion measures of Table 4.1 computed
//! from the physics (the oracle reward).

use std::rc::Rc;

use image::RgbImage;
use mujoco_rs::prelude::*;
use mujoco_rs::renderer::MjRenderer;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::EnvError;
use crate::world::{CameraSpec, Task, WorldSpec};

/// Proprioceptive state (plus positions the oracle uses).
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Joint angles (rad).
    pub q: Vec<f64>,
    /// Joint velocities (rad/s).
    pub qdot: Vec<f64>,
    /// Object centre (x, y).
    pub object: [f64; 2],
    /// Manipulator centre (x, y).
    pub tip: [f64; 2],
}

impl Observation {
    /// Flat state vector for learners: q, qdot, object x/y.
    pub fn to_vec(&self) -> Vec<f64> {
        let mut v = self.q.clone();
        v.extend(&self.qdot);
        v.extend(self.object);
        v
    }
}

/// What `step` reports besides the observation.
#[derive(Debug, Clone, PartialEq)]
pub struct Info {
    pub step: usize,
    /// Task completion so far (Table 4.1), from the physics.
    pub completion: f64,
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Table 4.1's measures, from initial/final positions. Reach-push (§4.3.7
/// defines no measure) averages reaching the disc (1 - min/initial distance
/// from the manipulator to the disc) and pushing it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Completion {
    pub task: Task,
    pub goal: [f64; 2],
    pub tip0: [f64; 2],
    pub object0: [f64; 2],
    pub min_tip_object: f64,
}

impl Completion {
    pub fn new(task: Task, goal: [f64; 2], tip0: [f64; 2], object0: [f64; 2]) -> Self {
        Completion {
            task,
            goal,
            tip0,
            object0,
            min_tip_object: dist(tip0, object0),
        }
    }

    pub fn observe(&mut self, tip: [f64; 2], object: [f64; 2]) {
        self.min_tip_object = self.min_tip_object.min(dist(tip, object));
    }

    /// Completion given the current (final) positions.
    pub fn value(&self, tip: [f64; 2], object: [f64; 2]) -> f64 {
        let ratio = |fin: f64, ini: f64| if ini > 0.0 { 1.0 - fin / ini } else { 1.0 };
        let push = ratio(dist(object, self.goal), dist(self.object0, self.goal));
        match self.task {
            Task::Reach => ratio(dist(tip, self.goal), dist(self.tip0, self.goal)),
            Task::Push => push,
            Task::ReachPush => {
                let reach = ratio(self.min_tip_object, dist(self.tip0, self.object0));
                0.5 * reach + 0.5 * push
            }
        }
    }
}

/// A world being simulated.
pub struct Env {
    pub spec: WorldSpec,
    model: Rc<MjModel>,
    data: MjData<Rc<MjModel>>,
    renderer: RendererSlot,
    tip_site: usize,
    object_body: usize,
    nu: usize,
    step_count: usize,
    completion: Completion,
    /// Initial joint-angle noise at reset (rad, uniform ±); 0 = the fixed start.
    pub reset_noise: f64,
}

impl Env {
    pub fn new(spec: WorldSpec) -> Result<Self, EnvError> {
        spec.check()?;
        let xml = spec.to_mjcf();
        let model =
            Rc::new(MjModel::from_xml_string(&xml).map_err(|e| EnvError::Model(format!("{e}")))?);
        let data = MjData::new(model.clone());
        let tip_site = model
            .site("tip")
            .ok_or_else(|| EnvError::Model("no site 'tip'".into()))?
            .id;
        let object_body = model
            .body("object")
            .ok_or_else(|| EnvError::Model("no body 'object'".into()))?
            .id;
        let nu = model.ffi().nu as usize;
        let task = spec.task;
        let goal = spec.goal;
        let mut env = Env {
            spec,
            model,
            data,
            renderer: None,
            tip_site,
            object_body,
            nu,
            step_count: 0,
            completion: Completion::new(task, goal, [0.0; 2], [0.0; 2]),
            reset_noise: 0.0,
        };
        env.reset(0);
        Ok(env)
    }

    pub fn model(&self) -> &MjModel {
        &self.model
    }

    pub fn n_actions(&self) -> usize {
        self.nu
    }

    /// Resets to the start configuration (perturbed by `reset_noise`, seeded).
    pub fn reset(&mut self, seed: u64) -> Observation {
        self.data.reset();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = self.spec.arm.n_joints();
        let noise = self.reset_noise;
        {
            let qpos = self.data.qpos_mut();
            for i in 0..n {
                let e = if noise > 0.0 {
                    rng.random_range(-noise..noise)
                } else {
                    0.0
                };
                qpos[i] = self.spec.arm.init_q[i] + e;
            }
        }
        self.data.forward();
        self.step_count = 0;
        let obs = self.observe();
        self.completion = Completion::new(self.spec.task, self.spec.goal, obs.tip, obs.object);
        obs
    }

    /// Applies joint torques (clipped to the motors' -3..3) for `frame_skip`
    /// physics steps.
    pub fn step(&mut self, action: &[f64]) -> Result<(Observation, Info), EnvError> {
        if action.len() != self.nu {
            return Err(EnvError::ActionLen {
                got: action.len(),
                want: self.nu,
            });
        }
        if let Some((index, &value)) = action.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(EnvError::NonFinite { index, value });
        }
        self.data.ctrl_mut().copy_from_slice(action);
        for _ in 0..self.spec.frame_skip {
            self.data.step();
        }
        // mj_step leaves positions (xpos, site_xpos) at the start of its last
        // step; recompute them for the state we report.
        self.data.forward_kinematics();
        self.step_count += 1;
        let obs = self.observe();
        self.completion.observe(obs.tip, obs.object);
        let info = Info {
            step: self.step_count,
            completion: self.completion.value(obs.tip, obs.object),
        };
        Ok((obs, info))
    }

    pub fn observe(&self) -> Observation {
        let n = self.spec.arm.n_joints();
        let qpos = self.data.qpos();
        let qvel = self.data.qvel();
        let tip = self.data.site_xpos()[self.tip_site];
        let obj = self.data.xpos()[self.object_body];
        Observation {
            q: qpos[..n].to_vec(),
            qdot: qvel[..n].to_vec(),
            object: [obj[0], obj[1]],
            tip: [tip[0], tip[1]],
        }
    }

    /// Motor controls that give the arm joint accelerations `qacc` in the
    /// current state (computed torque: M(q) qacc + bias + joint damping),
    /// divided by the gear and clipped to the motors' -3..3.
    pub fn controls_for_acceleration(&self, qacc: &[f64]) -> Vec<f64> {
        let n = self.spec.arm.n_joints();
        let nv = self.model.ffi().nv as usize;
        let mut m = vec![0.0; nv * nv];
        if self.data.full_m(&mut m).is_err() {
            return vec![0.0; n];
        }
        let bias = self.data.qfrc_bias();
        let qvel = self.data.qvel();
        // Appendix 6.6: joint damping 1 (passive force -damping * qdot).
        let damping = 1.0;
        (0..n)
            .map(|i| {
                let mut tau = bias[i] + damping * qvel[i];
                for j in 0..n {
                    tau += m[i * nv + j] * qacc[j];
                }
                (tau / self.spec.arm.gear).clamp(-3.0, 3.0)
            })
            .collect()
    }

    /// Task completion so far (Table 4.1).
    pub fn completion(&self) -> f64 {
        let o = self.observe();
        self.completion.value(o.tip, o.object)
    }

    /// Sets joint angles (and optionally the object) directly, for tests and
    /// hand-set states; velocities are zeroed.
    pub fn set_state(&mut self, q: &[f64], object: Option<[f64; 2]>) {
        let n = self.spec.arm.n_joints();
        {
            let qpos = self.data.qpos_mut();
            qpos[..n].copy_from_slice(&q[..n]);
            if let Some(o) = object {
                // slide joints hold displacements from the body's start
                let start = if self.spec.task.has_object() {
                    self.spec.object.start
                } else {
                    [20.0, 20.0]
                };
                qpos[n] = o[0] - start[0];
                qpos[n + 1] = o[1] - start[1];
            }
        }
        self.data.qvel_mut().fill(0.0);
        self.data.forward();
    }

    /// Renders the current state from `camera` at `width` x `height`. A
    /// world with a `viewport` is rendered at the viewport's size and resized
    /// (bilinear with a support widened to the scale, as PIL's `BILINEAR`,
    /// which `scipy.misc.imresize` called in the thesis's scripts).
    pub fn render(
        &mut self,
        camera: &CameraSpec,
        width: usize,
        height: usize,
    ) -> Result<RgbImage, EnvError> {
        let (rw, rh) = match self.spec.viewport {
            Some([vw, vh]) if width > 0 && height > 0 => (vw, vh),
            _ => (width, height),
        };
        let img = render_with(
            &mut self.renderer,
            &self.model,
            &mut self.data,
            camera,
            rw,
            rh,
        )?;
        if (rw, rh) == (width, height) {
            return Ok(img);
        }
        Ok(image::imageops::resize(
            &img,
            width as u32,
            height as u32,
            image::imageops::FilterType::Triangle,
        ))
    }

    /// Renders with the world's own camera at the default 112x112.
    pub fn render_default(&mut self) -> Result<RgbImage, EnvError> {
        let cam = self.spec.camera;
        self.render(&cam, 112, 112)
    }
}

/// A renderer kept per size (MjRenderer is not `Send`: one per thread).
pub(crate) type RendererSlot = Option<(MjRenderer, usize, usize)>;

/// Renders `data` of `model` from `camera`, creating the renderer on first
/// use or when the size changes.
pub(crate) fn render_with(
    slot: &mut RendererSlot,
    model: &MjModel,
    data: &mut MjData<Rc<MjModel>>,
    camera: &CameraSpec,
    width: usize,
    height: usize,
) -> Result<RgbImage, EnvError> {
    let rerr = |e: &dyn std::fmt::Display| EnvError::Render(e.to_string());
    let max = crate::world::MAX_RENDER_SIDE;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(EnvError::Render(format!(
            "{width}x{height}: sizes must be 1..={max}"
        )));
    }
    let rebuild = !matches!(slot, Some((_, w, h)) if *w == width && *h == height);
    if rebuild {
        let r = MjRenderer::builder()
            .width(width as u32)
            .height(height as u32)
            .build(model)
            .map_err(|e| rerr(&format!("{e:?} (is EGL/Mesa installed? run `make setup`)")))?;
        *slot = Some((r, width, height));
    }
    let Some((r, _, _)) = slot.as_mut() else {
        return Err(EnvError::Render("renderer unavailable".into()));
    };
    let mut cam = MjvCamera::default();
    cam.lookat = camera.lookat;
    cam.distance = camera.distance;
    cam.azimuth = camera.azimuth_deg;
    cam.elevation = camera.elevation_deg;
    r.set_camera(cam);
    r.sync_data(data).map_err(|e| rerr(&format!("{e:?}")))?;
    r.render().map_err(|e| rerr(&format!("{e:?}")))?;
    let flat = r
        .rgb_flat()
        .ok_or_else(|| EnvError::Render("no RGB buffer".into()))?;
    // mujoco-rs has already flipped OpenGL's bottom-up rows.
    RgbImage::from_raw(width as u32, height as u32, flat.to_vec())
        .ok_or_else(|| EnvError::Render(format!("RGB buffer is not {width}x{height}")))
}
