# Every target calls scripts/ or the o2a CLI; nothing else lives here.
O2A := target/release/o2a
CARGO ?= cargo

.PHONY: setup test demo table-3.6 table-3.7 table-3.8 table-3.9 fig-3.13 table-6.3 fig-3.9 fig-3.10 fig-3.11 fig-3.12 fig-6.2 table-4.5 fig-4.7 fig-4.18 fig-4.19 fig-4.23 fig-4.24 table-4.7 table-3.6-bf16 pretrain-onednn sim-simdemo sim-simdemo-reach sim-simdemo-push sim-seeds sim-networks thesis real-robot sim-reach sim-push sim-layout sim-pretrained sim-pretraining fig-4.10 fig-4.11 fig-4.12 fig-4.13 fig-4.14 fig-4.15 reports leaderboard leaderboard-quick nightly nightly-baseline test-slurm pretrain data validate list bench clean

setup:
	scripts/setup

## The test suite (CI runs exactly this).
test:
	$(CARGO) test --release --locked --workspace

## The Slurm backend of `o2a sweep` on a real one-node cluster (root; CI runs it).
test-slurm: $(O2A)
	scripts/test_slurm.sh

$(O2A): $(shell find crates -name '*.rs' -o -name Cargo.toml) Cargo.lock
	$(CARGO) build --release --locked -p o2a

## The main job on the embedded default: record a one-shot push demonstration
## in the simulator, turn the real thesis demonstrations into Baseline-R
## action vectors and cluster them (Tables 3.6/3.8), and learn reaching from
## one demonstration under a viewpoint shift (a reduced protocol: 2 runs).
demo: $(O2A)
	$(O2A) env demo --task push --shift I --out results/demo/push_I_frames
	$(O2A) run experiments/baseline_r_thesis_demos.yaml --out results/demo
	$(O2A) run experiments/sim_reach_V.yaml --set sim.runs=2 --out results/demo

## Chapter 3 on SynthLMD (stand-in) and on the real demonstrations: ARI per
## tap (Table 3.6) and concatenation (3.7), cosine similarity (3.8), ARI after
## PCA (6.3) and the PCA figures (3.9-3.12, 6.3-6.5), written to reports/:
## with the committed pre-trained CPU-profile weights (weights/, from
## `make pretrain`) and, for the Baseline-R rows, seeded random weights.
table-3.6: $(O2A)
	$(O2A) run experiments/table_3_6_synth_lmd_baseline_r.yaml
	$(O2A) run experiments/baseline_r_thesis_demos.yaml
	$(O2A) run experiments/table_3_6_synth_lmd_pretrained.yaml
	$(O2A) run experiments/table_3_6_thesis_demos_pretrained.yaml
	$(O2A) run experiments/table_3_6_synth_lmd_cpu_random.yaml
	$(O2A) run experiments/table_3_6_synth_lmd_narrow.yaml
	$(O2A) run experiments/table_3_6_synth_lmd_layers.yaml
	$(O2A) run experiments/table_3_6_thesis_demos_layers.yaml
	$(O2A) run experiments/table_3_6_thesis_demos_i3d.yaml
	$(O2A) run experiments/table_3_6_thesis_demos_i3d_random.yaml
	$(O2A) report --results results --out reports
table-3.7 table-3.8 table-6.3 fig-3.9 fig-3.10 fig-3.11 fig-3.12: table-3.6
## Table 3.6's bf16 rows (issue 16: the effect of bf16 on the ARI), where
## oneDNN has bf16 kernels (AVX-512 and up; `o2a model backends` says);
## elsewhere they are skipped, saying why, and the committed runs stand.
table-3.6-bf16: $(O2A)
	@if $(O2A) model backends --require bf16 >/dev/null; then \
	  $(O2A) run experiments/table_3_6_synth_lmd_pretrained_bf16.yaml && \
	  $(O2A) run experiments/table_3_6_thesis_demos_i3d_bf16.yaml && \
	  $(O2A) report --results results --out reports; \
	else echo "table-3.6-bf16: skipped: this CPU has no oneDNN bf16 kernels"; fi

