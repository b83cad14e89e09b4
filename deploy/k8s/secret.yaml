# The bearer token every client sends (fourpop --token-file). Replace the placeholder before
# applying, with a fresh random value:
#   head -c 32 /dev/urandom | base64
# or create the Secret without this file (then drop it from kustomization.yaml):
#   kubectl -n fourpop create secret generic fourpop-token \
#     --from-literal=token="$(head -c 32 /dev/urandom | base64)"
---
apiVersion: v1
kind: Secret
metadata:
  name: fourpop-token
  labels:
    app.kubernetes.io/name: fourpopd
    app.kubernetes.io/part-of: fourpop
type: Opaque
stringData:
  token: REPLACE-ME
