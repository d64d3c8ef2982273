// stinr simulate --scene NAME | --video DIR [--psf FILE | --psf-synthetic] --frames N --size H W
//                --photons P [--read-noise S] [--bits B] [--channels 1|3] --seed S --out DIR
// Writes DIR/gt/frame_*.png (8-bit truth), DIR/gt/motion_*.npy (a built-in scene's true motion,
// H x W x 2 pixels to frame 0), DIR/meas/frame_*.png (16-bit digital numbers),
// DIR/psf.png (16-bit, max-normalised) and DIR/manifest.json. Everything is checked before
// anything is written, and DIR appears only when complete.
#include <cstdio>

#include "backend/select.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/preprocess.hpp"
#include "io/dataset.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "options.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

namespace stinr::cli {
namespace {
Json truth_channels_wavelengths(const MicrolensMask& m, int channels) {
  Json a = Json::array();
  if (channels == 1) a.push(m.wavelength_um[1]);
  else for (double w : m.wavelength_um) a.push(w);
  return a;
}

struct Opts {
  std::string scene, video, psf, out, bg = "none", device;
  bool psf_synthetic = false, force = false;
  int frames = 0, channels = 1, bits = 16, downsample = 1;
  std::vector<int> size;
  double photons = 0, read_noise = 0, full_well = 0;
  uint64_t seed = 1;
  bool channels_given = false, bg_given = false, downsample_given = false;
};

// The truth: a built-in scene, or the first --frames frames of a video, clipped to [0, 1].
Video load_truth(const Opts& o) {
  const int H = o.size[0], W = o.size[1];
  if (!o.scene.empty()) return render_scene(o.scene, o.frames, o.channels, H, W, o.seed);
  Video truth = to_unit(read_frames(o.video));
  if (o.frames < 1 || o.frames > truth.shape.frames)
    bad_input("--frames " + std::to_string(o.frames) + ": " + o.video + " holds " + std::to_string(truth.shape.frames) +
              " frames");
  if (truth.shape.height != H || truth.shape.width != W)
    bad_input(o.video + ": frames are " + std::to_string(truth.shape.height) + "x" + std::to_string(truth.shape.width) +
              " but --size is " + std::to_string(H) + "x" + std::to_string(W));
  truth.shape.frames = o.frames;
  truth.data.resize(truth.shape.count());
  for (float& v : truth.data) v = std::clamp(v, 0.f, 1.f);
  return truth;
}

// What was simulated, beside the files: the seed, the scene, the PSF's model or file.
void describe(Simulation& s, const Opts& o, const MicrolensMask& mask) {
  s.manifest.set("seed", double(o.seed));
  s.manifest.set("scene", o.scene.empty() ? "video:" + o.video : o.scene);
  if (o.psf.empty()) {
    Json p = Json::object();
    p.set("model", "random microlens phase mask, angular-spectrum propagation").set("seed", double(o.seed));
    p.set("wavelength_um", truth_channels_wavelengths(mask, s.truth.shape.channels));
    p.set("pitch_um", mask.pitch_um).set("distance_mm", mask.distance_mm);
    p.set("focal_min_mm", mask.focal_min_mm).set("focal_max_mm", mask.focal_max_mm).set("lenslet_px", mask.lenslet_px);
    s.manifest.set("psf", p);
  } else {
    s.manifest.set("psf", o.psf);
  }
  const float pmax = max_value(s.psf);
  s.manifest.set("psf_png_scale", pmax > 0 ? 1.0 / pmax : 1.0);  // psf.png = psf * this, on [0, 1]
  s.manifest.set("meas_png", "stored values are digital numbers: photons = value / dn_per_photon");
}

void run(const Opts& o) {
  if (o.scene.empty() && o.video.empty()) bad_input("give --scene NAME or --video DIR");
  refuse_unless(o.video.empty(), o.channels_given, "--channels", "--scene (a --video has its own channels)");
  refuse_unless(!o.psf.empty(), o.bg_given, "--bg", "--psf FILE");
  refuse_unless(!o.psf.empty(), o.downsample_given, "--downsample", "--psf FILE");
  check_downsample_factor(o.downsample, "--downsample " + std::to_string(o.downsample));
  const SensorModel sensor{o.photons, o.read_noise, o.bits, o.full_well};
  check_sensor(sensor);
  const int H = o.size[0], W = o.size[1];
  const Background bg = parse_background(o.bg);
  const OutputFolder out = plan_output_folder(o.out, {o.video, o.psf, config_file()}, o.force, "stinr simulate");
  Video truth = load_truth(o);
  const MicrolensMask mask;
  const Video psf = o.psf.empty() ? microlens_psf(H, W, truth.shape.channels, o.seed, mask)
                                  : prepare_psf(read_image(o.psf), o.psf, {bg, o.downsample});
  // The true motion of a built-in scene (frames to frame 0), for eval's endpoint error.
  const Video true_motion = o.scene.empty() ? Video() : scene_motion(o.scene, truth.shape.frames, H, W, o.seed);
  OpenedBackend ob = open_backend({o.device});
  Simulation s = simulate(*ob.backend, std::move(truth), psf, sensor, o.seed + 1);
  if (max_value(s.sensor.counts) <= 0)
    bad_input("--photons " + num(o.photons) + ": every measurement is zero at this photon level; nothing was "
              "written (raise --photons)");
  describe(s, o, mask);
  const float pmax = max_value(s.psf);
  publish_folder(out, "{\"made_by\": \"stinr simulate\"}\n", [&](const std::string& tmp) {
    write_frames(tmp + "/gt", s.truth, 8, 1.f);
    if (!true_motion.data.empty()) write_motion(tmp + "/gt", true_motion);
    write_frames(tmp + "/meas", s.sensor.counts, 16, 1.f / 65535.f);
    write_png(tmp + "/psf.png", s.psf, 0, 16, pmax > 0 ? 1.f / pmax : 1.f);
    write_text(tmp + "/manifest.json", s.manifest.dump() + "\n");
  });
  std::printf("simulate: %s, %d frame(s) of %dx%d, %d channel(s), %g photons; wrote %s/{gt,meas}/, psf.png, manifest.json\n",
              o.scene.empty() ? o.video.c_str() : o.scene.c_str(), s.truth.shape.frames, H, W, s.truth.shape.channels,
              o.photons, o.out.c_str());
}

}  // namespace

void add_simulate(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("simulate", "Simulate DiffuserCam measurements of a built-in scene or a video");
  auto o = std::make_shared<Opts>();
  auto* scene = cmd->add_option("--scene", o->scene, "Built-in scene: hydra, duck, hand, static");
  auto* video = cmd->add_option("--video", o->video, "Ground-truth frames (folder or file) instead of a scene");
  scene->excludes(video);
  auto* psf = cmd->add_option("--psf", o->psf, "PSF file (.png, .tif, .npy); any normalisation");
  auto* syn = cmd->add_flag("--psf-synthetic", o->psf_synthetic,
                            "A simulated random-microlens PSF, seeded by --seed (the default)");
  psf->excludes(syn);
  auto* bg_opt = cmd->add_option("--bg", o->bg, "Background of the --psf file: none | corner | VALUE")->capture_default_str();
  auto* ds_opt = cmd->add_option("--downsample", o->downsample, "Box-downsample the --psf file by this factor (a power of two, 1-64)")->capture_default_str();
  cmd->add_option("--frames", o->frames, "Number of frames")->required();
  cmd->add_option("--size", o->size, "Scene and sensor size H W")->expected(2)->required();
  cmd->add_option("--photons", o->photons, "Photons at the brightest noiseless sensor pixel")->required();
  cmd->add_option("--read-noise", o->read_noise, "Gaussian read noise, photo-electrons (default 0)");
  cmd->add_option("--full-well", o->full_well, "Photons at the sensor's full scale; brighter pixels saturate (default: 5 sigma above the brightest)");
  cmd->add_option("--bits", o->bits, "ADC bit depth, 8..16")->capture_default_str();
  auto* channels = cmd->add_option("--channels", o->channels, "1 (mono) or 3 (RGB) (--scene only: a video has its own)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the scene, the PSF and the noise")->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder (new, empty, or one stinr made)")->required();
  cmd->add_flag("--force", o->force, "Replace an existing non-empty folder stinr did not make");
  cmd->add_option("--device", o->device, "auto | cpu | vulkan | index | name");
  cmd->callback([o, channels, bg_opt, ds_opt, &exit_code] {
    o->channels_given = channels->count() > 0, o->bg_given = bg_opt->count() > 0, o->downsample_given = ds_opt->count() > 0;
    run(*o);
    exit_code = 0;
  });
}

}  // namespace stinr::cli
