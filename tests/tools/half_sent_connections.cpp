// A slowloris attacker for the cross-host test: opens COUNT connections to
// HOST:PORT, sends half a GIOP header on each and never the rest, says
// "opened N", then waits (at most SECONDS) until the server has closed
// every one, and says how: "refused R" (closed with nothing sent, as a
// server closes a connection it will not take), "closed idle I" (a GIOP
// CloseConnection first, the idle close) and "still open O".
//   fv_half_sent_connections HOST PORT COUNT SECONDS
#include <poll.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "half_sent_requests.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: fv_half_sent_connections HOST PORT COUNT SECONDS\n";
    return 2;
  }
  const std::string host = argv[1];
  const int port = std::stoi(argv[2]), count = std::stoi(argv[3]);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(std::stoi(argv[4]));
  rlimit files{};
  ::getrlimit(RLIMIT_NOFILE, &files);
  files.rlim_cur = files.rlim_max;
  ::setrlimit(RLIMIT_NOFILE, &files);

  std::vector<pollfd> open;
  for (int k = 0; k < count; ++k) {
    const int fd = fv::test::halfSentConnection(host, port);
    if (fd >= 0) open.push_back({fd, POLLIN, 0});
  }
  std::cout << "opened " << open.size() << std::endl;
  int refused = 0, idle = 0, left = static_cast<int>(open.size());
  std::vector<std::string> received(open.size());
  while (left > 0 && std::chrono::steady_clock::now() < until) {
    ::poll(open.data(), open.size(), 100);
    for (std::size_t k = 0; k < open.size(); ++k) {
      pollfd& p = open[k];
      if (p.fd < 0 || !(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char bytes[64];
      const ssize_t n = ::recv(p.fd, bytes, sizeof bytes, MSG_DONTWAIT);
      if (n > 0) {
        received[k].append(bytes, static_cast<std::size_t>(n));
        continue;
      }
      ++(fv::test::isCloseConnection(received[k]) ? idle : refused);
      ::close(p.fd);
      p.fd = -1;
      --left;
    }
  }
  std::cout << "refused " << refused << ", closed idle " << idle << ", still open " << left << std::endl;
  return 0;
}
