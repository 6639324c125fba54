//! Prints the scripted and searched demonstrator completion of every task
//! and shift, with the search's time, in a scene (thesis or wide):
//! `cargo run --release -p o2a-envs --example demo_scan -- thesis`.
use o2a_envs::demo::{DemoStyle, Plan, plan_for, run_plan};
use o2a_envs::{Env, Scene, Shift, Task, WorldSpec};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arg = std::env::args().nth(1).unwrap_or_else(|| "thesis".into());
    let scene = Scene::named(&arg).ok_or("scene: thesis or wide")?;
    for task in [Task::Reach, Task::Push, Task::ReachPush] {
        for shift in Shift::ALL {
            let mut env = Env::new(WorldSpec::in_scene(task, scene).with_shift(shift))?;
            let len = task.episode_len_steps();
            let plain = DemoStyle {
                plan_search: false,
                ..Default::default()
            };
            let p0 = Plan::scripted(task, &env.spec.arm);
            let scripted = run_plan(&mut env, plain, &p0, len, |_| Ok(()))?;
            let t = std::time::Instant::now();
            let (plan, searched) = plan_for(&env, &DemoStyle::default(), len)?;
            println!(
                "{:>10} {:>4}: scripted {scripted:.3} planned {searched:.3} ({:.2} s) {plan:?}",
                task.name(),
                shift.name(),
                t.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}
