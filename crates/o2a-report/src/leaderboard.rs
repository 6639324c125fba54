//! The reward-quality leaderboard (`kind: leaderboard` runs): the ranking
//! by mean Spearman with its interval, Spearman per shift (table and
//! heatmap), per task, per demonstration kind, the clustering columns, the
//! cost per clip, pointers to the DDPG results of the same network, the
//! full grid per task × shift × demonstration, the long-format CSV of every
//! cell, and the computed answer to the thesis's claim that a generic
//! action network beats frame-wise features under each shift.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use o2a_core::results::MetricRow;
use o2a_experiment::{
    Arch, EntryNet, Experiment, ExtractorSpec, LeaderboardSpec, SimMethod, Tap, WeightsSpec,
    layer_name,
};

use crate::plots::{Heatmap, heatmap};
use crate::{ReportError, Written, write};

/// A finished leaderboard run.
pub(crate) struct LeaderboardRun {
    pub name: String,
    pub dir: PathBuf,
    pub spec: LeaderboardSpec,
    pub rows: Vec<MetricRow>,
}

/// What one network is, for matching a leaderboard row with the DDPG runs
/// that used the same network (architecture, profile, weights, taps).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum NetKey {
    Action {
        arch: String,
        profile: String,
        weights: String,
        taps: String,
    },
    Frame {
        arch: String,
        weights: String,
    },
    Hog,
}

fn weights_key(w: &WeightsSpec) -> String {
    match w {
        WeightsSpec::Random { seed } => format!("random:{seed}"),
        // File names, not paths: the same file is reached through different
        // relative paths from different experiment folders.
        WeightsSpec::File { path } => path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
    }
}

fn action_key(x: &ExtractorSpec, taps: &[Tap]) -> NetKey {
    NetKey::Action {
        arch: x.arch.name().to_string(),
        profile: format!("{:?}", x.profile),
        weights: weights_key(&x.weights),
        taps: layer_name(taps),
    }
}

/// The networks of a simulation run's methods, as the runner builds them
/// (`o2a-runner`'s `sim::encoder`): O2A taps on the run's extractor (or,
/// for I3D taps beside a C3D extractor, the installed I3D), Baseline-R on
/// its architecture with seeded random weights, Baseline-1 its frame CNN.
pub(crate) fn sim_method_keys(exp: &Experiment) -> Vec<(String, NetKey)> {
    let Some(sim) = exp.sim() else {
        return vec![];
    };
    let net_for = |taps: &[Tap]| -> Option<ExtractorSpec> {
        let arch = taps.first()?.arch();
        match &exp.extractor {
            Some(x) if x.arch == arch => Some(x.clone()),
            other if arch == Arch::I3d => Some(ExtractorSpec::kinetics_i3d(other.as_ref())),
            _ => None,
        }
    };
    sim.methods
        .iter()
        .filter_map(|m| {
            let key = match m {
                SimMethod::O2a(t) => action_key(&net_for(t)?, t),
                SimMethod::BaselineR(t) => {
                    let mut x = net_for(t)?;
                    if let WeightsSpec::File { .. } = x.weights {
                        x.weights = WeightsSpec::Random { seed: 0 };
                    }
                    action_key(&x, t)
                }
                SimMethod::Baseline1 => NetKey::Frame {
                    arch: format!("{:?}", sim.frame_cnn.arch),
                    weights: weights_key(&sim.frame_cnn.weights),
                },
                SimMethod::Baseline2 => NetKey::Hog,
                SimMethod::Oracle => return None,
            };
            Some((m.name(), key))
        })
        .collect()
}

