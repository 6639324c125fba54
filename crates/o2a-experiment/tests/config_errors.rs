//! The experiment loader's error messages: each kind of mistake names the
//! file, line and column, the field path, and what to do.

use std::fs;
use std::path::{Path, PathBuf};

use o2a_experiment::{ConfigError, DataSource, Tap, WeightsSpec, load_experiment};

const GOOD: &str = "\
name: t36
kind: analysis
seed: 3
data:
  source: thesis_demos
  classes: [reach, push]
extractor:
  weights: random
  layers: [pool5, pool5+fc6]
analysis:
  metrics: [ari, cosine]
  kmeans:
    n_init: 10
    tol: 1.0e-4
";

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p
}

fn err_of(text: &str) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let p = write(tmp.path(), "sim_reach_V.yaml", text);
    load_experiment(&p, &[]).unwrap_err().to_string()
}

#[test]
fn good_file_resolves_with_defaults() {
    let tmp = tempfile::tempdir().unwrap();
    let p = write(tmp.path(), "t.yaml", GOOD);
    let e = load_experiment(&p, &[]).unwrap();
    assert_eq!(e.name, "t36");
    assert_eq!(e.seed, 3);
    assert_eq!(e.data.source, DataSource::ThesisDemos);
    let x = e.extractor.unwrap();
    assert_eq!(x.weights, WeightsSpec::Random { seed: 0 });
    assert_eq!(x.layers, vec![vec![Tap::Pool5], vec![Tap::Pool5, Tap::Fc6]]);
    assert_eq!((x.frames, x.size, x.num_classes), (16, None, 101));
    assert_eq!(e.analysis.kmeans.max_iter, 300);
    assert_eq!(e.analysis.clustering_seeds, 5);
}

#[test]
fn unknown_key_names_line_column_and_nearest_key() {
    let text = GOOD.replace("    n_init: 10", "    n_inti: 10");
    let msg = err_of(&text);
    assert!(msg.contains("unknown field 'n_inti'"), "{msg}");
    assert!(msg.contains("sim_reach_V.yaml:13:5"), "{msg}");
    assert!(msg.contains("in 'analysis.kmeans'"), "{msg}");
    assert!(msg.contains("did you mean 'n_init'?"), "{msg}");
}

#[test]
fn unknown_top_level_key_lists_the_nearest() {
    let msg = err_of(&format!("{GOOD}sede: 4\n"));
    assert!(msg.contains("unknown field 'sede'"), "{msg}");
    assert!(msg.contains("sim_reach_V.yaml:15:1"), "{msg}");
    assert!(msg.contains("did you mean 'seed'?"), "{msg}");
}

#[test]
fn malformed_yaml_names_the_position() {
    let msg = err_of("name: x\nkind: analysis\ndata: [unclosed\n");
    assert!(msg.starts_with("malformed YAML at "), "{msg}");
    assert!(msg.contains("sim_reach_V.yaml:"), "{msg}");
}

#[test]
fn wrong_type_names_field_and_expectation() {
    let text = GOOD.replace("n_init: 10", "n_init: ten");
    let msg = err_of(&text);
    assert!(
        msg.contains("wrong type for 'analysis.kmeans.n_init'"),
        "{msg}"
    );
    assert!(msg.contains("sim_reach_V.yaml:13:13"), "{msg}");
    assert!(msg.contains("expected usize"), "{msg}");
}

#[test]
fn bad_enum_value_lists_variants() {
    let text = GOOD.replace("source: thesis_demos", "source: ucf");
    let msg = err_of(&text);
    assert!(msg.contains("wrong type for 'data.source'"), "{msg}");
    assert!(msg.contains("thesis_demos"), "{msg}");
}

#[test]
fn out_of_range_value_is_located_after_resolution() {
    let text = GOOD.replace("n_init: 10", "n_init: 0");
    let msg = err_of(&text);
    assert_eq!(
        msg.split(" at ").next().unwrap(),
        "invalid value for 'analysis.kmeans.n_init'"
    );
    assert!(msg.contains("sim_reach_V.yaml:13:5"), "{msg}");
    assert!(
        msg.contains("0 is out of range; expected 1 to 1000"),
        "{msg}"
    );
}

