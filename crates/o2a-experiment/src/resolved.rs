//! Stage 2: the resolved, validated experiment.

use crate::*;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// A resolved experiment: what every kind shares, and [`Spec`], the kind
/// with the one section that configures it. It reads and writes
/// `config.yaml` in the layout of [`ExperimentFile`], so the file (and the
/// check that a finished run had the same config) is as it always was.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "ExperimentFile", try_from = "ExperimentFile")]
pub struct Experiment {
    pub name: String,
    pub description: String,
    pub produces: Vec<String>,
    pub seed: u64,
    pub data: DataSpec,
    pub extractor: Option<ExtractorSpec>,
    pub analysis: AnalysisSpec,
    pub spec: Spec,
    /// The file it was loaded from (not part of the experiment's identity).
    pub source_file: PathBuf,
}

/// What an experiment computes, with the section that configures it: a
/// `kind: sim` experiment always has its sim section, and no other kind has
/// one.
#[derive(Debug, Clone, PartialEq)]
pub enum Spec {
    Analysis,
    Pretrain(PretrainSpec),
    Sim(SimSpec),
    /// Uses the `sim:` section, no learning.
    Graded(SimSpec),
    Leaderboard(LeaderboardSpec),
    Sto(StoSpec),
}

impl Spec {
    /// Pairs `kind` with its section; an error where the section is missing
    /// or another kind's is present (the message says which).
    pub fn assemble(
        kind: ExperimentKind,
        pretrain: Option<PretrainSpec>,
        sim: Option<SimSpec>,
        leaderboard: Option<LeaderboardSpec>,
        sto: Option<StoSpec>,
    ) -> Result<Spec, String> {
        use ExperimentKind as K;
        let extra = |present: bool, section: &str| {
            if present {
                Err(format!(
                    "a `kind: {}` experiment has a {section} section",
                    kind.name()
                ))
            } else {
                Ok(())
            }
        };
        let missing = |section: &str| format!("`kind: {}` needs a {section} section", kind.name());
        extra(pretrain.is_some() && kind != K::Pretrain, "pretrain")?;
        extra(sim.is_some() && !matches!(kind, K::Sim | K::Graded), "sim")?;
        extra(
            leaderboard.is_some() && kind != K::Leaderboard,
            "leaderboard",
        )?;
        extra(sto.is_some() && kind != K::Sto, "sto")?;
        Ok(match kind {
            K::Analysis => Spec::Analysis,
            K::Pretrain => Spec::Pretrain(pretrain.ok_or_else(|| missing("pretrain"))?),
            K::Sim => Spec::Sim(sim.ok_or_else(|| missing("sim"))?),
            K::Graded => Spec::Graded(sim.ok_or_else(|| missing("sim"))?),
            K::Leaderboard => Spec::Leaderboard(leaderboard.ok_or_else(|| missing("leaderboard"))?),
            K::Sto => Spec::Sto(sto.ok_or_else(|| missing("sto"))?),
        })
    }

    pub fn kind(&self) -> ExperimentKind {
        match self {
            Spec::Analysis => ExperimentKind::Analysis,
            Spec::Pretrain(_) => ExperimentKind::Pretrain,
            Spec::Sim(_) => ExperimentKind::Sim,
            Spec::Graded(_) => ExperimentKind::Graded,
            Spec::Leaderboard(_) => ExperimentKind::Leaderboard,
            Spec::Sto(_) => ExperimentKind::Sto,
        }
    }
}

impl Experiment {
    pub fn kind(&self) -> ExperimentKind {
        self.spec.kind()
    }

    /// The `sim:` section (`kind: sim` and `kind: graded`).
    pub fn sim(&self) -> Option<&SimSpec> {
        match &self.spec {
            Spec::Sim(s) | Spec::Graded(s) => Some(s),
            _ => None,
        }
    }

    pub fn pretrain(&self) -> Option<&PretrainSpec> {
        match &self.spec {
            Spec::Pretrain(p) => Some(p),
            _ => None,
        }
    }

    pub fn leaderboard(&self) -> Option<&LeaderboardSpec> {
        match &self.spec {
            Spec::Leaderboard(l) => Some(l),
            _ => None,
        }
    }

