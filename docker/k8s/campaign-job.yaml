# A campaign split over N pods with an Indexed Job: pod i runs shard i/N of the work list and
# writes its own SQLite file; the merge Job below joins them once all shards are done.
#   kubectl create secret generic graspd-token --from-file=token=./token
#   kubectl apply -f docker/k8s/ && kubectl wait --for=condition=complete job/graspd-campaign
#   kubectl apply -f docker/k8s/campaign-merge-job.yaml
apiVersion: batch/v1
kind: Job
metadata:
  name: graspd-campaign
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 8  # a shard that dies resumes from its own database
  template:
    spec:
      restartPolicy: OnFailure
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: campaign
          image: graspd:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec /opt/graspd/bin/graspctl campaign
              /opt/graspd/share/graspd/campaigns/quickstart.yaml
              --server dns:///graspd:50051 --token-file /run/secrets/graspd_token
              --shard "${JOB_COMPLETION_INDEX}/4"
              --db "/results/shard-${JOB_COMPLETION_INDEX}.sqlite"
          resources:
            requests: {cpu: 500m, memory: 512Mi}
            limits: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
            - {name: token, mountPath: /run/secrets, readOnly: true}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: graspd-results}
        - name: token
          secret:
            secretName: graspd-token
            items:
              - {key: token, path: graspd_token}
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: graspd-results
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests: {storage: 10Gi}