#[test]
fn nan_tolerance_is_refused() {
    let text = GOOD.replace("tol: 1.0e-4", "tol: .nan");
    let msg = err_of(&text);
    assert!(
        msg.contains("'analysis.kmeans.tol'") && msg.contains("finite"),
        "{msg}"
    );
}

#[test]
fn unknown_tap_suggests_nearest() {
    let text = GOOD.replace("pool5+fc6", "pool5+fc_6");
    let msg = err_of(&text);
    assert!(msg.contains("'extractor.layers.1'"), "{msg}");
    assert!(
        msg.contains("unknown tap 'fc_6', did you mean 'fc6'?"),
        "{msg}"
    );
}

#[test]
fn missing_file_names_it() {
    let msg = load_experiment(Path::new("/nonexistent/x.yaml"), &[])
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("cannot read experiment file /nonexistent/x.yaml"),
        "{msg}"
    );
}

#[test]
fn extends_merges_one_level_and_set_overrides() {
    let tmp = tempfile::tempdir().unwrap();
    write(tmp.path(), "base.yaml", GOOD);
    let child = write(
        tmp.path(),
        "child.yaml",
        "extends: base.yaml\nname: child\nanalysis:\n  kmeans:\n    n_init: 3\n",
    );
    let e = load_experiment(&child, &[]).unwrap();
    assert_eq!(e.name, "child");
    assert_eq!(e.analysis.kmeans.n_init, 3);
    assert_eq!(e.analysis.kmeans.tol, 1e-4); // from the base
    assert_eq!(e.seed, 3);

    let e = load_experiment(
        &child,
        &["seed=9".into(), "analysis.kmeans.max_iter=50".into()],
    )
    .unwrap();
    assert_eq!((e.seed, e.analysis.kmeans.max_iter), (9, 50));

    let err = load_experiment(&child, &["analysis.kmeans.max_iter=0".into()]).unwrap_err();
    assert!(
        err.to_string().contains("--set analysis.kmeans.max_iter"),
        "{err}"
    );
    let err = load_experiment(&child, &["analysis.kmeans.n_iter=5".into()]).unwrap_err();
    assert!(matches!(err, ConfigError::Set { .. }), "{err}");
    assert!(err.to_string().contains("n_iter"), "{err}");

    write(tmp.path(), "grand.yaml", "extends: child.yaml\n");
    let err = load_experiment(&tmp.path().join("grand.yaml"), &[]).unwrap_err();
    assert!(matches!(err, ConfigError::NestedExtends { .. }), "{err}");
}

#[test]
fn errors_in_the_base_are_located_in_the_base() {
    let tmp = tempfile::tempdir().unwrap();
    write(
        tmp.path(),
        "base.yaml",
        &GOOD.replace("tol: 1.0e-4", "tol: 2.0"),
    );
    let child = write(tmp.path(), "child.yaml", "extends: base.yaml\nseed: 1\n");
    let msg = load_experiment(&child, &[]).unwrap_err().to_string();
    assert!(msg.contains("base.yaml:14:5"), "{msg}");
}

#[test]
fn input_normalisation_is_checked() {
    let tmp = tempfile::tempdir().unwrap();
    let text = GOOD.replace(
        "  layers: [pool5, pool5+fc6]\n",
        "  layers: [pool5, pool5+fc6]\n  mean: [133.3, 135.5, 134.3]\n  scale: 68.8\n",
    );
    let p = write(tmp.path(), "t.yaml", &text);
    let x = load_experiment(&p, &[]).unwrap().extractor.unwrap();
    assert_eq!((x.mean, x.scale), (Some([133.3, 135.5, 134.3]), Some(68.8)));
    let msg = err_of(&text.replace("scale: 68.8", "scale: 0"));
    assert!(
        msg.contains("extractor.scale") && msg.contains("positive"),
        "{msg}"
    );
    let msg = err_of(&text.replace("[133.3, 135.5, 134.3]", "[133.3, 135.5]"));
    assert!(msg.contains("mean"), "{msg}");
}

