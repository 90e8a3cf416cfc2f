#pragma once
// Where an object reference says its server listens: every address the ORB
// would connect to for it ("giop:tcp:10.0.0.2:7001", "giop:ssl:...",
// "giop:unix:/path"), read from its IOR (every IIOP profile and
// alternate address), before any call is made to it.
#include <string>
#include <vector>

#include <omniORB4/CORBA.h>

namespace fv::corba {

/// The addresses of `object` (none for a nil or a local one).
std::vector<std::string> endpointsOf(CORBA::Object_ptr object);

}  // namespace fv::corba