/// `(row name, key, is frame-wise, is a pre-trained I3D)` of every row.
fn row_keys(spec: &LeaderboardSpec) -> Vec<(String, NetKey, bool, bool)> {
    let mut out = Vec::new();
    for e in &spec.extractors {
        for (name, taps) in e.rows() {
            let (key, framewise, i3d) = match (&e.net, &taps) {
                (EntryNet::ActionNet(x), Some(t)) => (
                    action_key(x, t),
                    false,
                    x.arch == Arch::I3d && matches!(x.weights, WeightsSpec::File { .. }),
                ),
                (EntryNet::FrameCnn(f), _) => (
                    NetKey::Frame {
                        arch: format!("{:?}", f.arch),
                        weights: weights_key(&f.weights),
                    },
                    true,
                    false,
                ),
                (EntryNet::Hog, _) => (NetKey::Hog, true, false),
                // An ONNX model's kind is not known; it takes part in the
                // ranking, not in the claim.
                (EntryNet::Onnx(o), _) => (
                    NetKey::Frame {
                        arch: "onnx".into(),
                        weights: weights_key(&WeightsSpec::File {
                            path: o.path.clone(),
                        }),
                    },
                    false,
                    false,
                ),
                (EntryNet::ActionNet(_), None) => continue,
            };
            out.push((name, key, framewise, i3d));
        }
    }
    out
}

/// One DDPG result of a network: (run, method, Pearson mean, completion mean).
pub(crate) type Learning = (String, String, NetKey, Option<f64>, Option<f64>);

fn fmt(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| format!("{v:.3}"))
}

pub(crate) fn write_leaderboards(
    out: &Path,
    runs: &[LeaderboardRun],
    learning: &[Learning],
    readme: &mut String,
    written: &mut Written,
) -> Result<(), ReportError> {
    if runs.is_empty() {
        return Ok(());
    }
    readme.push_str("\n## Reward-quality leaderboard\n\n");
    for run in runs {
        let (md, csv, claim) = one(out, run, learning, written)?;
        let p = out.join(format!("{}.md", run.name));
        write(&p, &md)?;
        written.files.push(p);
        let p = out.join(format!("{}.csv", run.name));
        write(&p, &csv)?;
        written.files.push(p);
        readme.push_str(&format!(
            "[{0}]({0}.md) ranks every extractor by one protocol (cells, intervals, clustering, cost; long-format [CSV]({0}.csv)). {claim}\n\n![{0}](figures/{0}_heatmap.png)\n\n",
            run.name
        ));
    }
    Ok(())
}

