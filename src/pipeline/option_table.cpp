#include "pipeline/option_table.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <type_traits>

#include "core/format.hpp"
#include "core/settings.hpp"

namespace stinr::pipeline {
namespace {

bool fista_like(const Options& o) { return o.method == "fista" || o.method == "fista-avg" || o.method == "fista-st"; }
template <auto M>
OptionField fista_st(Options& o) {
  return o.method == "fista-st" ? &(o.fista.*M) : decltype(&(o.fista.*M))(nullptr);
}

// An INR-only field, by its member.
template <auto M>
OptionField inr(Options& o) {
  return o.method == "inr" ? &(o.inr.*M) : decltype(&(o.inr.*M))(nullptr);
}
template <auto M>
OptionField udn(Options& o) {
  return o.method == "udn" ? &(o.udn.*M) : decltype(&(o.udn.*M))(nullptr);
}
template <auto M>
OptionField admm(Options& o) {
  return o.method == "admm" ? &(o.admm.*M) : decltype(&(o.admm.*M))(nullptr);
}

OptionField iters(Options& o) {
  if (fista_like(o)) return &o.fista.iters;
  if (o.method == "admm") return &o.admm.iters;
  if (o.method == "udn") return &o.udn.iters;
  if (o.method == "inr") return &o.inr.iters;
  return static_cast<std::optional<int>*>(nullptr);
}
OptionField tv(Options& o) {
  if (fista_like(o)) return &o.fista.tv;
  if (o.method == "admm") return &o.admm.tv;
  if (o.method == "inr") return &o.inr.tv;
  return static_cast<std::optional<float>*>(nullptr);
}
OptionField window(Options& o) {
  if (fista_like(o)) return &o.fista.window;
  if (o.method == "admm") return &o.admm.window;
  if (o.method == "wiener") return &o.wiener.window;
  if (o.method == "inr") return &o.inr.window;
  return static_cast<std::optional<int>*>(nullptr);
}
OptionField overlap(Options& o) {
  if (o.method == "fista-st") return &o.fista.overlap;
  if (o.method == "inr") return &o.inr.overlap;
  return static_cast<std::optional<int>*>(nullptr);
}
OptionField step_scale(Options& o) { return fista_like(o) ? &o.fista.step_scale : static_cast<std::optional<float>*>(nullptr); }
OptionField lambda(Options& o) { return o.method == "wiener" ? &o.wiener.lambda : static_cast<std::optional<float>*>(nullptr); }
OptionField preset(Options& o) {
  if (o.method == "udn") return &o.udn.preset;
  if (o.method == "inr") return &o.inr.preset;
  return static_cast<std::optional<std::string>*>(nullptr);
}
OptionField seed(Options& o) {
  if (o.method == "udn") return &o.udn.seed;
  if (o.method == "inr") return &o.inr.seed;
  return static_cast<std::optional<uint64_t>*>(nullptr);
}

std::vector<OptionSpec> make_table() {
  using I = InrOptions;
  using U = UdnOptions;
  using A = AdmmOptions;
  return {
      // Every method's (or several methods') own.
      {"iters", "Method",
       "iterations: fista, fista-avg, fista-st, admm " + std::to_string(kDefaultIters) + " by default; udn: Adam steps a frame and "
       "inr: steps, the preset's by default", &iters, Interval{1, 1e7}},
      {"tv", "Method",
       "TV weight. fista, fista-avg: mu in 1/2||Ax - y||^2 + mu TV(x), the PSF summing to 1 and the measurements scaled to "
       "a maximum of 1 (default: from the data's noise, the plan's rule " + num(kTvScale) + " x photons^-" + num(kTvPower) +
       " for the photons of each image reconstructed); fista-st: lambda of its space-time TV in the same units (default: "
       "its rule, docs/space_time.md); inr: the same mu on every rendered frame (default the "
       "plan's); admm: the tutorial's tau, the PSF and each frame of unit L2 norm (default: FISTA's rule for the photons "
       "of each frame in these units, x " + num(kAdmmRuleFactor) + ")",
       &tv, Interval{0, 1e6}},
      {"window", "Method", "fista-avg: frames averaged together (0 = all); the others: frames per batch (0 = all)", &window,
       Interval{0, 1e9}, false, " (udn fits each frame on its own)"},
      {"preset", "Method",
       "udn: udn-small (default: 4 scales of 16 channels, 1000 steps a frame at lr 1e-2) | udn-paper (5 scales of 128, "
       "2000 steps at 1e-3). inr: auto (default: the model `stinr plan` chooses from the data) | fast (a hash grid whose "
       "finest level follows the noise level, Object 2x64, Motion 2x32) | small (Motion 2x32, Object 4x64) | medium "
       "(2x64, 4x128) | paper (2x64, 8x256) | tiny (2x16, 2x32)", &preset},
      {"seed", "Method", "seed of the initialisation (inr: and of the frame order and the held-out values; default 1)", &seed,
       Interval{0, 18446744073709551616.0}},
      {"step_scale", "Method", "fista: the step in units of 1/L (default 1; above 1 it may diverge)", &step_scale,
       Interval{0, 4, true}},
      {"tv_time", "Method",
       "fista-st: the temporal weight mu_t of space-time TV, lambda sum sqrt(dy^2 + dx^2 + (mu_t dt)^2) (a change over one "
       "frame costs what one over mu_t pixels does); " + num(kTimeConstantMu) + " or more: the window's frames are one "
       "image, averaged FISTA-TV over the window (default: from the data's motion, the plan's rule)", &fista_st<&FistaOptions::tv_time>,
       Interval{0, 1e6}},
      {"tv_time_norm", "Method",
       "fista-st: joint (default: one norm over (dy, dx, mu_t dt), isotropic) | split (|(dy, dx)| + mu_t |dt|, anisotropic "
       "in time)", &fista_st<&FistaOptions::tv_time_norm>},
      {"tv_choice", "Method",
       "fista-st without --tv: heldout (default: the rule's weight refined by the held-out choice, three solves of "
       "the first frames more) | rule (the rule's weight alone: the fastest)", &fista_st<&FistaOptions::tv_choice>},
      {"mu1", "Method", "admm: penalty of v = Mx (default 1e-6)", &admm<&A::mu1>, Interval{0, 1e6, true}},
      {"mu2", "Method", "admm: penalty of u = Psi x (default 1e-5)", &admm<&A::mu2>, Interval{0, 1e6, true}},
      {"mu3", "Method", "admm: penalty of w = x, non-negativity (default 4e-5)", &admm<&A::mu3>, Interval{0, 1e6, true}},
      {"lambda", "Method",
       "wiener: lambda in 1/2||Mx - y||^2 + lambda/2||x||^2, the PSF of unit L2 norm (default: from the data's noise, "
       + num(kWienerScale) + " x photons^-" + num(kWienerPower) + " for the photons of each frame)", &lambda, Interval{0, 1e12, true}},
      // The INR.
      {"motion", "INR", "a Motion MLP, or one object for every frame (default the plan's: on for presets)", &inr<&I::motion>},
      {"overlap", "Method",
       "fista-st, inr: frames consecutive windows share, blended across so the video has no seam, at most half a window (default: none "
       "when one window holds the video, else a fifth of a window with motion, 2 frames without; fista-st: as with "
       "motion)", &overlap, Interval{0, 1e9}},
      {"patience", "INR",
       "stop a window when its loss has not fallen by 2% (above the noise floor, with auto) for this many steps, 0: never "
       "(the default)", &inr<&I::patience>, Interval{0, 1e9}},
      {"holdout", "INR",
       "validation: hold this fraction of the measurement values out of the loss, keep the parameters where their loss was "
       "lowest and stop when it stops falling (0: off; default: the plan's 0.1 with auto, 0 with a preset)",
       &inr<&I::holdout>, Interval{0, 0.5}},
      {"warm_start", "INR",
       "first fit the INR for this many steps to FISTA-TV's frames (the plan's weight; with a named preset the default "
       "weight), then to the measurements; 0: off (default: the plan's 500 with auto, 0 with a preset)",
       &inr<&I::warm_start>, Interval{0, 1e7}},
      {"warm_start_method", "INR",
       "the warm start's frames: fista (FISTA-TV frame by frame) | fista-st (space-time TV over the INR's windows at the "
       "plan's weights; needs the preset auto) (default: the plan's choice with auto, fista with a preset)",
       &inr<&I::warm_start_method>},
      {"frames_per_step", "INR", "frames per optimisation step, 1..frames (default the preset's)", &inr<&I::frames_per_step>},
      {"enc_max_freq", "INR", "the spatial encoding's highest frequency, in cycles across the image (a power of 2)",
       &inr<&I::enc_max_freq>},
      {"lr_object", "INR", "Adam learning rate of the Object MLP (default the preset's)", &inr<&I::lr_object>,
       Interval{0, 1, true}},
      {"lr_motion", "INR", "Adam learning rate of the Motion MLP (default the preset's)", &inr<&I::lr_motion>,
       Interval{0, 1, true}},
      {"output", "INR", "output activation sigmoid | relu | squareplus (default the preset's)", &inr<&I::output>},
      {"coarse_to_fine", "INR", "fraction of the steps over which the spatial encoding's levels switch on (0 = off)",
       &inr<&I::coarse_to_fine>, Interval{0, 1}},
      {"lr_decay", "INR", "factor the learning rates reach by the last step (default the preset's)", &inr<&I::lr_decay>,
       Interval{0, 1, true}},
      {"ema", "INR", "render with a moving average of the parameters of this decay, 0 = off", &inr<&I::ema>,
       Interval{0, 1, false, true}},
      {"t_levels", "INR", "levels of the time encoding (default the preset's)", &inr<&I::t_levels>, Interval{0, 24}},
      {"motion_xy_levels", "INR", "levels of the Motion MLP's (x, y) encoding, 0 = raw (x, y)",
       &inr<&I::motion_xy_levels>, Interval{0, 24}},
      {"object_grid", "INR",
       "a hash-grid encoding for the Object MLP whose finest level has this many cells a side (0: the sinusoidal encoding; "
       "default the preset's: fast's follows the noise level, others 0)", &inr<&I::object_grid>, Interval{0, 65536}},
      {"motion_grid", "INR",
       "a hash-grid encoding of (x, y, t) for the Motion MLP, finest level this many cells a side (0: sinusoidal, the "
       "default)", &inr<&I::motion_grid>, Interval{0, 1024}},
      {"lr_grid", "INR", "Adam learning rate of the hash grids' tables (default 0.01)", &inr<&I::lr_grid>,
       Interval{0, 1, true}},
      {"precision", "INR",
       "fp32 (default) | fp16: the MLPs' weights and hidden activations stored as halves, sums in fp32 (docs/inr.md, "
       "\"Half-precision storage\")", &inr<&I::precision>},
      {"tv_factor", "INR", "the TV prior's weight as a multiple of the plan's frame-by-frame FISTA-TV weight (instead of tv)",
       &inr<&I::tv_factor>, Interval{0, 1e6}},
      {"motion_prior", "INR",
       "weight of the motion prior, a Gaussian of standard deviation 1/sqrt(W) pixels on (dx, dy) against the "
       "measurements' noise (0: off; default the plan's; needs the auto preset)", &inr<&I::motion_prior>,
       Interval{0, 1e6}},
      {"motion_tv", "INR",
       "weight of the motion-TV prior, a Laplacian of scale 1/W pixels on the movement between consecutive frames against "
       "the measurements' noise (0: off; default the plan's; needs the auto preset)", &inr<&I::motion_tv>,
       Interval{0, 1e6}},
      {"motion_gate", "INR",
       "a static/dynamic split: the motion gated on a coarse grid, the gates' mean weighed W x the measurements' noise, so "
       "a part moves only where the data pay for it (0: off; default the plan's, off: measured worse, docs/inr.md)",
       &inr<&I::motion_gate>, Interval{0, 1e6}},
      // The untrained network.
      {"lr", "UDN", "Adam's learning rate (default the preset's)", &udn<&U::lr>, Interval{0, 1, true}},
      {"noise_stop", "UDN",
       "stop a frame once its data residual reaches what the measured noise alone leaves (the discrepancy principle), "
       "before the network fits the noise (default off)", &udn<&U::noise_stop>},
      {"udn_warm_start", "UDN", "start each frame from the previous frame's weights instead of fresh ones (default off)",
       &udn<&U::warm_start>, std::nullopt, true},
  };
}

template <class T>
T parse_text(const std::string& name, const std::string& v) {
  char* end = nullptr;
  if constexpr (std::is_same_v<T, std::string>) {
    return v;
  } else if constexpr (std::is_same_v<T, bool>) {
    if (v == "true" || v == "on" || v == "1") return true;
    if (v == "false" || v == "off" || v == "0") return false;
    bad_setting(name, "'" + v + "'", "expected on or off");
  } else if constexpr (std::is_floating_point_v<T>) {
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end) bad_setting(name, "'" + v + "'", "expected a number");
    return T(d);
  } else if constexpr (std::is_unsigned_v<T>) {
    if (!v.empty() && v[0] == '-') bad_setting(name, "'" + v + "'", "must not be negative");
    const unsigned long long i = std::strtoull(v.c_str(), &end, 10);
    if (v.empty() || *end) bad_setting(name, "'" + v + "'", "expected an integer");
    return T(i);
  } else {
    const long long i = std::strtoll(v.c_str(), &end, 10);
    if (v.empty() || *end) bad_setting(name, "'" + v + "'", "expected an integer");
    if (i < -2147483647LL || i > 2147483647LL) bad_setting(name, v, "out of range");
    return T(i);
  }
}

template <class T>
std::string to_text(const T& v) {
  if constexpr (std::is_same_v<T, std::string>) {
    return v;
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "on" : "off";
  } else if constexpr (std::is_floating_point_v<T>) {
    char b[64];
    std::snprintf(b, sizeof b, "%a", double(v));
    return b;
  } else {
    return std::to_string(v);
  }
}

// The field of o that s names, to read only: OptionSpec::field takes a mutable Options (set_option
// writes through it), and copying o instead would copy its weights video.
OptionField read_field(const OptionSpec& s, const Options& o) { return s.field(const_cast<Options&>(o)); }

OptionField field_for(const OptionSpec& s, const std::string& method) {
  Options o;
  o.method = method;
  return s.field(o);
}

}  // namespace

