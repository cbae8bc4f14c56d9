# Kubernetes: an Indexed Job of 4 completions, 4 at a time. Each pod gets JOB_COMPLETION_INDEX (0..3);
# HILBENCH_SHARDS gives the count. Every pod writes its report and run times to the shared results
# volume; after the Job completes, merge them from any pod or machine that mounts it:
#   hilbench junit-merge /results/junit.xml /results/junit-*.xml
# The image is one built from this repository with `./hilbench.sh build` (hilbench in /opt/hilbench).
apiVersion: batch/v1
kind: Job
metadata:
  name: hilbench-scenarios
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: suite
          image: registry.example.org/hilbench:latest
          workingDir: /opt/hilbench
          env:
            - name: HILBENCH_SHARDS
              value: "4"
          command: ["/bin/sh", "-c"]
          args:
            - >
              build/hilbench suite fixtures/scenarios -j 2 --no-plot
              --durations tests/scenario/shipped_suite_durations.json
              --junit /results/junit-$JOB_COMPLETION_INDEX.xml
              --durations-out /results/durations-$JOB_COMPLETION_INDEX.json
              --out /results/runs-$JOB_COMPLETION_INDEX
          resources:
            requests: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: hilbench-results
