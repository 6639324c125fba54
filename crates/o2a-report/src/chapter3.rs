//! Chapter 3 in the report: each analysis run's tables, its PCA
//! projections (Figs 3.9-3.12, 6.3-6.5), Fig 3.13 along pre-training and
//! Fig 6.2's ANOVA bars.

use std::path::{Path, PathBuf};

use o2a_core::results::read_metrics_csv;

use crate::{ReportError, Written, pca_files, plots, read_pca, write};

/// Figs 3.11-3.12's classes: reach and push as one class ("reach+push"),
/// the others as they were; `None` unless both are there beside another.
fn merge_reach_push(
    classes: &[String],
    points: &[(usize, [f64; 3])],
) -> Option<(Vec<String>, Vec<(usize, [f64; 3])>)> {
    let reach = classes.iter().position(|c| c == "reach")?;
    let push = classes.iter().position(|c| c == "push")?;
    if classes.len() < 3 {
        return None;
    }
    let mut merged = vec!["reach+push".to_string()];
    let mut map = vec![0; classes.len()];
    for (i, c) in classes.iter().enumerate() {
        if i != reach && i != push {
            map[i] = merged.len();
            merged.push(c.clone());
        }
    }
    Some((merged, points.iter().map(|(c, p)| (map[*c], *p)).collect()))
}

