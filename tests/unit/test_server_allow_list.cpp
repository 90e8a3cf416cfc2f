// The servers a client trusts: entries HOST or HOST:PORT, matched against
// every address a reference names, a Unix socket or no address refused.
#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "client/skill_client/server_allow_list.hpp"
#include "expect_throw_with.hpp"

namespace fv {
namespace {

TEST(ServerAllowList, AHostAllowsEveryPortAndAHostAndPortOnlyItsOwn) {
  const ServerAllowList allowed({"10.0.0.2", "127.0.0.1:7001", "[::1]:7002", "Robot-PC"});
  EXPECT_EQ(allowed.refusalOf({"giop:tcp:10.0.0.2:40001", "giop:ssl:10.0.0.2:40002"}, "X"), "");
  EXPECT_EQ(allowed.refusalOf({"giop:tcp:127.0.0.1:7001"}, "X"), "");
  EXPECT_EQ(allowed.refusalOf({"giop:tcp:[::1]:7002"}, "X"), "");
  EXPECT_EQ(allowed.refusalOf({"giop:tcp:robot-pc:5000"}, "X"), "") << "host names compare without case";
  EXPECT_EQ(allowed.refusalOf({"giop:tcp:127.0.0.1:7001", "giop:tcp:127.0.0.1:7009"}, "FRIEND/Vision/DefineROI"),
            "FRIEND/Vision/DefineROI is bound to a server at giop:tcp:127.0.0.1:7009, which is not an allowed server "
            "(--allow-servers 10.0.0.2,127.0.0.1:7001,[::1]:7002,Robot-PC): refused, an impostor or a server left "
            "out of the list");
}

TEST(ServerAllowList, AUnixSocketOrAReferenceWithoutAddressIsRefused) {
  const ServerAllowList allowed({"127.0.0.1"});
  EXPECT_NE(allowed.refusalOf({"giop:unix:/tmp/x"}, "X"), "");
  EXPECT_NE(allowed.refusalOf({}, "X").find("at no address"), std::string::npos);
}

TEST(ServerAllowList, NoEntriesAllowEveryServer) {
  EXPECT_EQ(ServerAllowList().refusalOf({"giop:unix:/tmp/x"}, "X"), "");
}

TEST(ServerAllowList, AnEntryThatIsNotHostOrHostAndPortIsRefused) {
  for (const char* bad : {"", ":7001", "10.0.0.2:", "10.0.0.2:0", "10.0.0.2:65536", "10.0.0.2:7a", "a host"})
    EXPECT_THROW_WITH(ServerAllowList({bad}), InvalidInput,
                      (std::string("allowed server '") + bad + "': expected HOST or HOST:PORT (e.g. 10.0.0.2:7001)").c_str());
}

}  // namespace
}  // namespace fv
