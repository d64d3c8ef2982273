#include "outputs.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/plot.hpp"
#include "io/subprocess.hpp"

extern char** environ;

namespace stinr::cli {

void write_loss(const std::string& dir, const std::vector<pipeline::LossPoint>& history, const std::string& objective,
                std::optional<int> kept_step, int warm_steps) {
  std::string csv = "batch,iteration,seconds,data_residual,objective,psnr,ssim,held_out\n";
  auto cell = [](double v, const char* fmt) {
    char b[40] = "";
    if (std::isfinite(v)) std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  pipeline::LossPoint last;
  int offset = 0, last_batch = -1, batch_end = 0;
  std::vector<double> x, obj, res;
  for (const auto& p : history) {
    csv += std::to_string(p.batch) + "," + std::to_string(p.iteration) + "," + cell(p.seconds, "%.4f") + "," +
           cell(p.data_residual, "%.9g") + "," + cell(p.objective, "%.9g") + "," + cell(p.psnr, "%.4f") + "," +
           cell(p.ssim, "%.5f") + "," + cell(p.held_out, "%.9g") + "\n";
    if (p.batch != last_batch) offset = batch_end, last_batch = p.batch;
    batch_end = offset + p.iteration;
    x.push_back(double(offset + p.iteration));
    obj.push_back(p.objective > 0 ? p.objective : NAN);
    res.push_back(p.data_residual > 0 ? p.data_residual : NAN);
  }
  write_text(dir + "/loss.csv", csv);
  // The residual where it was measured (the INR renders it at some checked steps only), and the
  // INR's held-out loss where it validated, each joined across the steps without one.
  std::vector<double> rx, ry, hx, hy;
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(res[i])) rx.push_back(x[i]), ry.push_back(res[i]);
    if (std::isfinite(history[i].held_out) && history[i].held_out > 0) hx.push_back(x[i]), hy.push_back(history[i].held_out);
  }
  std::vector<PlotSeries> series = {{objective, x, obj, plot_colour(0)}, {"data residual", rx, ry, plot_colour(1)}};
  if (!hx.empty()) series.push_back({"held-out loss (the values left out of the fit)", hx, hy, plot_colour(2)});
  PlotSpec spec;
  spec.title = "loss";
  spec.x_label = history.size() > 0 && history.back().batch > 0 ? "iteration (batches one after another)" : "iteration";
  spec.y_label = "loss (log scale)";
  spec.log_y = true;
  if (kept_step) spec.marks.push_back({double(*kept_step), "kept: step " + std::to_string(*kept_step)});
  if (warm_steps > 0)  // its loss is towards other targets (FISTA-TV's frames), so only its extent is drawn
    spec.spans.push_back({-double(warm_steps), 0.0, "warm start: " + std::to_string(warm_steps) + " steps to FISTA-TV's frames"});
  bool any = false;
  for (size_t i = 0; i < x.size(); ++i) any = any || std::isfinite(obj[i]) || std::isfinite(res[i]);  // NaN: not positive
  if (!any) {  // nothing positive to draw (an empty history): one point at 0 keeps the picture honest
    series = {{"no loss recorded", {0.0}, {1.0}, plot_colour(0), true}};
  }
  write_png(dir + "/loss.png", plot_lines(series, spec), 0, 8, 1.f);
}

void check_video(const std::string& format) {
  if (format != "mp4" && format != "gif") bad_input("--video '" + format + "': expected mp4 or gif");
  if (io::find_program("ffmpeg").empty())
    bad_input("--video " + format + ": needs the ffmpeg program, which is not on PATH (Debian: apt-get install ffmpeg)");
}

