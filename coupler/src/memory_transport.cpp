#include "rotor/coupling/memory_transport.hpp"

#include <thread>
#include <utility>

namespace rotor::coupling {

bool Subscriptions::reads(Topic t) const {
  switch (t) {
    case Topic::kSetup: return setup;
    case Topic::kCommand: return command;
    case Topic::kLoads: return loads;
    case Topic::kMotion: return motion;
    case Topic::kStatus: return status;
    case Topic::kDiagnostics: return diagnostics;
  }
  return false;
}

bool wait_until(const std::function<bool()>& ready, Duration timeout, Duration poll) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() >= deadline) return ready();
    std::this_thread::sleep_for(poll);
  }
  return true;
}

void MemoryBus::attach(MemoryTransport* t, const std::string& run_id, Subscriptions subs) {
  std::lock_guard lock(mutex_);
  Endpoint& e = endpoints_[t];
  e.owner = t;
  e.run_id = run_id;
  e.subs = subs;
  auto kept = retained_setup_.find(run_id);
  if (subs.setup && kept != retained_setup_.end())
    e.queue[static_cast<int>(Topic::kSetup)].push_back(kept->second);
}

void MemoryBus::detach(MemoryTransport* t) {
  std::lock_guard lock(mutex_);
  endpoints_.erase(t);
  status_names_.erase(t);
  for (auto& [run, pub] : setup_publisher_)
    if (pub == t) pub = nullptr;
}

void MemoryBus::kill(const std::string& run_id, const std::string& participant_name) {
  std::lock_guard lock(mutex_);
  dead_.insert({run_id, participant_name});
  for (auto& [ptr, e] : endpoints_) {
    auto name = status_names_.find(ptr);
    const bool is_victim = name != status_names_.end() && name->second == participant_name;
    if (e.run_id == run_id && !is_victim) e.lost.push_back(participant_name);
  }
  arrived_.notify_all();
}

void MemoryBus::deliver(MemoryTransport* from, Topic topic, AnyMessage m) {
  std::lock_guard lock(mutex_);
  const std::string& run = from->run_id();
  if (auto* s = std::get_if<ParticipantStatus>(&m)) status_names_[from] = s->name;
  auto name = status_names_.find(from);
  if (name != status_names_.end() && dead_.count({run, name->second})) return;
  if (topic == Topic::kSetup) {
    retained_setup_[run] = std::get<RunSetup>(m);
    setup_publisher_[run] = from;
  }
  for (auto& [ptr, e] : endpoints_)
    if (ptr != from && e.run_id == run && e.subs.reads(topic)) e.queue[static_cast<int>(topic)].push_back(m);
  arrived_.notify_all();
}

bool MemoryBus::wait_take(MemoryTransport* to, Topic topic, AnyMessage& out, Duration timeout) {
  std::unique_lock lock(mutex_);
  auto& q = endpoints_.at(to).queue[static_cast<int>(topic)];
  if (!arrived_.wait_for(lock, timeout, [&] { return !q.empty(); })) return false;
  out = std::move(q.front());
  q.pop_front();
  return true;
}

int MemoryBus::count_readers(const MemoryTransport* from, Topic topic) const {
  std::lock_guard lock(mutex_);
  int n = 0;
  for (const auto& [ptr, e] : endpoints_)
    if (ptr != from && e.run_id == from->run_id() && e.subs.reads(topic)) ++n;
  return n;
}

bool MemoryBus::setup_publisher_reads(const std::string& run_id, Topic topic) const {
  std::lock_guard lock(mutex_);
  auto pub = setup_publisher_.find(run_id);
  if (pub == setup_publisher_.end()) return false;
  auto e = endpoints_.find(pub->second);
  return e != endpoints_.end() && e->second.subs.reads(topic);
}

std::vector<std::string> MemoryBus::take_lost(MemoryTransport* t) {
  std::lock_guard lock(mutex_);
  return std::exchange(endpoints_.at(t).lost, {});
}

MemoryTransport::MemoryTransport(std::shared_ptr<MemoryBus> bus, std::string run_id, Subscriptions subs)
    : bus_(std::move(bus)), run_id_(std::move(run_id)) {
  bus_->attach(this, run_id_, subs);
}

MemoryTransport::~MemoryTransport() { bus_->detach(this); }

void MemoryTransport::publish(const RunSetup& m) { bus_->deliver(this, Topic::kSetup, m); }
void MemoryTransport::publish(const StepCommand& m) { bus_->deliver(this, Topic::kCommand, m); }
void MemoryTransport::publish(const BladeLoads& m) { bus_->deliver(this, Topic::kLoads, m); }
void MemoryTransport::publish(const BladeMotion& m) { bus_->deliver(this, Topic::kMotion, m); }
void MemoryTransport::publish(const ParticipantStatus& m) { bus_->deliver(this, Topic::kStatus, m); }
void MemoryTransport::publish(const CouplingDiagnostics& m) { bus_->deliver(this, Topic::kDiagnostics, m); }

template <class T>
bool MemoryTransport::take_as(Topic topic, T& m, Duration timeout) {
  AnyMessage any;
  if (!bus_->wait_take(this, topic, any, timeout)) return false;
  m = std::get<T>(std::move(any));
  return true;
}

bool MemoryTransport::take(RunSetup& m, Duration t) { return take_as(Topic::kSetup, m, t); }
bool MemoryTransport::take(StepCommand& m, Duration t) { return take_as(Topic::kCommand, m, t); }
bool MemoryTransport::take(BladeLoads& m, Duration t) { return take_as(Topic::kLoads, m, t); }
bool MemoryTransport::take(BladeMotion& m, Duration t) { return take_as(Topic::kMotion, m, t); }
bool MemoryTransport::take(ParticipantStatus& m, Duration t) { return take_as(Topic::kStatus, m, t); }
bool MemoryTransport::take(CouplingDiagnostics& m, Duration t) { return take_as(Topic::kDiagnostics, m, t); }

int MemoryTransport::matched_readers(Topic t) const { return bus_->count_readers(this, t); }
bool MemoryTransport::coordinator_reads(Topic t) const { return bus_->setup_publisher_reads(run_id_, t); }
std::vector<std::string> MemoryTransport::lost_peers() { return bus_->take_lost(this); }

}  // namespace rotor::coupling
