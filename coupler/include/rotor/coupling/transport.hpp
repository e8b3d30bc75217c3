// The transport under the coupling protocol: one endpoint of one run, as seen from one process.
//
// The coupling code never sees DDS: it talks to this interface. MemoryTransport (memory_transport.hpp) is
// the in-process implementation and the test double; coupler/dds/ holds the Cyclone DDS implementation.
// Semantics every implementation keeps:
//  - samples of other runs (run id) are never delivered; an endpoint never receives its own samples;
//  - delivery is reliable and in order per topic; RunSetup is kept for endpoints that join late;
//  - take() blocks at most `timeout` and returns false when nothing arrived;
//  - lost_peers() names participants (by the name in their ParticipantStatus) whose liveliness lapsed.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "rotor/coupling/messages.hpp"

namespace rotor::coupling {

using Duration = std::chrono::milliseconds;

enum class Topic { kSetup, kCommand, kLoads, kMotion, kStatus, kDiagnostics };
inline constexpr int kTopicCount = 6;

/// Which topics an endpoint reads. Unread topics get no reader, so nothing accumulates.
struct Subscriptions {
  bool setup = false, command = false, loads = false, motion = false, status = false, diagnostics = false;
  bool reads(Topic t) const;
};

class Transport {
 public:
  virtual ~Transport() = default;

  virtual const std::string& run_id() const = 0;

  virtual void publish(const RunSetup& m) = 0;
  virtual void publish(const StepCommand& m) = 0;
  virtual void publish(const BladeLoads& m) = 0;
  virtual void publish(const BladeMotion& m) = 0;
  virtual void publish(const ParticipantStatus& m) = 0;
  virtual void publish(const CouplingDiagnostics& m) = 0;

  virtual bool take(RunSetup& m, Duration timeout) = 0;
  virtual bool take(StepCommand& m, Duration timeout) = 0;
  virtual bool take(BladeLoads& m, Duration timeout) = 0;
  virtual bool take(BladeMotion& m, Duration timeout) = 0;
  virtual bool take(ParticipantStatus& m, Duration timeout) = 0;
  virtual bool take(CouplingDiagnostics& m, Duration timeout) = 0;

  /// Readers of other endpoints currently matched with this endpoint's writer of `t`.
  virtual int matched_readers(Topic t) const = 0;

  /// True once this endpoint's writer of `t` is matched with a reader of the endpoint that published the
  /// run set-up taken here (the coordinator). Until then a sample written on `t` may not reach it.
  /// @pre a RunSetup was taken.
  virtual bool coordinator_reads(Topic t) const = 0;

  /// Participants whose liveliness lapsed since the last call (each reported once).
  virtual std::vector<std::string> lost_peers() = 0;
};

/// Polls `ready` until it returns true or `timeout` passes; returns the last result.
bool wait_until(const std::function<bool()>& ready, Duration timeout, Duration poll = Duration(2));

}  // namespace rotor::coupling
