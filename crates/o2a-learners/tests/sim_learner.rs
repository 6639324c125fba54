//! A learner in the reach world: the oracle reward equals the completion
//! measure, runs are deterministic, and a run resumed from a checkpoint
//! continues exactly as an uninterrupted one.

use o2a_envs::{Env, Task, WorldSpec};
use o2a_learners::ddpg::DdpgConfig;
use o2a_learners::protocol::{Learner, RunSettings, RunState, StateKind};
use o2a_learners::reward::OracleReward;

fn settings(seed: u64) -> RunSettings<'static> {
    RunSettings {
        ddpg: DdpgConfig::builder()
            .hidden([32, 24])
            .batch_size(16)
            .buffer_size(500)
            .build()
            .unwrap(),
        steps: 20,
        dense: None,
        render_size: 32,
        state: StateKind::Proprio,
        seed,
    }
}

fn learner(seed: u64) -> Learner<'static> {
    Learner {
        env: Env::new(WorldSpec::new(Task::Reach)).unwrap(),
        reward: &OracleReward,
        settings: settings(seed),
    }
}

#[test]
fn oracle_reward_is_the_completion_and_runs_resume_exactly() {
    let mut l = learner(4);
    let mut st = l.new_state().unwrap();
    for _ in 0..2 {
        let e = l.episode(&mut st).unwrap().clone();
        assert_eq!(
            e.reward, e.completion,
            "the oracle's reward is Table 4.1's completion"
        );
        assert_eq!(e.path.len(), 21);
    }
    let saved = bincode::serialize(&st).unwrap();
    l.episode(&mut st).unwrap();
    let uninterrupted = st.clone();

    let mut l2 = learner(4);
    let mut resumed: RunState = bincode::deserialize(&saved).unwrap();
    l2.episode(&mut resumed).unwrap();
    assert_eq!(resumed, uninterrupted, "resumed run differs");

    // the completion measure agrees with the environment's own after the last step
    let mut l3 = learner(9);
    let mut st3 = l3.new_state().unwrap();
    let e = l3.episode(&mut st3).unwrap().clone();
    assert!((e.completion - l3.env.completion()).abs() < 1e-12);
    assert_ne!(
        st3.episodes,
        uninterrupted.episodes[..1],
        "another seed explores differently"
    );
}
