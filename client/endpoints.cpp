#include "client/endpoints.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>

#include <algorithm>
#include <charconv>
#include <set>

#include "client/exit_codes.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

struct HostPort {
  std::string host;  // without brackets
  int port = 0;
};

bool HasScheme(const std::string& server) {
  auto colon = server.find(':');
  if (colon == std::string::npos) return false;
  std::string scheme = server.substr(0, colon);
  return scheme == "dns" || scheme == "ipv4" || scheme == "ipv6" || scheme == "unix" ||
         scheme == "unix-abstract" || server.find("://") != std::string::npos;
}

HostPort ParseHostPort(const std::string& server) {
  HostPort parsed;
  std::string port_text;
  if (!server.empty() && server[0] == '[') {
    auto close = server.find(']');
    if (close == std::string::npos || close + 1 >= server.size() || server[close + 1] != ':') {
      throw UsageError(Cat("--server '", server, "': expected [IPv6]:port"));
    }
    parsed.host = server.substr(1, close - 1);
    port_text = server.substr(close + 2);
  } else {
    auto colon = server.rfind(':');
    if (colon == std::string::npos || server.find(':') != colon) {
      throw UsageError(Cat("--server '", server, "': expected host:port (IPv6 as [addr]:port)"));
    }
    parsed.host = server.substr(0, colon);
    port_text = server.substr(colon + 1);
  }
  auto [ptr, error] =
      std::from_chars(port_text.data(), port_text.data() + port_text.size(), parsed.port);
  if (parsed.host.empty() || error != std::errc() || ptr != port_text.data() + port_text.size() ||
      parsed.port < 1 || parsed.port > 65535) {
    throw UsageError(Cat("--server '", server, "': expected host:port with a port in [1, 65535]"));
  }
  return parsed;
}

// Every address of `host` as text, each with its family.
std::vector<std::pair<int, std::string>> Resolve(const std::string& host) {
  unsigned char buffer[sizeof(in6_addr)];
  if (inet_pton(AF_INET, host.c_str(), buffer) == 1) return {{AF_INET, host}};
  if (inet_pton(AF_INET6, host.c_str(), buffer) == 1) return {{AF_INET6, host}};
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  int code = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (code != 0) {
    throw CommandError(kExitRpc,
                       Cat("cannot resolve server host '", host, "': ", gai_strerror(code)));
  }
  std::vector<std::pair<int, std::string>> addresses;
  std::set<std::string> seen;
  for (addrinfo* entry = found; entry != nullptr; entry = entry->ai_next) {
    char text[INET6_ADDRSTRLEN] = {};
    const void* address = nullptr;
    if (entry->ai_family == AF_INET) {
      address = &reinterpret_cast<const sockaddr_in*>(entry->ai_addr)->sin_addr;
    } else if (entry->ai_family == AF_INET6) {
      address = &reinterpret_cast<const sockaddr_in6*>(entry->ai_addr)->sin6_addr;
    } else {
      continue;
    }
    if (inet_ntop(entry->ai_family, address, text, sizeof(text)) && seen.insert(text).second) {
      addresses.emplace_back(entry->ai_family, text);
    }
  }
  freeaddrinfo(found);
  return addresses;
}

}  // namespace

std::vector<std::string> SplitServerList(const std::vector<std::string>& servers) {
  std::vector<std::string> split;
  for (const std::string& value : servers) {
    std::size_t start = 0;
    while (start <= value.size()) {
      std::size_t comma = value.find(',', start);
      if (comma == std::string::npos) comma = value.size();
      std::string part = value.substr(start, comma - start);
      part.erase(0, part.find_first_not_of(" \t"));
      part.erase(part.find_last_not_of(" \t") + 1);
      if (!part.empty()) split.push_back(part);
      start = comma + 1;
    }
  }
  return split;
}

ChannelTarget ResolveTarget(const std::vector<std::string>& servers) {
  std::vector<std::string> list = SplitServerList(servers);
  if (list.empty()) throw UsageError("--server: no server given");
  ChannelTarget target;
  if (std::any_of(list.begin(), list.end(), HasScheme)) {
    if (list.size() != 1) {
      throw UsageError(Cat("--server: a name with a scheme ('", list[0],
                           "', ...) must be the only server; list plain host:port values or "
                           "use one dns:/// name"));
    }
    target.target = list[0];
    target.endpoints = list;
    // The host of dns:///host:port or dns://authority/host:port, for TLS name checks.
    std::string rest = list[0].substr(list[0].find(':') + 1);
    if (rest.rfind("//", 0) == 0) rest = rest.substr(rest.find('/', 2) + 1);
    target.tls_host = rest.substr(0, rest.rfind(':'));
    return target;
  }
  std::vector<HostPort> parsed;
  for (const std::string& server : list)
    parsed.push_back(ParseHostPort(server));
  target.tls_host = parsed[0].host;
  if (list.size() == 1) {
    target.target = list[0];
    target.endpoints = list;
    return target;
  }
  int family = AF_UNSPEC;
  std::vector<std::string> addresses;
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    int usable = 0;
    for (const auto& [address_family, address] : Resolve(parsed[i].host)) {
      if (family == AF_UNSPEC) family = address_family;
      // gRPC's ipv4:/ipv6: targets take one family; a host with both keeps the first family's.
      if (address_family != family) continue;
      ++usable;
      std::string endpoint = address_family == AF_INET6 ? Cat("[", address, "]:", parsed[i].port)
                                                        : Cat(address, ":", parsed[i].port);
      if (std::find(addresses.begin(), addresses.end(), endpoint) == addresses.end()) {
        addresses.push_back(endpoint);
      }
    }
    if (usable == 0) {
      throw UsageError(Cat("--server '", list[i],
                           "': servers in one list must all have IPv4 or "
                           "all IPv6 addresses; use a dns:/// name for mixed families"));
    }
  }
  target.target = (family == AF_INET6 ? "ipv6:" : "ipv4:");
  for (std::size_t i = 0; i < addresses.size(); ++i) {
    target.target += (i ? "," : "") + addresses[i];
  }
  target.endpoints = addresses;
  return target;
}

}  // namespace graspd::client
