#pragma once
// Slowloris's parts, for the tests and the attack benchmark: a TCP
// connection, and the start of a GIOP request that never ends.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <string>

namespace fv::test {

/// A TCP connection to `host`:`port` (IPv4 dotted); -1 when refused.
inline int connectTcp(const std::string& host, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(static_cast<std::uint16_t>(port));
  if (fd >= 0 && ::inet_pton(AF_INET, host.c_str(), &at.sin_addr) == 1 &&
      ::connect(fd, reinterpret_cast<sockaddr*>(&at), sizeof at) == 0)
    return fd;
  if (fd >= 0) ::close(fd);
  return -1;
}

/// A GIOP 1.2 Request header that announces `bodyBytes` of body, and the
/// first `sentBytes` of that body: a request that never ends.
inline std::string halfSentRequest(std::uint32_t bodyBytes, std::size_t sentBytes) {
  std::string message = "GIOP";
  message += std::string{1, 2, 1 /* little endian */, 0 /* Request */};
  for (int k = 0; k < 4; ++k) message += static_cast<char>((bodyBytes >> (8 * k)) & 0xff);
  message += std::string(sentBytes, '\0');
  return message;
}

/// A connection to `host`:`port` that has sent half a GIOP header (its
/// first 6 bytes) and never sends the rest; -1 when refused.
inline int halfSentConnection(const std::string& host, int port) {
  const int fd = connectTcp(host, port);
  const std::string half = halfSentRequest(0, 0).substr(0, 6);
  if (fd >= 0 && ::send(fd, half.data(), half.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(half.size())) return fd;
  if (fd >= 0) ::close(fd);
  return -1;
}

/// Whether `bytes`, the first a server sent on a connection, are a GIOP
/// CloseConnection message: the orderly close of an idle connection.
inline bool isCloseConnection(const std::string& bytes) {
  return bytes.size() >= 12 && bytes.compare(0, 4, "GIOP") == 0 && bytes[7] == 5;
}

}  // namespace fv::test
