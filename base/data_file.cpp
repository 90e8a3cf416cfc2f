#include "base/data_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "base/errors.hpp"
#include "base/yaml_reader.hpp"

namespace fv {

namespace fs = std::filesystem;

DataFile::DataFile(std::string kind, std::string file)
    : kind_(std::move(kind)), file_(std::move(file)), storage_(openYaml(file_, kind_)) {}

void DataFile::bad(const std::string& key, const std::string& what) const {
  throw InvalidInput(kind_ + " '" + file_ + "', key '" + key + "': " + what);
}

void DataFile::malformed(const std::string& what) const {
  throw InvalidInput(kind_ + " '" + file_ + "' is malformed: " + what);
}

double DataFile::number(const cv::FileNode& node, const std::string& key) const {
  if (node.empty() || !(node.isReal() || node.isInt())) bad(key, "expected a number");
  const double value = double(node);
  if (!std::isfinite(value)) bad(key, "expected a finite number, got a NaN or infinity");
  return value;
}

cv::Point3d DataFile::point(const cv::FileNode& node, const std::string& key) const {
  if (!node.isSeq() || node.size() != 3) bad(key, "expected [x, y, z] in metres");
  return {number(node[0], key), number(node[1], key), number(node[2], key)};
}

std::string DataFile::text(const cv::FileNode& node, const std::string& key) const {
  if (node.empty() || !node.isString() || std::string(node).empty()) bad(key, "expected a non-empty string");
  return std::string(node);
}

std::vector<std::string> dataFilesIn(const std::string& folder, const std::string& kind) {
  if (!fs::is_directory(folder)) throw InvalidInput(kind + " folder '" + folder + "' does not exist");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".yml" || ext == ".yaml")) files.push_back(entry.path().string());
  }
  if (files.empty()) throw InvalidInput(kind + " folder '" + folder + "' holds no .yml entry");
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace fv