/// The report, the long-format CSV and the claim sentence of one run.
fn one(
    out: &Path,
    run: &LeaderboardRun,
    learning: &[Learning],
    written: &mut Written,
) -> Result<(String, String, String), ReportError> {
    let l = &run.spec;
    let mut by: BTreeMap<(&str, &str), f64> = BTreeMap::new();
    for r in &run.rows {
        by.insert((r.variant.as_str(), r.metric.as_str()), r.value);
    }
    let get = |row: &str, metric: &str| by.get(&(row, metric)).copied();
    let ci = |row: &str, metric: &str| match (
        get(row, &format!("{metric}_ci95_lo")),
        get(row, &format!("{metric}_ci95_hi")),
    ) {
        (Some(a), Some(b)) => format!(" [{a:.2}, {b:.2}]"),
        _ => String::new(),
    };
    let keys = row_keys(l);
    let mut ranked: Vec<&(String, NetKey, bool, bool)> = keys.iter().collect();
    ranked.sort_by(|a, b| {
        let s = |n: &str| get(n, "score/spearman").unwrap_or(f64::NEG_INFINITY);
        s(&b.0).total_cmp(&s(&a.0)).then(a.0.cmp(&b.0))
    });
    let costs = read_costs(&run.dir.join("costs.csv"))?;
    let shifts: Vec<&str> = l.shifts.iter().map(|s| s.name()).collect();
    let tasks: Vec<&str> = l.tasks.iter().map(|t| t.name()).collect();
    let commit = std::fs::read_to_string(run.dir.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v["git_commit"].as_str().map(str::to_string))
        .unwrap_or_else(|| "unknown".into());

    let mut md = format!(
        "# {} — reward-quality leaderboard\n\n\
         One protocol for any extractor (the thesis's §2.6 asks for one). In every cell (task × shift × demonstration) the scripted \
         demonstrator attempts {} extents of the task ({}) in the learning domain, {} times each with its own torque-noise seed \
         (std {}); every trial is scored by r = −‖x_D − x_R‖₂ (Eq 4.1) against the demonstration and compared with its physics completion \
         (Table 4.1). **Score** = mean Spearman ρ over the cells where it is defined, with a 95% percentile-bootstrap interval ({} resamples \
         of the trials of every cell, the same draws for every extractor). Demonstrations: the simulator's (recorded in the demonstration \
         domain) and the real thesis demonstrations of the task (`thesis-demos`; reach-push has none). Trials are simulated; the real \
         demonstrations are the thesis's own videos; SynthLMD is a generated stand-in for LMD. Scene: {}. Run at commit `{commit}`.\n\n",
        run.name,
        l.extents.len(),
        l.extents
            .iter()
            .map(|e| format!("{:.0}%", 100.0 * e))
            .collect::<Vec<_>>()
            .join(", "),
        l.trials_per_extent,
        l.torque_noise,
        l.bootstrap,
        l.scene.describe(),
    );
    md.push_str("## Ranking\n\n| rank | extractor | score (mean ρ) | Pearson | ranking accuracy | ρ, simulator demo | ρ, real demos |");
    let clusters: Vec<&str> = l.clustering.iter().map(|c| c.name()).collect();
    for c in &clusters {
        md.push_str(&format!(" ARI {c} | cosine intra / inter {c} |"));
    }
    md.push_str(" seconds per clip | DDPG runs of this network (Pearson, completion) |\n|---:|---|---:|---:|---:|---:|---:|");
    md.push_str(&"---:|---:|".repeat(clusters.len()));
    md.push_str("---:|---|\n");
    for (i, (name, key, _, _)) in ranked.iter().enumerate() {
        md.push_str(&format!(
            "| {} | {name} | {}{} | {}{} | {}{} | {}{} | {}{} |",
            i + 1,
            fmt(get(name, "score/spearman")),
            ci(name, "score/spearman"),
            fmt(get(name, "score/pearson")),
            ci(name, "score/pearson"),
            fmt(get(name, "score/ranking_accuracy")),
            ci(name, "score/ranking_accuracy"),
            fmt(get(name, "demo_kind/simulator/spearman")),
            ci(name, "demo_kind/simulator/spearman"),
            fmt(get(name, "demo_kind/real/spearman")),
            ci(name, "demo_kind/real/spearman"),
        ));
        for c in &clusters {
            md.push_str(&format!(
                " {} ± {} | {} / {} |",
                fmt(get(name, &format!("cluster/{c}/ari"))),
                fmt(get(name, &format!("cluster/{c}/ari_std"))),
                fmt(get(name, &format!("cluster/{c}/cosine_intra"))),
                fmt(get(name, &format!("cluster/{c}/cosine_inter"))),
            ));
        }
        let entry = name.split('/').next().unwrap_or(name);
        let cost = costs.get(entry).map_or("—".into(), |c| format!("{c:.3}"));
        let runs: Vec<&Learning> = learning.iter().filter(|l| &l.2 == key).collect();
        let cell = match runs.as_slice() {
            [] => "—".to_string(),
            [_] | [_, _] => runs
                .iter()
                .map(|(run, method, _, p, c)| {
                    format!("[{run}]({run}.md) `{method}` ({}, {})", fmt(*p), fmt(*c))
                })
                .collect::<Vec<_>>()
                .join("; "),
            _ => {
                let mean = |f: fn(&Learning) -> Option<f64>| {
                    let v: Vec<f64> = runs.iter().filter_map(|l| f(l)).collect();
                    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
                };
                format!(
                    "{} runs, mean ({}, {}), e.g. [{}]({}.md)",
                    runs.len(),
                    fmt(mean(|l| l.3)),
                    fmt(mean(|l| l.4)),
                    runs[0].0,
                    runs[0].0
                )
            }
        };
        md.push_str(&format!(" {cost} | {cell} |\n"));
    }
    md.push_str(
        "\nSeconds per clip: wall-clock encoding time of the entry over every landscape clip (trials and demonstrations), \
         one forward pass for all its rows, on the machine that ran it (not part of the reproducible metrics).\n\n",
    );

    // Per shift: table and heatmap.
    md.push_str("## Spearman ρ per shift\n\nMean over the tasks and demonstrations of each shift, [95% interval].\n\n| extractor |");
    for s in &shifts {
        md.push_str(&format!(" {s} |"));
    }
    md.push_str("\n|---|");
    md.push_str(&"---:|".repeat(shifts.len()));
    md.push('\n');
    let mut values = Vec::new();
    for (name, ..) in &ranked {
        md.push_str(&format!("| {name} |"));
        let mut row = Vec::new();
        for s in &shifts {
            let m = format!("shift/{s}/spearman");
            md.push_str(&format!(" {}{} |", fmt(get(name, &m)), ci(name, &m)));
            row.push(get(name, &m));
        }
        md.push('\n');
        values.push(row);
    }
    let names: Vec<String> = ranked.iter().map(|k| k.0.clone()).collect();
    let cols: Vec<String> = shifts.iter().map(|s| s.to_string()).collect();
    let title = format!("{}: Spearman ρ of the reward with completion", run.name);
    written.files.extend(heatmap(
        &out.join("figures").join(format!("{}_heatmap", run.name)),
        &Heatmap {
            title: &title,
            rows: &names,
            cols: &cols,
            values: &values,
        },
    )?);
    md.push_str(&format!(
        "\n![heatmap](figures/{}_heatmap.png) ([SVG](figures/{}_heatmap.svg))\n\n",
        run.name, run.name
    ));

    // Per task.
    md.push_str("## Spearman ρ per task\n\n| extractor |");
    for t in &tasks {
        md.push_str(&format!(" {t} |"));
    }
    md.push_str("\n|---|");
    md.push_str(&"---:|".repeat(tasks.len()));
    md.push('\n');
    for (name, ..) in &ranked {
        md.push_str(&format!("| {name} |"));
        for t in &tasks {
            let m = format!("task/{t}/spearman");
            md.push_str(&format!(" {}{} |", fmt(get(name, &m)), ci(name, &m)));
        }
        md.push('\n');
    }
    md.push('\n');

    // The thesis's claim, computed.
    let (claim_md, claim) = claim(&ranked, &shifts, &get);
    md.push_str(&claim_md);

    // The full grid, and the long-format CSV of every cell.
    let mut csv = String::from("extractor,task,shift,demo,metric,value,ci95_lo,ci95_hi\n");
    md.push_str("## Every cell\n\nSpearman ρ per task × shift × demonstration (Pearson and ranking accuracy with intervals in the CSV).\n\n");
    let mut cells: Vec<(String, String, String)> = Vec::new();
    for r in &run.rows {
        if let Some(rest) = r.metric.strip_prefix("cell/")
            && let Some(key) = rest.strip_suffix("/spearman")
        {
            let parts: Vec<&str> = key.splitn(3, '/').collect();
            if parts.len() == 3 {
                let c = (
                    parts[0].to_string(),
                    parts[1].to_string(),
                    parts[2].to_string(),
                );
                if !cells.contains(&c) {
                    cells.push(c);
                }
            }
        }
    }
    for (name, ..) in &keys {
        for (t, s, d) in &cells {
            for stat in ["spearman", "pearson", "ranking_accuracy"] {
                let m = format!("cell/{t}/{s}/{d}/{stat}");
                if let Some(v) = get(name, &m) {
                    let lo =
                        get(name, &format!("{m}_ci95_lo")).map_or(String::new(), |v| v.to_string());
                    let hi =
                        get(name, &format!("{m}_ci95_hi")).map_or(String::new(), |v| v.to_string());
                    csv.push_str(&format!("{name},{t},{s},{d},{stat},{v},{lo},{hi}\n"));
                }
            }
        }
    }
    for t in &tasks {
        md.push_str(&format!("### {t}\n\n| shift | demonstration |"));
        for (name, ..) in &ranked {
            md.push_str(&format!(" {name} |"));
        }
        md.push_str("\n|---|---|");
        md.push_str(&"---:|".repeat(ranked.len()));
        md.push('\n');
        for (ct, s, d) in cells.iter().filter(|c| c.0 == *t) {
            md.push_str(&format!("| {s} | {d} |"));
            for (name, ..) in &ranked {
                md.push_str(&format!(
                    " {} |",
                    fmt(get(name, &format!("cell/{ct}/{s}/{d}/spearman")))
                ));
            }
            md.push('\n');
        }
        md.push('\n');
    }
    Ok((md, csv, claim))
}

