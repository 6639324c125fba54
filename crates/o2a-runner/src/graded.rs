//! `kind: graded` — the rewards of clips of graded completion against one
//! demonstration (§4.3.7, Figs 4.18–4.19, shown there for reach-push): the
//! scripted demonstrator attempts `sim.extents` of the task in the learning
//! domain, and every method scores each clip against the demonstration. A
//! good reward rises with completion; the table gives each method's Pearson
//! correlation with the completion over the clips.

use std::path::Path;

use candle_core::Device;
use o2a_analysis::stats::{bootstrap_ci, pearson, ranking_accuracy, spearman};
use o2a_envs::Env;
use o2a_envs::demo::DemoStyle;
use o2a_envs::record::record_demo;
use o2a_experiment::Experiment;
use o2a_experiment::SimSpec;
use o2a_learners::reward::Trial;

use crate::sim::{demonstration, worlds};
use crate::{Progress, RunError, RunOutcome};

pub fn run(
    exp: &Experiment,
    s: &SimSpec,
    dir: &Path,
    progress: &dyn Progress,
) -> Result<RunOutcome, RunError> {
    let (mut rd, opened) = crate::open_run(exp, dir)?;
    let (demo, demo_completion) = demonstration(exp, s)?;
    let task = s.task;
    let (_, learn_world) = worlds(s);
    let steps = s.steps.unwrap_or(task.episode_len_steps());
    progress.start("graded clips", s.extents.len() as u64);
    let mut clips = Vec::new();
    for (i, &extent) in s.extents.iter().enumerate() {
        let mut env = Env::new(learn_world.clone())?;
        let cam = env.spec.camera;
        let style = DemoStyle {
            extent,
            seed: 100 + i as u64,
            ..Default::default()
        };
        let (clip, completion) = record_demo(&mut env, style, steps, &cam, s.render_size)?;
        clips.push((extent, clip, completion));
        progress.inc();
    }
    progress.finish();
    let device = Device::Cpu;
    let mut rows = Vec::new();
    let row = |variant: &str, seed: u64, metric: &str, value: f64| {
        crate::metric_row(exp, variant, seed, metric, value)
    };
    if let Some(c) = demo_completion {
        rows.push(row("demonstration", exp.seed, "completion", c));
    }
    let mut t = format!(
        "# {} — rewards of graded clips against one demonstration ({} under shift {})\n\n\
         Clips: the scripted demonstrator attempting {} of the task in the learning domain (§4.3.7, Figs 4.18–4.19). \
         Rewards are Eq 4.1 (O2A, baselines) or the completion (oracle).\n\n| method |",
        exp.name,
        s.task,
        s.shift,
        s.extents
            .iter()
            .map(|e| format!("{:.0}%", 100.0 * e))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (i, (_, _, c)) in clips.iter().enumerate() {
        t.push_str(&format!(" clip {} (completion {c:.2}) |", i + 1));
        rows.push(row("clips", i as u64, "completion", *c));
    }
    t.push_str(" Pearson r | Spearman ρ | ranking accuracy |\n|---|");
    t.push_str(&"---:|".repeat(clips.len() + 3));
    t.push('\n');
    for m in &s.methods {
        let name = m.name();
        let reward = crate::sim::method_reward(exp, &s.frame_cnn, m, &demo.frames, &device)?;
        let mut rs = Vec::new();
        for (i, (_, clip, c)) in clips.iter().enumerate() {
            let r = reward.score(&Trial {
                frames: &clip.frames,
                completion: *c,
            })?;
            rows.push(row(&name, i as u64, "reward", r));
            rs.push(r);
        }
        let cs: Vec<f64> = clips.iter().map(|(_, _, c)| *c).collect();
        // Each score with a 95% percentile-bootstrap interval over the clips
        // (2000 resamples, seeded by the experiment), as the leaderboard
        // protocol asks: with a handful of clips the intervals are wide.
        let scores: [(&str, fn(&[f64], &[f64]) -> Option<f64>); 3] = [
            ("pearson", pearson),
            ("spearman", spearman),
            ("ranking_accuracy", ranking_accuracy),
        ];
        let mut cells = Vec::new();
        for (metric, f) in scores {
            let v = f(&rs, &cs).unwrap_or(f64::NAN);
            rows.push(row(&name, exp.seed, metric, v));
            let ci = bootstrap_ci(&rs, &cs, f, 2000, 0.95, exp.seed);
            if let Some((lo, hi)) = ci {
                rows.push(row(&name, exp.seed, &format!("{metric}_ci95_lo"), lo));
                rows.push(row(&name, exp.seed, &format!("{metric}_ci95_hi"), hi));
            }
            cells.push(match ci {
                Some((lo, hi)) => format!("{v:.3} [{lo:.2}, {hi:.2}]"),
                None => format!("{v:.3}"),
            });
        }
        t.push_str(&format!(
            "| {name} | {} | {} |\n",
            rs.iter()
                .map(|r| format!("{r:.4}"))
                .collect::<Vec<_>>()
                .join(" | "),
            cells.join(" | ")
        ));
    }
    t.push_str(
        "\nBrackets: 95% percentile-bootstrap intervals over the clips (2000 resamples of the \
         (reward, completion) pairs, seeded by the experiment's seed). Ranking accuracy: the fraction \
         of clip pairs with different completions that the reward orders the same way.\n",
    );
    rd.write_file("table.md", t.as_bytes())?;
    rd.finish(&rows)?;
    Ok(RunOutcome {
        dir: dir.to_path_buf(),
        resumed: opened == o2a_core::results::Opened::Resumed,
        table_md: t,
    })
}
