#pragma once
// friend-vision: the one front door (docs/cli.md). Every command and its
// options, the configuration file and the exit codes: 0 success, 1 run-time
// failure, 2 bad input or usage; on any failure one line
// "friend-vision: <reason>" on stderr.

namespace fv {

/// Parses `argv` and runs the command it names; the process's exit code.
int runCommandLine(int argc, char** argv);

}  // namespace fv
