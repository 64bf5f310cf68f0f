// Hand-written: a one-line, redrawn-in-place status is simpler to write than to
// adapt a progress-bar library to (the run count, the solver's running mean
// and the ETA all come from the library's callback).
#include "progress.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace cli {

namespace {

std::string duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "-";
  const auto total = static_cast<long long>(seconds + 0.5);
  if (total >= 3600)
    return fmt::format("{}:{:02}:{:02}", total / 3600, (total / 60) % 60, total % 60);
  return fmt::format("{}:{:02}", total / 60, total % 60);
}

std::string mean_text(double mean) {
  return std::isfinite(mean) ? fmt::format("{:.3f}", mean) : "-";
}

}  // namespace

int print_progress(const lbc_progress* p, void* payload) {
  auto* state = static_cast<ProgressState*>(payload);
  const bool last = p->done == p->total;
  if (state->plain && !last && p->elapsed_s - state->last_print < 2.0) return 0;
  state->last_print = p->elapsed_s;
  const std::string point = p->point[0] ? fmt::format(" · {}", p->point) : "";
  const std::string failed = p->failed > 0 ? fmt::format(" · {} failed", p->failed) : "";
  const std::string line =
      fmt::format("[ {}/{} ] {}{} · mean {} ({} runs){} · ETA {}", p->done, p->total, p->solver,
                  point, mean_text(p->running_mean), p->solver_runs, failed, duration(p->eta_s));
  if (state->tty)
    std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), last ? "\n" : "");
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
  return 0;
}

}  // namespace cli
