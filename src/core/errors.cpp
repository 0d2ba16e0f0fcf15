#include "warpkit/core/errors.h"

#include "core/printable_text.h"

namespace warpkit {

// What a file said (tokens, names, JSON keys) reaches the message and the location through here:
// whatever is not printable UTF-8 is escaped, so the message stays one readable line.
InputError::InputError(Kind kind, std::string file, std::string location, std::string message)
    : std::invalid_argument(format(kind, file, printable_text(location), printable_text(message))),
      kind_(kind),
      file_(std::move(file)),
      location_(printable_text(location)),
      message_(printable_text(message)) {}

LossError::LossError(const std::string& message) : Error(printable_text(message)) {}

std::string InputError::format(Kind kind, const std::string& file, const std::string& location,
                               const std::string& message) {
  switch (kind) {
    case Kind::line:
      return file + ":" + location + ": " + message;
    case Kind::byte:
    case Kind::path:
      if (location.empty()) return file + ": " + message;
      return file + ": " + location + ": " + message;
    case Kind::file:
      break;
  }
  return file + ": " + message;
}

InputError InputError::at_line(const std::string& file, std::size_t line,
                               const std::string& message) {
  return InputError(Kind::line, file, std::to_string(line), message);
}
InputError InputError::at_byte(const std::string& file, std::size_t offset,
                               const std::string& message) {
  return InputError(Kind::byte, file, "byte " + std::to_string(offset), message);
}
InputError InputError::at_path(const std::string& file, const std::string& path,
                               const std::string& message) {
  return InputError(Kind::path, file, path, message);
}
InputError InputError::in_file(const std::string& file, const std::string& message) {
  return InputError(Kind::file, file, "", message);
}
InputError InputError::with_file(const std::string& file) const {
  return InputError(kind_, file, location_, message_);
}

}  // namespace warpkit
