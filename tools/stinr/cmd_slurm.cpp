// stinr slurm submit --shards N --out OUT [--partition P] [--time T] [--gpus-per-shard G]
//   [--cpus-per-shard C] [--checkpoint-every S] [--max-restarts R] RECONSTRUCT_OPTIONS [-- SBATCH_OPTIONS]
// stinr slurm status OUT
// stinr slurm finish OUT   (what the merge job runs)
// A long video as a Slurm job array: one task per shard (reconstruct --shard K/N with
// checkpoints), and a merge job once every task has ended. A task killed, preempted or near
// its time limit resumes from its checkpoint: Slurm requeues it (--requeue; the signal before
// the time limit makes stinr checkpoint and the task requeue itself), and the merge job
// requeues a task that ended without its shard (up to --max-restarts times) and waits for it
// again. Nothing here schedules: Slurm does.
#include <cstdio>
#include <filesystem>
#include <set>

#include "commands.hpp"
#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "io/subprocess.hpp"
#include "options.hpp"
#include "reconstruct_output.hpp"
#include "slurm_jobs.hpp"

namespace stinr::cli {
namespace {

namespace fs = std::filesystem;

struct SubmitFlags {
  int shards = 0;
  std::string out, partition, time;
  int gpus = 0, cpus = 1, checkpoint_every = 200, max_restarts = 3;
  int warn_seconds = 120;  // the signal before the time limit
};

// A word for bash, single-quoted.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The submit command's arguments split: reconstruct's (everything not the command's own flag),
// and sbatch's (after "--").
struct SplitArgs {
  std::vector<std::string> reconstruct, sbatch;
};
SplitArgs split_args(const std::vector<std::string>& args) {
  static const std::set<std::string> own = {"--shards", "--out", "--partition", "--time", "--gpus-per-shard",
                                            "--cpus-per-shard", "--checkpoint-every", "--max-restarts", "--warn-seconds"};
  SplitArgs r;
  size_t i = 0;
  while (i < args.size() && (args[i] == "slurm" || args[i] == "submit")) ++i;
  bool after = false;
  for (; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (after) {
      r.sbatch.push_back(a);
    } else if (a == "--") {
      after = true;
    } else if (own.count(a)) {
      ++i;  // and its value
    } else if (own.count(a.substr(0, a.find('=')))) {
      continue;
    } else {
      r.reconstruct.push_back(a);
    }
  }
  return r;
}

std::string self_path() { return fs::read_symlink("/proc/self/exe").string(); }

// shard.sh: one array task per shard. A finished shard is not run again; a checkpoint is resumed.
std::string shard_script(const Submission& s, const SubmitFlags& f, const std::vector<std::string>& args) {
  std::string r = "#!/bin/bash\n# Written by stinr slurm submit: shard $SLURM_ARRAY_TASK_ID of " + std::to_string(s.shards) + " of " +
                  s.out + " (docs/scale.md).\n";
  r += "#SBATCH --job-name=stinr-shards\n#SBATCH --array=0-" + std::to_string(s.shards - 1) + "\n";
  r += "#SBATCH --requeue\n#SBATCH --open-mode=append\n";
  r += "#SBATCH --output=" + s.dir + "/shard_%a.log\n#SBATCH --chdir=" + fs::current_path().string() + "\n";
  r += "#SBATCH --cpus-per-task=" + std::to_string(f.cpus) + "\n";
  r += "#SBATCH --signal=B:USR1@" + std::to_string(f.warn_seconds) + "\n";
  if (!f.partition.empty()) r += "#SBATCH --partition=" + f.partition + "\n";
  if (!f.time.empty()) r += "#SBATCH --time=" + f.time + "\n";
  if (f.gpus > 0) r += "#SBATCH --gres=gpu:" + std::to_string(f.gpus) + "\n";
  r += "set -u\nk=$SLURM_ARRAY_TASK_ID\npart=" + quoted(s.dir) + "/shard_$k\n";
  r += "echo \"stinr shard $k/" + std::to_string(s.shards) +
       ": task ${SLURM_ARRAY_JOB_ID}_$k, restart ${SLURM_RESTART_COUNT:-0}, on $(hostname), $(date -u +%FT%TZ)\"\n";
  r += "if [ -f \"$part/shard.json\" ]; then echo \"shard $k: done already\"; exit 0; fi\n";
  r += "export STINR_THREADS=${SLURM_CPUS_PER_TASK:-1}\n";
  r += "if [ -d \"$part.checkpoint\" ]; then\n  set -- " + quoted(s.stinr) + " reconstruct --resume \"$part\"\nelse\n  set -- " +
       quoted(s.stinr) + " reconstruct";
  for (const auto& a : args) r += " " + quoted(a);
  r += " --shard \"$k/" + std::to_string(s.shards) + "\" --summary " + quoted(s.dir) + "/summary.json --out \"$part\" --checkpoint-every " +
       std::to_string(f.checkpoint_every) + "\nfi\n";
  r += "\"$@\" &\npid=$!\n";
  r += "# Before the time limit Slurm signals this script: stinr checkpoints and stops, and the task requeues itself.\n";
  r += "trap 'echo \"shard $k: time limit near, checkpointing\"; kill -TERM $pid; wait $pid; "
       "scontrol requeue \"${SLURM_ARRAY_JOB_ID}_$k\"; exit 0' USR1\n";
  r += "wait $pid\nrc=$?\necho \"shard $k: stinr exit $rc\"\nexit $rc\n";
  return r;
}

// merge.sh: `stinr slurm finish OUT`, once every task it waits for has ended.
std::string merge_script(const Submission& s, const SubmitFlags& f) {
  std::string r = "#!/bin/bash\n# Written by stinr slurm submit: joins the shards of " + s.out + " (docs/scale.md).\n";
  r += "#SBATCH --job-name=stinr-merge\n#SBATCH --open-mode=append\n#SBATCH --output=" + s.dir + "/merge.log\n";
  r += "#SBATCH --chdir=" + fs::current_path().string() + "\n#SBATCH --kill-on-invalid-dep=no\n";
  if (!f.partition.empty()) r += "#SBATCH --partition=" + f.partition + "\n";
  r += "export STINR_THREADS=${SLURM_CPUS_PER_TASK:-1}\n";
  r += "exec " + quoted(s.stinr) + " slurm finish " + quoted(s.out) + "\n";
  return r;
}

// Every number and name the scripts will carry, checked before anything is written: a value
// out of range, or a character a shell or an #SBATCH line would read (a newline, a quote, a
// space, $ or ;), is refused by name.
void check_submit_flags(const SubmitFlags& f) {
  auto range = [](const char* flag, int v, int lo, int hi) {
    if (v < lo || v > hi)
      bad_input(std::string(flag) + " " + std::to_string(v) + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  };
  range("--shards", f.shards, 1, 100000);
  range("--cpus-per-shard", f.cpus, 1, 4096);
  range("--gpus-per-shard", f.gpus, 0, 64);
  range("--checkpoint-every", f.checkpoint_every, 1, 1000000000);
  range("--max-restarts", f.max_restarts, 0, 1000);
  range("--warn-seconds", f.warn_seconds, 1, 86400);
  auto word = [](const char* flag, const std::string& v, const std::string& allowed, const char* what) {
    if (v.empty() || v.find_first_not_of(allowed) != std::string::npos) {
      std::string shown = v.size() > 60 ? v.substr(0, 60) + "..." : v;
      for (char& ch : shown) ch = (unsigned char)ch < 32 || ch == 127 ? '?' : ch;  // a newline shown as ?
      bad_input(std::string(flag) + " '" + shown + "': " + what);
    }
  };
  const std::string alnum = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  if (!f.partition.empty())
    word("--partition", f.partition, alnum + "_.,-", "a Slurm partition name (or a comma-separated list): letters, digits, _ . , -");
  if (!f.time.empty())
    word("--time", f.time, alnum + ":-", "a Slurm time limit (minutes, MM:SS, HH:MM:SS, D-HH:MM, UNLIMITED)");
  // The folders the scripts name in #SBATCH lines and shell words.
  const std::string safe = alnum + "_.,-+=@%/";
  std::error_code ec;
  for (const auto& [what, path] : {std::pair<std::string, std::string>{"--out", fs::absolute(f.out, ec).string()},
                                   {"the current folder", fs::current_path(ec).string()}})
    if (path.find_first_not_of(safe) != std::string::npos)
      bad_input(what + " " + path + ": the job scripts name it in #SBATCH lines, which cannot hold spaces, quotes or " +
                "control characters; use a path of letters, digits and _ . , - + = @ % /");
}

void submit_command(const SubmitFlags& f) {
  check_submit_flags(f);
  const SplitArgs split = split_args(original_args());
  for (const auto& a : split.reconstruct)
    for (const char* no : {"--shard", "--resume", "--checkpoint-every", "--check-only", "--gt", "--metrics-json", "--summary",
                           "--summary-out"})
      if (a == no || a.rfind(std::string(no) + "=", 0) == 0)
        bad_input(std::string(no) + ": stinr slurm submit sets the shards and checkpoints itself (--shards, --checkpoint-every)" +
                  (std::string(no) == "--gt" ? "; score the merged output with stinr eval" : ""));
  slurm_program("sbatch");  // refused now when Slurm's commands are not here
  // Every option and input checked as each task will see them, before anything is written.
  std::vector<std::string> check = {self_path(), "reconstruct"};
  check.insert(check.end(), split.reconstruct.begin(), split.reconstruct.end());
  for (const std::string& a : {std::string("--shard"), std::to_string(f.shards - 1) + "/" + std::to_string(f.shards),
                               std::string("--out"), f.out + ".slurm/check", std::string("--check-only"), std::string("--summary-out"),
                               std::string("-")})
    check.push_back(a);
  // (the video's summary on its stdout: each task then reads only its shard's frames)
  const io::ProgramOutput c = io::run_program(check, size_t(16) << 20);
  if (c.exit_code != 0) {
    std::string err = c.err;
    const size_t at = err.rfind("stinr: error: ");
    if (at != std::string::npos) err = err.substr(at + 14);
    while (!err.empty() && err.back() == '\n') err.pop_back();
    bad_input("the reconstruction these shards would run is refused: " + err + "; nothing was submitted");
  }
  // The output the merge writes, and OUT.slurm for the scripts, logs and shards: planned now.
  std::vector<std::string> inputs;
  for (size_t i = 0; i + 1 < split.reconstruct.size(); ++i)
    for (const char* in : {"--psf", "--meas", "--background", "--config"})
      if (split.reconstruct[i] == in) inputs.push_back(split.reconstruct[i + 1]);
  plan_output_folder(f.out, inputs, false, kMadeBy, "--out");
  Submission s;
  s.out = f.out, s.stinr = self_path(), s.shards = f.shards, s.max_restarts = f.max_restarts;
  s.dir = fs::absolute(f.out).lexically_normal().string() + ".slurm";
  if (fs::exists(submission_path(s.dir)))
    bad_input(s.dir + " holds a submission already (stinr slurm status " + f.out + "); remove it or choose another --out");
  const bool made_dir = !fs::exists(fs::symlink_status(s.dir));
  open_work_folder("--out", s.dir, "stinr slurm submit", {});
  std::string array, check_line;
  try {
    write_text(s.dir + "/summary.json", c.out);
    const size_t at = c.err.rfind("check: ");
    check_line = at == std::string::npos ? "checked" : c.err.substr(at, c.err.find("; the summary", at) - at);
    write_text(s.dir + "/shard.sh", shard_script(s, f, split.reconstruct));
    write_text(s.dir + "/merge.sh", merge_script(s, f));
    array = sbatch(split.sbatch, s.dir + "/shard.sh");
  } catch (...) {
    // Nothing was submitted: nothing is left behind (the folder, when this submit made it).
    std::error_code ec;
    if (made_dir) fs::remove_all(s.dir, ec);
    throw;
  }
  for (int k = 0; k < f.shards; ++k) s.tasks.push_back(array + "_" + std::to_string(k));
  write_submission(s);
  std::vector<std::string> mopts = split.sbatch;
  mopts.push_back("--dependency=afterany:" + array);
  s.merges.push_back(sbatch(mopts, s.dir + "/merge.sh"));
  write_submission(s);
  std::printf("slurm: %s (%s), %d shard(s) as job array %s, merge job %s (after every task)\n"
              "watch with: stinr slurm status %s   (or squeue -j %s,%s); logs in %s/\n",
              f.out.c_str(), check_line.c_str(), f.shards, array.c_str(), s.merges.back().c_str(),
              f.out.c_str(), array.c_str(), s.merges.back().c_str(), s.dir.c_str());
}

// What a shard's task is: done (its folder), or Slurm's word for its task.
std::string shard_word(const Submission& s, int k, const JobState& st) {
  if (shard_done(s, k)) return "done";
  const bool ckpt = fs::is_directory(shard_dir(s, k) + ".checkpoint");
  std::string w = st.state.empty() ? "unknown to Slurm" : st.state == "COMPLETED" ? "ended without its shard" : st.state;
  for (char& ch : w) ch = char(std::tolower(ch));
  if (st.state == "FAILED" || st.state == "CANCELLED" || st.state == "NODE_FAIL" || st.state == "TIMEOUT" || st.state == "PREEMPTED")
    w += " (exit " + std::to_string(st.exit_code) + (st.signal ? ", signal " + std::to_string(st.signal) : "") + ")";
  if (st.restarts > 0) w += ", restarted " + std::to_string(st.restarts) + "x";
  if (ckpt) w += st.state == "RUNNING" ? ", checkpointed" : ", checkpoint kept (it resumes from it)";
  return w;
}

void status_command(const std::string& out) {
  const Submission s = read_submission(out);
  int done = 0;
  std::printf("%s: %d shard(s)\n", out.c_str(), s.shards);
  for (int k = 0; k < s.shards; ++k) {
    const JobState st = shard_done(s, k) ? JobState{} : job_state(s.tasks[size_t(k)]);
    done += shard_done(s, k);
    std::printf("  shard %d (task %s): %s\n", k, s.tasks[size_t(k)].c_str(), shard_word(s, k, st).c_str());
  }
  const bool merged = fs::is_regular_file(out + "/run.json") && read_text(out + "/run.json").find("\"joined_by\"") != std::string::npos;
  const JobState m = s.merges.empty() ? JobState{} : job_state(s.merges.back());
  std::string mw = merged ? "done" : m.state.empty() ? "unknown to Slurm" : m.state;
  for (char& ch : mw) ch = char(std::tolower(ch));
  const std::string tail = merged ? ", merged into " + out + "/" : " (the merge runs once every task has ended)";
  std::printf("  merge (job %s): %s\n%d of %d shard(s) done%s; logs in %s/\n", s.merges.empty() ? "-" : s.merges.back().c_str(),
              mw.c_str(), done, s.shards, tail.c_str(), s.dir.c_str());
}

// The merge job: every shard done -> stinr merge; else each task that ended without its shard
// is requeued (a deterministic refusal, exit 2 or 3, is not: it would fail again), and a new
// merge job waits for them.
void finish_command(const std::string& out) {
  Submission s = read_submission(out);
  std::vector<int> missing;
  for (int k = 0; k < s.shards; ++k)
    if (!shard_done(s, k)) missing.push_back(k);
  if (missing.empty()) {
    std::vector<std::string> argv = {s.stinr, "merge", s.out};
    for (int k = 0; k < s.shards; ++k) argv.push_back(shard_dir(s, k));
    const io::ProgramOutput r = io::run_program(argv, size_t(1) << 20);
    std::fputs(r.out.c_str(), stdout), std::fputs(r.err.c_str(), stderr);
    if (r.exit_code != 0) throw Error(ErrorKind::BadInput, "stinr merge failed (exit " + std::to_string(r.exit_code) + ")");
    return;
  }
  std::vector<std::string> wait_for;
  for (int k : missing) {
    const std::string& task = s.tasks[size_t(k)];
    const JobState st = job_state(task);
    if (st.state == "PENDING" || st.state == "RUNNING" || st.state == "REQUEUED" || st.state == "CONFIGURING") {
      wait_for.push_back(task);  // (requeued already, by Slurm or by the task itself)
      continue;
    }
    if (st.state == "COMPLETED" || st.exit_code == 2 || st.exit_code == 3)
      bad_input("shard " + std::to_string(k) + " (task " + task + ") ended with exit " + std::to_string(st.exit_code) +
                " and no shard: it would fail again; see " + s.dir + "/shard_" + std::to_string(k) + ".log");
    if (st.restarts >= s.max_restarts)
      bad_input("shard " + std::to_string(k) + " (task " + task + ") ended without its shard after " + std::to_string(st.restarts) +
                " restarts (--max-restarts " + std::to_string(s.max_restarts) + "); see " + s.dir + "/shard_" + std::to_string(k) + ".log");
    if (st.state.empty()) {  // Slurm no longer knows the task: the shard alone as a new array task
      const std::string id = sbatch({"--array=" + std::to_string(k)}, s.dir + "/shard.sh");
      s.tasks[size_t(k)] = id + "_" + std::to_string(k);
    } else {  // requeued now, eligible at once (Slurm delays a requeued job otherwise)
      slurm_run({"scontrol", "requeue", task});
      slurm_run({"scontrol", "update", "jobid=" + task, "StartTime=now"});
    }
    std::printf("finish: shard %d (task %s) ended %s without its shard: requeued, it resumes from its checkpoint\n", k,
                s.tasks[size_t(k)].c_str(), st.state.empty() ? "(unknown to Slurm)" : st.state.c_str());
    wait_for.push_back(s.tasks[size_t(k)]);
  }
  std::string dep = "--dependency=afterany";
  for (const auto& t : wait_for) dep += ":" + t;
  s.merges.push_back(sbatch({dep}, s.dir + "/merge.sh"));
  write_submission(s);
  std::printf("finish: %zu shard(s) to wait for; merge job %s after them\n", wait_for.size(), s.merges.back().c_str());
}

}  // namespace

void add_slurm(CLI::App& app, int& exit_code) {
  auto* slurm = app.add_subcommand("slurm", "Run a long video as a Slurm job array of shards, and a merge (docs/scale.md)");
  slurm->require_subcommand(1);
  // What follows "--" (sbatch's options) reaches the parent as extras: submit reads them from
  // the original arguments (split_args).
  slurm->allow_extras();
  auto f = std::make_shared<SubmitFlags>();
  auto* submit = slurm->add_subcommand(
      "submit", "Submit the shards (reconstruct --shard K/N with checkpoints) as a job array, and a merge job after it");
  submit->add_option("--shards", f->shards, "N: shards, each a block of the INR's windows (at most the windows)")->required();
  submit->add_option("--out", f->out, "The merged output folder; OUT.slurm/ holds the scripts, logs and shards")->required();
  submit->add_option("--partition", f->partition, "sbatch --partition");
  submit->add_option("--time", f->time, "sbatch --time of each shard's task (its checkpoint is taken before the limit)");
  submit->add_option("--gpus-per-shard", f->gpus, "GPUs of each task (sbatch --gres=gpu:G)");
  submit->add_option("--cpus-per-shard", f->cpus, "CPU cores of each task (default 1), its threads");
  submit->add_option("--checkpoint-every", f->checkpoint_every, "steps between a shard's checkpoints (default 200)");
  submit->add_option("--max-restarts", f->max_restarts, "requeues of a task that ended without its shard (default 3)");
  submit->add_option("--warn-seconds", f->warn_seconds, "the signal before the time limit, in seconds (default 120)");
  submit->allow_extras();
  submit->footer(
      "Every other option is reconstruct's (--psf, --meas, --method inr, ...), given to every shard; options after -- go to "
      "sbatch.\nExample:\n  stinr slurm submit --psf psf.tif --meas raw/ --method inr --out rec --shards 16 --time 2:00:00 "
      "-- --account=lab");
  submit->callback([f, &exit_code] {
    submit_command(*f);
    exit_code = 0;
  });
  auto out = std::make_shared<std::string>();
  auto* status = slurm->add_subcommand("status", "Which shards of a submission are done, running, pending or failed");
  status->add_option("OUT", *out, "The submission's --out")->required();
  status->callback([out, &exit_code] {
    status_command(*out);
    exit_code = 0;
  });
  auto* finish = slurm->add_subcommand("finish", "What the merge job runs: merge, or requeue the tasks that ended without their shard");
  finish->add_option("OUT", *out, "The submission's --out")->required();
  finish->callback([out, &exit_code] {
    finish_command(*out);
    exit_code = 0;
  });
}

}  // namespace stinr::cli
