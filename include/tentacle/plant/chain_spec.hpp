#pragma once
/// \file chain_spec.hpp
/// Parameters of the vertebra-chain plant (issue 4). Placeholder until the chain plant lands:
/// a scenario with `plant.kind: chain` is rejected by validation until then.

namespace tentacle {

struct ChainSpec {
  int links = 24;  ///< number of rigid vertebrae

  bool operator==(const ChainSpec&) const = default;  ///< field-by-field, exact
};

}  // namespace tentacle
