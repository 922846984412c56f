# A robustness gate for a controller repository (issue 37.3): build quadmc, run the smoke
# study with its [criteria] (exit 5 when one fails), compare it with the committed
# baseline (exit 5 when a metric or a failure rate got worse) -- also when a criterion
# failed, so one run shows both -- and publish both JUnit files whatever happened.
# tests/scripts/workflow_test.py runs these steps in order in a clean clone, so the
# template cannot rot. Refresh the baseline after an intended change with
#   build/quadmc run experiments/ci_smoke.ini --set study.traces=0 \
#     --out results/baseline/ci_smoke.h5 --force
name: robustness
on: [push, pull_request]
jobs:
  smoke-study:
    runs-on: ubuntu-latest
    container: debian:bookworm
    steps:
      - name: Install the build packages
        run: |
          apt-get update -qq
          DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
            ca-certificates g++ cmake make git libeigen3-dev libhdf5-dev libhwy-dev \
            libboost-dev libboost-program-options-dev
      - uses: actions/checkout@v4
      - name: Build quadmc
        id: build
        run: |
          git config --global --add safe.directory "$PWD"
          cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DQUADMC_BUILD_TESTS=OFF
          cmake --build build --target quadmc -j"$(nproc)"
      - name: Smoke study and its criteria
        run: build/quadmc run experiments/ci_smoke.ini --set study.traces=0 --out smoke.h5 --junit smoke.xml
      - name: Compare with the baseline
        if: always() && steps.build.outcome == 'success'
        run: build/quadmc diff results/baseline/ci_smoke.h5 smoke.h5 --junit diff.xml
      - name: Publish the JUnit files
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: robustness
          path: |
            smoke.xml
            diff.xml
            smoke.h5
