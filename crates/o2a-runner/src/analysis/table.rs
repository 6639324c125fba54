//! The Markdown table of an analysis run: ours beside the thesis's
//! (Tables 3.6-3.9, 6.3; Fig 6.2).

use std::fmt::Write as _;

use super::*;

fn fmt3(v: f64) -> String {
    if v.is_nan() {
        "n/a".into()
    } else {
        format!("{v:.2}")
    }
}

/// The Markdown table: ours beside the thesis's.
pub fn table(exp: &Experiment, v: &Vectors, rows: &[MetricRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# {}\n", exp.name);
    if !exp.description.is_empty() {
        let _ = writeln!(s, "{}\n", exp.description.trim());
    }
    let _ = writeln!(s, "Data: {}.\n", v.data_note);
    if let Some(x) = &exp.extractor {
        let _ = writeln!(s, "Extractor: {}.\n", x.describe());
    }
    if exp.analysis.metrics.contains(&Metric::Ari) {
        let k = exp.analysis.kmeans.k.unwrap_or(v.classes.len());
        let _ = writeln!(
            s,
            "K-means (k={k}, k-means++, {} runs, max {} iterations, relative tolerance {:e}; Lloyd, not Elkan: same fixed point). \
             ARI is mean ± std over {} clustering seeds.\n",
            exp.analysis.kmeans.n_init,
            exp.analysis.kmeans.max_iter,
            exp.analysis.kmeans.tol,
            exp.analysis.clustering_seeds
        );
        let pca = exp.analysis.metrics.contains(&Metric::PcaAri);
        if pca {
            let _ = writeln!(
                s,
                "| Layer | Vector size | ARI (ours) | ARI (thesis, on LMD) | PCA components (≥ {:.0}% variance) | ARI after PCA (ours) | after PCA (thesis Table 6.3) |",
                100.0 * exp.analysis.pca_variance
            );
            let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|");
        } else {
            let _ = writeln!(
                s,
                "| Layer | Vector size | ARI (ours) | ARI (thesis, on LMD) |"
            );
            let _ = writeln!(s, "|---|---:|---:|---:|");
        }
        for (name, m) in &v.layers {
            let variant = variant_name(name, v.random_weights);
            let aris: Vec<f64> = rows
                .iter()
                .filter(|r| r.variant == variant && r.metric == "eval/ari")
                .map(|r| r.value)
                .collect();
            let (mu, sd) = mean_std(&aris);
            let reference = thesis::ari_reference(name, v.random_weights)
                .map(|(t, x)| format!("{x:.2} ({t})"))
                .unwrap_or_else(|| "—".into());
            let mut line = format!(
                "| {variant} | {} | {} ± {} | {reference} |",
                m.ncols(),
                fmt3(mu),
                fmt3(sd)
            );
            if pca {
                let p: Vec<f64> = rows
                    .iter()
                    .filter(|r| r.variant == variant && r.metric == "eval/pca_ari")
                    .map(|r| r.value)
                    .collect();
                let (pm, ps) = mean_std(&p);
                let nc = rows
                    .iter()
                    .find(|r| r.variant == variant && r.metric == "data/pca_components")
                    .map(|r| format!("{}", r.value))
                    .unwrap_or_else(|| "—".into());
                let th = thesis::pca_ari_reference(name, v.random_weights)
                    .map(|x| format!("{x:.2}"))
                    .unwrap_or_else(|| "—".into());
                let _ = write!(line, " {nc} | {} ± {} | {th} |", fmt3(pm), fmt3(ps));
            }
            let _ = writeln!(s, "{line}");
        }
        s.push('\n');
    }
    if exp.analysis.metrics.contains(&Metric::Cosine) {
        for (name, _) in &v.layers {
            let variant = variant_name(name, v.random_weights);
            let reference = thesis::cosine_reference(name, v.random_weights);
            let _ = writeln!(
                s,
                "Class cosine similarity, {variant} (Eq 3.4; thesis Table 3.8 in brackets where the class is in LMD):\n"
            );
            let _ = writeln!(s, "| | {} |", v.classes.join(" | "));
            let _ = writeln!(s, "|---|{}", "---:|".repeat(v.classes.len()));
            for ca in &v.classes {
                let mut line = format!("| {ca} |");
                for cb in &v.classes {
                    let key = format!("eval/cosine/{ca}/{cb}");
                    let val = rows
                        .iter()
                        .find(|r| r.variant == variant && r.metric == key)
                        .map(|r| r.value)
                        .unwrap_or(f64::NAN);
                    let th = match (
                        reference,
                        thesis::lmd_class_index(ca),
                        thesis::lmd_class_index(cb),
                    ) {
                        (Some(m), Some(i), Some(j)) => format!(" ({:.4})", m[i][j]),
                        _ => String::new(),
                    };
                    let cell = if val.is_nan() {
                        "n/a".to_string()
                    } else {
                        format!("{val:.4}")
                    };
                    let _ = write!(line, " {cell}{th} |");
                }
                let _ = writeln!(s, "{line}");
            }
            s.push('\n');
        }
    }
    if exp.analysis.metrics.contains(&Metric::AnovaAri) {
        let fr = &exp.analysis.anova_fractions;
        let _ = writeln!(
            s,
            "ARI with the top features by ANOVA F-value, fitted on the supplementary two-class set (appendix 6.3, Fig 6.2; mean ± std over clustering seeds, number of features in brackets):\n"
        );
        let _ = writeln!(
            s,
            "| Layer | {} |",
            fr.iter()
                .map(|f| format!("top {:.0}%", 100.0 * f))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        let _ = writeln!(s, "|---|{}", "---:|".repeat(fr.len()));
        for (name, _) in &v.layers {
            let variant = variant_name(name, v.random_weights);
            let mut line = format!("| {variant} |");
            for f in fr {
                let pct = format!("{:.0}", 100.0 * f);
                let vals: Vec<f64> = rows
                    .iter()
                    .filter(|r| r.variant == variant && r.metric == format!("eval/anova_ari/{pct}"))
                    .map(|r| r.value)
                    .collect();
                let n = rows
                    .iter()
                    .find(|r| {
                        r.variant == variant && r.metric == format!("data/anova_features/{pct}")
                    })
                    .map(|r| r.value)
                    .unwrap_or(f64::NAN);
                let (mu, sd) = mean_std(&vals);
                let _ = write!(line, " {} ± {} ({n}) |", fmt3(mu), fmt3(sd));
            }
            let _ = writeln!(s, "{line}");
        }
        s.push('\n');
    }
    if exp.analysis.metrics.contains(&Metric::CheckpointAri) {
        let epochs: Vec<u64> = {
            let mut e: Vec<u64> = rows
                .iter()
                .filter(|r| r.metric == "eval/test_accuracy" && r.variant == "checkpoint")
                .map(|r| r.step)
                .collect();
            e.dedup();
            e
        };
        let _ = writeln!(
            s,
            "ARI along pre-training (Table 3.9, Fig 3.13): the extractor of each epoch's checkpoint; mean ± std over clustering seeds.\n"
        );
        let names: Vec<&String> = v.layers.iter().map(|(n, _)| n).collect();
        let _ = writeln!(
            s,
            "| Epoch | Test accuracy (stand-in set) | {} |",
            names
                .iter()
                .map(|n| format!("ARI {n}"))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        let _ = writeln!(s, "|---:|---:|{}", "---:|".repeat(names.len()));
        for ep in &epochs {
            let acc = rows
                .iter()
                .find(|r| r.step == *ep && r.metric == "eval/test_accuracy")
                .map(|r| r.value)
                .unwrap_or(f64::NAN);
            let mut line = format!("| {ep} | {:.2}% |", 100.0 * acc);
            for n in &names {
                let vals: Vec<f64> = rows
                    .iter()
                    .filter(|r| {
                        r.step == *ep
                            && r.metric == "eval/ari"
                            && r.variant == format!("checkpoint/{n}")
                    })
                    .map(|r| r.value)
                    .collect();
                let (mu, sd) = mean_std(&vals);
                let _ = write!(line, " {} ± {} |", fmt3(mu), fmt3(sd));
            }
            let _ = writeln!(s, "{line}");
        }
        let _ = writeln!(
            s,
            "\nThesis Table 3.9 (NN:UCF101 on LMD; training time, UCF101 test accuracy, ARI pool5, ARI fc6): {}.\n",
            thesis::TABLE_3_9
                .iter()
                .map(|(t, a, p, f)| format!("{t} {:.2}% {p:.2} {f:.2}", 100.0 * a))
                .collect::<Vec<_>>()
                .join("; ")
        );
    }
    let n_vec = v
        .layers
        .first()
        .map(|(_, m)| m.len_of(Axis(0)))
        .unwrap_or(0);
    let _ = writeln!(
        s,
        "{n_vec} vectors; experiment seed {}. Generated by `o2a run {}` from results only.",
        exp.seed,
        exp.source_file.display()
    );
    s
}