#[test]
fn checkpoint_ari_needs_its_folder_and_only_it_uses_one() {
    let msg = err_of(&GOOD.replace("metrics: [ari, cosine]", "metrics: [ari, checkpoint_ari]"));
    assert!(
        msg.contains("analysis.checkpoints") && msg.contains("checkpoints folder"),
        "{msg}"
    );
    let msg = err_of(&GOOD.replace(
        "metrics: [ari, cosine]",
        "metrics: [ari]\n  checkpoints: ck",
    ));
    assert!(
        msg.contains("analysis.checkpoints") && msg.contains("only used by the checkpoint_ari"),
        "{msg}"
    );
    let tmp = tempfile::tempdir().unwrap();
    let p = write(
        tmp.path(),
        "t.yaml",
        &GOOD.replace(
            "metrics: [ari, cosine]",
            "metrics: [checkpoint_ari]\n  checkpoints: ck",
        ),
    );
    let e = load_experiment(&p, &[]).unwrap();
    assert_eq!(e.analysis.checkpoints, Some(tmp.path().join("ck")));
}

#[test]
fn pretrain_network_and_its_settings_are_checked() {
    const PT: &str = "name: pt\nkind: pretrain\ndata:\n  source: generic_actions\nextractor:\n  profile: cpu\n  weights: random\n  num_classes: 20\npretrain:\n  epochs: 1\n";
    let tmp = tempfile::tempdir().unwrap();
    let p = write(
        tmp.path(),
        "pt.yaml",
        &format!("{PT}  network: frame_cnn\n  frame_cnn: {{width_div: 16}}\n"),
    );
    let e = load_experiment(&p, &[]).unwrap();
    assert_eq!(
        e.pretrain().unwrap().network.clone(),
        o2a_experiment::PretrainNetwork::FrameCnn(o2a_experiment::PretrainFrames {
            width_div: 16,
            size: 112,
            frames: 4,
        })
    );
    let msg = err_of(&format!("{PT}  network: resnet\n"));
    assert!(
        msg.contains("pretrain.network") && msg.contains("c3d or frame_cnn"),
        "{msg}"
    );
    let msg = err_of(&format!("{PT}  frame_cnn: {{size: 64}}\n"));
    assert!(
        msg.contains("pretrain.frame_cnn") && msg.contains("only for"),
        "{msg}"
    );
    // The training backend: candle by default, onednn for C3D only.
    assert_eq!(
        e.pretrain().unwrap().backend,
        o2a_experiment::TrainBackend::Candle
    );
    let p = write(tmp.path(), "dnnl.yaml", &format!("{PT}  backend: onednn\n"));
    let e = load_experiment(&p, &[]).unwrap();
    assert_eq!(
        e.pretrain().unwrap().backend,
        o2a_experiment::TrainBackend::Onednn
    );
    let msg = err_of(&format!("{PT}  network: frame_cnn\n  backend: onednn\n"));
    assert!(
        msg.contains("pretrain.backend") && msg.contains("C3D's convolutions only"),
        "{msg}"
    );
    // The label column: `class` by default, any meta.tsv column by name.
    let label_of = |name: &str, text: &str| {
        let p = write(tmp.path(), name, text);
        load_experiment(&p, &[])
            .unwrap()
            .pretrain()
            .unwrap()
            .label
            .clone()
    };
    assert_eq!(
        label_of("pl.yaml", &format!("{PT}  label: shapes\n")),
        "shapes"
    );
    assert_eq!(label_of("pd.yaml", PT), "class");
    let msg = err_of(&format!("{PT}  label: \"two words\"\n"));
    assert!(
        msg.contains("pretrain.label") && msg.contains("meta.tsv column"),
        "{msg}"
    );
    let ucf = PT.replace("generic_actions", "ucf101");
    let msg = err_of(&format!("{ucf}  label: shapes\n"));
    assert!(
        msg.contains("pretrain.label") && msg.contains("UCF101"),
        "{msg}"
    );
}

