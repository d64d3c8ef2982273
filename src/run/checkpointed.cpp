#include "run/checkpointed.hpp"

#include <filesystem>
#include <memory>

#include "core/error.hpp"
#include "io/durable_file.hpp"
#include "run/checkpoint_file.hpp"

namespace stinr::run {
namespace fs = std::filesystem;

void plan_checkpoint_file(const CheckpointSpec& c, pipeline::Options& o) {
  if (c.path.empty()) {
    if (c.resume) bad_input("resume: needs the checkpoint file to continue from");
    return;
  }
  if (o.method != "inr" && o.method != "fista-st")
    bad_input("checkpoint " + c.path + ": only the INR and fista-st keep checkpoints (method " + o.method + ")");
  if (c.every && *c.every < 0) bad_input("checkpoint_every " + std::to_string(*c.every) + ": must be >= 0 (0: never)");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(c.path, ec);
  check_temporary_free(c.path, "checkpoint " + c.path);  // each checkpoint is written through it
  if (!c.resume) {
    if (fs::exists(st)) {
      if (fs::is_regular_file(st) && is_checkpoint_file(c.path))
        bad_input("checkpoint " + c.path + ": holds the checkpoint of an earlier run; continue it with resume=True, or "
                  "remove it to start again (nothing was changed)");
      bad_input("checkpoint " + c.path + ": exists and is not a stinr checkpoint; choose another path (nothing was changed)");
    }
    const fs::path parent = fs::absolute(c.path).parent_path();
    if (!fs::is_directory(parent, ec)) bad_input("checkpoint " + c.path + ": its folder " + parent.string() + " does not exist");
    return;
  }
  if (!fs::exists(st)) bad_input("resume: no checkpoint at " + c.path);
  if (!fs::is_regular_file(st)) bad_input("resume: " + c.path + " is not a file");
  const CheckpointRecord r = read_checkpoint_file(c.path);
  if (r.options.method != o.method) bad_input("resume: " + c.path + " is the checkpoint of a " + r.options.method + " run");
  if ((r.baseline ? r.baseline->inputs_hash : r.state.inputs_hash) != c.inputs_hash)
    bad_input("resume: " + c.path + " was made from other inputs (psf, meas or weights differ)");
  o.fista = r.options.fista, o.admm = r.options.admm, o.wiener = r.options.wiener, o.udn = r.options.udn;
  o.inr = r.options.inr;
}

pipeline::Result reconstruct_checkpointed(Backend& be, const Video& psf, const Video& meas, pipeline::Options o,
                                          const CheckpointSpec& c, const pipeline::Observer& obs) {
  plan_checkpoint_file(c, o);
  if (c.path.empty()) return pipeline::reconstruct(be, psf, meas, o, obs);
  std::unique_ptr<CheckpointRecord> resume;
  if (c.resume) resume = std::make_unique<CheckpointRecord>(read_checkpoint_file(c.path));
  pipeline::Options recorded;  // the method's options only
  recorded.method = o.method, recorded.fista = o.fista, recorded.admm = o.admm, recorded.wiener = o.wiener;
  recorded.udn = o.udn, recorded.inr = o.inr;
  pipeline::InrHooks& hooks = o.inr_hooks;
  pipeline::BaselineHooks& st = o.baseline_hooks;  // fista-st's (also when the INR's plan runs it)
  hooks.checkpoint_every = st.checkpoint_every = c.every;
  hooks.checkpoint_seconds = st.checkpoint_seconds = c.seconds;
  hooks.resume = resume && !resume->baseline ? &resume->state : nullptr;
  st.resume = resume && resume->baseline ? &*resume->baseline : nullptr;
  auto write = [&c, &obs, recorded, warned = std::make_shared<bool>(false)](CheckpointRecord r) {
    r.options = recorded;
    try {
      write_checkpoint_file(c.path, r);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::WriteFailed) throw;
      if (!*warned) obs.note("warning: " + std::string(e.what()) + "; the run goes on, and a resume would start from the last checkpoint written");
      *warned = true;
    }
  };
  if (c.every != 0) {  // none or a count
    hooks.checkpoint = [&c, write](pipeline::InrCheckpoint s) {
      s.inputs_hash = c.inputs_hash;
      CheckpointRecord r;
      r.state = std::move(s);
      write(std::move(r));
    };
    st.checkpoint = [&c, write](pipeline::BaselineCheckpoint s) {
      s.inputs_hash = c.inputs_hash;
      CheckpointRecord r;
      r.baseline = std::move(s);
      write(std::move(r));
    };
  }
  pipeline::Result r = pipeline::reconstruct(be, psf, meas, o, obs);
  std::error_code ec;
  if (is_checkpoint_file(c.path)) fs::remove(c.path, ec);  // complete: the state is no longer needed
  return r;
}

}  // namespace stinr::run
