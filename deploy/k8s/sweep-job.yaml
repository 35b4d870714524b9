# An operability sweep as a Kubernetes Indexed Job: each pod runs the shard
# JOB_COMPLETION_INDEX of JOB_COMPLETIONS (keep it equal to `completions`).
# Outputs go to a shared volume, one folder per shard; then merge them:
#   gangway-sim sweep merge /out/shard-* --out /out/merged
# Set the image to one with the gangway-sim binary and the sweep file.
apiVersion: batch/v1
kind: Job
metadata:
  name: gangway-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 16
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: sweep
          image: gangway-sim:latest   # an image with the gangway-sim binary
          command: ["/bin/sh", "-c"]
          args:
            - exec gangway-sim sweep /sweeps/standard.toml --out "/out/shard-${JOB_COMPLETION_INDEX}" --jobs 4
          env:
            - name: JOB_COMPLETIONS
              value: "8"
          resources:
            requests:
              cpu: "4"
              memory: 512Mi
          volumeMounts:
            - name: out
              mountPath: /out
            - name: sweeps
              mountPath: /sweeps
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: gangway-sweep-out
        - name: sweeps
          configMap:
            name: gangway-sweeps