const std::vector<OptionSpec>& option_table() {
  static const std::vector<OptionSpec> t = make_table();
  return t;
}

const OptionSpec* find_option(const std::string& name) {
  const std::string n = name == "lambda_" ? "lambda" : name;
  for (const OptionSpec& s : option_table())
    if (n == s.name) return &s;
  return nullptr;
}

bool option_applies(const OptionSpec& s, const std::string& method) {
  Options o;
  o.method = method;
  return std::visit([](auto* p) { return p != nullptr; }, s.field(o));
}

std::vector<std::string> option_methods(const OptionSpec& s) {
  std::vector<std::string> m;
  for (const std::string& x : methods())
    if (option_applies(s, x)) m.push_back(x);
  return m;
}

std::vector<std::string> options_of(const std::string& method) {
  std::vector<std::string> v;
  for (const OptionSpec& s : option_table())
    if (option_applies(s, method)) v.push_back(s.name);
  return v;
}

std::string option_takers(const OptionSpec& s) {
  const std::vector<std::string> m = option_methods(s);
  std::string t = m.size() <= 2 ? "--method " : "";
  for (size_t i = 0; i < m.size(); ++i) t += (i == 0 ? "" : i + 1 == m.size() ? " and " : ", ") + m[i];
  return t + s.note;
}

