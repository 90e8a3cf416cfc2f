#pragma once
// Opening a YAML data file (calibration, mount, catalogue entry, class
// model) with OpenCV's FileStorage, within a deadline. OpenCV 4.6's reader
// loops for ever on some files: a 120-byte catalogue entry that scripts/fuzz
// found (an indented map followed by a line such as "0---", issue 23) kept
// `serve` from ever starting. So a file is parsed first by a child process
// of its own, which is killed past the deadline, and only a file it read to
// its end is opened here.
#include <chrono>
#include <string>

#include <opencv2/core.hpp>

namespace fv {

/// How long a file's first parse may take: FRIEND_VISION_YAML_DEADLINE_MS
/// when set (100 to 600000), else 5 s.
std::chrono::milliseconds yamlDeadline();

/// `path` opened for reading. InvalidInput naming `kind` and the file when
/// it is not there ("KIND 'FILE' cannot be read"), when OpenCV's reader did
/// not finish it within the deadline, or when it is not valid YAML.
cv::FileStorage openYaml(const std::string& path, const std::string& kind);

}  // namespace fv
