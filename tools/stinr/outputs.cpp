#include "outputs.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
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

extern char** environ;

namespace stinr::cli {

void write_loss(const std::string& dir, const std::vector<pipeline::LossPoint>& history, const std::string& objective) {
  std::string csv = "batch,iteration,seconds,data_residual,objective,psnr,ssim\n";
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
           cell(p.ssim, "%.5f") + "\n";
    if (p.batch != last_batch) offset = batch_end, last_batch = p.batch;
    batch_end = offset + p.iteration;
    x.push_back(double(offset + p.iteration));
    obj.push_back(p.objective > 0 ? std::log10(p.objective) : NAN);
    res.push_back(p.data_residual > 0 ? std::log10(p.data_residual) : NAN);
  }
  write_text(dir + "/loss.csv", csv);
  std::vector<PlotSeries> series = {{objective, x, obj, plot_colour(0)}, {"data residual", x, res, plot_colour(1)}};
  PlotSpec spec;
  spec.title = "loss";
  spec.x_label = history.size() > 0 && history.back().batch > 0 ? "iteration (batches one after another)" : "iteration";
  spec.y_label = "log10";
  bool any = false;
  for (size_t i = 0; i < x.size(); ++i) any = any || std::isfinite(obj[i]) || std::isfinite(res[i]);
  if (!any) {  // nothing positive to draw (an empty history): one point at 0 keeps the picture honest
    series = {{"no loss recorded", {0.0}, {0.0}, plot_colour(0), true}};
  }
  write_png(dir + "/loss.png", plot_lines(series, spec), 0, 8, 1.f);
}

std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(ss, d, ':');) {
    const std::string f = (d.empty() ? "." : d) + "/ffmpeg";
    if (access(f.c_str(), X_OK) == 0) return f;
  }
  return "";
}

void check_video(const std::string& format) {
  if (format != "mp4" && format != "gif") bad_input("--video '" + format + "': expected mp4 or gif");
  if (find_ffmpeg().empty())
    bad_input("--video " + format + ": needs the ffmpeg program, which is not on PATH (Debian: apt-get install ffmpeg)");
}

void write_video(const std::string& dir, const std::string& format, int frames, double fps) {
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty()) bad_input("--video: ffmpeg is not on PATH");
  // The frames' names (frame_000.png ...: more digits past 1000 frames) as write_frames makes them.
  const int digits = std::max(3, int(std::to_string(std::max(0, frames - 1)).size()));
  const std::string pattern = dir + "/frame_%0" + std::to_string(digits) + "d.png";
  const std::string out = dir + "/recon." + format, log = dir + "/.ffmpeg.log";
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::vector<std::string> args = {ffmpeg, "-nostdin", "-y", "-loglevel", "error", "-framerate", rate, "-i", pattern};
  if (format == "mp4")
    args.insert(args.end(), {"-vf", "scale=trunc((iw+1)/2)*2:trunc((ih+1)/2)*2:flags=neighbor", "-c:v", "libx264",
                             "-pix_fmt", "yuv420p", "-crf", "18"});
  else
    args.insert(args.end(), {"-vf", "split[a][b];[a]palettegen[p];[b][p]paletteuse", "-loop", "0"});
  args.push_back(out);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, ffmpeg.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  if (rc == 0) waitpid(pid, &status, 0);
  std::string msg;
  {
    std::ifstream f(log);
    std::stringstream b;
    b << f.rdbuf();
    msg = b.str();
  }
  std::error_code ec;
  std::filesystem::remove(log, ec);
  if (rc != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || !std::filesystem::exists(out)) {
    std::filesystem::remove(out, ec);
    if (msg.size() > 400) msg = msg.substr(0, 400) + "...";
    bad_input("--video " + format + ": ffmpeg failed" + (msg.empty() ? std::string() : ": " + msg));
  }
}

