#include "io/safe_output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "core/error.hpp"
#include "core/json.hpp"
#include "io/durable_file.hpp"
#include "io/image_io.hpp"

namespace stinr {
namespace fs = std::filesystem;
namespace {

// Absolute, with symlinks of existing parts resolved, no "." or "..", no trailing slash.
fs::path resolved(const std::string& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p), ec);
  if (ec) r = fs::absolute(p).lexically_normal();
  if (!r.has_filename() && r.has_parent_path() && r != r.root_path()) r = r.parent_path();
  return r;
}

// Whether `a` is `b` or a folder above it.
bool is_ancestor_or_same(const fs::path& a, const fs::path& b) {
  auto ia = a.begin(), ib = b.begin();
  for (; ia != a.end(); ++ia, ++ib) {
    if (ia->empty()) continue;  // a trailing separator
    if (ib == b.end() || *ia != *ib) return false;
  }
  return true;
}

std::string normalised(const std::string& p) {
  std::string s = p;
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

std::string kind_of(const fs::file_status& st) {
  switch (st.type()) {
    case fs::file_type::regular: return "a file";
    case fs::file_type::directory: return "a folder";
    case fs::file_type::symlink: return "a symbolic link";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::character:
    case fs::file_type::block: return "a device";
    case fs::file_type::socket: return "a socket";
    default: return "a special file";
  }
}

// The folder that will hold `path` must exist and take a new entry: probed by creating one.
void check_parent_writable(const std::string& path, const std::string& what) {
  fs::path parent = fs::absolute(path).parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) bad_input(what + " " + path + ": the folder " + parent.string() + " does not exist");
  // mkdir, not fs::create_directory (which reports success over a folder already there): an
  // entry of that name, a user's file, folder or link, is never removed; access() decides then.
  const fs::path probe = parent / (".stinr-probe-" + std::to_string(getpid()));
  if (::mkdir(probe.c_str(), 0700) == 0) {
    ::rmdir(probe.c_str());
    return;
  }
  const int err = errno;
  if (err == EEXIST && ::access(parent.c_str(), W_OK | X_OK) == 0) return;
  bad_input(what + " " + path + ": cannot write in " + parent.string() + " (" + std::strerror(err == EEXIST ? EACCES : err) + ")");
}

// "" when `path` is absent or a regular file, else what it is ("a symbolic link", ...).
std::string unreplaceable(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  return fs::exists(st) && st.type() != fs::file_type::regular ? kind_of(st) : "";
}

void refuse_inputs(const fs::path& out, const std::vector<std::string>& inputs, const std::string& what,
                   const std::string& path) {
  for (const std::string& in : inputs) {
    if (in.empty()) continue;
    const fs::path r = resolved(in);
    if (is_ancestor_or_same(out, r))
      bad_input(what + " " + path + ": " + (r == out ? "is" : "holds") + " the input " + in + "; choose another output");
    std::error_code ec;
    if (fs::is_directory(r, ec) && is_ancestor_or_same(r, out))
      bad_input(what + " " + path + ": is inside the input folder " + in + "; choose another output");
  }
}

// "a, b, c and 2 more": the first three names of a list, for a message.
std::string short_list(const std::vector<std::string>& names) {
  std::string list;
  for (size_t i = 0; i < names.size() && i < 3; ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > 3) list += " and " + std::to_string(names.size() - 3) + " more";
  return list;
}

// A file's CRC-32 as 8 hex digits, read in blocks ("" when it cannot be read).
std::string crc32_hex(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return "";
  std::vector<char> buf(1 << 20);
  uint32_t c = 0;
  for (size_t n; (n = std::fread(buf.data(), 1, buf.size(), f)) > 0;) c = crc32_of(buf.data(), n, c);
  const bool ok = !std::ferror(f);
  std::fclose(f);
  if (!ok) return "";
  return stinr::crc32_hex(c);  // the CRC as digits (durable_file.hpp); this one reads a file
}

// Every file under `dir`, as paths relative to it (folders are not listed, their files are).
std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    std::error_code e2;
    if (it->is_directory(e2) && !it->is_symlink(e2)) continue;
    names.insert(it->path().lexically_relative(dir).string());
  }
  return names;
}

// Each file under `dir` with its size and modification time (OutputFolder::seen).
std::map<std::string, std::pair<uintmax_t, int64_t>> file_states(const fs::path& dir) {
  std::map<std::string, std::pair<uintmax_t, int64_t>> states;
  for (const std::string& f : files_under(dir)) {
    std::error_code ec;
    const fs::path p = dir / f;
    const uintmax_t size = fs::is_regular_file(fs::symlink_status(p, ec)) ? fs::file_size(p, ec) : 0;
    const auto t = fs::last_write_time(p, ec);
    states[f] = {size, int64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count())};
  }
  return states;
}

