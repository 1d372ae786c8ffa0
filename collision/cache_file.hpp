#pragma once
// The disk cache's file format, shared by the prepared meshes (mesh_preparation.cpp) and the
// meshes read from files (mesh.cpp): an 8-byte magic, fields in a fixed order, then an FNV-1a
// checksum of everything before it; written to a temporary file and renamed into place, so
// that concurrent processes never see a partial file.

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace nsq::collision::cache_file {

/// FNV-1a, 64 bits, over raw bytes.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i)
      h = (h ^ p[i]) * 1099511628211ull;
  }
};

/// 16 hexadecimal digits.
std::string hex(std::uint64_t value);

class Writer {
 public:
  explicit Writer(const char (&magic)[8]) { bytes_.append(magic, 8); }
  template <typename T>
  void pod(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void text(const std::string& s) {
    pod<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  void vectors(const std::vector<Eigen::Vector3d>& v) {
    pod<std::uint64_t>(v.size());
    for (const Eigen::Vector3d& x : v)
      bytes_.append(reinterpret_cast<const char*>(x.data()), 3 * sizeof(double));
  }
  void triangles(const std::vector<Eigen::Vector3i>& v) {
    pod<std::uint64_t>(v.size());
    for (const Eigen::Vector3i& x : v)
      bytes_.append(reinterpret_cast<const char*>(x.data()), 3 * sizeof(int));
  }
  /// The bytes with their checksum appended.
  std::string finish();

 private:
  std::string bytes_;
};

/// Reads the fields of a body (what follows the magic, before the checksum).
class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  bool pod(T& value) {
    if (bytes_.size() - at_ < sizeof(T)) return false;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool text(std::string& s);
  template <typename V, int kSize>
  bool items(std::vector<V>& v) {
    std::uint64_t n = 0;
    if (!pod(n) || (bytes_.size() - at_) / kSize < n) return false;
    v.resize(n);
    for (V& x : v) {
      std::memcpy(x.data(), bytes_.data() + at_, kSize);
      at_ += kSize;
    }
    return true;
  }
  bool vectors(std::vector<Eigen::Vector3d>& v) { return items<Eigen::Vector3d, 24>(v); }
  bool triangles(std::vector<Eigen::Vector3i>& v) { return items<Eigen::Vector3i, 12>(v); }
  size_t remaining() const { return bytes_.size() - at_; }

 private:
  const std::string& bytes_;
  size_t at_ = 0;
};

/// Writes `bytes` (from Writer::finish) to `file` through a temporary file of a name no other
/// writer uses, in the same folder, renamed over it. Throws std::runtime_error on failure.
void write_atomically(const std::string& bytes, const std::filesystem::path& file);

/// The body of a cache file (between the magic and the checksum); nothing when the file is
/// missing, has another magic, or fails its checksum.
std::optional<std::string> read_body(const std::filesystem::path& file, const char (&magic)[8]);

}  // namespace nsq::collision::cache_file
