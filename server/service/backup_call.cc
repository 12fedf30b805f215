// Coordinator.Backup: the store's file copied (store::BackupDatabase) into a temporary file, which
// is streamed in chunks and removed.
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "absl/cleanup/cleanup.h"
#include "absl/strings/str_cat.h"
#include "server/service/coordinator_service.h"
#include "server/service/status.h"
#include "server/store/backup.h"

namespace pumatune::server {
namespace {

constexpr size_t kChunkBytes = 1 << 20;

}  // namespace

grpc::Status CoordinatorService::Backup(grpc::ServerContext* context,
                                        const v1::BackupRequest* /*request*/,
                                        grpc::ServerWriter<v1::BackupChunk>* writer) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  const CallLimit::Slot slot(backups_);
  if (!slot.entered()) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        "a backup is running already; try again when it ends");
  }
  std::string path = (std::filesystem::temp_directory_path() / "pumatune-backup-XXXXXX").string();
  const int fd = mkstemp(path.data());
  if (fd < 0) {
    return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                        absl::StrCat("cannot create a temporary file for the copy in ",
                                     std::filesystem::temp_directory_path().string()));
  }
  close(fd);
  const absl::Cleanup remove = [&path] {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      std::error_code ignored;
      std::filesystem::remove(path + suffix, ignored);
    }
  };
  if (absl::Status s = store::BackupDatabase(db_, path); !s.ok()) {
    return ToGrpc(absl::Status(s.code(), absl::StrCat("the copy failed: ", s.message())));
  }
  std::ifstream in(path, std::ios::binary);
  std::error_code size_error;
  const uintmax_t total = std::filesystem::file_size(path, size_error);
  if (!in || size_error) {
    return grpc::Status(grpc::StatusCode::INTERNAL, "cannot read the copy back");
  }
  std::vector<char> buffer(kChunkBytes);
  v1::BackupChunk chunk;
  chunk.set_total_bytes(total);
  while (in.read(buffer.data(), buffer.size()) || in.gcount() > 0) {
    if (context->IsCancelled()) return grpc::Status::CANCELLED;
    chunk.set_data(buffer.data(), static_cast<size_t>(in.gcount()));
    if (!writer->Write(chunk)) return grpc::Status::CANCELLED;
  }
  return grpc::Status::OK;
}

}  // namespace pumatune::server