size_t option_type(const OptionSpec& s) { return field_for(s, option_methods(s).front()).index(); }

std::string option_type_name(const OptionSpec& s) {
  static const char* names[] = {"integer", "number", "number", "text", "on | off", "unsigned integer"};
  return names[option_type(s)];
}

void set_option(Options& o, const OptionSpec& s, const OptionValue& v) {
  OptionField f = s.field(o);
  std::visit(
      [&](auto* p) {
        using T = typename std::remove_pointer_t<decltype(p)>::value_type;
        if (!p) bad_setting(s.name, "", "applies to " + option_takers(s) + " only");
        std::visit(
            [&](const auto& x) {
              using V = std::decay_t<decltype(x)>;
              if constexpr (std::is_same_v<V, T>) *p = x;
              else if constexpr (std::is_arithmetic_v<V> && std::is_arithmetic_v<T> && !std::is_same_v<V, bool> &&
                                 !std::is_same_v<T, bool>)
                *p = T(x);
              else bad_setting(s.name, "", "expected a value of type " + option_type_name(s));
            },
            v);
      },
      f);
}

void set_option_text(Options& o, const std::string& name, const std::string& text) {
  const OptionSpec* s = find_option(name);
  if (!s) {
    std::string known;
    for (const std::string& n : options_of(o.method)) known += (known.empty() ? "" : ", ") + n;
    bad_setting(name, "'" + text + "'", "no such option of " + o.method + " (its options: " + known + ")");
  }
  std::visit(
      [&](auto* p) {
        using T = typename std::remove_pointer_t<decltype(p)>::value_type;
        if (!p) bad_setting(s->name, "'" + text + "'", "applies to " + option_takers(*s) + " only");
        *p = parse_text<T>(s->name, text);
      },
      s->field(o));
}

