// The Python module `stinr`: the library's reconstruct, simulate, plan, evaluate and device list
// on numpy arrays. Arrays are frames x H x W x channels float32 (or H x W, H x W x C, F x H x W),
// the layout numpy users hold; results come back C-contiguous in that layout. The work runs with
// the GIL released; the progress display (or callback) and Ctrl-C are served between steps.
#include <climits>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <set>
#include <tuple>
#include <type_traits>

#include "backend/select.hpp"
#include "convert.hpp"
#include "py_observer.hpp"
#include "core/error.hpp"
#include "core/metrics.hpp"
#include "core/settings.hpp"
#include "core/version.hpp"
#include "io/dataset.hpp"
#include "io/prepare_settings.hpp"
#include "pipeline/option_table.hpp"
#include "pipeline/reconstruct.hpp"
#include "pipeline/result_json.hpp"
#include "run/checkpoint_file.hpp"
#include "run/checkpointed.hpp"
#include "plan/plan.hpp"
#include "plan/plan_json.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

namespace py = pybind11;
using namespace stinr;

namespace {

using namespace stinr::py_bridge;

// reconstruct()'s docstring, its options by method from the library's table.
const std::string& reconstruct_doc() {
  static const std::string d = [] {
    std::string t =
        "Reconstruct a video from DiffuserCam measurements.\n\n"
        "psf: H x W or H x W x C, any normalisation. meas: F x H x W (x C), background removed, any scale.\n"
        "method: fista | fista-avg | fista-st | admm | wiener | udn | inr. Options by method (all optional; what each does:\n"
        "docs/options.md, the same table as `stinr reconstruct --help`):\n";
    for (const std::string& m : pipeline::methods()) {
      std::string line = "  " + m + ":";
      for (const std::string& n : pipeline::options_of(m)) line += " " + (n == "lambda" ? std::string("lambda_") : n) + ",";
      line.pop_back();
      t += line + "\n";
    }
    t += "device: auto | cpu | vulkan | index | name. progress: None (default) shows it on stderr (a tqdm bar\n"
         "when tqdm is installed), False nothing, a callable progress(label, iteration, total, loss or None) is\n"
         "called at most every 0.1 s (raising in it stops the run). truth: frames like meas, for .info['quality'] and\n"
         "the loss history's PSNR/SSIM. weights: 0/1 per measurement value (0: left out).\n"
         "checkpoint: a file (new) the INR's or fista-st's state is written to every checkpoint_every steps (default: about\n"
         "every minute of work) and when the run is stopped; removed when it completes. resume=True continues\n"
         "from it with the same inputs (its options are the checkpoint's), ending with the same bits. Returns a\n"
         "Reconstruction (a float32 ndarray F x H x W x C).";
    return t;
  }();
  return d;
}

py::object g_result_type;  // stinr.Reconstruction, a numpy.ndarray subclass with attributes

py::object result_to_py(pipeline::Result r, const pipeline::Options& o) {
  // The library's record of the run, the keys of `stinr reconstruct`'s metrics.json, and the
  // quality against truth in full (every frame's PSNR and SSIM).
  py::dict info = json_to_py(pipeline::result_json(r, o));
  if (r.quality) info["quality"] = metrics_dict(*r.quality);
  py::object arr = to_array(std::move(r.frames)).attr("view")(g_result_type);
  arr.attr("method") = r.method;
  arr.attr("solver") = r.solver;
  arr.attr("motion") = r.motion.data.empty() ? py::object(py::none()) : py::object(to_array(std::move(r.motion)));
  py::dict loss;
  const char* keys[] = {"batch", "iteration", "seconds", "data_residual", "objective", "psnr", "ssim", "held_out"};
  std::vector<std::vector<double>> cols(8);
  for (const auto& p : r.loss) {
    const double v[] = {double(p.batch), double(p.iteration), p.seconds, p.data_residual, p.objective, p.psnr, p.ssim, p.held_out};
    for (int k = 0; k < 8; ++k) cols[size_t(k)].push_back(v[k]);
  }
  for (int k = 0; k < 8; ++k) loss[keys[k]] = py::array_t<double>(py::ssize_t(cols[size_t(k)].size()), cols[size_t(k)].data());
  arr.attr("loss") = loss;
  arr.attr("plan") = r.plan ? json_to_py(plan_json(*r.plan)) : py::object(py::none());
  arr.attr("info") = info;
  return arr;
}

// A path argument (str or os.PathLike) as a string.
std::string fspath(const py::object& p) { return py::str(py::module_::import("os").attr("fspath")(p)).cast<std::string>(); }

// numpy's shape of an argument, as Python prints it: "(6, 48, 64)".
std::string shape_text(const py::handle& obj) { return py::str(py::module_::import("numpy").attr("shape")(obj)).cast<std::string>(); }

// The arguments' shapes against each other in numpy's order (frames, height, width, channels),
// before the library's own checks, which speak its frames x channels x H x W.
void check_shapes(const py::object& psf, const Video& p, const py::object& meas, const Video& m, const py::object& truth,
                  const Video& t, const py::object& weights, const Video& w) {
  const Shape &ps = p.shape, &ms = m.shape;
  const std::string hw = "(" + std::to_string(ms.height) + ", " + std::to_string(ms.width) + ")";
  if (ps.height != ms.height || ps.width != ms.width)
    throw py::value_error("psf " + shape_text(psf) + ": its height and width must be meas's " + hw + " (meas " + shape_text(meas) +
                          ": frames, height, width[, channels])");
  if (ps.channels != 1 && ps.channels != ms.channels)
    throw py::value_error("psf " + shape_text(psf) + ": " + std::to_string(ps.channels) + " channels, meas " + shape_text(meas) +
                          " has " + std::to_string(ms.channels) + ": give a mono PSF or one channel per measurement channel");
  for (const auto& [name, obj, v] : {std::tuple<const char*, const py::object&, const Video&>{"truth", truth, t}, {"weights", weights, w}}) {
    if (obj.is_none()) continue;
    if (!(v.shape == ms))
      throw py::value_error(std::string(name) + " " + shape_text(obj) + ": must have meas's shape " + shape_text(meas));
  }
}

OpenedBackend open(const std::string& device) {
  BackendRequest req;
  req.device = device;
  return open_backend(req);
}

py::object py_reconstruct(py::object psf, py::object meas, const std::string& method, const std::string& device,
                       py::object progress, py::object truth, py::object weights, bool history, py::object checkpoint,
                       std::optional<int> checkpoint_every, bool resume, py::kwargs kw) {
  if (resume && py::len(kw) > 0)
    throw py::type_error("reconstruct(): resume=True takes the method's options from the checkpoint; give none (got '" +
                         py::str(py::list(kw.attr("keys")())[0]).cast<std::string>() + "')");
  pipeline::Options o = options_from(method, py::dict(kw));
  pipeline::check_options(o);
  o.history = history;
  const Video p = to_video(psf, "psf", false), m = to_video(meas, "meas", true);
  if (!truth.is_none()) o.truth = to_video(truth, "truth", true);
  if (!weights.is_none()) o.weights = to_video(weights, "weights", true);
  check_shapes(psf, p, meas, m, truth, o.truth, weights, o.weights);
  run::CheckpointSpec ck;
  if (!checkpoint.is_none()) ck.path = fspath(checkpoint);
  if (checkpoint_every && ck.path.empty()) throw py::type_error("reconstruct(): checkpoint_every needs checkpoint=PATH");
  if (checkpoint_every && *checkpoint_every < 0) throw py::value_error("checkpoint_every=" + std::to_string(*checkpoint_every) + ": must be >= 0 (0: never)");
  ck.every = checkpoint_every;
  ck.resume = resume;
  ck.inputs_hash = run::hash_videos({&p, &m, o.weights.data.empty() ? nullptr : &o.weights});
  run::plan_checkpoint_file(ck, o);  // refusals before any work
  PyObserver obs(progress);
  pipeline::Result r;
  bool stopped = false;
  {
    py::gil_scoped_release nogil;
    OpenedBackend be = open(device);
    try {
      r = run::reconstruct_checkpointed(*be.backend, p, m, o, ck, obs.o);
    } catch (const pipeline::InrInterrupted&) {
      stopped = true;
    } catch (const pipeline::BaselineInterrupted&) {
      stopped = true;
    }
  }
  if (stopped) {
    if (obs.keyboard) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
      throw py::error_already_set();
    }
    throw std::runtime_error("reconstruct(): stopped because the progress callback raised: " + obs.callback_error +
                             (ck.path.empty() ? std::string() : "; the state is in " + ck.path + ", resume=True continues it"));
  }
  return result_to_py(std::move(r), o);
}

