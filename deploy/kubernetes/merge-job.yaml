# Merges the shards of hevsize-sweep-table4 (sweep-job.yaml) into one report on the shared
# volume; it fails (exit 2) unless every shard of the plan is there exactly once.
apiVersion: batch/v1
kind: Job
metadata:
  name: hevsize-merge-table4
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: hevsize:latest
          workingDir: /work
          command: ["hevsize"]
          args: ["merge", "/data/table4/sweep-parts", "--out", "/data/table4/sweep"]
          resources:
            requests:
              cpu: "1"
              memory: 128Mi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: hevsize-data