void write_trajectories(const std::string& dir, const pipeline::InrResult& r) {
  const Shape& s = r.rec.shape;
  const int F = s.frames, window = std::max(1, r.window);
  const pipeline::Trajectories t = pipeline::trajectories(r);
  const size_t P = t.start.size() / 2;
  std::string csv = "point,window,frame,x,y,dx,dy,on_object\n";
  for (int w0 = 0; w0 < F; w0 += window)
    for (size_t p = 0; p < P; ++p)
      for (int f = w0; f < std::min(F, w0 + window); ++f) {
        const float x = t.positions[size_t(f)][2 * p], y = t.positions[size_t(f)][2 * p + 1];
        char line[200];
        std::snprintf(line, sizeof line, "%zu,%d,%d,%.4f,%.4f,%.4f,%.4f,%d\n", p, w0 / window, f, x, y, x - t.start[2 * p],
                      y - t.start[2 * p + 1], int(t.on_object[size_t(w0 / window) * P + p]));
        csv += line;
      }
  write_text(dir + "/trajectories.csv", csv);
  // The picture, upscaled so the paths are visible: first frame grey, last frame magenta.
  const int up = std::max(1, 512 / std::max(s.height, s.width));
  const int H = s.height * up, W = s.width * up;
  Video img(Shape{1, 3, H, W});
  float m0 = 0, m1 = 0;
  for (int c = 0; c < s.channels; ++c)
    for (size_t i = 0; i < s.plane(); ++i) {
      m0 = std::max(m0, r.rec.plane(0, c)[i]);
      m1 = std::max(m1, r.rec.plane(F - 1, c)[i]);
    }
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      float g0 = 0, g1 = 0;
      for (int c = 0; c < s.channels; ++c) {
        g0 += r.rec.at(0, c, y / up, x / up) / float(s.channels);
        g1 += r.rec.at(F - 1, c, y / up, x / up) / float(s.channels);
      }
      g0 = m0 > 0 ? g0 / m0 : 0, g1 = m1 > 0 ? g1 / m1 : 0;
      img.at(0, 0, y, x) = std::min(1.f, 0.5f * g0 + 0.6f * g1);
      img.at(0, 1, y, x) = 0.5f * g0;
      img.at(0, 2, y, x) = std::min(1.f, 0.5f * g0 + 0.6f * g1);
    }
  // Paths: a line from frame to frame and a dot per frame, blue (first) through green to
  // yellow (last).
  auto put = [&](int x, int y, const float* col) {
    if (x < 0 || y < 0 || x >= W || y >= H) return;
    for (int c = 0; c < 3; ++c) img.at(0, c, y, x) = col[c];
  };
  for (int f = 0; f < F; ++f) {
    const float tt = F > 1 ? float(f) / float(F - 1) : 0.f;
    const float col[3] = {tt, 0.3f + 0.6f * tt, 1.f - tt};
    const int w = f / window;
    for (size_t p = 0; p < P; ++p) {
      if (!t.on_object[size_t(w) * P + p]) continue;
      const float x1 = t.positions[size_t(f)][2 * p] * float(up), y1 = t.positions[size_t(f)][2 * p + 1] * float(up);
      if (f > w * window) {
        const float x0 = t.positions[size_t(f - 1)][2 * p] * float(up), y0 = t.positions[size_t(f - 1)][2 * p + 1] * float(up);
        const int steps = std::max(1, int(std::ceil(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0)))));
        for (int k = 0; k <= steps; ++k) {
          const float a = float(k) / float(steps);
          put(int(x0 + a * (x1 - x0)), int(y0 + a * (y1 - y0)), col);
        }
      }
      put(int(x1), int(y1), col);
    }
  }
  write_png(dir + "/trajectories.png", img, 0, 8, 1.f);
}

bool is_output_name(const std::string& name) {
  for (const char* prefix : {"frame_", "motion", "recon.", "loss.", "trajectories.", ".stinr", ".ffmpeg"})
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
  if (const FolderMarker m = folder_marker(p); m.made_by == made_by && m.partial) {
    std::error_code ec;
    std::filesystem::remove_all(p, ec);
  }
}


std::string region_psnr_text(const RegionMetrics& r) {
  if (r.pixels <= 0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", r.psnr);
  return b;
}

}  // namespace stinr::cli