// The kMarker of `dir` parsed (a null value when absent or not JSON).
Json read_marker(const std::string& dir) {
  std::error_code ec;
  const fs::path m = fs::path(dir) / kMarker;
  if (!fs::is_regular_file(fs::symlink_status(m, ec))) return Json();
  try {
    return Json::parse(read_text(m.string(), 1 << 20), m.string());
  } catch (const Error&) {
    return Json();
  }
}

}  // namespace

std::string not_own_folder(const std::string& path, const std::string& made_by) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec)) || fs::is_empty(path, ec)) return "";
  const Json m = read_marker(path);
  if (m.type() != Json::Type::Object) return "is a folder stinr did not make and is not empty";
  const std::string by = m["made_by"].str();
  if (by != made_by) return "holds the output of '" + (by.empty() ? std::string("something else") : by) + "', not of '" + made_by + "'";
  if (!m.has("files")) return "";  // written before stinr listed its files: taken as its own
  std::set<std::string> listed = {kMarker};
  for (const Json& f : m["files"].items()) listed.insert(f.str());
  std::vector<std::string> added, changed;
  const Json& crc = m["crc32"];  // absent in the markers of a stinr from before: names only
  for (const std::string& f : files_under(path)) {
    // A temporary a killed stinr left mid-write (NAME.part-PID, its PID gone) is stinr's own:
    // the run that goes ahead removes it.
    if (dead_temporary(f)) continue;
    if (!listed.count(f)) added.push_back(f);
    else if (crc.type() == Json::Type::Object && crc.has(f) && crc[f].str() != crc32_hex(path + "/" + f)) changed.push_back(f);
  }
  if (!added.empty()) return "holds files stinr did not write there (" + short_list(added) + ")";
  if (!changed.empty()) return "holds files changed since stinr wrote them (" + short_list(changed) + ")";
  return "";
}

std::vector<std::string> remove_own_folder(const std::string& path, const std::string& made_by) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(path, ec))) return {};
  const Json m = read_marker(path);
  if (m.type() != Json::Type::Object || m["made_by"].str() != made_by) return {};
  std::set<std::string> listed = {kMarker};
  for (const Json& f : m["files"].items()) listed.insert(f.str());
  std::vector<std::string> kept;
  for (const std::string& f : files_under(path)) {
    if (f == kMarker) continue;
    if (listed.count(f) || dead_temporary(f)) fs::remove(fs::path(path) / f, ec);
    else kept.push_back(f);
  }
  if (!kept.empty()) return kept;
  fs::remove_all(path, ec);  // the marker and empty subfolders
  return {};
}

FolderMarker folder_marker(const std::string& path) {
  const Json m = read_marker(path);
  FolderMarker f;
  if (m.type() == Json::Type::Object) f.made_by = m["made_by"].str(), f.partial = m["partial"].boolean();
  return f;
}

std::string file_made_by(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(path, ec))) return "";
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return "";
  std::string head(1 << 16, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), f));
  std::fclose(f);
  static const char kPng[] = "\x89PNG\r\n\x1a\n";
  if (head.compare(0, 8, kPng, 8) == 0) {  // chunks: length, type, data, CRC; tEXt is "key\0text"
    for (size_t at = 8; at + 12 <= head.size();) {
      const auto* b = reinterpret_cast<const unsigned char*>(head.data() + at);
      const size_t len = size_t(b[0]) << 24 | size_t(b[1]) << 16 | size_t(b[2]) << 8 | b[3];
      const std::string type = head.substr(at + 4, 4);
      if (type == "IDAT" || type == "IEND" || at + 12 + len > head.size()) break;
      const std::string data = head.substr(at + 8, len);
      if (type == "tEXt" && data.compare(0, 9, std::string("Software\0", 9)) == 0) return data.substr(9);
      at += 12 + len;
    }
    return "";
  }
  if (fs::file_size(path, ec) > head.size()) return "";  // stinr's JSON files are small
  try {
    const Json j = Json::parse(head, path);
    if (j.type() != Json::Type::Object) return "";
    // The metrics of a stinr from before they recorded their maker: its own fields.
    if (!j.has("made_by") && j.has("method") && j.has("backend") && j.has("seconds_total")) return "stinr reconstruct";
    return j["made_by"].str();
  } catch (const Error&) {
    return "";
  }
}