## Table 3.9 / Fig 3.13: ARI along the pre-training checkpoints (needs the
## checkpoints of `make pretrain`, which are not committed; pre-trains first
## when they are missing).
table-3.9: $(O2A)
	test -f results/pretrain_cpu_generic/seed0/checkpoints/epoch_001_metrics.csv || $(MAKE) pretrain
	$(O2A) run experiments/table_3_9_synth_lmd.yaml
	$(O2A) report --results results --out reports
fig-3.13: table-3.9

## Fig 6.2: ANOVA F-value feature selection (supplementary set generated on first use).
fig-6.2: $(O2A)
	$(O2A) run experiments/fig_6_2_anova_synth_lmd.yaml
	$(O2A) report --results results --out reports

## Chapter 4 (§4.3): every task x domain shift at the full protocol in the
## thesis scene from the real demonstrations (10 runs x 20 episodes x 6
## methods each; measured times in reports/README.md's run list), then Table
## 4.5 and Fig 4.7 in reports/.
## THREADS=N runs N units (a method's run) of each sim and STO run at once
## (default: the files' own, sim.threads 2 and sto.threads 1). The units are
## independent, so no result depends on it, and the committed runs stay
## finished runs of the same configuration: `make thesis THREADS=16`.
## SEEDS="0 1 2" runs each canonical simulation file (and each _simdemo one)
## under every seed listed, into results/<experiment>/seed<N>/; Table 4.5,
## Fig 4.7 and the verdicts then take each method's mean ± std over the
## seeds (o2a-report's seeds.rs). Default: the seed each file names.
SEED_ARGS := $(if $(SEEDS),$(foreach s,$(SEEDS),"--seed $(s)"),"")
SIM_SET := $(if $(THREADS),--set sim.threads=$(THREADS))
STO_SET := $(if $(THREADS),--set sto.threads=$(THREADS))
SIM_REACH := $(foreach s,I V Obj ObjV BG M,experiments/sim_reach_$(s).yaml)
SIM_PUSH := $(foreach s,I V Obj ObjV BG M,experiments/sim_push_$(s).yaml)
SIM_LAYOUT := $(foreach t,reach push,$(foreach s,LL LR,experiments/sim_$(t)_$(s).yaml))
sim-reach: $(O2A)
	for s in $(SEED_ARGS); do for f in $(SIM_REACH); do $(O2A) run $$f $$s $(SIM_SET) || exit 1; done; done
sim-push: $(O2A)
	for s in $(SEED_ARGS); do for f in $(SIM_PUSH); do $(O2A) run $$f $$s $(SIM_SET) || exit 1; done; done
sim-layout: $(O2A)
	for s in $(SEED_ARGS); do for f in $(SIM_LAYOUT); do $(O2A) run $$f $$s $(SIM_SET) || exit 1; done; done
## The extra seeds (README, "Several seeds"): reach and push under each
## shift and each layout beside the files' seed 0, so their Table 4.5 cells,
## Fig 4.7 bars and verdicts (the layout one included) are over three seeds;
## both tasks learned from the simulator's demonstration, whose reach
## verdicts are the nearest to the thesis's; reach under V with the other
## networks; the two pre-training sets of §4.3.5 (generic > narrow); and
## the STO runs of §4.4, whose Fig 4.24 and verdict are then over three seeds.
sim-seeds: $(O2A)
	$(MAKE) sim-reach SEEDS="1 2"
	$(MAKE) sim-push SEEDS="1 2"
	$(MAKE) sim-layout SEEDS="1 2"
	$(MAKE) sim-simdemo SEEDS="1 2"
	$(MAKE) sim-networks SEEDS="1 2"
	$(MAKE) sim-pretraining SEEDS="1 2"
	$(MAKE) real-robot SEEDS="1 2"