py::dict py_simulate(const std::string& scene, int frames, std::pair<int, int> size, double photons, int channels, uint64_t seed,
                  py::object psf, double read_noise, int bits, const std::string& device) {
  if (!(photons > 0)) bad_setting("photons", num(photons), "must be > 0");
  Video truth, h;
  {
    truth = render_scene(scene, frames, channels, size.first, size.second, seed);
    h = psf.is_none() ? microlens_psf(size.first, size.second, channels, seed) : to_video(psf, "psf", false);
  }
  SensorModel sensor;
  sensor.photons = photons, sensor.read_noise = read_noise, sensor.bits = bits;
  Simulation sim;
  {
    py::gil_scoped_release nogil;
    OpenedBackend be = open(device);
    sim = stinr::simulate(*be.backend, truth, h, sensor, seed + 1);
  }
  py::dict d;
  d["truth"] = to_array(std::move(sim.truth));
  d["psf"] = to_array(std::move(sim.psf)).attr("__getitem__")(0);
  d["meas"] = to_array(std::move(sim.sensor.counts));
  d["motion"] = to_array(scene_motion(scene, frames, size.first, size.second, seed));
  d["photon_scale"] = sim.sensor.photon_scale;
  return d;
}

// load()'s docstring, its keywords from the library's description of the preprocessing.
const std::string& load_doc() {
  static const std::string d = [] {
    std::string t =
        "Read a PSF and measurements (PNG, TIFF pages, .npy, or a folder of frames) and prepare them as `stinr reconstruct`\n"
        "does, in this order: packed raw unpacked, dark frame, Bayer demosaic, background, channel order, flip, downsampling; the PSF to sum 1 per channel (a\n"
        "PSF stack averaged). Keywords:\n";
    for (const PrepareSettingSpec& s : prepare_setting_specs()) t += "  " + std::string(s.keyword) + ": " + s.doc + "\n";
    t += "Returns a dict: psf (H, W, C), meas (F, H, W, C), weights (0 at saturated values, or None), saturated (their\n"
         "count), psf_saturated, psf_frames, bayer_from_file (a DNG's CFA pattern, used when bayer is not given). Saturated values are also said as a UserWarning.";
    return t;
  }();
  return d;
}