OutputFolder plan_output_folder(const std::string& out_arg, const std::vector<std::string>& inputs, bool force,
                                const std::string& made_by, const std::string& flag, const std::string& force_flag) {
  if (out_arg.empty()) bad_input(flag + ": empty path");
  OutputFolder of;
  of.path = normalised(out_arg);
  of.made_by = made_by;
  const fs::path out = resolved(of.path);
  std::error_code ec;
  if (out == out.root_path()) bad_input(flag + " " + out_arg + ": the root folder cannot be an output");
  if (is_ancestor_or_same(out, resolved(fs::current_path(ec).string())))
    bad_input(flag + " " + out_arg + ": is the current folder or a folder above it; choose a new folder");
  refuse_inputs(out, inputs, flag, out_arg);
  of.recovered = recover_stale_outputs(of.path);
  const fs::file_status st = fs::symlink_status(of.path, ec);
  if (fs::exists(st)) {
    if (st.type() != fs::file_type::directory)
      bad_input(flag + " " + out_arg + ": exists and is " + kind_of(st) + ", not a folder; nothing was changed");
    if (const std::string why = not_own_folder(of.path, made_by); !why.empty() && !force)
      bad_input(flag + " " + out_arg + ": " + why + "; choose a new folder" +
                (force_flag.empty() ? std::string() : ", or pass " + force_flag + " to replace it") +
                " (nothing was changed)");
    of.replaces = true;
  }
  check_parent_writable(of.path, flag);
  if (of.replaces) of.seen = file_states(of.path);
  return of;
}

std::string plan_output_file(const std::string& flag, const std::string& path, const std::vector<std::string>& inputs,
                             const std::string& made_by, bool force, const std::string& force_flag) {
  if (path.empty()) bad_input(flag + ": empty path");
  if (path.back() == '/') bad_input(flag + " " + path + ": names a folder, expected a file");
  if (const std::string k = unreplaceable(path); !k.empty())
    bad_input(flag + " " + path + ": exists and is " + k + "; stinr replaces only regular files");
  refuse_inputs(resolved(path), inputs, flag, path);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(path, ec)) && !force) {
    const std::string by = file_made_by(path);
    if (by != made_by)
      bad_input(flag + " " + path + ": exists and " +
                (by.empty() ? std::string("is not a file stinr wrote") : "was written by '" + by + "', not by '" + made_by + "'") +
                "; choose another name" +
                (force_flag.empty() ? std::string() : ", or pass " + force_flag + " to replace it") +
                " (nothing was changed)");
  }
  check_parent_writable(path, flag);
  check_temporary_free(path, flag + " " + path);  // its temporary's name taken by someone else's file or link
  return path;
}

void recheck_output_file(const std::string& flag, const std::string& path, const std::string& made_by, bool force) {
  if (const std::string k = unreplaceable(path); !k.empty())
    bad_input(flag + " " + path + ": is now " + k + " (it changed while stinr was working); stinr replaces only regular files");
  std::error_code ec;
  if (!force && fs::exists(fs::symlink_status(path, ec)) && file_made_by(path) != made_by)
    bad_input(flag + " " + path + ": a file stinr did not write appeared there or replaced its own while stinr was working; " +
              "nothing was written (move it away, or pass --force)");
}

std::string open_work_folder(const std::string& flag, const std::string& path, const std::string& made_by,
                             const std::vector<std::string>& inputs) {
  if (path.empty()) bad_input(flag + ": empty path");
  const std::string p = normalised(path);
  const fs::path out = resolved(p);
  std::error_code ec;
  if (out == out.root_path()) bad_input(flag + " " + path + ": the root folder cannot be an output");
  if (is_ancestor_or_same(out, resolved(fs::current_path(ec).string())))
    bad_input(flag + " " + path + ": is the current folder or a folder above it; choose a new folder");
  refuse_inputs(out, inputs, flag, path);
  const std::string marker = "{\"made_by\": \"" + made_by + "\"}\n";
  const fs::file_status st = fs::symlink_status(p, ec);
  if (fs::exists(st)) {
    if (st.type() != fs::file_type::directory)
      bad_input(flag + " " + path + ": exists and is " + kind_of(st) + ", not a folder; nothing was changed");
    if (!fs::is_empty(p, ec)) {
      std::string text;
      if (fs::is_regular_file(out / kMarker, ec)) text = read_text((out / kMarker).string(), 4096);
      if (text != marker)
        bad_input(flag + " " + path + ": is not empty and was not made by " + made_by +
                  "; choose a new folder (nothing was changed)");
      return p;
    }
  } else {
    check_parent_writable(p, flag);
    fs::create_directory(p, ec);
    if (ec) bad_input(flag + " " + path + ": cannot create it (" + ec.message() + ")");
  }
  write_text(p + "/" + kMarker, marker);
  return p;
}

