#pragma once
// The library's observer for Python: the user's progress callback (or the default display) and
// Ctrl-C, each with the GIL taken, at most every 0.1 s (and at the start and end of every loop);
// notes go to logging.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>

#include "pipeline/observer.hpp"

namespace stinr::py_bridge {

namespace py = pybind11;

// progress=None's display on stderr: a tqdm bar per loop when tqdm is installed, else a line
// per loop at its start, at most every second, and at its end. Called with the GIL held.
class DefaultProgress {
 public:
  enum class Event { Begin, Step, End };

  void show(Event e, const std::string& label, int it, int total, double loss) {
    if (!tried_) {
      tried_ = true;
      try {
        tqdm_ = py::module_::import("tqdm").attr("tqdm");
      } catch (py::error_already_set&) {
        tqdm_ = py::none();
      }
    }
    const std::string loss_text = loss >= 0 ? "loss " + format_loss(loss) : std::string();
    if (!tqdm_.is_none()) {
      if (e == Event::Begin) {
        close();
        bar_ = tqdm_(py::arg("total") = total, py::arg("desc") = label, py::arg("file") = py::module_::import("sys").attr("stderr"),
                     py::arg("leave") = true, py::arg("dynamic_ncols") = true);
        return;
      }
      if (bar_.is_none()) return;
      bar_.attr("update")(it - bar_.attr("n").cast<int>());
      if (!loss_text.empty()) bar_.attr("set_postfix_str")(loss_text);
      if (e == Event::End) close();
      return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (e == Event::Step && it != total && now - last_line_ < std::chrono::seconds(1)) return;
    last_line_ = now;
    py::module_::import("sys").attr("stderr").attr("write")("stinr: " + label + ": step " + std::to_string(it) + " of " +
                                                           std::to_string(total) + (loss_text.empty() ? "" : ", " + loss_text) + "\n");
  }

  ~DefaultProgress() {
    if (!bar_.is_none()) {
      py::gil_scoped_acquire gil;
      close();
    }
  }

 private:
  static std::string format_loss(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
  }
  void close() {
    if (bar_.is_none()) return;
    try {
      bar_.attr("close")();
    } catch (py::error_already_set&) {
    }
    bar_ = py::none();
  }

  bool tried_ = false;
  py::object tqdm_ = py::none(), bar_ = py::none();
  std::chrono::steady_clock::time_point last_line_{};
};

// progress: a callable (label, iteration, total, loss or None), None (the default display) or
// False (nothing shown).
struct PyObserver {
  py::object callback;
  bool shown = false;  // progress=None: DefaultProgress
  DefaultProgress display;
  std::atomic<bool> interrupt{false};
  bool keyboard = false;  // the interrupt came from Ctrl-C
  std::string callback_error;  // or from an exception in the callback
  std::string label;
  int total = 0, last_it = 0;
  double last_loss = -1;
  std::chrono::steady_clock::time_point last{};
  pipeline::Observer o;
  using Event = DefaultProgress::Event;

  void call(Event e, int it, double loss, bool force) {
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
    if (shown) {
      try {
        display.show(e, label, it, total, loss);
      } catch (py::error_already_set&) {  // a display that fails (a closed stderr) shows nothing more
        shown = false;
      }
    } else if (!callback.is_none()) {
      try {
        callback(label, it, total, loss >= 0 ? py::object(py::float_(loss)) : py::object(py::none()));
      } catch (py::error_already_set& e) {  // an exception in the callback stops the run
        callback_error = e.what();
        interrupt = true;
      }
    }
  }

  explicit PyObserver(py::object cb) {
    if (cb.is_none()) shown = true, callback = py::none();
    else if (py::isinstance<py::bool_>(cb) && !cb.cast<bool>()) callback = py::none();
    else if (PyCallable_Check(cb.ptr())) callback = std::move(cb);
    else throw py::type_error("progress=" + py::repr(cb).cast<std::string>() + ": expected a callable, None (shown on stderr) or False");
    o.begin = [this](const std::string& l, int t) {
      label = l, total = t, last_it = 0, last_loss = -1;
      call(Event::Begin, 0, -1, true);
    };
    o.step = [this](int it, double loss) {
      last_it = it;
      if (loss >= 0) last_loss = loss;
      call(it == total ? Event::End : Event::Step, it, loss, it == total);
    };
    o.end = [this] {  // a loop that stopped early still reports where it ended
      if (last_it != total) call(Event::End, last_it, last_loss, true);
    };
    // Notes (the plan's reasons, rollbacks, early stops) to logging; a warning (a checkpoint that
    // could not be written) as a UserWarning, which Python shows by default.
    o.message = [this](const std::string& m) {
      py::gil_scoped_acquire gil;
      try {
        if (m.rfind("warning: ", 0) == 0)
          py::module_::import("warnings").attr("warn")(m.substr(9), py::module_::import("builtins").attr("UserWarning"));
        else
          py::module_::import("logging").attr("getLogger")("stinr").attr("info")(m);
      } catch (py::error_already_set&) {
      }
    };
    o.interrupt = &interrupt;
  }
};

}  // namespace stinr::py_bridge
