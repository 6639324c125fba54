//! The simulated tasks (Table 4.1) and domain shifts (Table 4.3, §4.3.6):
//! named once, here, for the experiment files that choose them, the worlds
//! that build them (`o2a-envs`) and the reports that tabulate them.

use serde::{Deserialize, Serialize};

/// The three simulated tasks (Table 4.1, §4.3.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Task {
    /// Bring the gripper to the blue target zone.
    Reach,
    /// Push the red disc into the blue target zone.
    Push,
    /// Reach the disc, then push it into the target zone.
    ReachPush,
}

impl Task {
    pub const ALL: [Task; 3] = [Task::Reach, Task::Push, Task::ReachPush];

    /// A task by its exact name (experiment files).
    pub fn named(s: &str) -> Option<Task> {
        Task::ALL.into_iter().find(|t| t.name() == s)
    }

    /// A task by name (`reach-push` too, for the command line).
    pub fn parse(s: &str) -> Option<Task> {
        match s {
            "reach" => Some(Task::Reach),
            "push" => Some(Task::Push),
            "reach_push" | "reach-push" => Some(Task::ReachPush),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Task::Reach => "reach",
            Task::Push => "push",
            Task::ReachPush => "reach_push",
        }
    }
    pub fn has_object(self) -> bool {
        !matches!(self, Task::Reach)
    }
    /// Steps per episode (§4.3.2: 60 for reach, 160 for push).
    pub fn episode_len_steps(self) -> usize {
        match self {
            Task::Reach => 60,
            Task::Push | Task::ReachPush => 160,
        }
    }
}

/// The domain shifts of Table 4.3, plus the layout shifts of §4.3.6.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Shift {
    I,
    V,
    Obj,
    ObjV,
    BG,
    M,
    LL,
    LR,
}

impl Shift {
    pub const ALL: [Shift; 8] = [
        Shift::I,
        Shift::V,
        Shift::Obj,
        Shift::ObjV,
        Shift::BG,
        Shift::M,
        Shift::LL,
        Shift::LR,
    ];
    /// A shift by name, any case, `Obj+V` for `ObjV` (the command line;
    /// experiment files spell names exactly, see [`Shift::named`]).
    pub fn parse(s: &str) -> Option<Shift> {
        Shift::ALL
            .into_iter()
            .find(|x| x.name().eq_ignore_ascii_case(s) || (s == "Obj+V" && *x == Shift::ObjV))
    }
    pub fn name(self) -> &'static str {
        match self {
            Shift::I => "I",
            Shift::V => "V",
            Shift::Obj => "Obj",
            Shift::ObjV => "ObjV",
            Shift::BG => "BG",
            Shift::M => "M",
            Shift::LL => "LL",
            Shift::LR => "LR",
        }
    }

    /// A shift by its exact name, or `Obj+V` as the thesis writes it.
    pub fn named(s: &str) -> Option<Shift> {
        Shift::ALL
            .into_iter()
            .find(|x| x.name() == s || (s == "Obj+V" && *x == Shift::ObjV))
    }

    /// The layout shifts of §4.3.6 (the target on the left or the right),
    /// which are not domain shifts of Table 4.3.
    pub fn is_layout(self) -> bool {
        matches!(self, Shift::LL | Shift::LR)
    }
}

impl std::fmt::Display for Task {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::fmt::Display for Shift {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The scene the simulated worlds are built in.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Scene {
    /// The thesis's own scene (`thesis-sim`'s `3link_gripper_push_2d_real_exp1*.xml`
    /// and `pusher3dofreal.py`): joint ranges enforced, the reference start
    /// pose, motors without gear, the camera at distance 3 and frames rendered
    /// at 360x640, then resized, as the real demonstrations were framed.
    #[default]
    Thesis,
    /// This project's first scene, in which every committed simulation result
    /// up to issue 18's rerun was computed: unlimited joints, gear 10, the
    /// camera at distance 6.5 rendering 112x112 directly.
    Wide,
}

impl Scene {
    pub const ALL: [Scene; 2] = [Scene::Thesis, Scene::Wide];

    pub fn name(self) -> &'static str {
        match self {
            Scene::Thesis => "thesis",
            Scene::Wide => "wide",
        }
    }

    pub fn named(s: &str) -> Option<Scene> {
        Scene::ALL.into_iter().find(|x| x.name() == s)
    }

    /// The scene in words, for tables and reports.
    pub fn describe(self) -> &'static str {
        match self {
            Scene::Thesis => {
                "the thesis's own scene (camera at distance 3, frames rendered at 360x640 and resized)"
            }
            Scene::Wide => {
                "this project's first, wide scene (camera at distance 6.5, 112x112 renders), the one of results before issue 18's rerun"
            }
        }
    }

    /// The scene of configs written before scenes existed (serde's default).
    pub fn wide() -> Scene {
        Scene::Wide
    }

    /// Whether a config can leave the scene out (serde's `skip_serializing_if`).
    pub fn is_wide(&self) -> bool {
        *self == Scene::Wide
    }
}

impl std::fmt::Display for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The real-robot tasks of §4.4 (Table 4.1, Fig 4.20), learned by STO on a
/// UR5-like arm seen from above.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotTask {
    /// Push the red disc into the blue target zone with a gripper tool.
    Push,
    /// Hammer the target block.
    Hammer,
    /// Sweep crumpled pieces into the tray with a brush.
    Sweep,
    /// Strike down a stack of cubes with a stick.
    Strike,
}

impl RobotTask {
    pub const ALL: [RobotTask; 4] = [
        RobotTask::Push,
        RobotTask::Hammer,
        RobotTask::Sweep,
        RobotTask::Strike,
    ];

    pub fn named(s: &str) -> Option<RobotTask> {
        RobotTask::ALL.into_iter().find(|t| t.name() == s)
    }

    pub fn name(self) -> &'static str {
        match self {
            RobotTask::Push => "push",
            RobotTask::Hammer => "hammer",
            RobotTask::Sweep => "sweep",
            RobotTask::Strike => "strike",
        }
    }

    /// The shifts §4.4 ran: "All six domain shifts ... for the pushing and
    /// hammering tasks ... only three domain shifts (I, V and M) ... for the
    /// sweeping and striking tasks".
    pub fn shifts(self) -> &'static [Shift] {
        match self {
            // the six of Table 4.3: every shift but the layout ones
            RobotTask::Push | RobotTask::Hammer => &Shift::ALL[..6],
            RobotTask::Sweep | RobotTask::Strike => &[Shift::I, Shift::V, Shift::M],
        }
    }
}

impl std::fmt::Display for RobotTask {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
