#pragma once
// What `stinr slurm` keeps in OUT.slurm/ and asks of Slurm: the job scripts (shard.sh: a job
// array, one task per shard; merge.sh: `stinr slurm finish` once every task has ended), the
// record of a submission (submit.json: the shard count, each shard's task, the merge jobs) and
// the queries and commands (sbatch, squeue, scontrol), each run without a shell.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace stinr::cli {

// A submission, as submit.json records it.
struct Submission {
  std::string out;                  // the merged output folder
  std::string dir;                  // OUT.slurm (absolute)
  std::string stinr;                // the stinr that runs the tasks (absolute)
  int shards = 0, max_restarts = 3;
  std::vector<std::string> tasks;   // per shard: its Slurm task, ARRAY_K
  std::vector<std::string> merges;  // the merge jobs, in order (the last is the live one)
};

std::string submission_path(const std::string& dir);  // dir/submit.json
void write_submission(const Submission& s);
Submission read_submission(const std::string& out);   // from OUT.slurm/submit.json; BadInput naming it

// The shard's folder inside OUT.slurm, and whether it is complete (its shard.json exists).
std::string shard_dir(const Submission& s, int k);
bool shard_done(const Submission& s, int k);

// A Slurm client command (sbatch, squeue, scontrol) on PATH; BadInput naming it when absent.
std::string slurm_program(const std::string& name);
// Runs it: stdout, or BadInput with its stderr when it fails.
std::string slurm_run(const std::vector<std::string>& argv);

// sbatch --parsable ... SCRIPT: the job id.
std::string sbatch(const std::vector<std::string>& options, const std::string& script);

// What Slurm says of a task or job ("ARRAY_K" or "ID"): its state (PENDING, RUNNING,
// COMPLETED, FAILED, CANCELLED, ...; "" when Slurm no longer knows it), exit code and signal,
// and restarts.
struct JobState {
  std::string state;
  int exit_code = 0, signal = 0, restarts = 0;
};
JobState job_state(const std::string& job);

}  // namespace stinr::cli
