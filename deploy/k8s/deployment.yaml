# One fourpopd pod. One replica and the Recreate strategy, because the catalogue is a SQLite
# file with exactly one writer: a rolling update would start a second daemon on the same volume
# before the first one stops.
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: fourpopd
  labels:
    app.kubernetes.io/name: fourpopd
    app.kubernetes.io/part-of: fourpop
spec:
  replicas: 1
  strategy:
    type: Recreate
  selector:
    matchLabels:
      app.kubernetes.io/name: fourpopd
  template:
    metadata:
      labels:
        app.kubernetes.io/name: fourpopd
        app.kubernetes.io/part-of: fourpop
    spec:
      # fourpopd never talks to the Kubernetes API; also keeps /run/secrets to the token alone.
      automountServiceAccountToken: false
      # A stopped daemon puts its running jobs back in the queue at the next start; the grace
      # period only has to cover closing the catalogue and the open streams.
      terminationGracePeriodSeconds: 60
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001          # makes the volume and the token readable by the image's user
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: fourpopd
          image: fourpop:0.1.0
          imagePullPolicy: IfNotPresent
          # The image's ENV already sets the listen address (0.0.0.0:50051), the catalogue
          # and data paths under /var/lib/fourpop and the token file /run/secrets/fourpop_token.
          env:
            - name: FOURPOPD_WORKERS
              value: "1"
            - name: FOURPOPD_THREADS_PER_JOB
              value: "2"
            - name: FOURPOPD_LOG_LEVEL
              value: info
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          # Sized for one SPH worker on two threads (FOURPOPD_WORKERS x FOURPOPD_THREADS_PER_JOB
          # CPUs; memory per worker: docs/deploy.md, "Sizing"). Scale requests with the workers.
          resources:
            requests:
              cpu: "2"
              memory: 4Gi
            limits:
              memory: 4Gi
          # Kubernetes' own gRPC probe (grpc.health.v1, which fourpopd serves without a token, so
          # the probes carry no secret). It speaks plain gRPC: with TLS on, use an exec probe
          # running `fourpop --tls --ca-cert ... health` instead (docs/deploy.md, "TLS").
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 2
            timeoutSeconds: 5
            failureThreshold: 30
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 30
            timeoutSeconds: 5
            failureThreshold: 4
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: data
              mountPath: /var/lib/fourpop
            - name: token
              mountPath: /run/secrets
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: fourpop-data
        - name: token
          secret:
            secretName: fourpop-token
            defaultMode: 0440
            items:
              - key: token
                path: fourpop_token
        - name: tmp
          emptyDir:
            sizeLimit: 1Gi
