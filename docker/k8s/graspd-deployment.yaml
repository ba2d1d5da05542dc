# graspd replicas behind a headless Service: clients resolve every pod's address through DNS
# (dns:///graspd.<namespace>.svc.cluster.local:50051) and balance with gRPC round_robin.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: graspd
  labels: {app: graspd}
spec:
  replicas: 4
  selector:
    matchLabels: {app: graspd}
  template:
    metadata:
      labels: {app: graspd}
      annotations:  # for Prometheus' kubernetes_sd "annotation" relabelling convention
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      terminationGracePeriodSeconds: 30
      containers:
        - name: graspd
          image: graspd:latest
          args: ["--config", "/etc/graspd/graspd.yaml"]
          ports:
            - {name: grpc, containerPort: 50051}
            - {name: metrics, containerPort: 9464}
          readinessProbe:
            grpc: {port: 50051}
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50051}
            initialDelaySeconds: 10
            periodSeconds: 10
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "2", memory: 4Gi}
          volumeMounts:
            - {name: token, mountPath: /run/secrets, readOnly: true}
      volumes:
        - name: token
          secret:
            secretName: graspd-token
            items:
              - {key: token, path: graspd_token}
---
apiVersion: v1
kind: Service
metadata:
  name: graspd
spec:
  clusterIP: None  # headless: DNS returns every ready pod, the client balances
  selector: {app: graspd}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc}
