// stinr montage --out FILE.png IMAGE... [--rows R] [--row-scale]
// Pictures side by side (each scaled to its own maximum, or to its row's), in R rows of equal count: how the
// pictures in docs/ are made from stinr's outputs.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "commands.hpp"
#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "io/montage.hpp"

namespace stinr::cli {

void add_montage(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("montage", "Write images side by side into one PNG (each scaled to its maximum)");
  struct Opts {
    std::string out;
    std::vector<std::string> images;
    int rows = 1;
    bool force = false, row_scale = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--out", o->out, "Output PNG")->required();
  cmd->add_option("--rows", o->rows, "Rows of tiles (the images are split evenly)")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_flag("--force", o->force, "Replace --out even when it is not a montage stinr wrote");
  cmd->add_flag("--row-scale", o->row_scale, "One scale per row (its largest value) instead of one per image: a row of "
                                              "frames, or of frame-to-frame changes, keeps its magnitudes comparable");
  cmd->add_option("images", o->images, "Input images (PNG, TIFF, NPY), in order")->required();
  cmd->callback([o, &exit_code] {
    const int n = int(o->images.size());
    if (n % o->rows != 0) bad_input(std::to_string(n) + " images do not split into " + std::to_string(o->rows) + " rows");
    o->out = plan_output_file("--out", o->out, o->images, "stinr montage", o->force, "--force");
    std::vector<Video> v;
    v.reserve(size_t(n));
    for (const auto& p : o->images) v.push_back(to_unit(read_image(p)));
    const int per_row = n / o->rows;
    std::vector<std::vector<Tile>> rows(size_t(o->rows));
    std::vector<float> row_max(size_t(o->rows), 0.f);
    for (int i = 0; i < n; ++i) row_max[size_t(i / per_row)] = std::max(row_max[size_t(i / per_row)], max_value(v[size_t(i)]));
    for (int i = 0; i < n; ++i) {
      const float m = row_max[size_t(i / per_row)];
      rows[size_t(i / per_row)].push_back({&v[size_t(i)], 0, o->row_scale && m > 0 ? 1.f / m : 0.f});
    }
    const Video m = compose_montage(rows);
    write_png(o->out, m, 0, 8, 1.f, "stinr montage");
    std::printf("montage: %d image(s) in %d row(s); wrote %s\n", n, o->rows, o->out.c_str());
    exit_code = 0;
  });
}

}  // namespace stinr::cli
