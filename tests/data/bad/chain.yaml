# expect: plant.kind = chain: the vertebra-chain plant is not available yet
plant: {kind: chain}
