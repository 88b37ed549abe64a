// What dupin-server reserves in its memory budget for a request (upper bounds measured on the
// Release build; README "Reliability"), and the failure a reservation that does not fit becomes.
#pragma once
#include <cstddef>

#include "memory_budget.h"
#include "reply.h"
#include "request.h"

namespace dupin::server {

constexpr size_t kMiB = size_t(1) << 20;
//! A body held in a std::string that grows by doubling: up to 2 bytes per body byte.
constexpr size_t kBodyFactor = 2;
//! Parsed mesh from a non-JSON body: at most 8 bytes of mesh per body byte ("f 1 2 3" → a 56-byte
//! face); the JSON reader reports its actual growth instead. A Hops body is a DOM: 10 per byte.
constexpr size_t kMeshPerBodyByte = 8, kHopsDomPerBodyByte = 10;
//! Pipeline peak: a base, per input triangle and per estimated output face. Fitted to the peak
//! resident memory of whole runs (input mesh and result included; the JSON answer fits in what the
//! stages freed) from 600 to 800k triangles at 0.1 to 1 output faces per triangle: the estimate
//! is 0.9–1.25 times the peak (tests/server_memory_peak_test.cpp, bench --scaling-real).
constexpr size_t kPipelineBase = 8 * kMiB, kPerTriangle = 1200, kPerTriangleTpi = 2500, kPerOutputFace = 9000;
//! The fabrication stage (include=fabrication, cut sheets): panel, node and beam records per output
//! face and their JSON (DOM and text), about as much again as the face itself.
constexpr size_t kPerOutputFaceFabrication = 8000;

//! The pipeline's peak for a parsed request, in bytes (includes its mesh).
size_t pipeline_estimate(const api::RemeshRequest& r);

//! `wanted` bytes did not fit: 413 when they exceed the whole budget, else 503 (retry later).
//! Both close the connection (the body may be unread).
Failure over_budget(const MemoryBudget& budget, size_t wanted);

//! Grows `mem` to `total` bytes or throws the Error over_budget describes (TooLarge, or "busy").
void reserve_or_throw(Reservation& mem, const MemoryBudget& budget, size_t total);

}  // namespace dupin::server