## The same tasks, shifts and layouts learned from the simulator's scripted
## demonstration instead of the real one (the reports judge each claim on
## both); sim-simdemo-reach and sim-simdemo-push run one task's eight files.
SIM_SIMDEMO_REACH := $(foreach s,I V Obj ObjV BG M LL LR,experiments/sim_reach_$(s)_simdemo.yaml)
SIM_SIMDEMO_PUSH := $(foreach s,I V Obj ObjV BG M LL LR,experiments/sim_push_$(s)_simdemo.yaml)
sim-simdemo-reach: $(O2A)
	for s in $(SEED_ARGS); do for f in $(SIM_SIMDEMO_REACH); do $(O2A) run $$f $$s $(SIM_SET) || exit 1; done; done
sim-simdemo-push: $(O2A)
	for s in $(SEED_ARGS); do for f in $(SIM_SIMDEMO_PUSH); do $(O2A) run $$f $$s $(SIM_SET) || exit 1; done; done
sim-simdemo: sim-simdemo-reach sim-simdemo-push
## Reach under V with other networks in the rewards: the Kinetics-400 I3D
## beside its random twin, this project's pre-trained C3D, and Baseline-1 on
## the ImageNet network and on the VGG16/8 stand-in (reduced protocol).
SIM_NETWORKS := $(foreach n,i3d pretrained baseline1 baseline1_vgg,experiments/sim_reach_V_$(n).yaml)
sim-networks: $(O2A)
	for s in $(SEED_ARGS); do for f in $(SIM_NETWORKS); do $(O2A) run $$f $$s $(SIM_SET) || exit 1; done; done
## §4.3.5, Figs 4.10-4.15: O2A on the CPU-profile C3D pre-trained on the
## narrow manipulation set (NN:MIME stand-in) and on the generic action set
## (NN:UCF101 stand-in), per task and shift, beside the canonical runs'
## Baseline-R and I3D; then reports/pretraining_sets.md and the figures.
SIM_PRETRAINING := $(foreach t,reach push,$(foreach s,I V Obj ObjV BG M,$(foreach n,narrow generic,experiments/sim_$(t)_$(s)_$(n).yaml)))
sim-pretraining: $(O2A)
	for s in $(SEED_ARGS); do for f in $(SIM_PRETRAINING); do $(O2A) run $$f $$s $(SIM_SET) || exit 1; done; done
	$(O2A) report --results results --out reports
fig-4.10 fig-4.11 fig-4.12 fig-4.13 fig-4.14 fig-4.15: sim-pretraining
## Reach under V with the pre-trained (generic) extractor in the O2A rewards.
sim-pretrained: $(O2A)
	$(O2A) run experiments/sim_reach_V_pretrained.yaml
	$(O2A) report --results results --out reports
table-4.5: sim-reach sim-push reports
fig-4.7: table-4.5

## Figs 4.18-4.19: rewards of reach-push clips of graded completion.
fig-4.18: $(O2A)
	$(O2A) run experiments/graded_reach_push.yaml
	$(O2A) report --results results --out reports
fig-4.19: fig-4.18

## §4.4 in simulation: push, hammer, sweep and strike learned by STO on the
## UR5-like arm from the real demonstrations (thesis-real-robot-demos/),
## under the thesis's shifts (6 for push and hammer, I/V/M for sweep and
## strike), then Figs 4.23-4.24 in reports/real_robot.md.
REAL_ROBOT := $(foreach s,I V Obj ObjV BG M,experiments/real_push_$(s).yaml experiments/real_hammer_$(s).yaml) \
	$(foreach t,sweep strike,$(foreach s,I V M,experiments/real_$(t)_$(s).yaml))
real-robot: $(O2A)
	for s in $(SEED_ARGS); do for f in $(REAL_ROBOT); do $(O2A) run $$f $$s $(STO_SET) || exit 1; done; done
	$(O2A) report --results results --out reports
fig-4.23 fig-4.24: real-robot

## Table 4.7: pre-training on the MIME stand-in (the narrow manipulation set).
table-4.7: $(O2A)
	$(O2A) run experiments/pretrain_cpu_narrow.yaml
	$(O2A) report --results results --out reports
## Both pre-trainings again on oneDNN's training primitives (issue 16: time
## and accuracy beside candle's; their weights are not installed).
pretrain-onednn: $(O2A)
	$(O2A) run experiments/pretrain_cpu_generic_onednn.yaml
	$(O2A) run experiments/pretrain_cpu_narrow_onednn.yaml
