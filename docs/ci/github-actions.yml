# GitHub Actions: the scenario suite over 4 runners, then one merged JUnit report.
# Each matrix job builds hilbench, runs its share (--shard K/4, balanced by the durations file kept in the
# repository), and uploads its report and its run times; the merge job joins the reports and fails the
# workflow if any scenario failed. Refresh the durations file now and then from the `durations` artifact.
name: hilbench scenarios
on: [push, pull_request]
jobs:
  shard:
    runs-on: ubuntu-24.04   # or a Debian 12 container: hilbench.sh installs what is missing with apt-get
    strategy:
      fail-fast: false
      matrix:
        shard: [1, 2, 3, 4]
    steps:
      - uses: actions/checkout@v4
      - run: ./hilbench.sh build
      - run: >
          build/hilbench suite fixtures/scenarios -j 2 --no-plot
          --shard ${{ matrix.shard }}/4 --durations tests/scenario/shipped_suite_durations.json
          --junit junit-${{ matrix.shard }}.xml --durations-out durations-${{ matrix.shard }}.json --out runs
      - if: always()
        uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.shard }}
          path: |
            junit-${{ matrix.shard }}.xml
            durations-${{ matrix.shard }}.json
            runs/
  merge:
    needs: shard
    if: always()
    runs-on: ubuntu-24.04
    steps:
      - uses: actions/checkout@v4
      - run: ./hilbench.sh build
      - uses: actions/download-artifact@v4
        with:
          path: shards
      - run: build/hilbench junit-merge junit.xml shards/shard-*/junit-*.xml --expect-tests "$(ls fixtures/scenarios/*.json | wc -l)"
      - if: always()
        uses: actions/upload-artifact@v4
        with:
          name: junit
          path: junit.xml
