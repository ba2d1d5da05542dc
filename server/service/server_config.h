// graspd/server/service/server_config.h: graspd's settings, from a YAML file and flags.
//
// Precedence: built-in defaults < the YAML file given by --config < command-line flags. Every
// value is validated once at start; a bad one is an error naming the key, the value and the
// rule, and graspd exits non-zero (a server that starts with a half-understood config is worse
// than one that does not start).
//
// Safety: a listen address beyond loopback requires TLS or a bearer token unless
// allow_insecure_remote is set, so a server on a network refuses strangers by default. The
// metrics endpoint is off by default and, being plain HTTP, stays on loopback unless
// metrics_allow_remote is set.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace graspd::service {

struct ServerConfig {
  std::string listen = "127.0.0.1:50051";
  int workers = 0;                   // 0: one per core
  int queue_capacity = 64;           // jobs waiting beyond the running ones
  std::filesystem::path plugin_dir;  // empty: next to the executable (see DefaultPluginDir)
  std::int64_t max_message_bytes = 80ll << 20;
  std::int64_t object_cache_bytes = 1ll << 30;
  std::int64_t max_mesh_triangles = 2'000'000;
  double grace_period_s = 10.0;
  std::filesystem::path tls_cert;
  std::filesystem::path tls_key;
  std::filesystem::path tls_client_ca;    // set: clients must present a certificate it signed
  std::filesystem::path auth_token_file;  // set: every RPC needs "authorization: Bearer <token>"
  std::string auth_token;                 // read from the file (or GRASPD_AUTH_TOKEN)
  bool allow_insecure_remote = false;
  std::string log_level = "info";
  // Prometheus endpoint (GET /metrics over HTTP); empty: off. It has no TLS or token, so an
  // address beyond loopback also needs metrics_allow_remote.
  std::string metrics_listen;
  bool metrics_allow_remote = false;
};

// Parses argv (flags: --config, --listen, --workers, --queue-capacity, --plugin-dir,
// --max-message-bytes, --object-cache-bytes, --max-mesh-triangles, --grace-period,
// --tls-cert, --tls-key, --tls-client-ca, --auth-token-file, --allow-insecure-remote,
// --log-level, --metrics-listen, --metrics-allow-remote). Returns InvalidArgument with the reason;
// `help_text` receives the --help text when asked for (status Cancelled).
absl::StatusOr<ServerConfig> ParseServerConfig(int argc, const char* const* argv,
                                               std::string* help_text);

// Checks a config's values and cross-field rules; reads the token file.
absl::Status ValidateServerConfig(ServerConfig& config);

// The first directory that exists of <exe dir>/../lib/graspd/plugins (an install),
// <exe dir>/../plugins and <exe dir>/../../plugins (a build tree), <exe dir>/plugins.
std::filesystem::path DefaultPluginDir();

// Whether host:port names a loopback interface ("127.x", "[::1]", "localhost").
bool IsLoopbackAddress(const std::string& address);

}  // namespace graspd::service
