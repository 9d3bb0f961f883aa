# A study as a Kubernetes Indexed Job (docs/sweeps.md): pod I runs point I
# (`lidarbench sweep STUDY --point $JOB_COMPLETION_INDEX`) into a shared ReadWriteMany volume,
# and a merge Job builds sweep.csv + report.html once every point folder is complete (it retries
# the merge, which fails while points are missing, every minute). Set `completions` to the
# study's point count:
#   N=$(lidarbench sweep studies/beams_and_rate.yaml --count)
#   sed "s/__POINTS__/$N/" tools/k8s/sweep-job.yaml | kubectl apply -f -
#   kubectl wait --for=condition=complete job/lidarbench-sweep-merge --timeout=3h
# The image holds the built lidarbench on PATH and the repository (scenarios/, studies/, sim/,
# sensors/models/, models/) at /opt/lidarbench. Re-applying resumes: complete points are skipped.
apiVersion: batch/v1
kind: Job
metadata:
  name: lidarbench-sweep
spec:
  completionMode: Indexed
  completions: __POINTS__
  parallelism: 8
  backoffLimitPerIndex: 1  # a failed point is retried once, without failing the others
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: point
          image: lidarbench:latest
          workingDir: /opt/lidarbench
          command: ["/bin/sh", "-c"]
          args:
            - lidarbench sweep studies/beams_and_rate.yaml --out /sweeps/beams_and_rate
              --point "$JOB_COMPLETION_INDEX"
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {memory: 4Gi}
          volumeMounts:
            - {name: sweeps, mountPath: /sweeps}
      volumes:
        - name: sweeps
          persistentVolumeClaim: {claimName: lidarbench-sweeps}  # ReadWriteMany
---
# The merge: retried until every point is complete (or the deadline).
apiVersion: batch/v1
kind: Job
metadata:
  name: lidarbench-sweep-merge
spec:
  backoffLimit: 0
  activeDeadlineSeconds: 10800
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: lidarbench:latest
          workingDir: /opt/lidarbench
          command: ["/bin/sh", "-c"]
          args:
            - until lidarbench sweep merge /sweeps/beams_and_rate; do sleep 60; done
          volumeMounts:
            - {name: sweeps, mountPath: /sweeps}
      volumes:
        - name: sweeps
          persistentVolumeClaim: {claimName: lidarbench-sweeps}
