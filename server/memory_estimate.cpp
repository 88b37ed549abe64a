// Memory estimates of dupin-server's requests and the failures of an exhausted budget.
#include "memory_estimate.h"

#include <string>

#include "core/errors.h"
#include "request_size.h"

namespace dupin::server {

size_t pipeline_estimate(const api::RemeshRequest& r) {
  const api::RequestSize s = api::estimate_request_size(r);
  if (r.options.method == Method::Tpi) return kPipelineBase + static_cast<size_t>(s.triangles * kPerTriangleTpi);
  const size_t per_face = kPerOutputFace + (r.options.fabrication ? kPerOutputFaceFabrication : 0);
  return kPipelineBase + static_cast<size_t>(s.triangles * kPerTriangle + s.output_faces * per_face);
}

Failure over_budget(const MemoryBudget& budget, size_t wanted) {
  const auto mb = [](size_t b) { return std::to_string((b + kMiB - 1) / kMiB); };
  if (budget.capacity() > 0 && wanted > budget.capacity())
    return Failure(ErrorCode::TooLarge,
                   "request: needs about " + mb(wanted) + " MB, more than the server's memory budget of " +
                       mb(budget.capacity()) + " MB (DUPIN_MEMORY_MB)",
                   "body")
        .close_connection();
  return Failure(ErrorCode::Busy,
                 "server: memory budget in use (" + mb(budget.used()) + " of " + mb(budget.capacity()) +
                     " MB reserved); retry later")
      .retry_later()
      .close_connection();
}

void reserve_or_throw(Reservation& mem, const MemoryBudget& budget, size_t total) {
  if (mem.resize(total)) return;
  const Failure f = over_budget(budget, total);
  if (f.status == 413) throw TooLarge(f.message, f.field);
  throw Error(ErrorCode::Busy, f.message);
}

}  // namespace dupin::server