std::vector<std::pair<std::string, std::string>> given_options(const Options& o) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const OptionSpec& s : option_table())
    std::visit(
        [&](auto* p) {
          if (p && *p) out.emplace_back(s.name, to_text(**p));
        },
        read_field(s, o));
  return out;
}

std::string option_doc(const OptionSpec& s) { return s.doc + (s.range ? "; range " + s.range->str() : ""); }

void check_option_ranges(const Options& o) {
  for (const OptionSpec& s : option_table()) {
    if (!s.range) continue;
    std::visit(
        [&](auto* p) {
          using T = typename std::remove_reference_t<decltype(*p)>::value_type;
          if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>)
            if (p) check_setting(s.name, *p, *s.range);
        },
        read_field(s, o));
  }
}

std::string options_markdown() {
  std::string t = "| option (command line / Python) | methods | type | what it does |\n|---|---|---|---|\n";
  for (const OptionSpec& s : option_table()) {
    std::string flag = s.name;
    for (char& c : flag) c = c == '_' ? '-' : c;
    const std::string py = std::string(s.name) == "lambda" ? "lambda_" : s.name;
    std::string m;
    for (const std::string& x : option_methods(s)) m += (m.empty() ? "" : ", ") + x;
    const std::string type = s.bare_flag ? "flag / bool" : option_type(s) == 4 ? "on \\| off / bool" : option_type_name(s);
    std::string doc = option_doc(s);
    for (size_t p = 0; (p = doc.find('|', p)) != std::string::npos; p += 2) doc.replace(p, 1, "\\|");
    t += "| `--" + flag + "` / `" + py + "` | " + m + " | " + type + " | " + doc + " |\n";
  }
  return t;
}

}  // namespace stinr::pipeline
