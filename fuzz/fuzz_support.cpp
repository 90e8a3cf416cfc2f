#include "fuzz/fuzz_support.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace fv::fuzz {

void initOrb() {
  static CORBA::ORB_var orb = [] {
    int argc = 0;
    return CORBA::ORB_init(argc, nullptr);
  }();
}

namespace {
/// This process's scratch file, removed when the process ends normally.
struct ScratchPath {
  std::string path;
  ~ScratchPath() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};
}  // namespace

std::string scratchFile(const std::uint8_t* data, std::size_t size, const std::string& suffix) {
  // One file per process, rewritten for every input: no growth over a run.
  static const ScratchPath scratch{
      (std::filesystem::temp_directory_path() / ("fv-fuzz-" + std::to_string(getpid()) + suffix)).string()};
  const std::string& path = scratch.path;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) finding("cannot write the scratch file");
  return path;
}

}  // namespace fv::fuzz
