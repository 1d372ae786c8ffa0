#include "core/notes.hpp"

#include <iostream>
#include <mutex>
#include <set>

namespace nsq::core {

bool say_once(const std::string& text) {
  static std::mutex mutex;
  static std::set<std::string> said;
  const std::lock_guard<std::mutex> lock(mutex);
  if (!said.insert(text).second) return false;
  std::cerr << "nsq: note: " << text << "\n";
  return true;
}

}  // namespace nsq::core
