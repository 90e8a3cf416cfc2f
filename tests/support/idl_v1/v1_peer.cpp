// A peer of interface version 1, for tests/integration/test_interface_version.cpp.
//   fv_v1_peer serve NAMING   binds FRIEND/Vision/DefineROI and FRIEND/WorldModel
//                             (version 1) on NAMING, prints READY, serves until killed
//   fv_v1_peer call NAMING    calls FRIEND/WorldModel's latestOfClass as a
//                             version-1 client, prints what it saw on one line
// Raw omniORB only: it must not link anything built from today's IDL.
#include <iostream>
#include <string>

#include "idl/friend_vision.hh"

namespace V = ::FRIEND::Vision;

namespace {

CosNaming::Name nameOf(const char* id) {
  CosNaming::Name name;
  name.length(1);
  name[0].id = id;
  return name;
}

/// The context `id` under `parent`, made when it is not there.
CosNaming::NamingContext_ptr contextUnder(CosNaming::NamingContext_ptr parent, const char* id) {
  try {
    return parent->bind_new_context(nameOf(id));
  } catch (const CosNaming::NamingContext::AlreadyBound&) {
    CORBA::Object_var existing = parent->resolve(nameOf(id));
    return CosNaming::NamingContext::_narrow(existing);
  }
}

class DefineRoiV1 : public POA_FRIEND::Vision::DefineROI {
 public:
  char* name() override { return CORBA::string_dup("DefineROI"); }
  V::SkillState state() override { return V::IDLE; }
  char* version() override { return CORBA::string_dup("friend-vision 0.1.0 (interface 1)"); }
  V::ROI* fromContainer(const V::ImageInput&, const V::Geometry&, const char*, const V::Points&) override {
    throw V::NotFound("a version-1 DefineROI finds nothing");
  }
  void forgetPose(const char*) override {}
  V::ROI* fromPixel(const V::ImageInput&, CORBA::Long, CORBA::Long) override {
    throw V::NotFound("a version-1 DefineROI finds nothing");
  }
};

class WorldModelV1 : public POA_FRIEND::Vision::WorldModel {
 public:
  V::StoredLook* storeLook(const V::Look&) override { throw V::StoreFailed("a version-1 WorldModel stores nothing"); }
  V::StoredObjects* latestInContainer(const char*, const char*, CORBA::Long) override { return new V::StoredObjects; }
  V::StoredObjects* latestOfClass(const char*, CORBA::Long) override { return new V::StoredObjects; }
};

int serve(CORBA::ORB_ptr orb, CosNaming::NamingContext_ptr root) {
  CORBA::Object_var poaObject = orb->resolve_initial_references("RootPOA");
  PortableServer::POA_var poa = PortableServer::POA::_narrow(poaObject);
  PortableServer::ObjectId_var roiId = poa->activate_object(new DefineRoiV1);
  PortableServer::ObjectId_var worldId = poa->activate_object(new WorldModelV1);
  CORBA::Object_var roi = poa->id_to_reference(roiId.in());
  CORBA::Object_var world = poa->id_to_reference(worldId.in());
  CosNaming::NamingContext_var friendContext = contextUnder(root, "FRIEND");
  CosNaming::NamingContext_var vision = contextUnder(friendContext, "Vision");
  vision->rebind(nameOf("DefineROI"), roi);
  friendContext->rebind(nameOf("WorldModel"), world);
  PortableServer::POAManager_var manager = poa->the_POAManager();
  manager->activate();
  std::cout << "READY" << std::endl;
  orb->run();
  return 0;
}

/// What a version-1 client sees of the WorldModel bound now.
std::string call(CosNaming::NamingContext_ptr root) {
  CosNaming::Name path;
  path.length(2);
  path[0].id = "FRIEND";
  path[1].id = "WorldModel";
  try {
    CORBA::Object_var object = root->resolve(path);
    V::WorldModel_var world = V::WorldModel::_narrow(object);
    if (CORBA::is_nil(world)) return "narrow: nil";
    V::StoredObjects_var found = world->latestOfClass("bottle", 1);
    return "answered " + std::to_string(found->length()) + " objects";
  } catch (const CORBA::SystemException& e) {
    return std::string("system exception ") + e._name();
  } catch (const CORBA::UserException& e) {
    return std::string("user exception ") + e._name();
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || (std::string(argv[1]) != "serve" && std::string(argv[1]) != "call")) {
    std::cerr << "usage: fv_v1_peer serve|call corbaname::HOST:PORT\n";
    return 2;
  }
  const std::string mode = argv[1];
  const std::string initRef = std::string("NameService=") + argv[2];
  // Loopback only, as every test server: a default endpoint would advertise
  // the host's external address.
  const char* options[][2] = {{"InitRef", initRef.c_str()},
                              {"endPoint", "giop:tcp:127.0.0.1:"},
                              {"giopMaxMsgSize", "33554432"},
                              {nullptr, nullptr}};
  int orbArgc = 1;
  CORBA::ORB_var orb = CORBA::ORB_init(orbArgc, argv, "omniORB4", options);
  CORBA::Object_var namingObject = orb->resolve_initial_references("NameService");
  CosNaming::NamingContext_var root = CosNaming::NamingContext::_narrow(namingObject);
  if (mode == "serve") return serve(orb, root);
  std::cout << call(root) << std::endl;
  orb->destroy();
  return 0;
}
