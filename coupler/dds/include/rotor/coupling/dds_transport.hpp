// The Cyclone DDS implementation of Transport (DESIGN.md §4): reliable QoS, the run set-up
// transient-local, liveliness with a lease on the status topic, one DDS partition per run id.
//
// The domain id is DdsOptions::domain_id, or the ROTOR_DDS_DOMAIN environment variable when that is -1, or
// 0. Network interfaces, peers and multicast come from Cyclone's own CYCLONEDDS_URI configuration (tests
// pin it to 127.0.0.1; see tests/dds_loopback.xml and scripts/dds/ for multi-host configurations).
#pragma once

#include <memory>

#include "rotor/coupling/transport.hpp"

namespace rotor::coupling {

struct DdsOptions {
  int domain_id = -1;
  Duration lease = Duration(500);  ///< liveliness lease of status writers
};

/// The domain id that DdsOptions{-1} resolves to (for messages and logs).
int resolve_dds_domain(int requested);

class DdsTransport final : public Transport {
 public:
  /// Throws std::runtime_error with Cyclone's message when the participant cannot be created.
  DdsTransport(std::string run_id, Subscriptions subs, DdsOptions options = {});
  ~DdsTransport() override;
  DdsTransport(const DdsTransport&) = delete;
  DdsTransport& operator=(const DdsTransport&) = delete;

  const std::string& run_id() const override;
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

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace rotor::coupling
