# A 1,600-match tournament in 16 shards as an Indexed Job; each pod writes its shard's JSON to
# the shared volume. After it completes, merge (for example in a pod on the same volume):
#   cmunited tournament merge /out/shard-*.json
apiVersion: batch/v1
kind: Job
metadata:
  name: cmunited-tournament
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: cmunited:latest
          resources:
            requests:
              cpu: "4"
          command: ["/bin/sh", "-c"]
          args:
            - >-
              cmunited tournament --us full --them chaser --matches 1600 --seed 100000
              --half-s 120 --robots 5 --preset robocup99 --jobs 4
              --shard "${JOB_COMPLETION_INDEX}/16" --json > "/out/shard-${JOB_COMPLETION_INDEX}.json"
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: cmunited-tournament-out
