//! Recording episodes as clips: frames in memory, written as numbered PNGs
//! (the layout `o2a_data::read_frame_folder` reads back).

use std::path::Path;

use o2a_data::Clip;

use crate::demo::{DemoStyle, run_demo};
use crate::world::CameraSpec;
use crate::{Env, EnvError};

/// Runs a scripted demonstration, rendering every step from `camera` at
/// `size` x `size`. Returns the clip and the final completion.
pub fn record_demo(
    env: &mut Env,
    style: DemoStyle,
    len_steps: usize,
    camera: &CameraSpec,
    size: usize,
) -> Result<(Clip, f64), EnvError> {
    let mut frames = Vec::with_capacity(len_steps + 1);
    let completion = run_demo(env, style, len_steps, |e| {
        frames.push(e.render(camera, size, size)?);
        Ok(())
    })?;
    Ok((
        Clip {
            frames,
            source: format!("sim:{}:{:?}", env.spec.task.name(), style).into(),
        },
        completion,
    ))
}

/// Writes a clip as `000.png`, `001.png`, ... into `dir` (created).
pub fn write_png_frames(clip: &Clip, dir: &Path) -> Result<(), EnvError> {
    std::fs::create_dir_all(dir).map_err(EnvError::io(dir))?;
    for (i, f) in clip.frames.iter().enumerate() {
        let p = dir.join(format!("{i:03}.png"));
        let tmp = dir.join(format!(".{i:03}.png.tmp"));
        f.save_with_format(&tmp, image::ImageFormat::Png)
            .map_err(|e| EnvError::Io {
                path: p.clone(),
                source: std::io::Error::other(e.to_string()),
            })?;
        std::fs::rename(&tmp, &p).map_err(EnvError::io(&p))?;
    }
    Ok(())
}
