// graspd/client/output_file.h: the files graspctl writes (CSV and JSON exports, reports).
//
// A campaign may run for hours before it writes them, so their paths are checked before it
// starts; and each is written whole or not at all, so a failure (a full disk) leaves the old
// file or none, never half a file.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <string_view>

#include "client/exit_codes.h"

namespace graspd::client {

// Why graspctl could not write `path` later ("" when it can): a missing folder, a folder that
// is not writable, a folder in its place. "" and "-" (stdout) pass. Leaves nothing behind.
std::string WhyNotWritable(const std::string& path);
// @throws CommandError(exit_code) "FLAG 'PATH': why" when WhyNotWritable has a reason.
void CheckOutputWritable(const std::string& path, std::string_view flag,
                         int exit_code = kExitUsage);

// Writes `path` with `write`: to PATH.partial beside it, renamed over PATH once complete. "-"
// is stdout; an existing file that is not a regular one (/dev/null, a pipe) is written
// directly. @throws CommandError(kExitUsage) naming the path.
void WriteOutputFile(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace graspd::client
