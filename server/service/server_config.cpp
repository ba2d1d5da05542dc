// graspd/server/service/server_config.cpp
#include "server/service/server_config.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "server/common/strings.h"

namespace graspd::service {
namespace {

absl::Status Bad(const std::string& key, const std::string& value, const std::string& rule) {
  return absl::InvalidArgumentError(Cat("config ", key, " = '", value, "': ", rule));
}

// Applies the YAML file's keys onto `config`; unknown keys are errors (a typo must not be
// silently ignored).
absl::Status ApplyYaml(const std::filesystem::path& file, ServerConfig& config) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(Cat("config file ", file.string(), ": ", e.what()));
  }
  if (root.IsNull()) return absl::OkStatus();
  if (!root.IsMap()) {
    return absl::InvalidArgumentError(Cat("config file ", file.string(), ": must be a mapping"));
  }
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    const YAML::Node& v = entry.second;
    try {
      if (key == "listen")
        config.listen = v.as<std::string>();
      else if (key == "workers")
        config.workers = v.as<int>();
      else if (key == "queue_capacity")
        config.queue_capacity = v.as<int>();
      else if (key == "plugin_dir")
        config.plugin_dir = v.as<std::string>();
      else if (key == "max_message_bytes")
        config.max_message_bytes = v.as<std::int64_t>();
      else if (key == "object_cache_bytes")
        config.object_cache_bytes = v.as<std::int64_t>();
      else if (key == "max_mesh_triangles")
        config.max_mesh_triangles = v.as<std::int64_t>();
      else if (key == "grace_period_s")
        config.grace_period_s = v.as<double>();
      else if (key == "tls_cert")
        config.tls_cert = v.as<std::string>();
      else if (key == "tls_key")
        config.tls_key = v.as<std::string>();
      else if (key == "tls_client_ca")
        config.tls_client_ca = v.as<std::string>();
      else if (key == "auth_token_file")
        config.auth_token_file = v.as<std::string>();
      else if (key == "allow_insecure_remote")
        config.allow_insecure_remote = v.as<bool>();
      else if (key == "log_level")
        config.log_level = v.as<std::string>();
      else if (key == "metrics_listen")
        config.metrics_listen = v.as<std::string>();
      else if (key == "metrics_allow_remote")
        config.metrics_allow_remote = v.as<bool>();
      else
        return absl::InvalidArgumentError(Cat("config file ", file.string(), " line ",
                                              entry.first.Mark().line + 1, ": unknown key '", key,
                                              "'"));
    } catch (const YAML::Exception& e) {
      return absl::InvalidArgumentError(Cat("config file ", file.string(), " line ",
                                            v.Mark().line + 1, ": key '", key,
                                            "' has the wrong type (", e.what(), ")"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> ReadToken(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    return absl::InvalidArgumentError(Cat("auth_token_file ", file.string(), ": cannot read"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string token = buffer.str();
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' '))
    token.pop_back();
  if (token.size() < 16) {
    return absl::InvalidArgumentError(
        Cat("auth_token_file ", file.string(), ": token must be at least 16 characters"));
  }
  return token;
}

}  // namespace

std::filesystem::path DefaultPluginDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "plugins";
  // The installed layout first (<prefix>/bin/graspd, <prefix>/lib/graspd/plugins): it is the
  // most specific name, so a stray "plugins" folder above an install prefix cannot win. Then
  // the build tree (build/server/graspd, build/plugins) and a plugins folder beside graspd.
  const std::filesystem::path bin = exe.parent_path();
  for (const auto& candidate :
       {bin.parent_path() / "lib" / "graspd" / "plugins", bin.parent_path() / "plugins",
        bin.parent_path().parent_path() / "plugins", bin / "plugins"}) {
    if (std::filesystem::is_directory(candidate, ec)) return candidate;
  }
  return bin.parent_path() / "plugins";
}

bool IsLoopbackAddress(const std::string& address) {
  const std::string host = address.substr(0, address.rfind(':'));
  return host.rfind("127.", 0) == 0 || host == "[::1]" || host == "localhost" ||
         host.rfind("unix:", 0) == 0 || address.rfind("unix:", 0) == 0;
}

absl::Status ValidateServerConfig(ServerConfig& config) {
  if (config.listen.empty() || config.listen.find(':') == std::string::npos) {
    return Bad("listen", config.listen, "must be host:port (e.g. 127.0.0.1:50051, [::]:50051)");
  }
  if (config.workers == 0) {
    config.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
  if (config.workers < 1 || config.workers > 256) {
    return Bad("workers", std::to_string(config.workers), "must lie in [1, 256] (0: one per core)");
  }
  if (config.queue_capacity < 0 || config.queue_capacity > 100000) {
    return Bad("queue_capacity", std::to_string(config.queue_capacity), "must lie in [0, 100000]");
  }
  if (config.max_message_bytes < (1 << 20) || config.max_message_bytes > (1ll << 31) - 1) {
    return Bad("max_message_bytes", std::to_string(config.max_message_bytes),
               "must lie in [1 MiB, 2 GiB)");
  }
  if (config.object_cache_bytes < 0) {
    return Bad("object_cache_bytes", std::to_string(config.object_cache_bytes), "must be >= 0");
  }
  if (config.max_mesh_triangles < 4 || config.max_mesh_triangles > 50'000'000) {
    return Bad("max_mesh_triangles", std::to_string(config.max_mesh_triangles),
               "must lie in [4, 50000000]");
  }
  if (!(config.grace_period_s >= 0.0 && config.grace_period_s <= 3600.0)) {
    return Bad("grace_period_s", Cat(config.grace_period_s), "must lie in [0, 3600] seconds");
  }
  if (config.tls_cert.empty() != config.tls_key.empty()) {
    return Bad("tls_cert/tls_key", config.tls_cert.string() + "/" + config.tls_key.string(),
               "give both or neither");
  }
  for (const auto& [key, path] :
       {std::pair{"tls_cert", config.tls_cert}, std::pair{"tls_key", config.tls_key},
        std::pair{"tls_client_ca", config.tls_client_ca}}) {
    if (!path.empty() && !std::filesystem::is_regular_file(path)) {
      return Bad(key, path.string(), "file does not exist");
    }
  }
  if (!config.tls_client_ca.empty() && config.tls_cert.empty()) {
    return Bad("tls_client_ca", config.tls_client_ca.string(), "needs tls_cert and tls_key");
  }
  if (!config.auth_token_file.empty()) {
    absl::StatusOr<std::string> token = ReadToken(config.auth_token_file);
    if (!token.ok()) return token.status();
    config.auth_token = *token;
  } else if (const char* env = std::getenv("GRASPD_AUTH_TOKEN"); env != nullptr && *env) {
    config.auth_token = env;
    if (config.auth_token.size() < 16) {
      return Bad("GRASPD_AUTH_TOKEN", "(hidden)", "token must be at least 16 characters");
    }
  }
  if (!IsLoopbackAddress(config.listen) && config.tls_cert.empty() && config.auth_token.empty() &&
      !config.allow_insecure_remote) {
    return Bad("listen", config.listen,
               "listening beyond loopback needs TLS (tls_cert, tls_key) or a bearer token "
               "(auth_token_file); set allow_insecure_remote to accept strangers anyway");
  }
  if (config.log_level != "debug" && config.log_level != "info" && config.log_level != "warning" &&
      config.log_level != "error") {
    return Bad("log_level", config.log_level, "must be debug, info, warning or error");
  }
  if (!config.metrics_listen.empty()) {
    const std::string& m = config.metrics_listen;
    const auto colon = m.rfind(':');
    const std::string port = colon == std::string::npos ? "" : m.substr(colon + 1);
    if (m.rfind("unix:", 0) == 0 || colon == std::string::npos || colon == 0 || port.empty() ||
        port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 ||
        std::stoi(port) > 65535) {
      return Bad("metrics_listen", m,
                 "must be host:port with a numeric port (e.g. 127.0.0.1:9464; port 0 picks one)");
    }
    if (!IsLoopbackAddress(m) && !config.metrics_allow_remote) {
      return Bad("metrics_listen", m,
                 "the metrics endpoint is plain HTTP with no token: serving it beyond loopback "
                 "needs metrics_allow_remote (--metrics-allow-remote)");
    }
  }
  if (config.plugin_dir.empty()) config.plugin_dir = DefaultPluginDir();
  return absl::OkStatus();
}

absl::StatusOr<ServerConfig> ParseServerConfig(int argc, const char* const* argv,
                                               std::string* help_text) {
  CLI::App app{"graspd: grasp-evaluation server for the Barrett BH8 hand", "graspd"};
  std::string config_file;
  ServerConfig flags;
  app.add_option("--config", config_file, "YAML config file (flags override its keys)");
  auto* listen = app.add_option("--listen", flags.listen, "host:port to serve on (port 0: pick)");
  auto* workers = app.add_option("--workers", flags.workers, "worker threads (0: one per core)");
  auto* queue = app.add_option("--queue-capacity", flags.queue_capacity, "jobs that may wait");
  auto* plugins = app.add_option("--plugin-dir", flags.plugin_dir, "directory of plugin .so files");
  auto* message = app.add_option("--max-message-bytes", flags.max_message_bytes, "request limit");
  auto* cache = app.add_option("--object-cache-bytes", flags.object_cache_bytes, "object cache");
  auto* triangles = app.add_option("--max-mesh-triangles", flags.max_mesh_triangles, "mesh limit");
  auto* grace = app.add_option("--grace-period", flags.grace_period_s, "SIGTERM drain, seconds");
  auto* cert = app.add_option("--tls-cert", flags.tls_cert, "server certificate (PEM)");
  auto* key = app.add_option("--tls-key", flags.tls_key, "server private key (PEM)");
  auto* ca = app.add_option("--tls-client-ca", flags.tls_client_ca, "CA for client certificates");
  auto* token = app.add_option("--auth-token-file", flags.auth_token_file, "bearer token file");
  auto* insecure = app.add_flag("--allow-insecure-remote", flags.allow_insecure_remote,
                                "serve beyond loopback without TLS or token");
  auto* level = app.add_option("--log-level", flags.log_level, "debug, info, warning, error");
  auto* metrics = app.add_option("--metrics-listen", flags.metrics_listen,
                                 "host:port for Prometheus GET /metrics (default: off)");
  auto* metrics_remote = app.add_flag("--metrics-allow-remote", flags.metrics_allow_remote,
                                      "serve metrics beyond loopback (plain HTTP)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    if (help_text) *help_text = app.help();
    return absl::CancelledError("help");
  } catch (const CLI::ParseError& e) {
    return absl::InvalidArgumentError(Cat("graspd: ", e.what(), " (see --help)"));
  }
  ServerConfig config;
  if (!config_file.empty()) {
    if (absl::Status s = ApplyYaml(config_file, config); !s.ok()) return s;
  }
  if (listen->count()) config.listen = flags.listen;
  if (workers->count()) config.workers = flags.workers;
  if (queue->count()) config.queue_capacity = flags.queue_capacity;
  if (plugins->count()) config.plugin_dir = flags.plugin_dir;
  if (message->count()) config.max_message_bytes = flags.max_message_bytes;
  if (cache->count()) config.object_cache_bytes = flags.object_cache_bytes;
  if (triangles->count()) config.max_mesh_triangles = flags.max_mesh_triangles;
  if (grace->count()) config.grace_period_s = flags.grace_period_s;
  if (cert->count()) config.tls_cert = flags.tls_cert;
  if (key->count()) config.tls_key = flags.tls_key;
  if (ca->count()) config.tls_client_ca = flags.tls_client_ca;
  if (token->count()) config.auth_token_file = flags.auth_token_file;
  if (insecure->count()) config.allow_insecure_remote = flags.allow_insecure_remote;
  if (level->count()) config.log_level = flags.log_level;
  if (metrics->count()) config.metrics_listen = flags.metrics_listen;
  if (metrics_remote->count()) config.metrics_allow_remote = flags.metrics_allow_remote;
  if (absl::Status s = ValidateServerConfig(config); !s.ok()) return s;
  return config;
}

}  // namespace graspd::service
