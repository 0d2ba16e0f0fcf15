#pragma once
/// \file errors.h
/// The exceptions warpkit throws. Every one derives from a std exception; InputError carries the
/// file and the place in it (line, byte offset or JSON path) so the CLI prints one line:
///   `mesh.obj:12: face index 9 out of range (8 vertices)`
///   `rig.json: deformers[1].rate: expected a number, got "fast"`

#include <cstddef>
#include <stdexcept>
#include <string>

namespace warpkit {

/// Base of warpkit's own errors that are not about an input file (failed operations).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a malformed file, a wrong rig field, NaN, a degenerate curve…
/// what() is the full one-line message, with the file and location in front. Bytes of the message
/// and location that are not printable UTF-8 (quoted from a file) are escaped as `\xNN`.
class InputError : public std::invalid_argument {
 public:
  /// `FILE:LINE: message` (line ≥ 1).
  static InputError at_line(const std::string& file, std::size_t line, const std::string& message);
  /// `FILE: byte OFFSET: message`, for binary formats.
  static InputError at_byte(const std::string& file, std::size_t offset,
                            const std::string& message);
  /// `FILE: PATH: message`, PATH a JSON path such as `deformers[1].rate`; an empty path is the
  /// root.
  static InputError at_path(const std::string& file, const std::string& path,
                            const std::string& message);
  /// `FILE: message`, when no finer location exists.
  static InputError in_file(const std::string& file, const std::string& message);

  const std::string& file() const { return file_; }
  /// "12", "byte 40", "deformers[1].rate" or "".
  const std::string& location() const { return location_; }
  /// The message without file and location.
  const std::string& message() const { return message_; }

  /// The same error attributed to another file name (parsers that read buffers use "<input>").
  InputError with_file(const std::string& file) const;

 private:
  enum class Kind { line, byte, path, file };
  InputError(Kind kind, std::string file, std::string location, std::string message);
  static std::string format(Kind kind, const std::string& file, const std::string& location,
                            const std::string& message);
  Kind kind_;
  std::string file_, location_, message_;
};

/// The operation was cancelled through RunOptions::cancel (run_options.h); the CLI exits 130.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

/// A format cannot hold what the input has (e.g. UVs into STL); the message names what would be
/// lost, with bytes that are not printable UTF-8 (names from the file) escaped as `\xNN`.
class LossError : public Error {
 public:
  explicit LossError(const std::string& message);
};

}  // namespace warpkit
