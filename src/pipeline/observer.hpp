#pragma once
// What a reconstruction tells its caller while it runs, and how it is stopped: progress of
// each long loop (begin, step, end), one-line notes (rollbacks, early stops, the plan's
// choices), and an interrupt flag. The library prints nothing; the command line draws a
// progress line on stderr, the Python module calls the user's callback. Any member may be empty.
#include <atomic>
#include <functional>
#include <string>

namespace stinr::pipeline {

struct Observer {
  std::function<void(const std::string& label, int total)> begin;  // a loop of `total` iterations starts
  std::function<void(int iteration, double loss)> step;            // after each; loss < 0: not measured
  std::function<void()> end;
  std::function<void(const std::string&)> message;
  const std::atomic<bool>* interrupt = nullptr;  // set (a signal): the run stops and throws its partial result

  void note(const std::string& m) const {
    if (message) message(m);
  }
  bool stopped() const { return interrupt && interrupt->load(); }
};

// A loop's progress through an Observer: begin on construction, end when it goes out of scope.
class Progress {
 public:
  Progress(const Observer& o, const std::string& label, int total) : o_(o) {
    if (o_.begin) o_.begin(label, total);
  }
  ~Progress() {
    if (o_.end) o_.end();
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void step(int it, double loss) const {
    if (o_.step) o_.step(it, loss);
  }

 private:
  const Observer& o_;
};

}  // namespace stinr::pipeline
