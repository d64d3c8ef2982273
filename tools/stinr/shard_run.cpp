#include "shard_run.hpp"

#include <tuple>

#include <cstdio>
#include <cstdlib>

#include "checkpoint.hpp"
#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "options.hpp"
#include "pipeline/option_table.hpp"

namespace stinr::cli {

// --shard K/N: whole numbers with 0 <= K < N, for the INR, without --gt or --metrics-json.
pipeline::Options::Shard parse_shard(const Flags& o, bool inr) {
  const std::string& t = *o.shard;
  if (!inr) bad_input("--shard " + t + ": only the INR is sharded (--method inr)");
  const size_t slash = t.find('/');
  char *e1 = nullptr, *e2 = nullptr;
  const long k = slash == std::string::npos ? -1 : std::strtol(t.substr(0, slash).c_str(), &e1, 10);
  const long n = slash == std::string::npos ? -1 : std::strtol(t.substr(slash + 1).c_str(), &e2, 10);
  if (slash == std::string::npos || slash == 0 || slash + 1 == t.size() || *e1 || *e2 || k < 0 || n < 1 || k >= n || n > 1000000)
    bad_input("--shard '" + t + "': expected K/N, whole numbers with 0 <= K < N (K counts from 0, as $SLURM_ARRAY_TASK_ID)");
  if (!o.gt.empty()) bad_input("--gt " + o.gt + ": a shard has no frames to score; score the merged output (stinr eval)");
  if (!o.metrics.empty()) bad_input("--metrics-json " + o.metrics + ": a shard's record is its run.json; merge writes the run's");
  return {int(k), int(n)};
}

// --check-only: the options (checked already) and the data read and checked as a run would,
// and the INR's windows and this shard's; nothing is written.
void check_only(const Flags& o, const pipeline::Options& po, const PrepareOptions& prep) {
  const DataPair d = load_pair(o.psf, o.meas, prep);
  pipeline::check_options(po, d.meas.shape.frames);
  const Shape& s = d.meas.shape;
  std::string line = "check: " + o.method + ", " + std::to_string(s.frames) + " frame(s) of " + std::to_string(s.height) + "x" +
                     std::to_string(s.width) + ", " + std::to_string(s.channels) + " channel(s)";
  if (o.method == "inr") {
    const auto spans = pipeline::inr_windows(d.meas, po, d.saturated);
    const int overlap = spans.size() > 1 ? spans[0].f0 + spans[0].n - spans[1].f0 : 0;
    line += "; " + std::to_string(spans.size()) + " window(s) of " + std::to_string(spans[0].n) + " frame(s), overlapping by " +
            std::to_string(overlap);
    if (po.shard.count > 0) {
      const auto r = pipeline::shard_windows(int(spans.size()), po.shard.index, po.shard.count);
      line += "; shard " + std::to_string(po.shard.index) + "/" + std::to_string(po.shard.count) + ": windows " +
              std::to_string(r.first) + "-" + std::to_string(r.end - 1);
    }
  }
  if (o.summary_out.empty()) {
    std::printf("%s; nothing written\n", line.c_str());
    return;
  }
  // The summary a shard's --summary reads: to stdout ("-"), or a file planned as any output.
  const SummaryFile f{pipeline::summarize(d.meas, po, d.saturated), input_checksums(o), frame_checksums(d.meas), given_json(po)};
  if (o.summary_out == "-") {
    std::fprintf(stderr, "%s; the summary on stdout\n", line.c_str());
    std::fputs(summary_text(f).c_str(), stdout);
    return;
  }
  const std::string path = plan_output_file("--summary-out", o.summary_out, {o.psf, o.meas, o.prep.dark, config_file()},
                                            "stinr reconstruct --check-only --summary-out", o.force, "--force");
  write_text(path, summary_text(f));
  std::printf("%s; wrote the summary %s\n", line.c_str(), path.c_str());
}

void check_summary_inputs(const SummaryFile& f, const Flags& o) {
  for (const auto& [key, flag, path] : {std::tuple<const char*, const char*, const std::string&>{"psf", "--psf", o.psf},
                                        {"dark", "--background", o.prep.dark}, {"gt", "--gt", o.gt}}) {
    const bool recorded = f.inputs.has(key);
    if (!recorded && path.empty()) continue;
    if (recorded != !path.empty())
      bad_input("--summary " + o.summary + ": made " + (recorded ? "with " : "without ") + flag + ", this shard runs " +
                (path.empty() ? "without it" : "with " + path) + "; make the summary with the shards' files");
    char hex[24];
    std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)hash_inputs({path}));
    if (f.inputs[key]["fnv1a64"].str() != hex)
      bad_input("--summary " + o.summary + ": made from another " + flag + " file than " + path + " (checksum " +
                f.inputs[key]["fnv1a64"].str() + ", this one's " + hex + "); make the summary with the shards' files");
  }
}

// A shard's frames (from `first`) against the summary it was given: the video's frame count and
// frame shape, and each frame's checksum.
void check_summary(const SummaryFile& f, const DataPair& d, const Flags& o, int first) {
  const Shape& v = f.summary.shape;
  const Shape& m = d.meas.shape;
  if (d.meas_frames != v.frames || m.channels != v.channels || m.height != v.height || m.width != v.width)
    bad_input("--summary " + o.summary + " is of " + v.str() + ", but --meas " + o.meas + " holds " + std::to_string(d.meas_frames) +
              " frame(s) of " + Shape{1, m.channels, m.height, m.width}.str() + " after preprocessing");
  // The frames read are the summary's, prepared the same way.
  const std::vector<uint64_t> got = frame_checksums(d.meas);
  for (size_t i = 0; i < got.size(); ++i)
    if (got[i] != f.frame_checksums[size_t(first) + i])
      bad_input("--summary " + o.summary + ": frame " + std::to_string(first + int(i)) + " of --meas " + o.meas +
                " is not the one it was made from (other data, or other preprocessing); make the summary again");
}

}  // namespace stinr::cli
