// graspd/client/exit_codes.h: graspctl's exit codes and the error type that carries one.
//
// Scripts rely on these numbers; they are part of graspctl's interface (README, --help) and
// must not be renumbered. Every failure inside graspctl is a CommandError (or is turned into
// one at the top level) so main() has one place that maps failures to codes.
#pragma once

#include <stdexcept>
#include <string>

namespace graspd::client {

inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 1;             // bad flags, bad campaign or object file
inline constexpr int kExitRpc = 2;               // an RPC failed (status printed) or not SERVING
inline constexpr int kExitCampaignFailures = 3;  // campaign finished, some items failed
inline constexpr int kExitLocalServer = 4;       // the local graspd could not be found/started
inline constexpr int kExitDatabase = 5;          // results database unusable or holds another
                                                 // campaign (use a new --db or --force)
inline constexpr int kExitInterrupted = 130;     // SIGINT/SIGTERM; finished items are kept

// A failure with the exit code graspctl should end with.
class CommandError : public std::runtime_error {
 public:
  CommandError(int exit_code, const std::string& message)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

// Shorthands for the common kinds.
inline CommandError UsageError(const std::string& message) {
  return CommandError(kExitUsage, message);
}
inline CommandError DatabaseError(const std::string& message) {
  return CommandError(kExitDatabase, message);
}

}  // namespace graspd::client
