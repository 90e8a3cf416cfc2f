#pragma once
// What the load benchmark counts per operation (bench/bench_load.cpp): every
// call issued, answered or ended by an error of a kind, and the wall time
// of each answered call. A kind is the IDL exception a skill answered with
// (typed: the caller can act on it) or what else ended the call (untyped:
// a CORBA system exception, a timeout, a lost connection).
#include <omniORB4/CORBA.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/errors.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "worldmodel/storage_failure.hpp"

namespace fv::load {

/// A SkillBusy because every pair the ring may lease is held
/// (PAIRS_LEASED), not for a grab in progress.
constexpr const char* kLeasesBusy = "SkillBusy (all leased)";

/// The IDL exceptions an operation of this load may answer by contract.
inline bool isTyped(const std::string& kind) {
  static const std::set<std::string> typed{"SkillBusy", kLeasesBusy, "FrameGone", "CameraFailure", "StoreFailed",
                                           "InvalidArgument", "NotFound"};
  return typed.count(kind) != 0;
}

/// The kind of the exception being handled (called in a catch block).
inline std::string currentErrorKind(std::string& message) {
  try {
    throw;
  } catch (const PairsLeased& e) {
    message = e.what();
    return kLeasesBusy;
  } catch (const SkillFailure& e) {
    message = e.what();
    return e.type();
  } catch (const StorageFailure& e) {
    message = e.what();
    return "StoreFailed";
  } catch (const SystemFailure& e) {
    message = e.what();
    return e.name();
  } catch (const OperationTimeout& e) {
    message = e.what();
    return "TIMEOUT";
  } catch (const NotFound& e) {
    message = e.what();
    return "NotFound";
  } catch (const InvalidInput& e) {
    message = e.what();
    return "InvalidArgument";
  } catch (const CORBA::Exception& e) {
    message = e._name();
    return std::string("CORBA ") + e._name();
  } catch (const std::exception& e) {  // e.g. unreachable after its attempts
    message = e.what();
    return "other";
  }
}

/// One operation's calls, in one phase (warm-up or measured) of a client.
struct OpTally {
  long issued = 0, answered = 0;
  std::map<std::string, long> errors;  ///< by kind
  std::vector<double> ms;              ///< wall time of each answered call
  std::vector<std::string> untypedExamples;  ///< the first few messages

  /// Runs `call`, counting it; true when it answered.
  template <class Call>
  bool run(Call&& call) {
    const auto started = std::chrono::steady_clock::now();
    ++issued;
    try {
      call();
    } catch (...) {
      std::string message;
      const std::string kind = currentErrorKind(message);
      ++errors[kind];
      if (!isTyped(kind) && untypedExamples.size() < 3) untypedExamples.push_back(kind + ": " + message);
      return false;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count());
    ++answered;
    return true;
  }

  void add(const OpTally& other) {
    issued += other.issued;
    answered += other.answered;
    for (const auto& [kind, n] : other.errors) errors[kind] += n;
    ms.insert(ms.end(), other.ms.begin(), other.ms.end());
    for (const std::string& e : other.untypedExamples)
      if (untypedExamples.size() < 3) untypedExamples.push_back(e);
  }
};

inline void to_json(nlohmann::json& j, const OpTally& t) {
  j = {{"issued", t.issued}, {"answered", t.answered}, {"errors", t.errors}, {"ms", t.ms},
       {"untyped_examples", t.untypedExamples}};
}
inline void from_json(const nlohmann::json& j, OpTally& t) {
  t.issued = j.at("issued").get<long>();
  t.answered = j.at("answered").get<long>();
  t.errors = j.at("errors").get<std::map<std::string, long>>();
  t.ms = j.at("ms").get<std::vector<double>>();
  t.untypedExamples = j.at("untyped_examples").get<std::vector<std::string>>();
}

/// Every operation of a client (or of all of them), by name.
using Tallies = std::map<std::string, OpTally>;

/// The q-quantile (0..1) of `ms`, nearest rank; 0 for none.
inline double quantile(std::vector<double> ms, double q) {
  if (ms.empty()) return 0.0;
  std::sort(ms.begin(), ms.end());
  return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1) + 0.5))];
}

}  // namespace fv::load