py::dict py_load(const py::object& psf, const py::object& meas, const std::string& background, const py::object& bg_region,
                 const py::object& dark, std::optional<int> downsample, std::optional<int> psf_downsample, const std::string& flip,
                 bool bgr, const std::string& bayer, std::optional<int> bit_depth, const std::string& raw_packing,
                 std::optional<int> raw_width) {
  PrepareSettings s;
  s.bg = background, s.flip = flip, s.bgr = bgr, s.downsample = downsample, s.psf_downsample = psf_downsample;
  s.bayer = bayer, s.bit_depth = bit_depth, s.raw_packing = raw_packing, s.raw_width = raw_width;
  if (!bg_region.is_none()) s.bg_region = bg_region.cast<std::vector<int>>();
  if (!dark.is_none()) s.dark = fspath(dark);
  const DataPair d = load_pair(fspath(psf), fspath(meas), prepare_options(s, SettingNames::Keywords));
  auto warn = [](const std::string& m) {
    if (PyErr_WarnEx(PyExc_UserWarning, m.c_str(), 2) < 0) throw py::error_already_set();  // warnings as errors
  };
  if (d.psf_saturated > 1)
    warn(std::to_string(d.psf_saturated) + " PSF value(s) are saturated: the PSF's brightest caustics are clipped, which blurs "
         "the reconstruction; capture it with a shorter exposure");
  if (d.saturated > 0)
    warn(std::to_string(d.saturated) + " measurement value(s) are saturated (stored at the file's full scale): weights is 0 there");
  py::dict out;
  out["psf"] = to_array(d.psf).attr("__getitem__")(0);
  out["meas"] = to_array(d.meas);
  out["weights"] = d.weights.data.empty() ? py::object(py::none()) : py::object(to_array(d.weights));
  out["saturated"] = d.saturated;
  out["psf_saturated"] = d.psf_saturated;
  out["psf_frames"] = d.psf_frames;
  // The Bayer pattern the files stated (a DNG's CFA pattern) when none was given, else None.
  out["bayer_from_file"] = d.bayer_from_file.empty() ? py::object(py::none()) : py::object(py::str(d.bayer_from_file));
  return out;
}

}  // namespace

namespace {

// Library errors as Python's: bad input a ValueError, an interrupt a KeyboardInterrupt, the
// rest RuntimeError.
void register_errors() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const stinr::Error& e) {
      switch (e.kind()) {
        case ErrorKind::BadInput: PyErr_SetString(PyExc_ValueError, e.what()); break;
        case ErrorKind::Interrupted: PyErr_SetString(PyExc_KeyboardInterrupt, e.what()); break;
        default: PyErr_SetString(PyExc_RuntimeError, e.what()); break;
      }
    }
  });
}

// stinr.Reconstruction: a numpy.ndarray subclass whose instances carry the run's attributes.
void define_result_type(py::module_& m) {
  py::object ndarray = py::module_::import("numpy").attr("ndarray");
  py::dict ns;
  ns["__module__"] = "stinr";
  ns["__doc__"] =
      "A reconstruction: frames x H x W x C float32 (numpy.ndarray), with .method, .solver (what ran), .motion "
      "(frames x H x W x 2 or None), .loss (dict of arrays), .plan (dict or None) and .info (dict).";
  g_result_type = py::reinterpret_borrow<py::object>(reinterpret_cast<PyObject*>(&PyType_Type))("Reconstruction",
                                                                                                py::make_tuple(ndarray), ns);
  m.attr("Reconstruction") = g_result_type;
}

