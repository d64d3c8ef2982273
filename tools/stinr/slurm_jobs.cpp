#include "slurm_jobs.hpp"

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/json.hpp"
#include "io/image_io.hpp"
#include "io/subprocess.hpp"
#include "shard_files.hpp"

namespace stinr::cli {

std::string submission_path(const std::string& dir) { return dir + "/submit.json"; }

void write_submission(const Submission& s) {
  Json j = Json::object();
  j.set("made_by", "stinr slurm submit").set("out", s.out).set("dir", s.dir).set("stinr", s.stinr);
  j.set("shards", s.shards).set("max_restarts", s.max_restarts);
  Json tasks = Json::array(), merges = Json::array();
  for (const auto& t : s.tasks) tasks.push(t);
  for (const auto& m : s.merges) merges.push(m);
  j.set("tasks", tasks).set("merges", merges);
  write_text(submission_path(s.dir), j.dump() + "\n");
}

Submission read_submission(const std::string& out) {
  const std::string dir = std::filesystem::absolute(out).lexically_normal().string() + ".slurm";
  const std::string path = submission_path(dir);
  if (!std::filesystem::is_regular_file(path))
    bad_input(out + ": no submission (" + path + " is missing; stinr slurm submit --out " + out + " makes one)");
  const Json j = Json::parse(read_text(path), path);
  if (!j.has("made_by") || j["made_by"].str() != "stinr slurm submit") bad_input(path + ": not written by stinr slurm submit");
  Submission s;
  s.out = j["out"].str(), s.dir = j["dir"].str(), s.stinr = j["stinr"].str();
  s.shards = int(j["shards"].number(0)), s.max_restarts = int(j["max_restarts"].number(3));
  for (const Json& t : j["tasks"].items()) s.tasks.push_back(t.str());
  for (const Json& m : j["merges"].items()) s.merges.push_back(m.str());
  if (s.shards < 1 || int(s.tasks.size()) != s.shards) bad_input(path + ": its tasks do not match its " + std::to_string(s.shards) + " shards");
  return s;
}

std::string shard_dir(const Submission& s, int k) { return s.dir + "/shard_" + std::to_string(k); }

bool shard_done(const Submission& s, int k) {
  return std::filesystem::is_regular_file(shard_dir(s, k) + "/" + kShardManifest);
}

std::string slurm_program(const std::string& name) {
  const std::string p = io::find_program(name);
  if (p.empty())
    bad_input(name + " is not on PATH: stinr slurm needs Slurm's client commands (Debian: apt install slurm-client) on a "
                     "machine of the cluster");
  return p;
}

std::string slurm_run(const std::vector<std::string>& argv) {
  std::vector<std::string> a = argv;
  a[0] = slurm_program(a[0]);
  const io::ProgramOutput r = io::run_program(a, size_t(16) << 20);
  if (r.exit_code != 0) {
    std::string cmd;
    for (const auto& x : argv) cmd += (cmd.empty() ? "" : " ") + x;
    std::string err = r.err.substr(0, 600);
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    bad_input(cmd + " failed (exit " + std::to_string(r.exit_code) + ")" + (err.empty() ? "" : ": " + err));
  }
  return r.out;
}

std::string sbatch(const std::vector<std::string>& options, const std::string& script) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), options.begin(), options.end());
  argv.push_back(script);
  std::string id = slurm_run(argv);
  id = id.substr(0, id.find_first_of(";\n"));  // "ID" or "ID;CLUSTER"
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) bad_input("sbatch " + script + ": no job id in its answer");
  return id;
}

JobState job_state(const std::string& job) {
  JobState st;
  std::vector<std::string> a = {slurm_program("scontrol"), "show", "job", "--oneliner", job};
  const io::ProgramOutput r = io::run_program(a, size_t(1) << 20);
  if (r.exit_code != 0) return st;  // Slurm no longer knows it (its record aged out)
  // The first record's KEY=VALUE words (an array task's own record).
  std::istringstream in(r.out.substr(0, r.out.find('\n')));
  for (std::string w; in >> w;) {
    const size_t eq = w.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = w.substr(0, eq), v = w.substr(eq + 1);
    if (key == "JobState") st.state = v;
    else if (key == "Restarts") st.restarts = std::atoi(v.c_str());
    else if (key == "ExitCode") st.exit_code = std::atoi(v.c_str()), st.signal = std::atoi(v.substr(v.find(':') + 1).c_str());
  }
  return st;
}

}  // namespace stinr::cli
