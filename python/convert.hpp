#pragma once
// Between numpy and the library: arrays to and from Videos, the library's JSON and metrics as
// Python objects, and reconstruct()'s keyword arguments read strictly into the method's options.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <type_traits>

#include "core/json.hpp"
#include "core/metrics.hpp"
#include "core/video.hpp"
#include "pipeline/reconstruct.hpp"

namespace stinr::py_bridge {

namespace py = pybind11;

// A numpy array as a Video. `what` names the argument in errors. 2-D: one grey frame; 3-D:
// H x W x C when the last axis is 1 or 3 and as_frames is false, else frames x H x W; 4-D:
// frames x H x W x C.
Video to_video(const py::handle& obj, const std::string& what, bool as_frames);

// A Video as a C-contiguous frames x H x W x C array over a buffer the array keeps alive (the
// Video's own for one channel, an interleaved copy for more).
py::array to_array(Video v);

py::object json_to_py(const Json& j);
py::dict metrics_dict(const VideoMetrics& m);

// The method's options from the keyword arguments, by the library's table
// (pipeline/option_table.hpp): one it does not take is a TypeError listing those it does.
pipeline::Options options_from(const std::string& method, py::dict kw);

// A keyword's value, read strictly: TypeError naming the keyword when it is not of the option's
// type (a bool is not a number, 20.5 and '20' are not integers, 'yes' is not a bool), ValueError
// for a negative unsigned value (seed=-1); None is "not given".
template <class T>
std::optional<T> take(py::dict& kw, const char* key) {
  if (!kw.contains(key)) return std::nullopt;
  py::object v = kw[key];
  PyDict_DelItemString(kw.ptr(), key);
  if (v.is_none()) return std::nullopt;
  const std::string shown = std::string(key) + "=" + py::repr(v).cast<std::string>();
  const bool is_bool = PyBool_Check(v.ptr()) || (py::hasattr(v, "dtype") && py::str(v.attr("dtype")).cast<std::string>() == "bool");
  const bool is_text = PyUnicode_Check(v.ptr()) || PyBytes_Check(v.ptr());
  if constexpr (std::is_same_v<T, bool>) {
    if (!is_bool) throw py::type_error(shown + ": expected True or False");
    return v.cast<bool>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!PyUnicode_Check(v.ptr())) throw py::type_error(shown + ": expected a string");
    return v.cast<std::string>();
  } else if constexpr (std::is_integral_v<T>) {
    if (is_bool || is_text || !PyIndex_Check(v.ptr())) throw py::type_error(shown + ": expected an integer");
    const py::int_ i(v);
    if (std::is_unsigned_v<T> && i < py::int_(0)) throw py::value_error(shown + ": must be a non-negative integer");
    try {
      return i.cast<T>();
    } catch (const py::cast_error&) {
      throw py::value_error(shown + ": out of range");
    }
  } else {
    if (is_bool || is_text) throw py::type_error(shown + ": expected a number");
    try {
      return T(v.cast<double>());
    } catch (const py::cast_error&) {
      throw py::type_error(shown + ": expected a number");
    }
  }
}

}  // namespace stinr::py_bridge
