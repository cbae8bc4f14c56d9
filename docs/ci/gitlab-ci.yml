# GitLab CI: `parallel: 4` starts four copies of the job with CI_NODE_INDEX (1..4) and CI_NODE_TOTAL (4),
# which `hilbench suite` reads by itself; GitLab merges the four JUnit reports in its test view, and the
# merge job also writes one file for other tools.
stages: [test, report]

scenarios:
  stage: test
  image: debian:12
  parallel: 4
  script:
    - ./hilbench.sh build
    - build/hilbench suite fixtures/scenarios -j 2 --no-plot --durations tests/scenario/shipped_suite_durations.json
        --junit junit-$CI_NODE_INDEX.xml --durations-out durations-$CI_NODE_INDEX.json --out runs
  artifacts:
    when: always
    paths: [junit-*.xml, durations-*.json, runs/]
    reports:
      junit: junit-*.xml

merged-report:
  stage: report
  image: debian:12
  when: always
  script:
    - ./hilbench.sh build
    - build/hilbench junit-merge junit.xml junit-*.xml
  artifacts:
    when: always
    paths: [junit.xml]
