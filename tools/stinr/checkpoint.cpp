#include "checkpoint.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/json.hpp"
#include "io/durable_file.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "pipeline/option_table.hpp"

namespace stinr::cli {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFile = "checkpoint.bin";

}  // namespace

std::string checkpoint_dir(const std::string& out) {
  std::string o = out;
  while (o.size() > 1 && o.back() == '/') o.pop_back();
  return o + ".checkpoint";
}

void clean_checkpoint_temporaries(const std::string& out) {
  const std::string dir = checkpoint_dir(out);
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (dead_temporary(e.path().filename().string(), kFile)) {
      std::error_code e2;
      fs::remove(e.path(), e2);
    }
}

void plan_checkpoint(const std::string& out, const std::vector<std::string>& inputs, bool force) {
  const std::string dir = checkpoint_dir(out);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  const std::string where = "; --out " + out + " keeps its checkpoint there";
  if (fs::exists(st) && st.type() != fs::file_type::directory)
    bad_input(dir + ": exists and is not a folder" + where + ": move it away (nothing was changed)");
  if (fs::exists(st) && !force) {
    if (const std::string why = not_own_folder(dir, kCheckpointMaker); !why.empty())
      bad_input(dir + ": " + why + where + ": move it away, or pass --force to replace it (nothing was changed)");
    if (fs::exists(fs::path(dir) / "state.txt", ec) && !fs::exists(fs::path(dir) / kFile, ec))
      bad_input(dir + ": holds the checkpoint of an earlier run, in the format of an earlier stinr (5), which this one "
                "cannot resume; pass --force to discard it and start again (nothing was changed)");
    if (fs::exists(fs::path(dir) / kFile, ec)) {
      std::string step;
      try {
        const InrCheckpoint c = read_checkpoint(out).state;
        step = " (step " + std::to_string(c.steps_done + c.state.k) + ")";
      } catch (const Error&) {
      }
      bad_input(dir + ": holds the checkpoint of an earlier run" + step + "; continue it with: stinr reconstruct --resume " +
                out + ", or pass --force to discard it and start again (nothing was changed)");
    }
  }
  // The rules every output keeps (not the current folder, an input, inside an input folder).
  plan_output_folder(dir, inputs, true, kCheckpointMaker, "the checkpoint folder of --out " + out + ",");
  // Only a run that goes ahead removes a killed run's temporaries: a refused one changes nothing.
  clean_checkpoint_temporaries(out);
}

void remove_checkpoint(const std::string& out) {
  const std::string dir = checkpoint_dir(out);
  // Only the checkpoint's own files: what someone put in the folder stays, and so does it.
  if (const std::vector<std::string> kept = remove_own_folder(dir, kCheckpointMaker); !kept.empty())
    std::fprintf(stderr, "stinr: kept %s: it holds files stinr did not write (%s%s)\n", dir.c_str(), kept.front().c_str(),
                 kept.size() > 1 ? (" and " + std::to_string(kept.size() - 1) + " more").c_str() : "");
}

uint64_t hash_inputs(const std::vector<std::string>& paths) {
  uint64_t h = 1469598103934665603ull;
  auto feed = [&](const std::string& file) {
    std::ifstream f(file, std::ios::binary);
    char buf[65536];
    while (f.read(buf, sizeof buf) || f.gcount() > 0) {
      for (std::streamsize i = 0; i < f.gcount(); ++i) h = (h ^ uint8_t(buf[i])) * 1099511628211ull;
      if (!f) break;
    }
    for (char c : fs::path(file).filename().string()) h = (h ^ uint8_t(c)) * 1099511628211ull;
  };
  for (const std::string& p : paths) {
    if (p.empty()) continue;
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(p, ec))
        if (e.is_regular_file()) files.push_back(e.path().string());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) feed(f);
    } else {
      feed(p);
    }
  }
  return h;
}

void write_checkpoint(const std::string& out, const run::CheckpointRecord& r) {
  const std::string dir = checkpoint_dir(out);
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) {  // the first checkpoint of this run (planned: absent or ours)
    fs::create_directory(dir, ec);
    if (ec) bad_input(dir + ": cannot create the checkpoint folder (" + ec.message() + ")");
    Json m = Json::object();
    m.set("made_by", kCheckpointMaker).set("files", Json::array().push(kFile));
    write_text(dir + "/" + kMarker, m.dump() + "\n");
  }
  run::write_checkpoint_file(dir + "/" + kFile, r);  // one rename: the old checkpoint or the new, whole
}

void write_floats(const std::string& path, const std::vector<float>& v) {
  write_text(path, std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float)));
}

run::CheckpointRecord read_checkpoint(const std::string& out) {
  const std::string path = checkpoint_dir(out) + "/" + kFile;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec)) && fs::exists(checkpoint_dir(out) + "/state.txt", ec))
    bad_input("--resume " + out + ": " + checkpoint_dir(out) + " holds a checkpoint in the format of an earlier stinr (5); "
              "this one reads format " + std::to_string(run::kCheckpointFormat) + " and cannot continue it: start again with --force");
  if (!fs::exists(fs::symlink_status(path, ec))) bad_input("--resume " + out + ": no checkpoint (" + path + " is missing)");
  return run::read_checkpoint_file(path);
}

std::vector<std::string> caller_args(const std::vector<std::string>& args) {
  std::vector<std::string> kept;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const pipeline::OptionSpec* s = nullptr;
    if (a.rfind("--", 0) == 0) {
      std::string name = a.substr(2, a.find('=') == std::string::npos ? std::string::npos : a.find('=') - 2);
      for (char& c : name) c = c == '-' ? '_' : c;
      s = pipeline::find_option(name);
      if (name == "lambda_") s = nullptr;
    }
    if (!s) {
      kept.push_back(a);
      continue;
    }
    if (a.find('=') == std::string::npos && !s->bare_flag) ++i;  // and its value
  }
  return kept;
}

ResumeCommandLine resume_command_line(const std::vector<std::string>& given) {
  std::string dir, device;
  bool has_device = false;
  std::vector<std::string> others;
  for (size_t i = 0; i < given.size(); ++i) {
    if (given[i] == "--resume" && i + 1 < given.size()) dir = given[++i];
    else if (given[i].rfind("--resume=", 0) == 0) dir = given[i].substr(9);
    else if (given[i] == "--device" && i + 1 < given.size()) device = given[++i], has_device = true;
    else if (given[i] != "reconstruct") others.push_back(given[i]);
  }
  if (dir.empty()) bad_input("--resume needs the output folder of the run to continue");
  if (!others.empty())
    bad_input("--resume " + dir + ": the other options come from the checkpoint; only --device may be given (got " +
              others.front() + ")");
  ResumeCommandLine r;
  r.recorded = read_checkpoint(dir).caller;
  if (has_device)
    for (size_t i = 0; i + 1 < r.recorded.size(); ++i)
      if (r.recorded[i] == "--device") r.recorded.erase(r.recorded.begin() + long(i), r.recorded.begin() + long(i) + 2);
  r.parse = r.recorded;
  if (has_device) r.parse.insert(r.parse.end(), {"--device", device});
  r.parse.insert(r.parse.end(), {"--resume", dir});
  return r;
}

}  // namespace stinr::cli
