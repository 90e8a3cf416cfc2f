#pragma once
// The World Model's run-time failure: the request was valid but the SQLite
// file could not serve it (disk full, locked past the busy timeout, not a
// database, written by a newer build, read-only). Callers that only care
// whether "it worked" catch RuntimeFailure; the Sequencer catches this one
// to tell "the store is broken" from "the skill failed".
#include "base/errors.hpp"

namespace fv {

class StorageFailure : public RuntimeFailure {
 public:
  using RuntimeFailure::RuntimeFailure;
};

}  // namespace fv
