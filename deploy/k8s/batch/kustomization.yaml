# A single collision as a Kubernetes Job: kubectl apply -k deploy/k8s/batch (docs/deploy.md).
# The spec is small-collision.json beside this file; edit it or point `files` at another one.
---
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: fourpop
resources:
  - job.yaml
configMapGenerator:
  - name: fourpop-collision-spec
    files:
      - collision.json=small-collision.json
images:
  - name: fourpop
    newTag: 0.1.0
