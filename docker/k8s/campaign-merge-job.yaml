# Joins the shard databases of graspd-campaign into one results.sqlite and CSV.
apiVersion: batch/v1
kind: Job
metadata:
  name: graspd-campaign-merge
spec:
  template:
    spec:
      restartPolicy: OnFailure
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: merge
          image: graspd:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec /opt/graspd/bin/graspctl merge /results/results.sqlite /results/shard-*.sqlite
              && /opt/graspd/bin/graspctl export /results/results.sqlite --csv /results/results.csv
          resources:
            requests: {cpu: 250m, memory: 256Mi}
            limits: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: graspd-results}
