#pragma once
// Notes on what a loader accepted but a user should know (a massless link, a mesh found by a
// fallback, dropped mesh primitives): each distinct text is said once per process on stderr.

#include <string>

namespace nsq::core {

/// Writes "nsq: note: TEXT" to stderr unless the same text was said before in this process.
/// Thread-safe. Returns true when it was written.
bool say_once(const std::string& text);

}  // namespace nsq::core
