//! `o2a env`: render, record a demonstration, print the MJCF.

use std::process::ExitCode;

use anyhow::{Context, Result, bail};

use crate::cli::EnvCommand;

pub fn run(cmd: EnvCommand) -> Result<ExitCode> {
    match cmd {
        EnvCommand::Xml { world } => {
            print!("{}", world.spec()?.to_mjcf());
        }
        EnvCommand::Render { world, out, size } => {
            let mut env = o2a_envs::Env::new(world.spec()?)?;
            let cam = env.spec.camera;
            let img = env.render(&cam, size, size)?;
            img.save(&out)
                .with_context(|| format!("writing {}", out.display()))?;
            println!("wrote {}", out.display());
        }
        EnvCommand::Demo {
            world,
            out,
            video,
            extent,
            noise,
            seed,
            size,
        } => {
            if !(0.0..=1.0).contains(&extent) || !noise.is_finite() || noise < 0.0 {
                bail!("--extent must be in 0..=1 and --noise a non-negative number");
            }
            let spec = world.spec()?;
            let len = spec.task.episode_len_steps();
            let cam = spec.camera;
            let mut env = o2a_envs::Env::new(spec)?;
            let style = o2a_envs::demo::DemoStyle {
                extent,
                torque_noise: noise,
                seed,
                ..Default::default()
            };
            let (clip, completion) =
                o2a_envs::record::record_demo(&mut env, style, len, &cam, size)?;
            o2a_envs::record::write_png_frames(&clip, &out)?;
            println!(
                "{} frames in {}; completion {completion:.3}",
                clip.len(),
                out.display()
            );
            if let Some(v) = video {
                // frame skip 5 x timestep 0.01: 20 frames per simulated second
                o2a_data::write_video(&clip, &v, 20)?;
                println!("wrote {}", v.display());
            }
        }
        EnvCommand::Robot {
            task,
            shift,
            out,
            offset,
            steps,
            size,
            xml,
        } => {
            let [x, y] = offset[..] else {
                bail!("--offset takes two numbers, x,y in metres (e.g. 0,0.06)");
            };
            robot(&task, &shift, &out, [x, y], steps, size, xml)?
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn robot(
    task: &str,
    shift: &str,
    out: &std::path::Path,
    offset: [f64; 2],
    steps: usize,
    size: usize,
    xml: bool,
) -> Result<()> {
    use o2a_envs::robot::{self, Performer, RobotEnv, RobotSpec, RobotTask, Shift};
    let names = || RobotTask::ALL.map(|t| t.name()).join(", ");
    let task = RobotTask::named(task)
        .with_context(|| format!("--task {task}: expected one of {}", names()))?;
    let shift = Shift::parse(shift)
        .filter(|s| task.shifts().contains(s))
        .with_context(|| {
            let ok: Vec<&str> = task.shifts().iter().map(|s| s.name()).collect();
            format!("--shift {shift}: {task} runs {}", ok.join(", "))
        })?;
    if steps < 2 {
        bail!("--steps must be at least 2");
    }
    let spec = RobotSpec::new(task).with_shift(shift);
    if xml {
        print!("{}", spec.to_mjcf());
        return Ok(());
    }
    let mut env = RobotEnv::new(spec)?;
    let e = match env.spec.performer {
        Performer::Arm => {
            let (w, err) = robot::scripted_waypoints(task, offset, 16);
            if err > 1e-3 {
                bail!(
                    "--offset {offset:?} puts the motion out of the arm's reach (IK error {err:.3} m)"
                );
            }
            env.execute(&w, steps, Some(size))?
        }
        Performer::Hand => {
            let pts = robot::keypoints(task, offset);
            let mut path = vec![pts[0]];
            path.extend(robot::resample(&pts, 16));
            env.execute_tool_path(&path, steps, Some(size))?
        }
    };
    let clip = o2a_data::Clip {
        frames: e.frames,
        source: format!("o2a env robot --task {task}").into(),
    };
    o2a_envs::record::write_png_frames(&clip, out)?;
    println!(
        "{} frames in {}; completion {:.3}{}",
        clip.len(),
        out.display(),
        e.completion,
        if task == RobotTask::Strike {
            format!(", stack fell: {}", e.fell)
        } else {
            String::new()
        }
    );
    Ok(())
}