#[test]
fn paths_resolve_against_the_file_that_writes_them() {
    // A weights path written in a base (experiments/base/sim.yaml) must mean
    // the same file for every experiment extending it, wherever it lives
    // (experiments/, experiments/nightly/).
    let tmp = tempfile::tempdir().unwrap();
    fs::create_dir_all(tmp.path().join("base")).unwrap();
    fs::create_dir_all(tmp.path().join("nightly")).unwrap();
    write(
        &tmp.path().join("base"),
        "b.yaml",
        &GOOD.replace("weights: random", "weights: ../w/c3d.safetensors"),
    );
    let top = write(tmp.path(), "top.yaml", "extends: base/b.yaml\nname: top\n");
    let deep = write(
        &tmp.path().join("nightly"),
        "deep.yaml",
        "extends: ../base/b.yaml\nname: deep\n",
    );
    fs::create_dir_all(tmp.path().join("w")).unwrap();
    let want = write(&tmp.path().join("w"), "c3d.safetensors", "")
        .canonicalize()
        .unwrap();
    for f in [&top, &deep] {
        let e = load_experiment(f, &[]).unwrap();
        let WeightsSpec::File { path } = e.extractor.unwrap().weights else {
            panic!("{f:?}: not a weights file");
        };
        assert_eq!(path.canonicalize().unwrap(), want, "{f:?}: {path:?}");
    }
    // Overridden in the child: relative to the child; from --set: to the main file.
    let over = write(
        &tmp.path().join("nightly"),
        "over.yaml",
        "extends: ../base/b.yaml\nname: over\nextractor:\n  weights: mine.safetensors\n",
    );
    let e = load_experiment(&over, &[]).unwrap();
    assert_eq!(
        e.extractor.unwrap().weights,
        WeightsSpec::File {
            path: tmp.path().join("nightly").join("mine.safetensors")
        }
    );
    let e = load_experiment(&top, &["extractor.weights=x.safetensors".into()]).unwrap();
    assert_eq!(
        e.extractor.unwrap().weights,
        WeightsSpec::File {
            path: tmp.path().join("x.safetensors")
        }
    );
}

const I3D: &str = "\
name: t36_i3d
kind: analysis
data:
  source: thesis_demos
  classes: [reach, push]
extractor:
  arch: i3d
";

#[test]
fn i3d_defaults_and_its_taps() {
    use o2a_experiment::Arch;
    let tmp = tempfile::tempdir().unwrap();
    let p = write(tmp.path(), "t.yaml", I3D);
    let e = load_experiment(&p, &[]).unwrap();
    let x = e.extractor.clone().unwrap();
    assert_eq!(x.arch, Arch::I3d);
    assert_eq!(x.layers, vec![vec![Tap::Mixed5c]]);
    assert_eq!((x.frames, x.num_classes), (16, 400));
    let WeightsSpec::File { path } = &x.weights else {
        panic!("{:?}", x.weights)
    };
    assert!(
        path.ends_with("vendor/weights/i3d_kinetics400.safetensors"),
        "{}",
        path.display()
    );
    assert!(x.describe().contains("Kinetics-400"), "{}", x.describe());
    // The report reads the extractor back from the resolved config.
    let back =
        o2a_experiment::Experiment::from_resolved_yaml(Path::new("config.yaml"), &e.to_yaml());
    assert_eq!(back.unwrap().extractor, Some(x));

    let msg = err_of(&format!("{I3D}  layers: [mixed_5c, pool5]\n"));
    assert!(msg.contains("extractor.layers.1"), "{msg}");
    assert!(
        msg.contains("'pool5' is not a tap of i3d; use mixed_4f, mixed_5c, logits"),
        "{msg}"
    );
    let msg = err_of(&format!("{I3D}  frames: 8\n"));
    assert!(msg.contains("extractor.frames"), "{msg}");
    // C3D keeps its own taps.
    let msg = err_of(&GOOD.replace("[pool5, pool5+fc6]", "[mixed_5c]"));
    assert!(msg.contains("'mixed_5c' is not a tap of c3d"), "{msg}");
}

