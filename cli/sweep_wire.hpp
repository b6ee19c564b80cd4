#pragma once
/// Sweep points as bytes, to send them from process to process (`coldgas sweep` under mpirun):
/// CBOR (RFC 8949) of every member, which keeps each double bit for bit (infinities and NaN
/// included), so that a sweep split over processes writes the file one process writes.

#include <cstdint>
#include <span>
#include <vector>

#include "app/sweep_run.hpp"  // SweepPoint

namespace coldgas {

std::vector<std::uint8_t> SweepPointsToBytes(std::span<const SweepPoint> points);
/// The points of a SweepPointsToBytes buffer; nlohmann::json::parse_error when it is not one.
std::vector<SweepPoint> SweepPointsFromBytes(std::span<const std::uint8_t> bytes);

}  // namespace coldgas
