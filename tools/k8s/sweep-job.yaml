# A study as a Kubernetes Indexed Job (docs/sweeps.md): pod I runs point I
# (`lidarbench sweep STUDY --point $JOB_COMPLETION_INDEX`) into a shared ReadWriteMany volume
# (the claim below), and a merge Job builds sweep.csv, costs.csv and report.html once every
# point folder is complete (it retries the merge, which fails while points are missing, every
# minute; its log names each missing point and why). Set `completions` to the study's point
# count:
#   N=$(lidarbench sweep studies/beams_and_rate.yaml --count)
#   sed "s/__POINTS__/$N/" tools/k8s/sweep-job.yaml | kubectl apply -f -
#   kubectl wait --for=condition=complete job/lidarbench-sweep-merge --timeout=3h
# The results are on the volume: copy them out with a pod that mounts it (`kubectl cp`).
# The image (tools/k8s/Dockerfile) holds the built lidarbench on PATH and the repository at
# /opt/lidarbench. Re-applying resumes: complete points are skipped. Checked offline against
# the API schema in the suite (tests/e2e/k8s_manifest_test.cpp: node tools/k8s/validate.mjs).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: lidarbench-sweeps
spec:
  accessModes: [ReadWriteMany]  # every point's pod writes its own points/NNNN/ folder
  resources:
    requests: {storage: 20Gi}
---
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
