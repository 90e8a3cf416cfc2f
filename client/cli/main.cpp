// friend-vision: the program (client/cli/command_line.hpp).
#include "client/cli/command_line.hpp"

int main(int argc, char** argv) { return fv::runCommandLine(argc, argv); }
