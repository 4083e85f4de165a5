// qjulia/error.h: the error types qjulia throws, and the exit code each one becomes.
//
// Two tiers (STYLE.md): user errors carry a location where there is one (a scene's file, line,
// column and key; a mesh's file and line) and become exit code 2; failures of the machine
// (Embree, the file system) become exit code 1. Internal invariants are not errors: they are
// assertions. Every room throws these types and only these, so the command line maps them to
// exit codes in one place: exitCodeFor below.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace qjulia {

// ---- Exit codes
// ----------------------------------------------------------------------------------

// The process exit codes of the qjulia command. An interrupted command exits with 128 + the
// signal's number (130 for SIGINT, 143 for SIGTERM), which only the command line knows.
enum ExitCode : int {
    kOk = 0,        // done
    kFailure = 1,   // a render or I/O failure: Embree, a full disk, an unwritable directory
    kBadInput = 2,  // the input is wrong: a flag, a scene, a mesh, a value outside its domain
};

// ---- User errors (exit code 2)
// -------------------------------------------------------------------

// A value outside an operation's domain: inverting zero, normalising a zero axis, and so on.
// Thrown by the maths headers; whoever passed in the offending value maps it.
class MathError : public std::domain_error {
  public:
    explicit MathError(const std::string& what) : std::domain_error(what) {}
};

// A problem with a scene file's content or a --set override, at file:line:column and key.
class SceneError : public std::runtime_error {
  public:
    SceneError(std::string file, int line, int column, std::string key, const std::string& message)
        : std::runtime_error(format(file, line, column, key, message)),
          file_(std::move(file)),
          line_(line),
          column_(column),
          key_(std::move(key)),
          message_(message) {}

    const std::string& file() const { return file_; }
    int line() const { return line_; }
    int column() const { return column_; }
    const std::string& key() const { return key_; }
    // What is wrong, without the location.
    const std::string& message() const { return message_; }

  private:
    static std::string format(const std::string& file, int line, int column, const std::string& key,
                              const std::string& message) {
        std::string where = file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
        return where + (key.empty() ? "" : "'" + key + "': ") + message;
    }
    std::string file_;
    int line_, column_;
    std::string key_;
    std::string message_;
};

// A problem with a mesh file, at file and line (for binary PLY data, the element's number).
class MeshError : public std::runtime_error {
  public:
    MeshError(const std::string& file, int line, const std::string& message)
        : std::runtime_error(file + ":" + std::to_string(line) + ": " + message),
          file_(file),
          line_(line) {}
    const std::string& file() const { return file_; }
    int line() const { return line_; }

  private:
    std::string file_;
    int line_;
};

// A bad command-line value: --frames, --shard, an output pattern or extension, a kernel name.
class UsageError : public std::invalid_argument {
  public:
    using std::invalid_argument::invalid_argument;
};

// ---- Failures (exit code 1)
// ----------------------------------------------------------------------

// An Embree call failed; the message carries Embree's error code and text.
class EmbreeError : public std::runtime_error {
  public:
    explicit EmbreeError(const std::string& what) : std::runtime_error(what) {}
};

// A file could not be read or written.
class IoError : public std::runtime_error {
  public:
    explicit IoError(const std::string& what) : std::runtime_error(what) {}
};

// ---- Interruption
// --------------------------------------------------------------------------------

// The render was cancelled (RenderOptions::cancel, set by a signal handler).
class Interrupted : public std::runtime_error {
  public:
    Interrupted() : std::runtime_error("interrupted") {}
};

// ---- The table
// -----------------------------------------------------------------------------------

// The exit code of an error that reached the command line. Interrupted is not here: its code
// depends on the signal. std::invalid_argument is the standard library's and CLI11's word for a
// bad value, so it counts as bad input too; anything else is a failure.
inline int exitCodeFor(const std::exception& error) {
    if (dynamic_cast<const SceneError*>(&error) || dynamic_cast<const MeshError*>(&error) ||
        dynamic_cast<const MathError*>(&error) ||
        dynamic_cast<const std::invalid_argument*>(&error))
        return kBadInput;
    return kFailure;
}

}  // namespace qjulia
