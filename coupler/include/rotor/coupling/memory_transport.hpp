// In-process transport: endpoints on a shared MemoryBus. The test double for the coupling schemes and the
// baseline of the transport benchmark.
#pragma once

#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <variant>

#include "rotor/coupling/transport.hpp"

namespace rotor::coupling {

using AnyMessage =
    std::variant<RunSetup, StepCommand, BladeLoads, BladeMotion, ParticipantStatus, CouplingDiagnostics>;

class MemoryTransport;

/// A bus that many endpoints (of any runs) share; thread-safe.
class MemoryBus {
 public:
  /// Simulates the death of the endpoint that published status under `participant_name`: every other
  /// endpoint of that run reports it from lost_peers(), and its later samples are dropped.
  void kill(const std::string& run_id, const std::string& participant_name);

 private:
  friend class MemoryTransport;
  struct Endpoint {
    MemoryTransport* owner;
    std::string run_id;
    Subscriptions subs;
    std::deque<AnyMessage> queue[kTopicCount];
    std::vector<std::string> lost;
  };
  void attach(MemoryTransport* t, const std::string& run_id, Subscriptions subs);
  void detach(MemoryTransport* t);
  void deliver(MemoryTransport* from, Topic topic, AnyMessage m);
  bool wait_take(MemoryTransport* to, Topic topic, AnyMessage& out, Duration timeout);
  int count_readers(const MemoryTransport* from, Topic topic) const;
  bool setup_publisher_reads(const std::string& run_id, Topic topic) const;
  std::vector<std::string> take_lost(MemoryTransport* t);

  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<const MemoryTransport*, Endpoint> endpoints_;
  std::map<std::string, RunSetup> retained_setup_;  // transient-local: last setup per run
  std::map<std::string, const MemoryTransport*> setup_publisher_;
  std::set<std::pair<std::string, std::string>> dead_;
  std::map<const MemoryTransport*, std::string> status_names_;
};

class MemoryTransport final : public Transport {
 public:
  MemoryTransport(std::shared_ptr<MemoryBus> bus, std::string run_id, Subscriptions subs);
  ~MemoryTransport() override;
  MemoryTransport(const MemoryTransport&) = delete;
  MemoryTransport& operator=(const MemoryTransport&) = delete;

  const std::string& run_id() const override { return run_id_; }
  void publish(const RunSetup& m) override;
  void publish(const StepCommand& m) override;
  void publish(const BladeLoads& m) override;
  void publish(const BladeMotion& m) override;
  void publish(const ParticipantStatus& m) override;
  void publish(const CouplingDiagnostics& m) override;
  bool take(RunSetup& m, Duration timeout) override;
  bool take(StepCommand& m, Duration timeout) override;
  bool take(BladeLoads& m, Duration timeout) override;
  bool take(BladeMotion& m, Duration timeout) override;
  bool take(ParticipantStatus& m, Duration timeout) override;
  bool take(CouplingDiagnostics& m, Duration timeout) override;
  int matched_readers(Topic t) const override;
  bool coordinator_reads(Topic t) const override;
  std::vector<std::string> lost_peers() override;

 private:
  template <class T>
  bool take_as(Topic topic, T& m, Duration timeout);

  std::shared_ptr<MemoryBus> bus_;
  std::string run_id_;
};

}  // namespace rotor::coupling