OutputLock::OutputLock(const std::string& out) : path_(normalised(out) + ".lock") {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path_, ec);
  if (fs::exists(st)) {
    if (st.type() != fs::file_type::regular)
      bad_input(path_ + ": exists and is " + kind_of(st) + "; stinr keeps the lock of " + out + " there: move it away");
    const std::string text = read_text(path_, 4096);
    if (!text.empty() && text.rfind("stinr lock pid ", 0) != 0)
      bad_input(path_ + ": exists and stinr did not write it; stinr keeps the lock of " + out + " there: move it away");
  }
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) bad_input(path_ + ": cannot create the lock of " + out);
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    std::string holder = read_text(path_, 4096);
    while (!holder.empty() && holder.back() == '\n') holder.pop_back();
    ::close(fd_);
    fd_ = -1;
    bad_input(out + ": another stinr run is writing it (" + (holder.empty() ? path_ + " is locked" : holder.substr(11)) +
              "); wait for it to finish or stop it (nothing was changed)");
  }
  const std::string mine = "stinr lock pid " + std::to_string(getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, mine.data(), mine.size(), 0) != ssize_t(mine.size())) {
    const int err = errno;
    ::unlink(path_.c_str());  // no empty lock left behind
    ::close(fd_);
    fd_ = -1;
    write_failed(path_ + ": cannot write the lock of " + out + " (" + std::strerror(err ? err : ENOSPC) + ")");
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still held: a run that starts now makes a new one
  ::close(fd_);
}

std::string recover_stale_outputs(const std::string& out_arg) {
  const fs::path out = normalised(out_arg);
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const std::string stem = out.filename().string();
  std::error_code ec;
  std::vector<std::pair<fs::path, bool>> stale;  // (path, is the new one)
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    for (const bool is_new : {true, false})
      if (left_by_dead_process(name, stem + (is_new ? ".stinr-new-" : ".stinr-old-"))) stale.emplace_back(e.path(), is_new);
  }
  if (stale.empty()) return "";
  std::string did;
  if (!fs::exists(fs::symlink_status(out, ec))) {
    for (bool want_new : {true, false})
      for (const auto& [p, is_new] : stale)
        if (did.empty() && is_new == want_new && (!is_new || fs::exists(p / kMarker, ec))) {
          fs::rename(p, out, ec);
          if (!ec) did = out.string() + ": put back from " + p.filename().string() + " (a run was killed while publishing it)";
        }
  }
  for (const auto& [p, is_new] : stale)
    if (fs::exists(fs::symlink_status(p, ec))) fs::remove_all(p, ec);
  if (did.empty()) did = out.string() + ": removed the temporary folders of a run that was killed";
  return did;
}

bool is_inside(const std::string& path, const std::string& folder) {
  const fs::path f = resolved(folder), p = resolved(path);
  return f != p && is_ancestor_or_same(f, p);
}

void check_replaceable_file(const std::string& path) {
  if (const std::string k = unreplaceable(path); !k.empty())
    bad_input(path + ": exists and is " + k + "; stinr replaces only regular files");
}

void publish_folder(const OutputFolder& out, const std::string& marker,
                    const std::function<void(const std::string& tmp)>& write) {
  const std::string pid = std::to_string(getpid());
  const std::string tmp = out.path + ".stinr-new-" + pid, old = out.path + ".stinr-old-" + pid;
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    fs::create_directories(tmp, ec);
    if (ec) write_failed(out.path + ": cannot create " + tmp + " (" + ec.message() + ")");
    write(tmp);
    Json m = Json::parse(marker, "the output marker");
    if (!m.has("made_by")) m.set("made_by", out.made_by);
    Json files = Json::array(), crc = Json::object();
    for (const std::string& f : files_under(tmp)) files.push(f), crc.set(f, crc32_hex(tmp + "/" + f));
    m.set("files", files).set("crc32", crc);
    write_text(tmp + "/" + kMarker, m.dump() + "\n");
    // The old output (checked by plan_output_folder) goes aside first, so a kill between the
    // two renames leaves it under `old`, never lost.
    const fs::file_status st = fs::symlink_status(out.path, ec);
    const bool had = fs::exists(st);
    if (had) {
      if (st.type() != fs::file_type::directory || !out.replaces)
        bad_input(out.path + ": appeared while stinr was working; nothing was replaced");
      // Checked again: what someone put there or changed during the run is never deleted.
      std::vector<std::string> since;
      for (const auto& [f, state] : file_states(out.path)) {
        if (dead_temporary(f)) continue;
        const auto it = out.seen.find(f);
        if (it == out.seen.end() || it->second != state) since.push_back(f);
      }
      if (!since.empty())
        bad_input(out.path + ": files were added or changed in it while stinr was working (" + short_list(since) +
                  "); nothing was replaced: move them away and run again");
      fs::rename(out.path, old, ec);
      if (ec) write_failed(out.path + ": cannot move the old output aside (" + ec.message() + ")");
    }
    fs::rename(tmp, out.path, ec);
    if (ec) {
      if (had) fs::rename(old, out.path, ec);
      write_failed(out.path + ": cannot move the output into place");
    }
    if (had) fs::remove_all(old, ec);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace stinr