## Every table and figure of the thesis: the runs of the targets above in
## order (finished runs are kept), then reports/, and the time it took.
thesis: $(O2A)
	@start=$$(date +%s); \
	$(MAKE) table-3.6 table-3.6-bf16 table-3.9 fig-6.2 table-4.7 pretrain-onednn sim-reach sim-seeds sim-push sim-layout sim-simdemo sim-networks sim-pretraining fig-4.18 real-robot reports && \
	echo "make thesis: $$(( ($$(date +%s) - start) / 60 )) min on $$(nproc) cores"
## Every table and figure in reports/, regenerated from results/ only.
reports: $(O2A)
	$(O2A) report --results results --out reports

## The reward-quality leaderboard (experiments/leaderboard.yaml): every
## extractor over 3 tasks x 8 shifts x the simulator's and the real thesis
## demonstrations, then reports/leaderboard.md; `leaderboard-quick` is the
## nightly's grid.
leaderboard: $(O2A)
	$(O2A) leaderboard experiments/leaderboard.yaml
	$(O2A) report --results results --out reports
leaderboard-quick: $(O2A)
	$(O2A) leaderboard experiments/leaderboard.yaml --quick
	$(O2A) report --results results --out reports

## The fast regression suite (experiments/nightly/, under 30 min on 2 cores)
## against results/baselines/nightly.json; exits non-zero on a regression.
nightly: $(O2A)
	$(O2A) nightly
## Write a new baseline on purpose (never implicit).
nightly-baseline: $(O2A)
	$(O2A) nightly --update-baseline

## Pre-train the CPU-profile extractor on the generic action set (He init,
## input normalisation, 8 epochs: under 30 min on an idle 2-core machine) and
## install its weights, config and checksum under weights/; then the
## NN:MIME stand-in on the narrow manipulation set (about 4 min); then
## Baseline-1's frame CNN on the generic set's frames (actor shapes, about 20 min).
pretrain: $(O2A)
	$(O2A) pretrain experiments/pretrain_cpu_generic.yaml --install weights/c3d_cpu_generic20.safetensors
	$(O2A) pretrain experiments/pretrain_cpu_narrow.yaml --install weights/c3d_cpu_narrow8.safetensors
	$(O2A) pretrain experiments/pretrain_frame_cnn_shapes.yaml --install weights/vgg_cpu_shapes.safetensors

## Stand-in datasets.
data: $(O2A)
	$(O2A) data generate synth-lmd

validate: $(O2A)
	$(O2A) validate experiments/*.yaml

list: $(O2A)
	$(O2A) list

## Benchmarks with their peers measured in the same run (peers need
## `pip install onnx onnxruntime safetensors mujoco==3.17.0`). BENCH names
## the folder: one per machine kind (results/bench is the AVX2 EPYC's).
BENCH ?= results/bench
bench: $(O2A)
	$(O2A) bench peak --out $(BENCH)/peak.csv
	$(O2A) bench c3d --profile paper --repeats 5 --out $(BENCH)/c3d.csv
	python3 scripts/bench_onnx.py target/bench-c3d $(BENCH)/c3d.csv 5
	$(O2A) bench i3d --repeats 5 --out $(BENCH)/i3d.csv
	python3 scripts/bench_onnx_i3d.py target/bench-i3d $(BENCH)/i3d.csv 5
	$(O2A) bench train --repeats 5 --out $(BENCH)/train.csv
	$(O2A) bench env --task push --shift I --out $(BENCH)/env.csv
	$(O2A) env xml --task push --shift I > target/bench-env.xml
	python3 scripts/bench_mujoco_py.py target/bench-env.xml $(BENCH)/env.csv 2000 push I $(BENCH)/env.render.json
	$(O2A) bench ddpg --out $(BENCH)/ddpg.csv
	$(O2A) bench serve --extractor hog,i3d --trials 20 --out $(BENCH)/serve.csv
	python3 scripts/bench_table.py $(BENCH)
	python3 scripts/bench_table.py $(BENCH) serve
	python3 scripts/bench_table.py $(BENCH) peak

clean:
	$(CARGO) clean
