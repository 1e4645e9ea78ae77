// Error -> gRPC status mapping (see status.hpp).
#include "status.hpp"

#include "gsph/errors.hpp"
#include "job.hpp"

namespace gsph::server {

grpc::Status toStatus(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const InvalidArgument& e) {
    return {grpc::StatusCode::INVALID_ARGUMENT, e.what()};
  } catch (const ResourceExhausted& e) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, e.what()};
  } catch (const NotFound& e) {
    return {grpc::StatusCode::NOT_FOUND, e.what()};
  } catch (const FailedPrecondition& e) {
    return {grpc::StatusCode::FAILED_PRECONDITION, e.what()};
  } catch (const Unavailable& e) {
    return {grpc::StatusCode::UNAVAILABLE, e.what()};
  } catch (const std::exception& e) {
    return {grpc::StatusCode::INTERNAL, e.what()};
  } catch (...) {
    return {grpc::StatusCode::INTERNAL, "unknown error"};
  }
}

}  // namespace gsph::server
