# Several graspd replicas and a campaign that runs across all of them.
#   echo "$(openssl rand -hex 24)" > docker/secrets/graspd_token
#   docker-compose -p graspd -f docker/compose.yaml up --build --scale graspd=3 campaign
# (or `docker compose`). No top-level `name:`: Debian 12's docker-compose 1.29 refuses it, so the
# project name is given with -p.
# The campaign reaches every replica through Docker's DNS name "graspd" (one A record per
# replica) with gRPC round_robin; results land in the `results` volume (results.sqlite, CSV).
services:
  graspd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: graspd:latest
    deploy:
      replicas: 3
      resources:
        limits:
          cpus: "2"
          memory: 4g
    secrets:
      - graspd_token
    expose:
      - "50051"
      - "9464"   # Prometheus GET /metrics, on the compose network only
    stop_grace_period: 30s

  campaign:
    image: graspd:latest
    depends_on:
      graspd:
        condition: service_healthy
    entrypoint: ["/opt/graspd/bin/graspctl"]
    command:
      - campaign
      - /opt/graspd/share/graspd/campaigns/quickstart.yaml
      - --server
      - dns:///graspd:50051
      - --token-file
      - /run/secrets/graspd_token
      - --db
      - /results/results.sqlite
      - --csv
      - /results/results.csv
    secrets:
      - graspd_token
    volumes:
      - results:/results

secrets:
  graspd_token:
    file: ./secrets/graspd_token

volumes:
  results:
