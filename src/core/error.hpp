#pragma once
// Errors carry an exit code class and a message that names the file, value or call at fault.
// Library code throws; only tools/stinr/main.cpp turns an Error into a process exit code.
#include <stdexcept>
#include <string>

namespace stinr {

enum class ErrorKind : int {
  BadInput = 2,        // bad file, value or usage: the user can fix it
  OutOfResources = 3,  // memory, buffer or device limits exceeded
  Numerics = 3,        // unrecoverable numerics: divergence, a constant or useless result
  DeviceFailure = 4,   // the Vulkan device or driver failed
  WriteFailed = 5,     // an output could not be written: disk full, file too large, I/O error
  Interrupted = 130,   // SIGINT / SIGTERM: the state was saved (reconstruct --resume)
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  ErrorKind kind() const { return kind_; }
  int exit_code() const { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

[[noreturn]] inline void bad_input(const std::string& what) { throw Error(ErrorKind::BadInput, what); }
[[noreturn]] inline void write_failed(const std::string& what) { throw Error(ErrorKind::WriteFailed, what); }

}  // namespace stinr
