# Every target calls scripts/ or the o2a CLI; nothing else lives here.
O2A := target/release/o2a
CARGO ?= cargo

.PHONY: setup test demo table-3.6 table-3.8 validate list bench clean

setup:
	scripts/setup

## The test suite (CI runs exactly this).
test:
	$(CARGO) test --release --locked --workspace

$(O2A): $(shell find crates -name '*.rs' -o -name Cargo.toml) Cargo.lock
	$(CARGO) build --release --locked -p o2a

## The main job on the embedded default: Baseline-R action vectors of the real
## thesis demonstrations, clustered and compared (Tables 3.6/3.8).
demo: $(O2A)
	$(O2A) run experiments/baseline_r_thesis_demos.yaml

## Table 3.6: so far its Baseline-R row (pre-trained extractor: issue 6).
table-3.6: $(O2A)
	$(O2A) run experiments/baseline_r_thesis_demos.yaml

## Table 3.8: so far its random-weights matrix.
table-3.8: $(O2A)
	$(O2A) run experiments/baseline_r_thesis_demos.yaml

validate: $(O2A)
	$(O2A) validate experiments/*.yaml

list: $(O2A)
	$(O2A) list

bench: $(O2A)
	$(CARGO) bench --locked -p o2a-model

clean:
	$(CARGO) clean
