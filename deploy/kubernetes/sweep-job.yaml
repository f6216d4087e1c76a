# A hevsize sweep as a Kubernetes Indexed Job: pod K runs shard K of `completions` (hevsize reads
# JOB_COMPLETION_INDEX) and writes part-K-of-N/ to the shared volume; a failed index is retried
# and its part rewritten whole. When the Job is complete, run merge-job.yaml:
#   kubectl apply -f deploy/kubernetes/sweep-job.yaml
#   kubectl wait --for=condition=complete --timeout=2h job/hevsize-sweep-table4
#   kubectl apply -f deploy/kubernetes/merge-job.yaml
# The image holds the hevsize binary on PATH and the repository (plans/, vehicles/) in /work;
# the claim `hevsize-data` is a ReadWriteMany volume every pod mounts. Keep `completions`,
# `parallelism` and `--shards` equal. `backoffLimitPerIndex` needs Kubernetes 1.29 or later (on
# an older cluster, use `backoffLimit`).
apiVersion: batch/v1
kind: Job
metadata:
  name: hevsize-sweep-table4
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          image: hevsize:latest
          workingDir: /work
          command: ["hevsize"]
          args: ["sweep", "--plan", "plans/table4.toml", "--shards", "4",
                 "--out", "/data/table4/sweep-parts", "--quiet"]
          env:
            - name: RAYON_NUM_THREADS
              value: "2"
          resources:
            requests:
              cpu: "2"
              memory: 256Mi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: hevsize-data
