#include "collision/cache_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <thread>

namespace nsq::collision::cache_file {

namespace fs = std::filesystem;

std::string hex(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::string Writer::finish() {
  Fnv sum;
  sum.add(bytes_.data(), bytes_.size());
  pod(sum.h);
  return std::move(bytes_);
}

bool Reader::text(std::string& s) {
  std::uint64_t n = 0;
  if (!pod(n) || bytes_.size() - at_ < n) return false;
  s.assign(bytes_.data() + at_, n);
  at_ += n;
  return true;
}

void write_atomically(const std::string& bytes, const fs::path& file) {
  static std::atomic<unsigned> counter{0};
  const fs::path temporary =
      file.string() + ".tmp." + std::to_string(::getpid()) + "." +
      std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id())) + "." +
      std::to_string(counter++);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw std::runtime_error("cannot write " + temporary.string());
    }
  }
  std::error_code error;
  fs::rename(temporary, file, error);
  if (error) {
    fs::remove(temporary, error);
    throw std::runtime_error("cannot rename into " + file.string());
  }
}

std::optional<std::string> read_body(const fs::path& file, const char (&magic)[8]) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 8 + 8 || std::memcmp(bytes.data(), magic, 8) != 0) return std::nullopt;
  Fnv sum;
  sum.add(bytes.data(), bytes.size() - 8);
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (stored != sum.h) return std::nullopt;
  return bytes.substr(8, bytes.size() - 8 - 8);
}

}  // namespace nsq::collision::cache_file
