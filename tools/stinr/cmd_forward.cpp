// stinr forward [--out DIR] [--size H W] [--psf FILE [--meas FILE|DIR] [--downsample F] [--bg B]] [--device D]
// The forward-model view: a built-in test chart seen through a DiffuserCam (the built-in
// caustic PSF or yours), written as PNGs, with your real capture beside it if given.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "backend/select.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/json.hpp"
#include "core/preprocess.hpp"
#include "io/dataset.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "options.hpp"
#include "io/montage.hpp"
#include "recon/diffuser_model.hpp"
#include "sim/builtin.hpp"

namespace stinr::cli {

void add_forward(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("forward", "A built-in test chart through the forward model (your PSF or the built-in one), as PNGs");
  struct Opts {
    std::string out = "stinr-forward", psf, meas, bg = "none", device;
    std::vector<int> size = {256, 256};
    int downsample = 1;
    uint64_t seed = 1;
    bool force = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--out", o->out, "Output folder (new, empty, or one stinr made)")->capture_default_str();
  cmd->add_flag("--force", o->force, "Replace an existing non-empty folder stinr did not make");
  cmd->add_option("--size", o->size, "Scene size H W (built-in PSF only)")->expected(2)->capture_default_str();
  cmd->add_option("--psf", o->psf, "PSF file (.png, .tif, .npy) instead of the built-in caustic");
  cmd->add_option("--meas", o->meas, "A real measurement (file or folder) to show beside the simulated one; needs --psf");
  cmd->add_option("--downsample", o->downsample, "Box-downsample the PSF (and --meas) by this factor (an integer, 1-64)")->capture_default_str();
  cmd->add_option("--bg", o->bg, "Background of the PSF (and --meas): none | corner | VALUE")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the built-in PSF")->capture_default_str();
  cmd->add_option("--device", o->device, "auto | cpu | vulkan | index | name");
  cmd->callback([o, &exit_code] {
    // Every option is checked before any file is read or written.
    if (o->size[0] < 1 || o->size[1] < 1 || o->size[0] > 4096 || o->size[1] > 4096)
      bad_input("--size: each dimension must be 1..4096");
    check_downsample_factor(o->downsample, "--downsample " + std::to_string(o->downsample));
    const Background bg = parse_background(o->bg);
    if (!o->meas.empty() && o->psf.empty()) bad_input("--meas needs --psf (the PSF it was captured with)");
    const OutputFolder out = plan_output_folder(o->out, {o->psf, o->meas, config_file()}, o->force, "stinr forward");
    Video psf, real;
    const PrepareOptions prep{bg, o->downsample};
    if (!o->meas.empty()) {
      DataPair pair = load_pair(o->psf, o->meas, prep);
      psf = std::move(pair.psf);
      real = std::move(pair.meas);
    } else if (!o->psf.empty()) {
      psf = prepare_psf(read_image(o->psf), o->psf, prep);
    } else {
      psf = synthetic_psf(o->size[0], o->size[1], 1, o->seed);
    }
    const Shape& s = psf.shape;
    const Video scene = test_chart(s.height, s.width, s.channels);
    OpenedBackend ob = open_backend({o->device});
    Backend& be = *ob.backend;
    std::printf("forward: %dx%d, %d channel(s), backend %s (%s)\n", s.height, s.width, s.channels, be.kind_name().c_str(),
                be.device_name().c_str());
    const auto t0 = std::chrono::steady_clock::now();
    DiffuserModel A(be, psf, 1);
    auto x = be.alloc(scene.data.size()), y = be.alloc(scene.data.size());
    be.upload(*x, scene.data.data());
    A.apply(*x, *y);
    Video meas(s);
    be.download(*y, meas.data.data());
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    const float pmax = max_value(psf), mmax = max_value(meas);
    Json j = Json::object();
    j.set("backend", be.kind_name()).set("device", be.device_name());
    j.set("height", s.height).set("width", s.width).set("channels", s.channels);
    j.set("fft_size", std::to_string(A.fft_shape().ny) + "x" + std::to_string(A.fft_shape().nx));
    j.set("seconds_forward_model", ms / 1000.0).set("measurement_max", mmax);
    publish_folder(out, "{\"made_by\": \"stinr forward\"}\n", [&](const std::string& tmp) {
      const std::string dir = tmp + "/";
      write_png(dir + "scene.png", scene, 0, 8, 1.f);
      write_png(dir + "psf.png", psf, 0, 16, pmax > 0 ? 1.f / pmax : 1.f);
      write_png(dir + "measurement.png", meas, 0, 16, mmax > 0 ? 1.f / mmax : 1.f);
      std::vector<Tile> tiles = {{&scene}, {&psf}, {&meas}};
      if (!real.data.empty()) tiles.push_back({&real});  // the real capture, first frame
      write_montage(dir + "montage.png", tiles);
      write_text(dir + "metrics.json", j.dump() + "\n");
    });
    const std::string dir = o->out + "/";
    std::printf("forward: forward model (plan + apply) %.1f ms; wrote %sscene.png, psf.png, measurement.png, montage.png, metrics.json\n",
                ms, dir.c_str());
    exit_code = 0;
  });
}

}  // namespace stinr::cli