/// The claim "a generic action network beats frame-wise features under each
/// shift", per shift and per demonstration kind (all, the simulator's, the
/// real ones): the best pre-trained I3D row against the best frame-wise row
/// (Baseline-1, Baseline-2) by mean Spearman; *holds* where the I3D row's
/// interval lies above the frame-wise row's, *fails* where below, and is
/// *not separated* where they overlap (a conservative test: the intervals
/// are not of the difference).
fn claim(
    ranked: &[&(String, NetKey, bool, bool)],
    shifts: &[&str],
    get: &dyn Fn(&str, &str) -> Option<f64>,
) -> (String, String) {
    let interval = |row: &str, m: &str| -> Option<(f64, f64, f64)> {
        Some((
            get(row, m)?,
            get(row, &format!("{m}_ci95_lo"))?,
            get(row, &format!("{m}_ci95_hi"))?,
        ))
    };
    let best = |framewise: bool, m: &str| {
        ranked
            .iter()
            .filter(|k| if framewise { k.2 } else { k.3 })
            .filter_map(|k| interval(&k.0, m).map(|v| (k.0.clone(), v)))
            .max_by(|a, b| a.1.0.total_cmp(&b.1.0).then(b.0.cmp(&a.0)))
    };
    let mut md = String::from(
        "## Does a generic action network beat frame-wise features under each shift?\n\n\
         The thesis's claim (§4.3.2–4.3.6), tested per shift and demonstration: the best tap of the Kinetics-400 I3D against the best \
         frame-wise extractor (Baseline-1, Baseline-2) by mean Spearman ρ. *Holds* where the I3D interval lies wholly above, *fails* \
         where wholly below, *not separated* where the 95% intervals overlap.\n\n\
         | shift | demonstrations | best I3D tap | best frame-wise | verdict |\n|---|---|---|---|---|\n",
    );
    let kinds = [
        ("all", "shift/{s}/spearman", "every demonstration"),
        (
            "simulator",
            "shift_demo/{s}/simulator/spearman",
            "the simulator's",
        ),
        (
            "real",
            "shift_demo/{s}/real/spearman",
            "the real thesis demonstrations",
        ),
    ];
    let mut sentences = Vec::new();
    for (kind, pattern, words) in kinds {
        let (mut holds, mut fails, mut open) = (Vec::new(), Vec::new(), Vec::new());
        for s in shifts {
            let m = pattern.replace("{s}", s);
            let (Some((an, a)), Some((fname, f))) = (best(false, &m), best(true, &m)) else {
                continue;
            };
            let verdict = if a.1 > f.2 {
                holds.push(*s);
                "holds"
            } else if a.2 < f.1 {
                fails.push(*s);
                "fails"
            } else {
                open.push(*s);
                "not separated"
            };
            md.push_str(&format!(
                "| {s} | {kind} | {an} {:.3} [{:.2}, {:.2}] | {fname} {:.3} [{:.2}, {:.2}] | {verdict} |\n",
                a.0, a.1, a.2, f.0, f.1, f.2
            ));
        }
        if holds.is_empty() && fails.is_empty() && open.is_empty() {
            continue;
        }
        let list = |v: &[&str]| {
            if v.is_empty() {
                "none".to_string()
            } else {
                v.join(", ")
            }
        };
        sentences.push(format!(
            "with {words}: holds under {}, fails under {}, not separated under {}",
            list(&holds),
            list(&fails),
            list(&open)
        ));
    }
    let sentence = format!(
        "Generic action network (I3D) above frame-wise features — {}.",
        sentences.join("; ")
    );
    md.push_str(&format!("\n{sentence}\n\n"));
    (md, sentence)
}

fn read_costs(path: &Path) -> Result<BTreeMap<String, f64>, ReportError> {
    let text = std::fs::read_to_string(path).map_err(ReportError::io(path))?;
    let mut out = BTreeMap::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let v = f
            .get(3)
            .and_then(|v| v.parse::<f64>().ok())
            .ok_or_else(|| ReportError::Format {
                path: path.to_path_buf(),
                message: format!(
                    "line {}: expected extractor,clips,seconds,seconds_per_clip",
                    i + 1
                ),
            })?;
        out.insert(f[0].to_string(), v);
    }
    Ok(out)
}
