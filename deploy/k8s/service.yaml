---
apiVersion: v1
kind: Service
metadata:
  name: fourpopd
  labels:
    app.kubernetes.io/name: fourpopd
    app.kubernetes.io/part-of: fourpop
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: fourpopd
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
