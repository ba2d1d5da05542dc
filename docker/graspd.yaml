# graspd configuration for containers: listen on every interface, require a bearer token
# (mounted as a secret), plugins from the image, Prometheus metrics on port 9464.
listen: "[::]:50051"
workers: 0                      # one per core the container is given
queue_capacity: 64
plugin_dir: /opt/graspd/lib/graspd/plugins
grace_period_s: 20
auth_token_file: /run/secrets/graspd_token
log_level: info
# GET /metrics is plain HTTP without the token: reachable on the container network so that
# Prometheus can scrape it, never published to the host by docker/compose.yaml. (Debian's
# civetweb is built without IPv6, hence 0.0.0.0.)
metrics_listen: "0.0.0.0:9464"
metrics_allow_remote: true
