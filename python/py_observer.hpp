#pragma once
// The library's observer for Python: the user's progress callback and Ctrl-C, each with the GIL
// taken, at most every 0.1 s (and at the start and end of every loop); notes go to logging.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <string>

#include "pipeline/observer.hpp"

namespace stinr::py_bridge {

namespace py = pybind11;

struct PyObserver {
  py::object callback;
  std::atomic<bool> interrupt{false};
  bool keyboard = false;  // the interrupt came from Ctrl-C
  std::string callback_error;  // or from an exception in the callback
  std::string label;
  int total = 0, last_it = 0;
  double last_loss = -1;
  std::chrono::steady_clock::time_point last{};
  pipeline::Observer o;

  void call(int it, double loss, bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last < std::chrono::milliseconds(100)) return;
    last = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {  // Ctrl-C: stop at the next step
      PyErr_Clear();
      keyboard = true;
      interrupt = true;
      return;
    }
    if (!callback.is_none()) {
      try {
        callback(label, it, total, loss >= 0 ? py::object(py::float_(loss)) : py::object(py::none()));
      } catch (py::error_already_set& e) {  // an exception in the callback stops the run
        callback_error = e.what();
        interrupt = true;
      }
    }
  }

  explicit PyObserver(py::object cb) : callback(std::move(cb)) {
    o.begin = [this](const std::string& l, int t) {
      label = l, total = t, last_it = 0, last_loss = -1;
      call(0, -1, true);
    };
    o.step = [this](int it, double loss) {
      last_it = it;
      if (loss >= 0) last_loss = loss;
      call(it, loss, it == total);
    };
    o.end = [this] {  // a loop that stopped early still reports where it ended
      if (last_it != total) call(last_it, last_loss, true);
    };
    o.message = [this](const std::string& m) {  // notes (the plan's reasons, rollbacks, early stops) to logging
      py::gil_scoped_acquire gil;
      try {
        py::module_::import("logging").attr("getLogger")("stinr").attr("info")(m);
      } catch (py::error_already_set&) {
      }
    };
    o.interrupt = &interrupt;
  }
};

}  // namespace stinr::py_bridge
