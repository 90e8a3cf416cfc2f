#pragma once
// Writes a group of files (images, text) all or nothing: each goes to a hidden
// temporary beside its target, and only when every one is written are they
// renamed into place. On any failure the temporaries are removed and no
// target is touched, so a failed command leaves no partial output.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace fv {

class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();  ///< removes whatever was staged and not committed

  /// Encodes `image` (format from the extension) into a temporary. Throws
  /// RuntimeFailure naming the file when it cannot be written.
  void stage(const std::string& path, const cv::Mat& image);
  /// Writes `text` into a temporary, as stage() does.
  void stageText(const std::string& path, const std::string& text);
  /// Renames every staged file into place; throws RuntimeFailure on failure.
  void commit();

 private:
  struct Staged { std::string temporary, target; };
  std::vector<Staged> staged_;
  void stageBytes(const std::string& path, const char* bytes, std::size_t size);
};

}  // namespace fv
