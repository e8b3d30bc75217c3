// The generic coupling-scheme checks over the Cyclone DDS transport (three DDS participants in one
// process); the same checks as test_coupling_memory.cpp must give the same numbers.
#include <unistd.h>

#include "../../unit/coupling/coupling_scheme_cases.hpp"
#include "rotor/coupling/dds_transport.hpp"

using namespace rotor::coupling;
using namespace rotor::coupling::testing;

namespace {
TransportFactory dds_factory(const std::string& name) {
  const std::string run = name + "-" + std::to_string(getpid());
  return [run](Subscriptions s) { return std::make_unique<DdsTransport>(run, s); };
}
}  // namespace

TEST(CouplingDdsInProcess, ExplicitSchemeReproducesTheHandComputedSequence) {
  check_explicit_sequence(dds_factory("explicit"));
}

TEST(CouplingDdsInProcess, ImplicitSchemeConvergesAndAitkenBeatsConstantRelaxation) {
  check_aitken_beats_constant(dds_factory("implicit"));
}
