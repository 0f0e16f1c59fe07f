// The one error type snell throws for bad input: a single line naming the file and the element.
#pragma once

#include <stdexcept>
#include <string>

namespace snell {

/// Bad input or an impossible request. `what()` is one line: "<file>: <element>: <message>".
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Builds the canonical one-line message "file: element: message" (element may be empty).
inline std::string error_message(const std::string& file, const std::string& element, const std::string& message) {
    std::string out = file;
    if (!element.empty()) out += ": " + element;
    out += ": " + message;
    return out;
}

/// Throws snell::Error with the canonical message.
[[noreturn]] inline void fail(const std::string& file, const std::string& element, const std::string& message) {
    throw Error(error_message(file, element, message));
}

}  // namespace snell
