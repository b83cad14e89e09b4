# The daemon: kubectl apply -k deploy/k8s (docs/deploy.md). The batch Job example is in batch/.
---
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: fourpop
resources:
  - namespace.yaml
  - secret.yaml
  - pvc.yaml
  - deployment.yaml
  - service.yaml
# Point the image at your registry (docs/deploy.md):
# add `newName: REGISTRY/fourpop` below, or run
#   cd deploy/k8s && kustomize edit set image fourpop=REGISTRY/fourpop:0.1.0
images:
  - name: fourpop
    newTag: 0.1.0
