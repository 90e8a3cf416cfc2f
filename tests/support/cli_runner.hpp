#pragma once
// Runs the friend-vision binary as a user would, capturing its stdout,
// stderr and exit code.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace fv::test {

/// The whole text of `file` ("" when it cannot be read): a log to look in.
inline std::string fileText(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct CliRun {
  int code = -1;
  std::string out, err;
};

/// `args` is appended to `program` in a shell command line; `scratch` is a
/// folder for the captured stderr.
inline CliRun runProgram(const std::string& program, const std::string& args,
                         const std::filesystem::path& scratch) {
  const std::string errFile = (scratch / "stderr.txt").string();
  const std::string command = program + " " + args + " 2>" + errFile;
  CliRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = fileText(errFile);
  std::filesystem::remove(errFile);
  return r;
}

/// The friend-vision binary of this build (FV_CLI) with `args`.
inline CliRun runCli(const std::string& args, const std::filesystem::path& scratch) {
  return runProgram(FV_CLI, args, scratch);
}

/// A fresh folder named after the running test, removed by the destructor.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("fv-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace fv::test
