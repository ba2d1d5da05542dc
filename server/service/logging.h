// graspd/server/service/logging.h: structured logs, one JSON object per line on stderr.
//
//   Log(LogLevel::kInfo, "listening", {{"address", "127.0.0.1:5000"}});
// writes {"ts":"2026-12-12T11:50:00.123Z","level":"info","msg":"listening","address":"..."}.
// Thread-safe; lines are never interleaved. Values are strings or numbers.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace graspd::service {

enum class LogLevel { kDebug, kInfo, kWarning, kError };

using LogValue = std::variant<std::string, double, long long, bool>;
using LogField = std::pair<std::string_view, LogValue>;

void Log(LogLevel level, std::string_view message, std::initializer_list<LogField> fields = {});

// Lines below this level are dropped (default kInfo).
void SetLogLevel(LogLevel level);

// JSON string escaping (quotes included), exposed for tests.
std::string JsonQuote(std::string_view text);

}  // namespace graspd::service
