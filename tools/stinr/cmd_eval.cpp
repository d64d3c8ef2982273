// stinr eval --gt DIR --rec DIR [--json] [--no-fit-scale]: PSNR and SSIM per frame and mean, and
// the motion's endpoint error on the object when both folders hold motion_*.npy.
#include <algorithm>
#include <cstdio>
#include <optional>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json.hpp"
#include "core/metrics.hpp"
#include "inr/motion_field.hpp"
#include "outputs.hpp"
#include "io/image_io.hpp"

namespace stinr::cli {

void add_eval(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("eval", "PSNR and SSIM of reconstructed frames against ground truth, on [0, 1]");
  struct Opts {
    std::string gt, rec;
    bool json = false, no_fit = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--gt", o->gt, "Ground-truth frames: a folder (sorted by name) or a file")->required();
  cmd->add_option("--rec", o->rec, "Reconstructed frames, same count and size")->required();
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_flag("--no-fit-scale", o->no_fit,
                "Compare as stored; by default the reconstruction is first scaled by the one factor that best fits "
                "the truth (least squares over the whole video)");
  cmd->callback([o, &exit_code] {
    const Video gt = to_unit(read_frames(o->gt)), rec = to_unit(read_frames(o->rec));
    if (gt.shape.frames != rec.shape.frames)
      bad_input(o->gt + " holds " + std::to_string(gt.shape.frames) + " frames but " + o->rec + " holds " +
                std::to_string(rec.shape.frames));
    check_truth_varies(gt, "--gt " + o->gt);
    const VideoMetrics m = evaluate(gt, rec, !o->no_fit);
    // The motion's endpoint error on the object when both folders hold motion fields.
    std::optional<ObjectMotionError> me;
    const Video true_motion = read_motion(o->gt), est_motion = read_motion(o->rec);
    if (!true_motion.data.empty() && !est_motion.data.empty()) {
      if (!(true_motion.shape == est_motion.shape))
        bad_input(o->rec + ": its motion fields (" + est_motion.shape.str() + ") do not match " + o->gt + "'s (" +
                  true_motion.shape.str() + ")");
      me = object_motion_error(est_motion, true_motion, gt);
    }
    if (o->json) {
      Json j = Json::object(), frames = Json::array();
      for (const auto& f : m.frames) frames.push(Json::object().set("psnr", f.psnr).set("ssim", f.ssim));
      j.set("psnr_mean", m.psnr_mean).set("ssim_mean", m.ssim_mean).set("frames", frames);
      j.set("fit_scale", !o->no_fit).set("scale", m.scale);
      Json regions = Json::object();
      regions.set("static", Json::object().set("psnr", region_psnr(m.static_region)).set("pixels", double(m.static_region.pixels)));
      regions.set("moving", Json::object().set("psnr", region_psnr(m.moving_region)).set("pixels", double(m.moving_region.pixels)));
      j.set("regions", regions);
      if (me) j.set("motion_epe_px", me->estimate.mean_px).set("motion_epe_zero_px", me->zero_px).set("motion_pixels", double(me->estimate.pixels));
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%-6s %8s %7s\n", "frame", "PSNR dB", "SSIM");
      for (size_t i = 0; i < m.frames.size(); ++i) std::printf("%-6zu %8.2f %7.4f\n", i, m.frames[i].psnr, m.frames[i].ssim);
      std::printf("%-6s %8.2f %7.4f   (reconstruction scaled by %.6g%s)\n", "mean", m.psnr_mean, m.ssim_mean, m.scale,
                  o->no_fit ? "" : ", the least-squares fit");
      std::printf("static pixels %ld: PSNR %s dB; moving pixels %ld: PSNR %s dB\n", m.static_region.pixels,
                  region_psnr_text(m.static_region).c_str(), m.moving_region.pixels, region_psnr_text(m.moving_region).c_str());
      if (me)
        std::printf("motion on the object (%ld pixels): endpoint error %.3f px (no motion: %.3f px)\n", me->estimate.pixels,
                    me->estimate.mean_px, me->zero_px);
    }
    exit_code = 0;
  });
}

}  // namespace stinr::cli
