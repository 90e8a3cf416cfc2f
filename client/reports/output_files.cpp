#include "client/reports/output_files.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "base/errors.hpp"

namespace fv {

namespace fs = std::filesystem;

OutputFiles::~OutputFiles() {
  for (const Staged& s : staged_) std::remove(s.temporary.c_str());
}

void OutputFiles::stage(const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  bool encoded = false;
  try {
    encoded = cv::imencode(fs::path(path).extension().string(), image, bytes);
  } catch (const cv::Exception&) {
    encoded = false;
  }
  if (!encoded)
    throw InvalidInput("cannot encode " + path + ": use a .png (or .jpg) file name");
  stageBytes(path, reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

void OutputFiles::stageText(const std::string& path, const std::string& text) {
  stageBytes(path, text.data(), text.size());
}

void OutputFiles::stageBytes(const std::string& path, const char* bytes, std::size_t size) {
  const fs::path target(path);
  const fs::path temporary =
      target.parent_path() / ("." + target.stem().string() + ".partial" + target.extension().string());
  staged_.push_back({temporary.string(), target.string()});
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  out.write(bytes, static_cast<std::streamsize>(size));
  out.close();
  if (!out)
    throw RuntimeFailure("cannot write " + path + ": " + std::strerror(errno));
}

void OutputFiles::commit() {
  for (const Staged& s : staged_)
    if (std::rename(s.temporary.c_str(), s.target.c_str()) != 0)
      throw RuntimeFailure("cannot move " + s.target + " into place: " + std::strerror(errno));
  staged_.clear();
}

}  // namespace fv
