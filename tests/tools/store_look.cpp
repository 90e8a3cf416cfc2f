// Stores one look (smarties.png as a look into the tray) into the
// WorldModel of a naming service, as a remote writer does: for the
// cross-host test, which runs it on another host than the WorldModel's.
//   fv_store_look corbaname::HOST:PORT [ROOT]
// Prints "stored frame N" (exit 0), or "refused: REASON" for NotAllowed
// (exit 3); anything else exits 1 with what happened.
#include <iostream>
#include <string>

#include "idl/corba/orb_runtime.hpp"
#include "smarties_look.hpp"

namespace V = ::FRIEND::Vision;

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: fv_store_look corbaname::HOST:PORT [ROOT]\n";
    return 2;
  }
  fv::corba::OrbConfig config;
  config.naming = argv[1];
  CORBA::ORB_var orb = fv::corba::initOrb(config, "fv_store_look");
  int code = 1;
  try {
    CORBA::Object_var object = fv::corba::resolvePath(orb, fv::corba::worldModelPath(argc == 3 ? argv[2] : "FRIEND"));
    V::WorldModel_var world = V::WorldModel::_narrow(object);
    V::StoredLook_var stored = world->storeLook(fv::test::smartiesLook());
    std::cout << "stored frame " << stored->frame << std::endl;
    code = 0;
  } catch (const V::NotAllowed& e) {
    std::cout << "refused: " << e.info.reason.in() << std::endl;
    code = 3;
  } catch (const CORBA::Exception& e) {
    std::cout << "failed: " << e._name() << std::endl;
  } catch (const std::exception& e) {
    std::cout << "failed: " << e.what() << std::endl;
  }
  orb->destroy();
  return code;
}