    pub fn sto(&self) -> Option<&StoSpec> {
        match &self.spec {
            Spec::Sto(s) => Some(s),
            _ => None,
        }
    }
}

/// `config.yaml` as written since the first runs: one optional field per
/// kind's section, `null` where absent (the leaderboard and sto sections,
/// which came later, are left out where absent).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct ExperimentFile {
    name: String,
    description: String,
    produces: Vec<String>,
    kind: ExperimentKind,
    seed: u64,
    data: DataSpec,
    extractor: Option<ExtractorSpec>,
    analysis: AnalysisSpec,
    pretrain: Option<PretrainSpec>,
    sim: Option<SimSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    leaderboard: Option<LeaderboardSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sto: Option<StoSpec>,
}

impl From<Experiment> for ExperimentFile {
    fn from(e: Experiment) -> Self {
        let kind = e.kind();
        let (mut pretrain, mut sim, mut leaderboard, mut sto) = (None, None, None, None);
        match e.spec {
            Spec::Analysis => {}
            Spec::Pretrain(p) => pretrain = Some(p),
            Spec::Sim(s) | Spec::Graded(s) => sim = Some(s),
            Spec::Leaderboard(l) => leaderboard = Some(l),
            Spec::Sto(s) => sto = Some(s),
        }
        ExperimentFile {
            name: e.name,
            description: e.description,
            produces: e.produces,
            kind,
            seed: e.seed,
            data: e.data,
            extractor: e.extractor,
            analysis: e.analysis,
            pretrain,
            sim,
            leaderboard,
            sto,
        }
    }
}

impl TryFrom<ExperimentFile> for Experiment {
    type Error = String;

    fn try_from(f: ExperimentFile) -> Result<Self, String> {
        Ok(Experiment {
            spec: Spec::assemble(f.kind, f.pretrain, f.sim, f.leaderboard, f.sto)?,
            name: f.name,
            description: f.description,
            produces: f.produces,
            seed: f.seed,
            data: f.data,
            extractor: f.extractor,
            analysis: f.analysis,
            source_file: PathBuf::new(),
        })
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DataSpec {
    pub source: DataSource,
    pub path: Option<PathBuf>,
    pub classes: Vec<String>,
    pub vectors: Option<PathBuf>,
    pub labels: Option<PathBuf>,
    pub split: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnalysisSpec {
    pub metrics: Vec<Metric>,
    pub kmeans: KMeansSpec,
    pub clustering_seeds: u32,
    /// Runs written before the field existed used Table 6.3's 0.7.
    #[serde(default = "table_6_3_pca_variance")]
    pub pca_variance: f64,
    pub anova_fractions: Vec<f64>,
    pub supplementary: Option<PathBuf>,
    pub checkpoints: Option<PathBuf>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KMeansSpec {
    /// `None`: the number of classes.
    pub k: Option<usize>,
    pub n_init: usize,
    pub max_iter: usize,
    pub tol: f64,
}

impl Default for AnalysisSpec {
    /// What an experiment file that says nothing gets: ARI only, five
    /// clustering seeds, Table 6.3's PCA variance and Fig 6.2's fractions.
    fn default() -> Self {
        AnalysisSpec {
            metrics: vec![Metric::Ari],
            kmeans: KMeansSpec::default(),
            clustering_seeds: 5,
            pca_variance: table_6_3_pca_variance(),
            anova_fractions: vec![0.2, 0.4, 0.6, 0.8, 1.0],
            supplementary: None,
            checkpoints: None,
        }
    }
}

impl Default for KMeansSpec {
    /// scikit-learn's `KMeans` defaults, which the thesis's analysis used
    /// (k-means++, 10 initialisations, 300 iterations, relative tolerance 1e-4).
    fn default() -> Self {
        KMeansSpec {
            k: None,
            n_init: 10,
            max_iter: 300,
            tol: 1e-4,
        }
    }
}

/// Table 6.3's fraction of variance kept by PCA.
fn table_6_3_pca_variance() -> f64 {
    0.7
}
