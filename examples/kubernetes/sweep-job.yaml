# A coxswain sweep as a Kubernetes Indexed Job: pod I runs shard I of 10 (docs/sweeps.md).
# Then: coxswain merge /data/shards/* --out /data/out/robustness
apiVersion: batch/v1
kind: Job
metadata:
  name: coxswain-sweep
spec:
  completions: 10
  parallelism: 10
  completionMode: Indexed
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: sweep
          image: registry.example/coxswain:0.1.0
          command: ["sh", "-c"]
          args:
            - coxswain sweep /data/sweeps/case1-robustness.toml
              --shard auto --shards 10 --out /data/shards/${JOB_COMPLETION_INDEX}
          resources: { requests: { cpu: "4" } }
          volumeMounts: [{ name: data, mountPath: /data }]
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: coxswain-data }
