# Catalogue (SQLite in WAL mode) and run data. ReadWriteOnce on a block-backed storage class:
# SQLite's WAL needs one host and a local file system, never NFS or another shared file system.
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: fourpop-data
  labels:
    app.kubernetes.io/name: fourpopd
    app.kubernetes.io/part-of: fourpop
spec:
  accessModes: ["ReadWriteOnce"]
  resources:
    requests:
      storage: 20Gi
