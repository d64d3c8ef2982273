#pragma once
// A shard folder (`reconstruct --shard K/N`) and what `stinr merge` reads back from it: each of
// its windows' own frames and canonical motion (window_NNNN.npy, window_NNNN_motion.npy, float32,
// before the blend), and shard.json: the shard and its windows, the video, the inputs'
// checksums, the options, the stinr version, the values the join needs exactly (hex floats),
// the loss history and the shard's run record.
#include <string>
#include <vector>

#include "core/json.hpp"
#include "pipeline/reconstruct.hpp"

namespace stinr::cli {

constexpr const char* kShardManifest = "shard.json";

// What makes two shards parts of one run: the same stinr, inputs, options and command line
// (its outputs and device aside), the same video and windows. Compared key by key by merge.
struct ShardIdentity {
  std::string version, commit;
  Json inputs = Json::object();   // key -> {path, fnv1a64}
  Json options = Json::object();  // the method's options as given (name -> text)
  Json command = Json::array();   // the command line's own arguments (no method options) without identity_args' flags
  int count = 0;                  // N of K/N
  int frames = 0, channels = 0, height = 0, width = 0;
  int window = 0, overlap = 0;
  bool motion = false;
};

struct ShardFolder {
  ShardIdentity id;
  int index = 0;             // K of K/N
  int first = 0, end = 0;    // its windows [first, end)
  float ymax = 1;            // the measurements' maximum (Result::measurement_max)
  double zero_residual = 0;  // the whole video's
  Json record;               // the shard's run record (run.json)
  Json plan;                 // the plan (null without one)
  std::string device;
  pipeline::InrResult inr;   // its windows (parts), history and sums, as reconstruct() left them
  // read_shard: parameters.f32's bytes, checked against the CRC-32 shard.json records (empty
  // when the run kept none); merge writes these, never the file read a second time.
  std::string parameter_bytes;
};

// The command line's arguments that name this shard or where and how it runs, left out of
// ShardIdentity::command: --out, --shard, --checkpoint-every, --device, --resume (each with its
// value). Given the caller's arguments (caller_args: the method's options are compared apart),
// a resumed shard's are those of the run it continues.
std::vector<std::string> identity_args(const std::vector<std::string>& args);

// Writes shard.json and the windows' arrays into `dir` (a folder being published).
void write_shard(const std::string& dir, const ShardFolder& s);

// Reads a shard folder back, every count and shape checked: BadInput naming `dir` and what is
// wrong (not a shard folder, damaged, a window missing).
ShardFolder read_shard(const std::string& dir);

}  // namespace stinr::cli
