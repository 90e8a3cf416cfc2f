#include "base/image_checks.hpp"

#include <algorithm>

#include <opencv2/core.hpp>

#include "base/errors.hpp"

namespace fv {
namespace {

/// "8-bit BGR" for CV_8UC3; empty for a type without a plain name.
std::string plainName(int type) {
  switch (type) {
    case CV_8UC1: return "8-bit grey";
    case CV_8UC3: return "8-bit BGR";
    case CV_8UC4: return "8-bit BGRA";
    default: return "";
  }
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t k = 0; k < words.size(); ++k)
    out += (k == 0 ? "" : k + 1 == words.size() ? " or " : ", ") + words[k];
  return out;
}

/// "an 8-bit grey or BGR image (CV_8UC1 or CV_8UC3)", "a CV_16UC1 image".
std::string expected(std::initializer_list<int> types) {
  std::vector<std::string> plain, codes;
  bool allPlain = true;
  for (int t : types) {
    const std::string name = plainName(t);
    allPlain = allPlain && !name.empty();
    // "8-bit grey", "8-bit BGR" -> "8-bit grey or BGR": the depth once.
    plain.push_back(plain.empty() || name.rfind("8-bit ", 0) != 0 ? name : name.substr(6));
    codes.push_back(cv::typeToString(t));
  }
  if (!allPlain) return "a " + joined(codes) + " image";
  return "an " + joined(plain) + " image (" + joined(codes) + ")";
}

}  // namespace

std::string describeImage(const cv::Mat& image) {
  if (image.empty()) return "an empty image";
  return std::to_string(image.cols) + "x" + std::to_string(image.rows) + " " + cv::typeToString(image.type());
}

void requireImage(const cv::Mat& image, const std::string& what, std::initializer_list<int> acceptedTypes,
                  EmptyImage empty) {
  const bool emptyOk = empty == EmptyImage::allowed;
  if (image.empty() && !emptyOk) throw InvalidInput(what + ": expected " + expected(acceptedTypes) + ", got an empty image");
  if (image.empty()) return;
  if (std::find(acceptedTypes.begin(), acceptedTypes.end(), image.type()) == acceptedTypes.end())
    throw InvalidInput(what + ": expected " + expected(acceptedTypes) + ", got " + describeImage(image));
}

}  // namespace fv
