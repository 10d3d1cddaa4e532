#include "FaultInjection.h"

namespace sgf {

namespace {
FaultInjection none;
FaultInjection* installed = &none;
}  // namespace

FaultInjection& faultInjection() { return *installed; }

void installFaultInjection(FaultInjection* f) { installed = f ? f : &none; }

}  // namespace sgf
