#pragma once
// Stereo pairs from image files: two globs, two lists, or one folder with
// left* and right* files. Pairs are matched by sorted order.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "camera/stereo_source.hpp"

namespace fv {

/// The files a pattern names, sorted: an existing file gives itself; a
/// folder gives the image files (.png .jpg .jpeg .bmp .tif .tiff .ppm .pgm)
/// in it; anything else is a shell glob ("data/left*.jpg").
/// Throws InvalidInput naming the pattern when nothing matches.
std::vector<std::string> expandImageFiles(const std::string& pattern);

struct FileSourceOptions {
  bool loop = false;  ///< start over after the last pair instead of NotFound
  /// Attached to every frame (not applied: wrap in a RectifyingSource).
  std::shared_ptr<const StereoCalibration> calibration;
};

/// Reads pair i from leftFiles[i] and rightFiles[i] on the i-th grab().
/// Frames are stamped with the time of the grab: that is when the pair
/// entered the system, and file times say nothing about the exposure.
class FileStereoSource : public StereoSource {
 public:
  /// InvalidInput: lists empty, of different lengths, or naming a missing file.
  FileStereoSource(std::vector<std::string> leftFiles, std::vector<std::string> rightFiles,
                   FileSourceOptions options = {});

  /// From two patterns (see expandImageFiles).
  static std::unique_ptr<FileStereoSource> fromGlobs(const std::string& leftPattern,
                                                     const std::string& rightPattern,
                                                     FileSourceOptions options = {});
  /// From the left* and right* image files of one folder.
  static std::unique_ptr<FileStereoSource> fromFolder(const std::string& folder,
                                                      FileSourceOptions options = {});

  void open() override;
  bool isOpen() const override { return open_; }
  /// InvalidInput before open() or when the two images of a pair differ in
  /// size (naming both files and sizes); RuntimeFailure when a file is not a
  /// readable image; NotFound after the last pair unless looping.
  StereoFrame grab() override;
  void close() noexcept override { open_ = false; }
  std::string description() const override;

  std::size_t size() const { return left_.size(); }
  const std::vector<std::string>& leftFiles() const { return left_; }
  const std::vector<std::string>& rightFiles() const { return right_; }

 private:
  std::vector<std::string> left_, right_;
  FileSourceOptions options_;
  bool open_ = false;
  std::size_t next_ = 0;
  std::uint64_t sequence_ = 0;
};

}  // namespace fv
