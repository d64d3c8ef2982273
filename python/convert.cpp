#include "convert.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/settings.hpp"
#include "pipeline/option_table.hpp"

namespace stinr::py_bridge {

using Array = py::array_t<float, py::array::c_style | py::array::forcecast>;

Video to_video(const py::handle& obj, const std::string& what, bool as_frames) {
  // Complex values would lose their imaginary part and objects be converted one by one:
  // refused, as are dates and raw bytes.
  if (py::hasattr(obj, "dtype")) {
    const std::string kind = py::str(obj.attr("dtype").attr("kind")).cast<std::string>();
    if (kind == "c" || kind == "O" || kind == "M" || kind == "m" || kind == "V" || kind == "S" || kind == "U")
      throw py::type_error(what + ": an array of dtype " + py::str(obj.attr("dtype")).cast<std::string>() +
                           ", expected real numbers (integers or floats)");
  }
  Array a = Array::ensure(obj);
  if (!a) throw py::type_error(what + ": expected an array of numbers");
  const auto nd = a.ndim();
  int F = 1, H = 0, W = 0, C = 1;
  if (nd == 2) H = int(a.shape(0)), W = int(a.shape(1));
  else if (nd == 3 && !as_frames && (a.shape(2) == 1 || a.shape(2) == 3)) H = int(a.shape(0)), W = int(a.shape(1)), C = int(a.shape(2));
  else if (nd == 3) F = int(a.shape(0)), H = int(a.shape(1)), W = int(a.shape(2));
  else if (nd == 4) F = int(a.shape(0)), H = int(a.shape(1)), W = int(a.shape(2)), C = int(a.shape(3));
  else throw py::value_error(what + ": expected 2 to 4 dimensions, got " + std::to_string(nd));
  if (C != 1 && C != 3) throw py::value_error(what + ": expected 1 or 3 channels, got " + std::to_string(C));
  if (F < 1 || H < 1 || W < 1) throw py::value_error(what + ": an empty array");
  Video v(Shape{F, C, H, W});
  const float* p = a.data();
  const size_t P = v.shape.plane();
  for (int f = 0; f < F; ++f)
    for (size_t i = 0; i < P; ++i)
      for (int c = 0; c < C; ++c) {
        const float x = p[(size_t(f) * P + i) * size_t(C) + size_t(c)];
        if (!std::isfinite(x)) throw py::value_error(what + ": holds NaN or Inf");
        v.plane(f, c)[i] = x;
      }
  return v;
}

py::array to_array(Video v) {
  const Shape s = v.shape;
  // Planar (F, C, H, W) to numpy's (F, H, W, C), C-contiguous: one channel is that already;
  // more are interleaved once into the array's own buffer.
  auto* owned = new std::vector<float>();
  if (s.channels == 1) {
    *owned = std::move(v.data);
  } else {
    owned->resize(v.data.size());
    const size_t P = s.plane(), C = size_t(s.channels);
    for (int f = 0; f < s.frames; ++f)
      for (size_t c = 0; c < C; ++c) {
        const float* src = v.plane(f, int(c));
        float* dst = owned->data() + size_t(f) * P * C + c;
        for (size_t i = 0; i < P; ++i) dst[i * C] = src[i];
      }
  }
  py::capsule keep(owned, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  return py::array_t<float>({py::ssize_t(s.frames), py::ssize_t(s.height), py::ssize_t(s.width), py::ssize_t(s.channels)},
                            owned->data(), keep);
}

py::object json_to_py(const Json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

py::dict metrics_dict(const VideoMetrics& m) {
  py::dict d;
  d["psnr_mean"] = m.psnr_mean, d["ssim_mean"] = m.ssim_mean, d["scale"] = m.scale;
  // None where the truth has no pixels of the region (a still scene has no moving ones), never a 0.
  auto region = [](const RegionMetrics& r) { return r.pixels > 0 ? py::object(py::float_(r.psnr)) : py::object(py::none()); };
  d["psnr_static"] = region(m.static_region), d["psnr_moving"] = region(m.moving_region);
  py::list psnr, ssim;
  for (const auto& f : m.frames) psnr.append(f.psnr), ssim.append(f.ssim);
  d["psnr"] = psnr, d["ssim"] = ssim;
  return d;
}

pipeline::Options options_from(const std::string& method, py::dict kw) {
  pipeline::Options o;
  o.method = method;
  const auto& m = pipeline::methods();
  if (std::find(m.begin(), m.end(), method) == m.end())
    bad_setting("method", "'" + method + "'", "expected fista, fista-avg, fista-st, admm, wiener, udn or inr");
  for (const py::handle& name : py::list(kw.attr("keys")())) {
    const std::string key = name.cast<std::string>();
    const pipeline::OptionSpec* s = pipeline::find_option(key);
    if (s && std::string(s->name) == "lambda" && key != "lambda_") s = nullptr;  // `lambda` is a Python keyword: lambda_
    if (!s || !pipeline::option_applies(*s, method)) {
      std::string accepted;
      for (const std::string& n : pipeline::options_of(method)) accepted += (accepted.empty() ? "" : ", ") + (n == "lambda" ? "lambda_" : n);
      throw py::type_error("reconstruct(): the option '" + key + "' does not apply to method '" + method + "' (its options: " +
                           accepted + ")");
    }
    std::optional<pipeline::OptionValue> v;
    const char* k = key.c_str();
    switch (pipeline::option_type(*s)) {
      case 0: if (auto x = take<int>(kw, k)) v = *x; break;
      case 1: if (auto x = take<float>(kw, k)) v = *x; break;
      case 2: if (auto x = take<double>(kw, k)) v = *x; break;
      case 3: if (auto x = take<std::string>(kw, k)) v = *x; break;
      case 4: if (auto x = take<bool>(kw, k)) v = *x; break;
      default: if (auto x = take<uint64_t>(kw, k)) v = *x; break;
    }
    if (v) pipeline::set_option(o, *s, *v);
  }
  return o;
}

}  // namespace stinr::py_bridge
