// The one mapping from errors to gRPC status codes.
#pragma once
#include <exception>

#include <grpcpp/support/status.h>

namespace gsph::server {

// gsph::InvalidArgument -> INVALID_ARGUMENT, gsph::ResourceExhausted -> RESOURCE_EXHAUSTED,
// NotFound -> NOT_FOUND, FailedPrecondition -> FAILED_PRECONDITION, Unavailable -> UNAVAILABLE,
// anything else -> INTERNAL. The message names the field ("field: reason").
grpc::Status toStatus(std::exception_ptr error);

// Runs f() (returning grpc::Status) and maps whatever it throws.
template <class F>
grpc::Status guarded(F&& f) {
  try {
    return f();
  } catch (...) {
    return toStatus(std::current_exception());
  }
}

}  // namespace gsph::server