void write_video(const std::string& dir, const std::string& format, int frames, double fps) {
  const std::string ffmpeg = io::find_program("ffmpeg");
  if (ffmpeg.empty()) bad_input("--video: ffmpeg is not on PATH");
  // The frames' names (frame_000.png ...: more digits past 1000 frames) as write_frames makes them.
  const int digits = std::max(3, int(std::to_string(std::max(0, frames - 1)).size()));
  const std::string pattern = dir + "/frame_%0" + std::to_string(digits) + "d.png";
  const std::string out = dir + "/recon." + format;
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::vector<std::string> args = {ffmpeg, "-nostdin", "-y", "-loglevel", "error", "-framerate", rate, "-i", pattern};
  if (format == "mp4")
    args.insert(args.end(), {"-vf", "scale=trunc((iw+1)/2)*2:trunc((ih+1)/2)*2:flags=neighbor", "-c:v", "libx264",
                             "-pix_fmt", "yuv420p", "-crf", "18"});
  else
    args.insert(args.end(), {"-vf", "split[a][b];[a]palettegen[p];[b][p]paletteuse", "-loop", "0"});
  args.push_back(out);
  const io::ProgramOutput r = io::run_program(args, 1 << 16);
  std::error_code ec;
  if (r.exit_code != 0 || !std::filesystem::exists(out)) {
    std::filesystem::remove(out, ec);
    std::string msg = r.err;
    if (msg.size() > 400) msg = msg.substr(0, 400) + "...";
    bad_input("--video " + format + ": ffmpeg failed" + (msg.empty() ? std::string() : ": " + msg));
  }
}

void write_trajectories(const std::string& dir, const pipeline::InrResult& r) {
  const Shape& s = r.rec.shape;
  const int F = s.frames;
  const pipeline::Trajectories t = pipeline::trajectories(r);
  const size_t P = t.start.size() / 2;
  std::string csv = "point,window,frame,x,y,dx,dy,on_object\n";
  for (size_t p = 0; p < P; ++p)
    for (int f = 0; f < F; ++f) {
      const float x = t.positions[size_t(f)][2 * p], y = t.positions[size_t(f)][2 * p + 1];
      char line[200];
      std::snprintf(line, sizeof line, "%zu,%d,%d,%.4f,%.4f,%.4f,%.4f,%d\n", p, t.owner[size_t(f)], f, x, y, x - t.start[2 * p],
                    y - t.start[2 * p + 1], int(t.on_object[p]));
      csv += line;
    }
  write_text(dir + "/trajectories.csv", csv);
  // The picture: the tracks on the object over the first frame, coloured by frame, with axes in
  // pixels and a colour bar.
  std::vector<Track> tracks;
  for (size_t p = 0; p < P; ++p) {
    if (!t.on_object[p]) continue;
    Track tr;
    tr.x.assign(size_t(F), NAN), tr.y.assign(size_t(F), NAN);
    for (int f = 0; f < F; ++f) tr.x[size_t(f)] = t.positions[size_t(f)][2 * p], tr.y[size_t(f)] = t.positions[size_t(f)][2 * p + 1];
    tracks.push_back(std::move(tr));
  }
  const Video first = r.rec.frames(0, 1);
  const float m0 = max_value(first);
  const Video img = plot_tracks(first, m0 > 0 ? 1.f / m0 : 1.f, tracks, F,
                                "tracks of points on the object (" + std::to_string(tracks.size()) + ")");
  write_png(dir + "/trajectories.png", img, 0, 8, 1.f);
}

bool is_output_name(const std::string& name) {
  for (const char* prefix : {"frame_", "motion", "recon.", "loss.", "trajectories.", ".stinr"})
    if (name.rfind(prefix, 0) == 0) return true;
  return name == "plan.json" || name == "parameters.f32" || name == "run.json";
}

std::optional<OutputFolder> plan_partial_folder(const OutputFolder& out, const std::vector<std::string>& inputs,
                                                const std::string& made_by) {
  const FolderMarker old = folder_marker(out.path);
  std::error_code ec;
  if (!out.replaces || std::filesystem::is_empty(out.path, ec) || (old.made_by == made_by && old.partial)) return std::nullopt;
  const std::string p = out.path + ".partial";
  if (const std::string why = not_own_folder(p, made_by); !why.empty())
    bad_input(p + ": " + why + "; an interrupted rerun of --out " + out.path +
              " would keep its frames there: move it away (nothing was changed)");
  return plan_output_folder(p, inputs, false, made_by, "--out " + out.path + "'s partial folder", "");
}

void remove_partial_folder(const OutputFolder& out, const std::string& made_by) {
  const std::string p = out.path + ".partial";
  if (const FolderMarker m = folder_marker(p); m.made_by == made_by && m.partial) remove_own_folder(p, made_by);
}


std::string region_psnr_text(const RegionMetrics& r) {
  if (r.pixels <= 0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", r.psnr);
  return b;
}

}  // namespace stinr::cli
