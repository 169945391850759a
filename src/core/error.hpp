// aiw::Error: the one exception type the library throws for anything a user can act on.
// Each error carries a kind, which the command line maps to its exit code (see exit_code()).
#pragma once
#include <stdexcept>
#include <string>

namespace aiw {

enum class ErrorKind {
  Usage = 2,      // bad command-line arguments
  Input = 3,      // an input file (glTF, OBJ, manifest) is missing, malformed or inconsistent
  Bind = 4,       // the input is well formed but the bind cannot be computed (a vertex no bone reaches, ...)
  Output = 5,     // the output could not be written
  Device = 6,     // no usable Vulkan device, or the device failed (lost, out of memory, a limit too small)
  Cancelled = 8,  // the bind was cancelled (a service's DELETE or job timeout; aiw::Cancelled)
  Internal = 70   // a bug: an invariant of aiw itself failed
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }
  int exit_code() const { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

[[noreturn]] inline void fail(ErrorKind kind, const std::string& message) { throw Error(kind, message); }

}  // namespace aiw