/// `name: ".."` wrote `<out>/../seed0` (and `--force` deleted it).
#[test]
fn a_name_must_stay_inside_the_results_folder() {
    for bad in ["..", ".", "a/b", "../x", ".hidden"] {
        let msg = err_of(&GOOD.replace("name: t36", &format!("name: '{bad}'")));
        assert!(
            msg.contains("invalid value for 'name'") || msg.contains("'name'"),
            "{bad}: {msg}"
        );
        assert!(msg.contains("results folder"), "{bad}: {msg}");
    }
}

const SIM: &str = "\
name: s
kind: sim
sim:
  task: reach
  shift: V
  methods: [baseline_1, oracle]
";

#[test]
fn baseline1_defaults_to_the_imagenet_efficientnet() {
    use o2a_experiment::FrameArch;
    let tmp = tempfile::tempdir().unwrap();
    let e = load_experiment(&write(tmp.path(), "s.yaml", SIM), &[]).unwrap();
    let fc = e.sim().unwrap().frame_cnn.clone();
    assert_eq!(fc.arch, FrameArch::EfficientnetLite0);
    let WeightsSpec::File { path } = &fc.weights else {
        panic!("{:?}", fc.weights)
    };
    assert!(
        path.ends_with("vendor/weights/efficientnet_lite0.safetensors"),
        "{}",
        path.display()
    );
    // VGG settings on EfficientNet, and random EfficientNet weights, are errors.
    let msg = err_of(&format!("{SIM}  frame_cnn:\n    width_div: 8\n"));
    assert!(
        msg.contains("width_div and size apply to arch: vgg"),
        "{msg}"
    );
    let msg = err_of(&format!("{SIM}  frame_cnn:\n    weights: random\n"));
    assert!(msg.contains("random weights are for arch: vgg"), "{msg}");
    // The stand-in by name.
    let vgg = format!("{SIM}  frame_cnn:\n    arch: vgg\n    weights: random\n");
    let e = load_experiment(&write(tmp.path(), "v.yaml", &vgg), &[]).unwrap();
    assert_eq!(e.sim().unwrap().frame_cnn.arch, FrameArch::Vgg);
}

