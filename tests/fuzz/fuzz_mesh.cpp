// libFuzzer target: an obstacle mesh as a run uses it. The first byte picks the file's format
// (o: OBJ, s: STL, p: PLY, f: OFF, d: COLLADA, b: an unknown extension, which assimp reads by
// content; another byte: its value modulo six), the rest is the file, written to a private
// folder; collision::load_mesh reads it through assimp and checks it, then a small mesh becomes
// collision geometry (its hull when convex, else the convex decomposition) as the scene builds
// it. Inputs over kMaxBytes are skipped, so that none takes seconds. Every input must load and
// build or fail with a MeshError; any other exception, a crash, a hang or a sanitizer report is
// a finding.

#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>

#include "collision/geometry.hpp"
#include "collision/mesh.hpp"

// assimp 5.2's OBJ reader allocates and fills a 16 MiB stream buffer for every file. Under ASan
// each such allocation is fresh memory (mapped, faulted in, unmapped), three quarters of an OBJ
// input's time (perf). The program's operator new and delete (which replace ASan's for every
// library, assimp's included) therefore keep the last freed block of 8 MiB or more and hand it
// out again for a request of exactly its size: only that block is exempt from ASan's
// use-after-free check; every other allocation, and every overflow of this one, is checked as
// before. Both still go through malloc and free, so ASan sees matching calls.
namespace {

constexpr std::size_t kRecycledBytes = std::size_t{8} << 20;
void* g_spare = nullptr;  // a freed big block, kept
std::size_t g_spare_size = 0;

void* allocate(std::size_t size) {
  if (size >= kRecycledBytes && size == g_spare_size && g_spare != nullptr) {
    void* block = g_spare;
    g_spare = nullptr;
    return block;
  }
  return std::malloc(size == 0 ? 1 : size);
}

void release(void* block, std::size_t size) {
  if (block == nullptr) return;
  if (size >= kRecycledBytes) {
    std::free(g_spare);
    g_spare = block;
    g_spare_size = size;
    return;
  }
  std::free(block);
}

}  // namespace

void* operator new(std::size_t size) {
  void* block = allocate(size);
  if (block == nullptr) throw std::bad_alloc();
  return block;
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return allocate(size);
}
void operator delete(void* block, std::size_t size) noexcept {
  release(block, size);
}
// Unsized deletes cannot tell a big block's size: those blocks are freed (none is then kept).
void operator delete(void* block) noexcept {
  std::free(block);
}
void operator delete(void* block, const std::nothrow_t&) noexcept {
  std::free(block);
}

namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxBytes = 64 * 1024;
// Collision geometry is built for a convex mesh of at most kMaxHullTriangles (its hull) and a
// non-convex one of at most kMaxDecompositionTriangles (the convex decomposition, whose cost
// grows much faster with the count), split into at most kMaxParts parts (a run allows 128: a
// mutated 52-triangle rock then took over a second here).
constexpr size_t kMaxHullTriangles = 400;
constexpr size_t kMaxDecompositionTriangles = 64;
constexpr int kMaxParts = 8;

// The file for the input's format, in a folder of this process's own.
fs::path input_file(uint8_t selector) {
  static const fs::path folder = [] {
    const fs::path path = fs::temp_directory_path() / ("nsq_fuzz_mesh_" + std::to_string(getpid()));
    fs::create_directories(path);
    return path;
  }();
  static const std::array<std::pair<char, const char*>, 6> kFormats{
      {{'o', "obj"}, {'s', "stl"}, {'p', "ply"}, {'f', "off"}, {'d', "dae"}, {'b', "bin"}}};
  for (const auto& [letter, extension] : kFormats) {
    if (selector == letter) return folder / (std::string("input.") + extension);
  }
  return folder / (std::string("input.") + kFormats[selector % kFormats.size()].second);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0 || size > kMaxBytes) return 0;
  const fs::path file = input_file(data[0]);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    nsq::collision::TriangleMesh mesh = nsq::collision::load_mesh(file);
    const size_t count = mesh.triangles.size();
    const bool convex = count <= kMaxHullTriangles && nsq::collision::is_convex(mesh);
    if (convex || count <= kMaxDecompositionTriangles) {
      nsq::collision::GeometryOptions options;
      options.preparation.plane_cut.max_parts = kMaxParts;
      options.preparation.disk_cache = false;  // one input's geometry is never wanted again
      const nsq::collision::Geometry geometry(nsq::collision::Shape::from_mesh(std::move(mesh)),
                                              options);
      if (geometry.part_count() < 1) __builtin_trap();
    }
  } catch (const nsq::collision::MeshError&) {
    // The expected outcome for a malformed file.
  }
  return 0;
}
