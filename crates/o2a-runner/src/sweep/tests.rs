//! Unit tests of `sweep.rs`: loading, errors located in the sweep file,
//! cells, states and the Slurm script.

use super::slurm::{SlurmOptions, array_spec, script};
use super::*;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn write(dir: &Path, text: &str) -> PathBuf {
    let base = repo().join("experiments/sim_reach_V.yaml");
    let p = dir.join("s.yaml");
    std::fs::write(&p, text.replace("BASE", &base.display().to_string())).unwrap();
    p
}

#[test]
fn the_smoke_sweep_has_four_cells_last_axis_fastest() {
    let s = load(&repo().join("experiments/sweeps/reach_smoke.yaml")).unwrap();
    assert_eq!(s.name, "reach_smoke");
    let labels: Vec<String> = s.cells.iter().map(|c| c.label(&s)).collect();
    assert_eq!(
        labels,
        [
            "sim.shift=I seed=0",
            "sim.shift=I seed=1",
            "sim.shift=V seed=0",
            "sim.shift=V seed=1"
        ]
    );
    assert_eq!(s.cells[3].run_id, "seed1");
    assert_eq!(s.cells[0].experiment, "sim_reach_V");
    assert_eq!(s.cells[1].sets.last().unwrap(), "seed=1");
    assert_eq!(s.throttle, Some(2));
    let root = Path::new("/r");
    assert_eq!(
        s.run_dir(root, &s.cells[2]),
        Path::new("/r/sweeps/reach_smoke/cell_2/sim_reach_V/seed0")
    );
}

#[test]
fn errors_name_the_file_line_and_fix() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "name: a\nbase: BASE\nmatrix:\n  seed: [0]\nthrotle: 2\n",
            vec!["unknown field 'throtle'", "s.yaml:5", "throttle"],
        ),
        (
            "name: a\nbase: BASE\nmatrix:\n  seed: [0]\n  sim.shift: []\n",
            vec!["s.yaml:5", "empty axis"],
        ),
        ("name: a\nbase: BASE\n", vec!["empty or missing `matrix:`"]),
        (
            "name: a\nbase: nowhere.yaml\nmatrix:\n  seed: [0]\n",
            vec!["s.yaml:2", "no such file"],
        ),
        (
            "name: a\nbase: BASE\nmatrix:\n  sim.shift: [I, Q]\n",
            vec!["s.yaml:4", "cell 1 (sim.shift=Q)", "sim.shift"],
        ),
        (
            "name: a\nbase: BASE\nmatrix:\n  sim.nothing: [1]\n",
            vec!["s.yaml:4", "cell 0 (sim.nothing=1)", "nothing"],
        ),
        (
            "name: a b\nbase: BASE\nmatrix:\n  seed: [0]\n",
            vec!["s.yaml:1", "letters, digits"],
        ),
        (
            "name: a\nbase: BASE\nmatrix:\n  seed: [0]\n  sim.episodes: [2, x]\n",
            vec!["s.yaml:5", "cell 1 (seed=0 sim.episodes=x)"],
        ),
        (
            "name: a\nbase: BASE\nmatrix:\n  seed: [0, 0]\n",
            vec!["cells 0 and 1 resolve to the same experiment"],
        ),
    ];
    for (text, wants) in cases {
        let p = write(dir.path(), text);
        let e = load(&p).unwrap_err();
        let msg = format!("{e}");
        let chain = match &e {
            SweepError::Cell { source, .. } => format!("{msg}: {source}"),
            _ => msg,
        };
        for w in wants {
            assert!(chain.contains(w), "{text:?}: {chain:?} lacks {w:?}");
        }
    }
}

#[test]
fn states_follow_the_run_folders_and_the_queue() {
    let s = load(&repo().join("experiments/sweeps/reach_smoke.yaml")).unwrap();
    let root = tempfile::tempdir().unwrap();
    let r = root.path();
    // cell 0 complete, cell 1 started (log only), cell 2 queued, cell 3 nothing
    let d0 = s.run_dir(r, &s.cells[0]);
    std::fs::create_dir_all(&d0).unwrap();
    // a finished run's record, as `o2a run` writes it
    std::fs::copy(
        repo().join("results/sim_reach_V/seed0/run.json"),
        d0.join("run.json"),
    )
    .unwrap();
    let log = s.log(r, &s.cells[1]);
    std::fs::create_dir_all(log.parent().unwrap()).unwrap();
    std::fs::write(&log, "killed\n").unwrap();
    let queued = BTreeMap::from([(2, "PD".to_string())]);
    let got: Vec<CellState> = states(&s, r, &queued).into_iter().map(|x| x.1).collect();
    assert_eq!(
        got,
        [
            CellState::Done,
            CellState::Failed,
            CellState::Pending,
            CellState::NotStarted
        ]
    );
}

#[test]
fn the_batch_script_holds_one_array_task_per_cell() {
    assert_eq!(array_spec(&[0, 1, 2, 3]), "0-3");
    assert_eq!(array_spec(&[1, 3, 4, 7]), "1,3-4,7");
    let s = load(&repo().join("experiments/sweeps/reach_smoke.yaml")).unwrap();
    let cells: Vec<&Cell> = s.cells.iter().filter(|c| c.index != 2).collect();
    let opts = SlurmOptions {
        partition: Some("gpu".into()),
        time: Some("01:00:00".into()),
        cpus_per_task: Some(2),
        mem: None,
        throttle: None,
    };
    let text = script(
        &s,
        &cells,
        Path::new("/opt/o2a"),
        Path::new("/x/s.yaml"),
        Path::new("/shared/results"),
        &opts,
    );
    for want in [
        "#SBATCH --array=0-1,3%2\n",
        "#SBATCH --output=/shared/results/sweeps/reach_smoke/logs/cell_%a.log\n",
        "#SBATCH --partition=gpu\n",
        "#SBATCH --time=01:00:00\n",
        "#SBATCH --cpus-per-task=2\n",
        "exec '/opt/o2a' sweep cell '/x/s.yaml' \"$SLURM_ARRAY_TASK_ID\" --root '/shared/results'\n",
    ] {
        assert!(text.contains(want), "{text}\nlacks {want:?}");
    }
    assert!(!text.contains("--mem"));
}
