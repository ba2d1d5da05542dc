# graspd configuration for containers: listen on every interface, require a bearer token
# (mounted as a secret), plugins from the image.
listen: "[::]:50051"
workers: 0                      # one per core the container is given
queue_capacity: 64
plugin_dir: /opt/graspd/lib/graspd/plugins
grace_period_s: 20
auth_token_file: /run/secrets/graspd_token
log_level: info
