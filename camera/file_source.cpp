#include "camera/file_source.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <glob.h>

#include <opencv2/imgcodecs.hpp>

#include "base/errors.hpp"
#include "base/rect_text.hpp"
#include "camera/calibration.hpp"

namespace fv {
namespace {

namespace stdfs = std::filesystem;

bool hasImageExtension(const stdfs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm"})
    if (ext == e) return true;
  return false;
}

std::vector<std::string> globFiles(const std::string& pattern) {
  glob_t g{};
  std::vector<std::string> files;
  // POSIX glob sorts its matches, which is what pairs left07 with right07.
  if (::glob(pattern.c_str(), 0, nullptr, &g) == 0) {
    for (std::size_t i = 0; i < g.gl_pathc; ++i)
      if (stdfs::is_regular_file(g.gl_pathv[i])) files.emplace_back(g.gl_pathv[i]);
  }
  ::globfree(&g);
  return files;
}

std::vector<std::string> imagesIn(const std::string& folder, const std::string& prefix) {
  std::vector<std::string> files;
  for (const auto& entry : stdfs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && hasImageExtension(entry.path()) && name.rfind(prefix, 0) == 0)
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

cv::Mat readColour(const std::string& file) {
  cv::Mat img = cv::imread(file, cv::IMREAD_COLOR);
  if (img.empty()) throw RuntimeFailure("file source: '" + file + "' is not a readable image");
  return img;
}

}  // namespace

std::vector<std::string> expandImageFiles(const std::string& pattern) {
  std::vector<std::string> files;
  if (stdfs::is_regular_file(pattern)) {
    files.push_back(pattern);
  } else if (stdfs::is_directory(pattern)) {
    files = imagesIn(pattern, "");
  } else {
    files = globFiles(pattern);
  }
  if (files.empty()) {
    throw InvalidInput("expected image files, nothing matches '" + pattern + "'");
  }
  return files;
}

FileStereoSource::FileStereoSource(std::vector<std::string> leftFiles,
                                   std::vector<std::string> rightFiles, FileSourceOptions options)
    : left_(std::move(leftFiles)), right_(std::move(rightFiles)), options_(std::move(options)) {
  if (left_.empty() || left_.size() != right_.size()) {
    throw InvalidInput("file source: expected as many left as right images (at least one), got " +
                       std::to_string(left_.size()) + " left and " +
                       std::to_string(right_.size()) + " right");
  }
  for (const auto* list : {&left_, &right_})
    for (const auto& f : *list)
      if (!stdfs::is_regular_file(f))
        throw InvalidInput("file source: expected an image file, '" + f + "' does not exist");
}

std::unique_ptr<FileStereoSource> FileStereoSource::fromGlobs(const std::string& leftPattern,
                                                              const std::string& rightPattern,
                                                              FileSourceOptions options) {
  return std::make_unique<FileStereoSource>(expandImageFiles(leftPattern),
                                            expandImageFiles(rightPattern), std::move(options));
}

std::unique_ptr<FileStereoSource> FileStereoSource::fromFolder(const std::string& folder,
                                                               FileSourceOptions options) {
  if (!stdfs::is_directory(folder)) {
    throw InvalidInput("file source: expected a folder, '" + folder + "' is not one");
  }
  auto left = imagesIn(folder, "left");
  auto right = imagesIn(folder, "right");
  if (left.empty()) {
    throw InvalidInput("file source: expected left* and right* images in '" + folder +
                       "', found no left* image");
  }
  return std::make_unique<FileStereoSource>(std::move(left), std::move(right), std::move(options));
}

void FileStereoSource::open() {
  if (open_) return;
  open_ = true;
  next_ = 0;
  sequence_ = 0;
}

StereoFrame FileStereoSource::grab() {
  if (!open_) throw InvalidInput("file source: grab() called before open()");
  if (next_ == left_.size()) {
    if (!options_.loop) {
      throw NotFound("file source: all " + std::to_string(left_.size()) +
                     " pairs have been grabbed");
    }
    next_ = 0;
  }
  const std::size_t i = next_++;
  StereoFrame frame;
  frame.left = readColour(left_[i]);
  frame.right = readColour(right_[i]);
  if (frame.left.size() != frame.right.size()) {
    throw InvalidInput("file source: the images of a pair must have one size, got '" + left_[i] +
                       "' " + sizeText(frame.left) + " and '" + right_[i] + "' " +
                       sizeText(frame.right));
  }
  frame.stamp = std::chrono::system_clock::now();
  frame.sequence = sequence_++;
  frame.calibration = options_.calibration;
  if (frame.calibration) frame.calibrationId = frame.calibration->id;
  return frame;
}

std::string FileStereoSource::description() const {
  return "files: " + std::to_string(left_.size()) + " pairs from '" + left_.front() + "' / '" +
         right_.front() + "'";
}

}  // namespace fv
