#pragma once
// One YAML data file of a kind (a container of the catalogue, a class
// model): opened with OpenCV's FileStorage, every value read checked, every
// error an InvalidInput that names the kind, the file and the key, e.g.
// "class model 'bottle.yml', key 'sizes.radius': expected [min, max] in
// metres". A new entry is a new file, not new code.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "base/errors.hpp"

namespace fv {

class DataFile {
 public:
  /// Opens `file`; InvalidInput "KIND 'FILE' cannot be read" or "... is not
  /// valid YAML: ..." when it cannot be.
  DataFile(std::string kind, std::string file);

  const std::string& file() const { return file_; }
  cv::FileNode root() const { return storage_.root(); }
  cv::FileNode operator[](const char* key) const { return storage_[key]; }

  /// Runs `read` on the file: OpenCV's reader asserts on nodes of the wrong
  /// kind (a list where a map belongs), which is a malformed file, not a
  /// bug: InvalidInput "KIND 'FILE' is malformed: ...".
  template <class Read>
  auto read(Read&& read) const -> decltype(read()) {
    try {
      return read();
    } catch (const cv::Exception& e) {
      malformed(e.err);
    }
  }

  [[noreturn]] void bad(const std::string& key, const std::string& what) const;
  double number(const cv::FileNode& node, const std::string& key) const;
  cv::Point3d point(const cv::FileNode& node, const std::string& key) const;
  std::string text(const cv::FileNode& node, const std::string& key) const;

 private:
  [[noreturn]] void malformed(const std::string& what) const;

  std::string kind_, file_;
  cv::FileStorage storage_;
};

/// Every *.yml / *.yaml file of `folder`, sorted by name. InvalidInput
/// "KIND folder 'F' does not exist" or "... holds no .yml entry".
std::vector<std::string> dataFilesIn(const std::string& folder, const std::string& kind);

/// Every entry `load` reads from the files of `folder` (dataFilesIn), in
/// their order; InvalidInput `twice(name, file)` when two share a `.name`.
template <class Load, class Twice>
auto loadNamedEntries(const std::string& folder, const std::string& kind, Load&& load, Twice&& twice) {
  std::vector<decltype(load(std::string()))> entries;
  for (const std::string& file : dataFilesIn(folder, kind)) {
    entries.push_back(load(file));
    for (std::size_t k = 0; k + 1 < entries.size(); ++k)
      if (entries[k].name == entries.back().name) twice(entries.back().name, file);
  }
  return entries;
}

/// The entry of `entries` whose `.name` is `name`; else `missing(names)`,
/// which throws, with the names there are (", " between them, "none").
template <class Entry, class Missing>
const Entry& findNamedEntry(const std::vector<Entry>& entries, const std::string& name, Missing&& missing) {
  std::string names;
  for (const Entry& entry : entries) {
    if (entry.name == name) return entry;
    names += (names.empty() ? "" : ", ") + entry.name;
  }
  missing(names.empty() ? std::string("none") : names);
  throw InvalidInput("no entry '" + name + "'");  // when `missing` does not throw
}

}  // namespace fv
