---
apiVersion: v1
kind: Namespace
metadata:
  name: fourpop
  labels:
    app.kubernetes.io/part-of: fourpop