// reconstruct and simulate.
void define_runs(py::module_& m) {
  m.def("reconstruct", &py_reconstruct, py::arg("psf"), py::arg("meas"), py::arg("method") = "inr", py::kw_only(),
        py::arg("device") = "auto", py::arg("progress") = py::none(), py::arg("truth") = py::none(),
        py::arg("weights") = py::none(), py::arg("history") = true, py::arg("checkpoint") = py::none(),
        py::arg("checkpoint_every") = py::none(), py::arg("resume") = false,
        reconstruct_doc().c_str());
  m.def("simulate", &py_simulate, py::kw_only(), py::arg("scene") = "hydra", py::arg("frames") = 10,
        py::arg("size") = std::pair<int, int>{64, 64}, py::arg("photons") = 10.0, py::arg("channels") = 1,
        py::arg("seed") = 1, py::arg("psf") = py::none(), py::arg("read_noise") = 0.0, py::arg("bits") = 16,
        py::arg("device") = "auto",
        "Simulate a built-in scene through a PSF (the built-in microlens caustic by default) and a Poisson sensor. "
        "Returns a dict: truth (F x H x W x C, [0, 1]), psf (H x W x C, sum 1), meas (counts), motion (F x H x W x 2, "
        "pixels to frame 0), photon_scale.");
}

// plan, evaluate, load and devices.
void define_data(py::module_& m) {
  m.def(
      "plan",
      [](py::object meas, py::object saturated) {
        // A count: an int, not True or False (as every integer keyword); one beyond 64 bits is
        // out of range for make_plan to refuse.
        if (PyBool_Check(saturated.ptr()) || !PyLong_Check(saturated.ptr()))
          throw py::type_error("saturated=" + py::repr(saturated).cast<std::string>() + ": expected a count (an int)");
        int overflow = 0;
        const long long n = PyLong_AsLongLongAndOverflow(saturated.ptr(), &overflow);
        const long count = overflow > 0 ? LONG_MAX : overflow < 0 ? -1 : long(n);
        return json_to_py(plan_json(make_plan(to_video(meas, "meas", true), count)));
      },
      py::arg("meas"), py::arg("saturated") = 0,
      "The scene model stinr plans from the measurements (as measured, in counts): solver, model, window, noise, reasons.");
  m.def(
      "evaluate",
      [](py::object truth, py::object rec, bool fit_scale) {
        Video t = to_video(truth, "truth", true), r = to_video(rec, "rec", true);
        if (!(t.shape == r.shape)) bad_setting("rec", r.shape.str(), "must have the truth's shape " + t.shape.str());
        check_truth_varies(t, "truth");
        for (float& v : r.data) v = std::max(v, 0.f);
        return metrics_dict(evaluate(t, r, fit_scale));
      },
      py::arg("truth"), py::arg("rec"), py::arg("fit_scale") = true,
      "PSNR and SSIM per frame and their means, and PSNR over the static and moving pixels (as `stinr eval`).");
  m.def("load", &py_load, py::arg("psf"), py::arg("meas"), py::kw_only(), py::arg("background") = "none",
        py::arg("bg_region") = py::none(), py::arg("dark") = py::none(), py::arg("downsample") = py::none(),
        py::arg("psf_downsample") = py::none(), py::arg("flip") = "none", py::arg("bgr") = false, py::arg("bayer") = "none",
        py::arg("bit_depth") = py::none(), py::arg("raw_packing") = "none", py::arg("raw_width") = py::none(),
        load_doc().c_str());
  m.def("devices", [] {
    std::string why;
    py::list out;
    for (const DeviceInfo& d : list_vulkan_devices("", &why)) {
      py::dict e;
      e["index"] = d.index, e["name"] = d.name, e["type"] = d.type, e["usable"] = d.rejected_because.empty();
      e["rejected_because"] = d.rejected_because;
      out.append(e);
    }
    py::dict cpu;
    cpu["index"] = py::none(), cpu["name"] = "cpu", cpu["type"] = "cpu backend", cpu["usable"] = true;
    cpu["rejected_because"] = why;
    out.append(cpu);
    return out;
  }, "The Vulkan devices (each usable or why not) and the CPU backend, as `stinr info` lists them.");
}

}  // namespace

PYBIND11_MODULE(stinr, m) {
  m.doc() = "stinr: lensless (DiffuserCam) video reconstruction with a space-time INR and frame-by-frame baselines";
  register_errors();
  define_result_type(m);
  m.attr("__version__") = version();  // as `stinr --version` says it
  m.attr("methods") = pipeline::methods();
  m.attr("scenes") = scene_names();
  define_runs(m);
  define_data(m);
}