/// `--set` values are blamed on `--set`, not on the file line they override,
/// and an empty one is an error (it silently kept the file's value).
#[test]
fn set_errors_point_at_the_set() {
    let tmp = tempfile::tempdir().unwrap();
    let p = write(tmp.path(), "t.yaml", GOOD);
    let e = load_experiment(&p, &["analysis.kmeans.tol=-1".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("--set analysis.kmeans.tol"), "{e}");
    assert!(!e.contains("t.yaml:"), "{e}");
    let e = load_experiment(&p, &["analysis.kmeans.n_init=".into()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("empty value for 'analysis.kmeans.n_init'"),
        "{e}"
    );
}

/// I3D methods may sit beside a C3D extractor (the installed Kinetics-400
/// I3D scores them), so one sim file compares the two networks; C3D taps
/// with an I3D extractor stay an error (no default C3D weights).
#[test]
fn i3d_methods_beside_a_c3d_extractor() {
    use o2a_experiment::{Arch, ExtractorSpec, SimMethod};
    let tmp = tempfile::tempdir().unwrap();
    let text = format!(
        "{}extractor:\n  weights: random\n  profile: cpu\n",
        SIM.replace(
            "[baseline_1, oracle]",
            "[o2a_pool5, o2a_mixed_5c, baseline_r_mixed_5c, oracle]"
        )
    );
    let e = load_experiment(&write(tmp.path(), "m.yaml", &text), &[]).unwrap();
    let m = &e.sim().unwrap().methods;
    assert_eq!(m[1], SimMethod::O2a(vec![Tap::Mixed5c]));
    assert_eq!(m[2], SimMethod::BaselineR(vec![Tap::Mixed5c]));
    assert_eq!(
        ExtractorSpec::kinetics_i3d(e.extractor.as_ref()).arch,
        Arch::I3d
    );
    let bad = format!(
        "{}extractor:\n  arch: i3d\n",
        SIM.replace("[baseline_1, oracle]", "[o2a_pool5]")
    );
    assert!(err_of(&bad).contains("does not have"), "{}", err_of(&bad));
}

/// `extractor.frames: 8` passed validation and failed at run time (C3D
/// halves time four times).
#[test]
fn too_few_c3d_frames_fail_validation() {
    let msg = err_of(&GOOD.replace("  weights: random\n", "  weights: random\n  frames: 8\n"));
    assert!(
        msg.contains("extractor.frames") && msg.contains("16"),
        "{msg}"
    );
}

/// A value the files give that fails to deserialise after merging is blamed
/// on the file, not on `--set` (found by config_fuzz: `classes: [&each]`).
#[test]
fn merged_type_errors_name_the_file() {
    let msg = err_of(&GOOD.replace("[reach, push]", "[&each, push]"));
    assert!(msg.contains("sim_reach_V.yaml"), "{msg}");
    assert!(msg.contains("data.classes.0"), "{msg}");
    assert!(!msg.contains("--set"), "{msg}");
}

const BOARD: &str = "\
kind: leaderboard
leaderboard:
  shifts: [I, V]
  quick: {shifts: [I]}
  extractors:
    - {name: hog, hog: {}}
    - name: i3d
      i3d: {layers: [mixed_5c, logits]}
";

#[test]
fn leaderboard_resolves_with_defaults_rows_and_the_quick_profile() {
    use o2a_experiment::task::{Shift, Task};
    use o2a_experiment::{ClusterSet, LeaderboardDemo, LeaderboardProfile};
    let tmp = tempfile::tempdir().unwrap();
    let p = write(tmp.path(), "board.yaml", BOARD);
    let e = load_experiment(&p, &[]).unwrap();
    let l = e.leaderboard().unwrap();
    assert_eq!(e.name, "board");
    assert_eq!(l.tasks, Task::ALL.to_vec());
    assert_eq!(l.shifts, vec![Shift::I, Shift::V]);
    assert_eq!(
        l.demos,
        vec![LeaderboardDemo::Simulator, LeaderboardDemo::Thesis]
    );
    assert_eq!(l.extents.len(), 10);
    assert_eq!(
        l.clustering,
        vec![ClusterSet::ThesisDemos, ClusterSet::SynthLmd]
    );
    let rows: Vec<String> = l
        .extractors
        .iter()
        .flat_map(|x| x.rows())
        .map(|r| r.0)
        .collect();
    assert_eq!(rows, ["hog", "i3d/mixed_5c", "i3d/logits"]);
    let q = load_experiment(&p, &["leaderboard.profile=quick".into()]).unwrap();
    assert_eq!(q.name, "board_quick");
    let ql = q.leaderboard().unwrap().clone();
    assert_eq!(
        (ql.profile, ql.shifts),
        (LeaderboardProfile::Quick, vec![Shift::I])
    );
}

#[test]
fn leaderboard_mistakes_name_the_field_and_the_fix() {
    let two = BOARD.replace("hog: {}}", "hog: {}, i3d: {}}");
    let msg = err_of(&two);
    assert!(
        msg.contains("leaderboard.extractors.0") && msg.contains("exactly one network"),
        "{msg}"
    );
    let msg = err_of(&BOARD.replace("[I, V]", "[I, Vv]"));
    assert!(
        msg.contains("leaderboard.shifts.1")
            && msg.contains("'Vv'")
            && msg.contains("did you mean 'V'"),
        "{msg}"
    );
    let onnx = BOARD.replace(
        "{name: hog, hog: {}}",
        "{name: m, onnx: {path: m.onnx, input: {frames: 16}}}",
    );
    let msg = err_of(&onnx);
    assert!(
        msg.contains("leaderboard.extractors.0.onnx.input.layout") && msg.contains("ncthw"),
        "{msg}"
    );
    let msg = err_of(&BOARD.replace("name: i3d", "name: hog"));
    assert!(msg.contains("'hog' names two extractors"), "{msg}");
    let msg = err_of(&BOARD.replace("  quick: {shifts: [I]}\n", "  profile: quick\n"));
    assert!(msg.contains("leaderboard.quick"), "{msg}");
    let msg = err_of(&BOARD.replace("layers: [mixed_5c, logits]", "layers: [pool5]"));
    assert!(
        msg.contains("leaderboard.extractors.1.i3d.layers.0"),
        "{msg}"
    );
}
