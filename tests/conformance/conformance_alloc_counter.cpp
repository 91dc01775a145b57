// The conformance executable's one definition of the counting operator new / delete (tests/support/alloc_counter.hpp).
#define TENTACLE_ALLOC_COUNTER_IMPLEMENTATION
#include "support/alloc_counter.hpp"
