#include "idl/corba/object_endpoints.hpp"

#include <omniORB4/giopEndpoint.h>
#include <omniORB4/omniIOR.h>

namespace fv::corba {

std::vector<std::string> endpointsOf(CORBA::Object_ptr object) {
  std::vector<std::string> out;
  if (CORBA::is_nil(object)) return out;
  omniIOR* ior = object->_PR_getobj()->_getIOR();
  // The ORB's own decoding of the IOR: the very list it connects from.
  _OMNI_NS(giopAddressList)& addresses = ior->getIORInfo()->addresses();
  for (CORBA::ULong k = 0; k < addresses.size(); ++k) out.emplace_back(addresses[k]->address());
  ior->release();
  return out;
}

}  // namespace fv::corba
