#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "server/store/sqlite/database.h"

struct sqlite3_stmt;

namespace pumatune::store::sqlite {

// A prepared statement (SQLiteCpp's Statement): finalized in the destructor, move-only, and
// never outliving its Database (which may move meanwhile). Parameters are 1-based, columns 0-based,
// as in SQLite.
//
// The Bind calls chain and keep their first error, which Step then returns, so that a query reads
// as one expression. A statement stepped short of its end holds a read snapshot: Reset it (or let
// a Statement::Scope do it) once done.
class Statement {
 public:
  static absl::StatusOr<Statement> Prepare(Database& db, absl::string_view sql);
  // Each of `sql` prepared, in order: the statements that a store keeps for the connection's life
  // and indexes by an enum of its own. The first failure, if any.
  static absl::StatusOr<std::vector<Statement>> PrepareAll(Database& db,
                                                           absl::Span<const std::string> sql);

  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);
  Statement& BindText(int index, absl::string_view value);
  Statement& BindBlob(int index, absl::string_view bytes);

  // True with a row to read, false when the statement is done.
  absl::StatusOr<bool> Step();
  // Steps a statement that returns no rows (INSERT, UPDATE, ...).
  absl::Status Run();
  // Back to the start, with every parameter NULL again.
  void Reset();

  bool ColumnIsNull(int column) const;
  int64_t ColumnInt64(int column) const;
  double ColumnDouble(int column) const;
  std::string ColumnText(int column) const;
  std::string ColumnBlob(int column) const;

  // Resets the statement when it goes out of scope.
  class Scope {
   public:
    explicit Scope(Statement& statement) : statement_(statement) {}
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
    ~Scope() { statement_.Reset(); }

   private:
    Statement& statement_;
  };

 private:
  explicit Statement(sqlite3_stmt* stmt) : stmt_(stmt) {}
  Statement& Check(int rc, int index);
  absl::Status Error(int rc, absl::string_view context) const;

  sqlite3_stmt* stmt_ = nullptr;
  absl::Status bind_status_;
};

}  // namespace pumatune::store::sqlite
