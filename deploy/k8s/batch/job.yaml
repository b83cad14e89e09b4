# One collision as a batch task, without a daemon: `fourpop run --spec` in a Job (the same core
# as fourpopd's workers). The outcome, the protobuf JSON of fourpop.v1.Outcome on one line
# (jsonl), goes to stdout; progress lines and errors go to stderr, starting "fourpop: ". Both end
# up in the pod's log, so keep the JSON line:
#   kubectl -n fourpop logs job/fourpop-small-collision | grep '^{' > outcome.json
---
apiVersion: batch/v1
kind: Job
metadata:
  name: fourpop-small-collision
  labels:
    app.kubernetes.io/name: fourpop-run
    app.kubernetes.io/part-of: fourpop
spec:
  # A failed SPH run fails the same way again: no retries.
  backoffLimit: 0
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels:
        app.kubernetes.io/name: fourpop-run
        app.kubernetes.io/part-of: fourpop
    spec:
      restartPolicy: Never
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: run
          image: fourpop:0.1.0
          imagePullPolicy: IfNotPresent
          command: ["fourpop"]
          args: ["run", "--spec", "/specs/collision.json", "--threads", "2", "--format", "jsonl"]
          # One SPH run on two threads; memory as for one daemon worker (docs/deploy.md, "Sizing").
          resources:
            requests:
              cpu: "2"
              memory: 4Gi
            limits:
              memory: 4Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: spec
              mountPath: /specs
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: spec
          configMap:
            name: fourpop-collision-spec
        - name: tmp
          emptyDir:
            sizeLimit: 1Gi
