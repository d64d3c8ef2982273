// stinr merge OUT SHARD_DIR... [--force]
// Joins the shard folders of one INR run (`reconstruct --shard K/N`) into OUT, the folder one
// `reconstruct` over every window would write, with its bits: every frame, motion file and
// track. Before anything is written, the shards are checked to belong together (the same stinr,
// inputs, options and command line; every shard exactly once); a refusal names the shard and
// what differs, and leaves OUT as it was. Two merges into one OUT at once: the second is refused.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <thread>

#include "commands.hpp"
#include "core/display.hpp"
#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "reconstruct_output.hpp"
#include "shard_files.hpp"

namespace stinr::cli {
namespace {

struct MergeFlags {
  std::string out;
  std::vector<std::string> shards;
  bool force = false;
};

// BadInput naming `b` unless its identity is `a`'s (key by key, saying which differs).
void check_same(const ShardFolder& a, const std::string& a_dir, const ShardFolder& b, const std::string& b_dir) {
  const ShardIdentity &x = a.id, &y = b.id;
  auto differ = [&](const std::string& what, const std::string& va, const std::string& vb) {
    bad_input(b_dir + ": not a shard of " + a_dir + "'s run: its " + what + " is " + vb + ", " + a_dir + "'s " + va +
              "; nothing was written");
  };
  if (x.version != y.version || x.commit != y.commit)
    differ("stinr", x.version + " (" + x.commit + ")", y.version + " (" + y.commit + ")");
  for (const auto& [key, v] : x.inputs.fields()) {
    if (!y.inputs.has(key)) differ("input list", key + " given", "no " + key);
    if (y.inputs[key]["fnv1a64"].str() != v["fnv1a64"].str())
      differ(key + " file (" + y.inputs[key]["path"].str() + ")", "checksum " + v["fnv1a64"].str(),
             "checksum " + y.inputs[key]["fnv1a64"].str());
  }
  if (y.inputs.fields().size() != x.inputs.fields().size()) differ("input list", x.inputs.dump(0), y.inputs.dump(0));
  if (x.options.dump(0) != y.options.dump(0)) differ("options", x.options.dump(0), y.options.dump(0));
  if (x.command.dump(0) != y.command.dump(0)) differ("command line (its files, preprocessing and outputs)", x.command.dump(0), y.command.dump(0));
  if (x.count != y.count) differ("shard count", std::to_string(x.count), std::to_string(y.count));
  const std::string sx = std::to_string(x.frames) + "x" + std::to_string(x.channels) + "x" + std::to_string(x.height) + "x" +
                         std::to_string(x.width) + ", windows of " + std::to_string(x.window) + " overlapping " +
                         std::to_string(x.overlap);
  const std::string sy = std::to_string(y.frames) + "x" + std::to_string(y.channels) + "x" + std::to_string(y.height) + "x" +
                         std::to_string(y.width) + ", windows of " + std::to_string(y.window) + " overlapping " +
                         std::to_string(y.overlap);
  if (sx != sy || x.motion != y.motion) differ("video", sx, sy);
  if (a.ymax != b.ymax) differ("measurement scale", std::to_string(a.ymax), std::to_string(b.ymax));
}

// The run record: the last shard's (its windows' model is the last window's, as one run
// reports it) with the joined run's numbers, the shards, and this command.
Json merged_record(const ShardFolder& last, const pipeline::Result& r, const std::vector<std::string>& dirs,
                   const std::vector<ShardFolder>& shards, float shown_scale) {
  Json m = Json::object();
  for (const auto& [k, v] : last.record.fields()) m.set(k, v);
  m.set("joined_by", "stinr merge");
  m.set("iterations", r.iterations).set("batches", r.batches).set("frames", r.frames.shape.frames);
  m.set("steps", r.inr->steps).set("rollbacks", r.inr->rollbacks).set("early_stops", r.inr->early_stops);
  m.set("seconds_total", r.seconds).set("seconds_per_step", r.inr->seconds_per_step);
  m.set("data_residual", r.residual).set("zero_residual", r.zero_residual).set("output_scale", double(shown_scale));
  Json list = Json::array();
  for (size_t k = 0; k < shards.size(); ++k)
    list.push(Json::object()
                  .set("folder", dirs[k])
                  .set("shard", shards[k].index)
                  .set("windows", std::to_string(shards[k].first) + "-" + std::to_string(shards[k].end - 1))
                  .set("seconds", shards[k].inr.seconds)
                  .set("device", shards[k].device));
  m.set("shards", list);
  Json command = Json::array();
  command.push("stinr");
  for (const std::string& a : original_args()) command.push(a);
  m.set("merge_command", command);
  return m;
}

void merge_command(const MergeFlags& o) {
  // 1. Every shard read and checked, in shard order; every one exactly once.
  std::vector<ShardFolder> shards;
  std::vector<std::string> dirs;
  std::map<int, std::string> seen;
  for (const std::string& dir : o.shards) {
    ShardFolder s = read_shard(dir);
    if (!shards.empty()) check_same(shards.front(), dirs.front(), s, dir);
    if (seen.count(s.index))
      bad_input("shard " + std::to_string(s.index) + "/" + std::to_string(s.id.count) + " is given twice: " + seen[s.index] + " and " +
                dir + "; nothing was written");
    seen[s.index] = dir;
    shards.push_back(std::move(s));
    dirs.push_back(dir);
  }
  const int N = shards.front().id.count;
  for (int k = 0; k < N; ++k)
    if (!seen.count(k))
      bad_input("shard " + std::to_string(k) + "/" + std::to_string(N) + " is missing (" + std::to_string(seen.size()) + " of " +
                std::to_string(N) + " given; its folder is written when its run finishes); nothing was written");
  {  // the run's totals fit what one run counts
    double steps = 0, rollbacks = 0, stops = 0;
    for (const ShardFolder& s : shards) steps += s.inr.steps, rollbacks += s.inr.rollbacks, stops += s.inr.early_stops;
    if (steps > 2147483647.0 || rollbacks > 2147483647.0 || stops > 2147483647.0)
      bad_input("the shards' steps (" + std::to_string(long(steps)) + ") pass what one run counts (2^31 - 1): a damaged shard.json; "
                "nothing was written");
  }
  std::vector<size_t> order(shards.size());
  for (size_t i = 0; i < shards.size(); ++i) order[size_t(shards[i].index)] = i;
  // 2. The output, planned (refused: nothing touched) and locked against a second merge.
  // The run's inputs too (the dataset the shards were made from): never replaced, even with
  // --force, as reconstruct refuses its own inputs.
  std::vector<std::string> inputs = o.shards;
  for (const auto& [key, v] : shards.front().id.inputs.fields())
    for (const char* k : {"path", "absolute"})
      if (v.has(k) && !v[k].str().empty()) inputs.push_back(v[k].str());
  const OutputFolder out = plan_output_folder(o.out, inputs, o.force, kMadeBy, "OUT");
  const OutputLock lock(out.path);
  if (const char* pause = std::getenv("STINR_TEST_MERGE_PAUSE"))  // tests only: hold the lock a while
    std::this_thread::sleep_for(std::chrono::milliseconds(std::atol(pause)));
  // 3. The join, in shard order.
  std::vector<ShardFolder> sorted;
  std::vector<std::string> sorted_dirs;
  for (size_t i : order) sorted.push_back(std::move(shards[i])), sorted_dirs.push_back(dirs[i]);
  const ShardFolder &first = sorted.front(), &last = sorted.back();
  std::vector<pipeline::InrResult> parts;
  for (const ShardFolder& s : sorted) parts.push_back(s.inr);
  const Shape video{first.id.frames, first.id.channels, first.id.height, first.id.width};
  pipeline::Result r = pipeline::join_shards(std::move(parts), video, first.ymax, first.zero_residual);
  for (const Video* v : {&r.frames, &r.motion})  // the windows' values at the measurements' scale
    for (float x : v->data)
      if (!std::isfinite(x))
        bad_input("the shards' windows at their measurement scale (" + std::to_string(first.ymax) +
                  ") give values beyond float32: damaged shard files; nothing was written");
  // 4. The files, as the shards' command line chose them.
  const Json& files = last.record["files"];
  FileChoices f;
  f.npy = files["save_npy"].boolean(), f.fps = files["fps"].number(10);
  if (!files["video"].is_null()) f.video = files["video"].str();
  f.display.gamma = files["display_gamma"].number(1), f.display.clip_percentile = files["display_clip"].number(100);
  if (f.video) {
    try {
      check_video(*f.video);
    } catch (const Error& e) {
      bad_input(sorted_dirs.back() + "/" + kShardManifest + ": record.files.video: " + e.what());
    }
  }
  float shown_scale = 1;
  const Video shown = display_frames(r.frames, f.display, &shown_scale);
  const Json record = merged_record(last, r, sorted_dirs, sorted, shown_scale);
  Json marker = Json::object();
  marker.set("made_by", kMadeBy).set("method", "inr").set("joined_by", "stinr merge").set("shards", N);
  publish_folder(out, marker.dump() + "\n", [&](const std::string& tmp) {
    write_result_files(tmp, r, shown, f);
    if (!first.plan.is_null()) write_text(tmp + "/plan.json", first.plan.dump() + "\n");
    write_text(tmp + "/run.json", record.dump() + "\n");
    if (!last.parameter_bytes.empty()) write_text(tmp + "/parameters.f32", last.parameter_bytes);  // checked by read_shard
  });
  std::printf("merge: %d shard(s), %d window(s), %d frame(s), %.2f s of shard work; wrote %s/\n", N, r.batches, video.frames,
              r.seconds, out.path.c_str());
}

}  // namespace

void add_merge(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("merge", "Join the shard folders of one INR run (reconstruct --shard K/N) into OUT");
  auto o = std::make_shared<MergeFlags>();
  cmd->add_option("OUT", o->out, "Output folder (new, empty, or one stinr made), as reconstruct --out writes it")->required();
  cmd->add_option("SHARD_DIR", o->shards, "The shard folders, every one of 0/N ... N-1/N, in any order")->required();
  cmd->add_flag("--force", o->force, "Replace an existing non-empty folder stinr did not make (never an input or above one)");
  cmd->footer(
      "Example (three shards of one video, each run anywhere, then joined):\n"
      "  for k in 0 1 2; do stinr reconstruct --psf psf.tif --meas raw/ --method inr --shard $k/3 --out part_$k; done\n"
      "  stinr merge rec part_0 part_1 part_2\n"
      "The frames, motion and tracks are those one reconstruct over every window writes (docs/scale.md).");
  cmd->callback([o, &exit_code] {
    merge_command(*o);
    exit_code = 0;
  });
}

}  // namespace stinr::cli
