// graspd/server/common/sha256.h: SHA-256 of bytes as lower-case hex, by OpenSSL. Content
// addresses of uploaded objects and the stable keys of campaign work items use it.
#pragma once

#include <string>
#include <string_view>

namespace graspd {

// @throws std::runtime_error if OpenSSL fails (out of memory).
std::string Sha256Hex(std::string_view bytes);

}  // namespace graspd
