#include "client/console_progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "client/exit_codes.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "--:--";
  auto total = static_cast<int64_t>(seconds + 0.5);
  char text[32];
  if (total >= 3600) {
    std::snprintf(text, sizeof(text), "%lld:%02lld:%02lld", static_cast<long long>(total / 3600),
                  static_cast<long long>(total / 60 % 60), static_cast<long long>(total % 60));
  } else {
    std::snprintf(text, sizeof(text), "%lld:%02lld", static_cast<long long>(total / 60),
                  static_cast<long long>(total % 60));
  }
  return text;
}

int TerminalWidth(std::FILE* out) {
  winsize size{};
  if (ioctl(fileno(out), TIOCGWINSZ, &size) == 0 && size.ws_col > 20) return size.ws_col;
  return 80;
}

}  // namespace

ProgressStyle ChooseProgressStyle(std::string_view flag, bool is_terminal) {
  if (flag == "auto") return is_terminal ? ProgressStyle::kBar : ProgressStyle::kLines;
  if (flag == "bar") return ProgressStyle::kBar;
  if (flag == "lines") return ProgressStyle::kLines;
  if (flag == "none") return ProgressStyle::kNone;
  throw UsageError(Cat("--progress '", flag, "': expected auto, bar, lines or none"));
}

ConsoleProgress::ConsoleProgress(const CampaignPlan& plan, ProgressStyle style, int total,
                                 int already_done, std::FILE* out)
    : plan_(plan),
      style_(style),
      out_(out),
      total_(total),
      finished_(already_done),
      started_with_(already_done),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

std::string ConsoleProgress::Describe(const WorkItem& item) const {
  return Cat(plan_.ObjectName(item), " / ", plan_.StyleName(item), " pose ",
             plan_.poses[item.pose_index].id, " mu ", item.friction, " [", item.key.substr(0, 12),
             "]");
}

void ConsoleProgress::Message(const std::string& line) {
  if (style_ == ProgressStyle::kNone) return;
  if (style_ == ProgressStyle::kBar && drawn_) std::fputs("\r\x1b[K", out_);
  std::fprintf(out_, "%s\n", line.c_str());
  if (style_ == ProgressStyle::kBar) Redraw(true);
  std::fflush(out_);
}

void ConsoleProgress::OnItemDone(const WorkItem& item, const ItemResult& result) {
  ++finished_;
  trials_ += result.candidates;
  held_ += result.held;
  if (style_ == ProgressStyle::kLines) {
    std::string note = result.candidates == 0 && !result.plan_note.empty()
                           ? Cat(" (no candidates: ", result.plan_note, ")")
                           : "";
    Message(Cat("[", finished_, "/", total_, "] done ", Describe(item), ": held ", result.held, "/",
                result.candidates, note, Cat(" in ", result.wall_s, " s")));
  } else {
    Redraw(false);
  }
}

void ConsoleProgress::OnItemFailed(const WorkItem& item, const std::string& error) {
  ++finished_;
  ++failed_;
  Message(Cat("[", finished_, "/", total_, "] FAILED ", Describe(item), ": ", error));
}

void ConsoleProgress::OnRetry(const WorkItem& item, int attempt, const std::string& status,
                              double delay_s) {
  ++retries_;
  char delay[32];
  std::snprintf(delay, sizeof(delay), "%.2f", delay_s);
  Message(Cat("retry ", Describe(item), " after attempt ", attempt, " (", status, ") in ", delay,
              " s"));
}

void ConsoleProgress::OnTick() {
  if (style_ == ProgressStyle::kBar) Redraw(false);
}

void ConsoleProgress::Redraw(bool force) {
  if (style_ != ProgressStyle::kBar) return;
  auto now = std::chrono::steady_clock::now();
  if (!force && drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int this_run = finished_ - started_with_;
  const double rate = elapsed > 0.0 ? this_run / elapsed : 0.0;
  const double eta = rate > 0.0 ? (total_ - finished_) / rate : -1.0;
  const double fraction = total_ > 0 ? static_cast<double>(finished_) / total_ : 1.0;
  char stats[200];
  std::snprintf(stats, sizeof(stats),
                " %d/%d %3.0f%% | held %lld/%lld | failed %d | retries %d | %.2f items/s | "
                "ETA %s",
                finished_, total_, 100.0 * fraction, static_cast<long long>(held_),
                static_cast<long long>(trials_), failed_, retries_, rate, Duration(eta).c_str());
  const int width =
      std::clamp(TerminalWidth(out_) - static_cast<int>(std::strlen(stats)) - 3, 10, 40);
  const int filled = static_cast<int>(fraction * width + 0.5);
  std::string bar = "\r[" + std::string(static_cast<std::size_t>(filled), '#') +
                    std::string(static_cast<std::size_t>(width - filled), '.') + "]" + stats +
                    "\x1b[K";
  std::fputs(bar.c_str(), out_);
  std::fflush(out_);
  drawn_ = true;
}

void ConsoleProgress::Finish() {
  if (style_ == ProgressStyle::kBar) {
    Redraw(true);
    std::fputs("\n", out_);
    std::fflush(out_);
  }
}

}  // namespace graspd::client
