#include "client/rpc/generations.h"

#include <string>

#include "pumatune/v1/coordinator.grpc.pb.h"

namespace pumatune::cli {

absl::StatusOr<v1::GetGenerationsResponse> FetchGenerations(const Connection& connection,
                                                            int64_t job_id) {
  const auto stub = v1::Coordinator::NewStub(connection.channel());
  v1::GetGenerationsRequest request;
  request.set_job_id(job_id);
  v1::GetGenerationsResponse all;
  while (true) {
    v1::GetGenerationsResponse page;
    const grpc::Status status =
        stub->GetGenerations(connection.UnaryContext().get(), request, &page);
    if (!status.ok()) return connection.Error(status, std::to_string(job_id));
    for (v1::GenerationRecord& record : *page.mutable_generations()) {
      *all.add_generations() = std::move(record);
    }
    if (!page.has_next_generation()) return all;
    request.set_from_generation(page.next_generation());
  }
}

}  // namespace pumatune::cli
