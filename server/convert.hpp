// The one place that converts between gsph.v1 messages and core / job-manager types.
#pragma once
#include <string>

#include "gsph/v1/gsph.pb.h"
#include "job.hpp"
#include "job_runner.hpp"

namespace gsph::server {

// Validates names and fills defaults (scheme godunov/auto/riemann, the scene's t_end); the
// numeric fields are validated by buildSetup(). Throws gsph::InvalidArgument naming the field.
RunSpec toRunSpec(const v1::JobSpec& spec);

// protobuf's JSON mapping; malformed JSON throws InvalidArgument("spec", ...).
v1::JobSpec specFromJson(const std::string& json);
std::string specToJson(const v1::JobSpec& spec);
// For the job manager's restart: stored JSON -> RunSpec.
RunSpec decodeStoredSpec(const std::string& json);

void toProto(const JobRecord& job, v1::Job* out);
void toProto(const ProgressInfo& p, v1::Progress* out);
void toProto(const FieldFrameData& f, v1::FieldFrame* out);
v1::JobState toProto(JobState s);
JobState fromProto(v1::JobState s);  // throws InvalidArgument("states", ...) for UNSPECIFIED

// AnalyzeStability: request -> the engine's stability table -> response.
void analyzeStability(const v1::AnalyzeStabilityRequest& req, v1::AnalyzeStabilityResponse* out);

void listScenes(v1::ListScenesResponse* out);
void listSchemes(v1::ListSchemesResponse* out);

}  // namespace gsph::server
