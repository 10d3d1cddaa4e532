#pragma once
// From an event of the seismic file to the free-field motion at every spring (analysis/seismic/README.md): the
// record (PEER .AT2, or a synthetic Kanai–Tajimi/Clough–Penzien record, seeded) scaled to the target
// PGA, then the linear 1D site response (analysis/signals SiteResponse: one uniform layer of the soil's
// G and ρ from the mudline to the pile tip, or column_depth_m, over an elastic half-space) to the depth
// of each spring. Without the site response every spring gets the record itself (uniform input).
#include <string>

#include "AccelerationRecord.h"
#include "SeismicConfig.h"
#include "SeismicSimulation.h"

namespace sgf {

/// The event's acceleration record at the target PGA. Throws Error(BadInput) for a bad AT2 file or
/// synthetic parameters (naming the event).
AccelerationRecord eventRecord(const EventSpec& event);

/// The motion at the system's channel depths: site response when soil.siteResponse, else uniform.
/// `tail` [s] of free vibration is appended (≤ 20 s).
SupportMotion supportMotion(const SeismicSystem& system, const AccelerationRecord& record, const SoilSpec& soil,
                            const TurbineSpec& turbine, double tail = 0);

/// Every channel the record itself (drift removed, integrated to velocity and displacement), with
/// `tail` [s] of zeros appended.
SupportMotion uniformSupportMotion(std::size_t channels, const AccelerationRecord& record, double tail = 0);

}  // namespace sgf