/// Writes Chapter 3's files and README section; returns Fig 6.2's verdicts.
pub(crate) fn write_chapter(
    out: &Path,
    analyses: &[(String, PathBuf, String)],
    readme: &mut String,
    written: &mut Written,
) -> Result<Vec<(String, String)>, ReportError> {
    let mut anova_claims: Vec<(String, String)> = Vec::new();
    // Chapter 3 tables, as the analysis runs wrote them.
    if !analyses.is_empty() {
        readme.push_str("## Chapter 3: action-vector analysis\n\n");
        for (name, dir, md) in analyses {
            let p = out.join(format!("{name}.md"));
            write(&p, md)?;
            written.files.push(p);
            readme.push_str(&format!(
                "- [{name}]({name}.md) (from `{}`)\n",
                dir.display()
            ));
            let mut figs = vec![];
            for csv in pca_files(dir)? {
                let layer = csv
                    .file_stem()
                    .map(|s| s.to_string_lossy().trim_start_matches("pca_").to_string())
                    .unwrap_or_default();
                // Figs 3.9-3.12 are per tap; concatenations get no figure.
                if layer.contains('_') {
                    continue;
                }
                let (classes, points, ratios) = read_pca(&csv)?;
                let pct = |i: usize| 100.0 * ratios.get(i).copied().unwrap_or(0.0);
                let title = format!(
                    "{name}: PCA of {layer} (PC1 {:.0}%, PC2 {:.0}%, PC3 {:.0}%)",
                    pct(0),
                    pct(1),
                    pct(2)
                );
                let label = |i: usize| {
                    format!(
                        "PC{} ({:.1}% of variance)",
                        i + 1,
                        100.0 * ratios.get(i).copied().unwrap_or(0.0)
                    )
                };
                let stem = out.join("figures").join(format!("pca_{name}_{layer}"));
                written.files.extend(plots::scatter(
                    &stem,
                    &plots::Scatter {
                        title: &title,
                        classes: &classes,
                        points: &points,
                        axis_labels: [label(0), label(1), label(2)],
                    },
                )?);
                figs.push(format!("[{layer} 2D](figures/pca_{name}_{layer}_2d.png) / [3D](figures/pca_{name}_{layer}_3d.png)"));
                // Figs 3.11-3.12: the same projection with reach and push
                // merged into one class, where a third class stands apart.
                if let Some((merged, remapped)) = merge_reach_push(&classes, &points) {
                    let stem = out
                        .join("figures")
                        .join(format!("pca_{name}_{layer}_merged"));
                    written.files.extend(plots::scatter(
                        &stem,
                        &plots::Scatter {
                            title: &format!("{title}, reach and push merged"),
                            classes: &merged,
                            points: &remapped,
                            axis_labels: [label(0), label(1), label(2)],
                        },
                    )?);
                    figs.push(format!(
                        "[{layer} merged 2D](figures/pca_{name}_{layer}_merged_2d.png)"
                    ));
                }
            }
            if !figs.is_empty() {
                readme.push_str(&format!(
                    "  - PCA projections (Figs 3.9–3.12, 6.3–6.5): {}\n",
                    figs.join(", ")
                ));
            }
            let rows = read_metrics_csv(&dir.join("metrics.csv"))?;
            // Fig 3.13: ARI along pre-training against the checkpoint's test accuracy.
            let acc: Vec<(u64, f64)> = rows
                .iter()
                .filter(|r| r.variant == "checkpoint" && r.metric == "eval/test_accuracy")
                .map(|r| (r.step, r.value))
                .collect();
            if !acc.is_empty() {
                let mut layers: Vec<String> = vec![];
                for r in rows.iter().filter(|r| r.metric == "eval/ari") {
                    if let Some(l) = r.variant.strip_prefix("checkpoint/")
                        && !layers.iter().any(|x| x == l)
                    {
                        layers.push(l.to_string());
                    }
                }
                let series: Vec<(String, Vec<(f64, f64)>)> = layers
                    .iter()
                    .map(|l| {
                        let pts = acc
                            .iter()
                            .filter_map(|(ep, _)| {
                                let v: Vec<f64> = rows
                                    .iter()
                                    .filter(|r| {
                                        r.step == *ep
                                            && r.metric == "eval/ari"
                                            && r.variant == format!("checkpoint/{l}")
                                    })
                                    .map(|r| r.value)
                                    .collect();
                                (!v.is_empty()).then(|| (*ep as f64, o2a_analysis::mean_std(&v).0))
                            })
                            .collect();
                        (l.clone(), pts)
                    })
                    .collect();
                // x is the epoch: our test accuracy is not monotonic in it
                // (the thesis's rose with training time), so the table gives it.
                let accs: Vec<String> = acc
                    .iter()
                    .map(|(e, a)| format!("{e}: {:.1}%", 100.0 * a))
                    .collect();
                let title = format!("Fig 3.13 ({name}): ARI along pre-training");
                let x_label = format!("epoch (test accuracy {})", accs.join(", "));
                written.files.extend(plots::lines(
                    &out.join("figures").join(format!("fig_3_13_{name}")),
                    &plots::Lines {
                        title: &title,
                        x_label: &x_label,
                        y_label: "ARI (mean over clustering seeds)",
                        series: &series,
                    },
                )?);
                readme.push_str(&format!(
                    "  - Fig 3.13: ![Fig 3.13](figures/fig_3_13_{name}.png)\n"
                ));
            }
            // Fig 6.2: ARI with the top fractions of ANOVA-selected features.
            let mut pcts: Vec<u32> = rows
                .iter()
                .filter_map(|r| {
                    r.metric
                        .strip_prefix("eval/anova_ari/")
                        .and_then(|p| p.parse().ok())
                })
                .collect();
            pcts.sort_unstable();
            pcts.dedup();
            if !pcts.is_empty() {
                let mut layers: Vec<String> = vec![];
                for r in rows
                    .iter()
                    .filter(|r| r.metric.starts_with("eval/anova_ari/"))
                {
                    if !layers.contains(&r.variant) {
                        layers.push(r.variant.clone());
                    }
                }
                let mean_of = |variant: &str, pct: u32| -> Option<(f64, f64)> {
                    let v: Vec<f64> = rows
                        .iter()
                        .filter(|r| {
                            r.variant == variant && r.metric == format!("eval/anova_ari/{pct}")
                        })
                        .map(|r| r.value)
                        .collect();
                    (!v.is_empty()).then(|| o2a_analysis::mean_std(&v))
                };
                let values: Vec<Vec<Option<(f64, f64)>>> = layers
                    .iter()
                    .map(|l| pcts.iter().map(|p| mean_of(l, *p)).collect())
                    .collect();
                let groups: Vec<String> = pcts.iter().map(|p| format!("top {p}%")).collect();
                let title = format!("Fig 6.2 ({name}): ARI with ANOVA-selected features");
                written.files.extend(plots::bars(
                    &out.join("figures").join(format!("fig_6_2_{name}")),
                    &plots::Bars {
                        title: &title,
                        y_label: "ARI",
                        groups: &groups,
                        series: &layers,
                        values: &values,
                    },
                )?);
                readme.push_str(&format!(
                    "  - Fig 6.2: ![Fig 6.2](figures/fig_6_2_{name}.png)\n"
                ));
                let (lo, hi) = (pcts[0], *pcts.last().expect("non-empty"));
                let better = layers
                    .iter()
                    .filter(|l| matches!((mean_of(l, lo), mean_of(l, hi)), (Some(a), Some(b)) if a.0 > b.0))
                    .count();
                anova_claims.push((
                    format!("{name}: the top {lo}% of features by ANOVA F give a higher ARI than all features (Fig 6.2)"),
                    format!(
                        "{} (ours: higher for {better} of {} layers)",
                        if better == layers.len() { "holds" } else { "does not hold" },
                        layers.len()
                    ),
                ));
            }
        }
        readme.push('\n');
    }

    Ok(anova_claims)
}

#[cfg(test)]
mod tests {
    use super::merge_reach_push;

    #[test]
    fn reach_and_push_merge_into_one_class_beside_the_third() {
        let classes: Vec<String> = ["push", "reach_push", "reach"].map(String::from).to_vec();
        let p = |c: usize| (c, [c as f64, 0.0, 0.0]);
        let (merged, points) = merge_reach_push(&classes, &[p(0), p(1), p(2)]).unwrap();
        assert_eq!(merged, ["reach+push", "reach_push"]);
        assert_eq!(
            points.iter().map(|(c, _)| *c).collect::<Vec<_>>(),
            [0, 1, 0]
        );
        // The coordinates stay.
        assert_eq!(points[2].1, [2.0, 0.0, 0.0]);
        // Two classes only: nothing to merge against.
        assert!(merge_reach_push(&classes[..1], &[]).is_none());
        let two: Vec<String> = ["reach", "push"].map(String::from).to_vec();
        assert!(merge_reach_push(&two, &[]).is_none());
    }
}
