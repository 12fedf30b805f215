// GoogleTest assertions on absl::Status and absl::StatusOr.
#pragma once

#include <gtest/gtest.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define PUMATUNE_CONCAT_INNER(a, b) a##b
#define PUMATUNE_CONCAT(a, b) PUMATUNE_CONCAT_INNER(a, b)

#define ASSERT_OK(expr)                   \
  do {                                    \
    const absl::Status status_ = (expr);  \
    ASSERT_TRUE(status_.ok()) << status_; \
  } while (false)

// NOLINTBEGIN(bugprone-macro-parentheses): lhs is a declaration ("auto x") and tmp a name, which
// parentheses would break.
#define ASSERT_OK_AND_ASSIGN(lhs, expr) \
  ASSERT_OK_AND_ASSIGN_IMPL(PUMATUNE_CONCAT(status_or_, __LINE__), lhs, expr)
#define ASSERT_OK_AND_ASSIGN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                              \
  ASSERT_TRUE(tmp.ok()) << tmp.status();          \
  lhs = *std::move(tmp)
// NOLINTEND(bugprone-macro-parentheses)
