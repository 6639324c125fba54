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
    }
    Ok(ExitCode::SUCCESS)
}
