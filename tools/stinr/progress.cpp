#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace stinr::cli {

Progress::Progress(std::string label, int total, int every)
    : label_(std::move(label)), total_(total), every_(every > 0 ? every : 1), tty_(isatty(fileno(stderr))),
      t0_(std::chrono::steady_clock::now()) {}

void Progress::update(int it, double loss) {
  if (loss >= 0) last_loss_ = loss;
  if (!tty_ && it % every_ != 0 && it != total_) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const double rate = s > 0 ? it / s : 0, eta = rate > 0 ? (total_ - it) / rate : 0;
  char loss_s[32] = "-";
  if (last_loss_ >= 0) std::snprintf(loss_s, sizeof loss_s, "%.4g", last_loss_);
  std::fprintf(stderr, "%s[%s] it %d/%d  loss %s  %.1f it/s  ETA %.0f s%s", tty_ ? "\r" : "", label_.c_str(), it, total_,
               loss_s, rate, eta, tty_ ? "   " : "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace stinr::cli

namespace stinr::cli {

StderrObserver::StderrObserver(const std::atomic<bool>* interrupt) {
  o_.begin = [this](const std::string& label, int total) {
    progress_ = std::make_unique<Progress>(label, total, std::max(1, total / 10));
  };
  o_.step = [this](int it, double loss) {
    if (progress_) progress_->update(it, loss);
  };
  o_.end = [this] {
    if (progress_) progress_->finish();
    progress_.reset();
  };
  o_.message = [this](const std::string& m) {
    if (progress_) progress_->finish();  // a note starts its own line
    std::fprintf(stderr, "%s\n", m.c_str());
  };
  o_.interrupt = interrupt;
}

}  // namespace stinr::cli
