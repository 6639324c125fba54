# The nightly regression: the fast suite of experiments/nightly/ compared with
# results/baselines/nightly.json (`make nightly` exits non-zero on a regression).
name: nightly
on:
  schedule:
    - cron: "17 2 * * *"
  workflow_dispatch: {}
jobs:
  nightly:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - name: Set up (Debian EGL/Mesa packages, MuJoCo 3.17.0 from PyPI, release build)
        run: make setup
      - name: Nightly suite against the committed baseline
        run: make nightly
      - if: always()
        uses: actions/upload-artifact@v4
        with:
          name: nightly-results
          path: results/nightly
