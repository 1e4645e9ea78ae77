// gsph submit [SPEC.json] [flags] [--watch]: create a job from a JSON spec and / or flags;
// --input FILE uploads an initial_conditions file first (the server keeps one copy per content).
#include <google/protobuf/util/json_util.h>

#include <fstream>
#include <ostream>
#include <optional>
#include <set>
#include <sstream>

#include "commands.hpp"

namespace gsph::client {

namespace {
struct SubmitArgs {
  std::string specFile, scene, method, interpolation, interfacePressure, reconstruction, requestId, input, inputId;
  std::vector<std::string> params;
  std::optional<unsigned> dimension, ranks;
  std::optional<double> kappa, cfl, tEnd, outputInterval, maxWallTime;
  bool watch = false, strict = false, dryRun = false, stopOnInstability = false;
};

// Deletes an input the dry run uploaded; a failure (a job started using the same content
// meanwhile) leaves it stored and says so.
void removeQuietly(Connection& conn, const std::string& id, std::ostream& err) {
  try {
    conn.deleteInput(id);
  } catch (const std::exception& e) {
    err << "gsph submit: the dry run's upload " << id << " stays stored: " << e.what() << "\n";
  }
}

v1::JobSpec buildSpec(const SubmitArgs& a) {
  v1::JobSpec spec;
  if (!a.specFile.empty()) {
    std::ifstream in(a.specFile);
    if (!in) throw UsageError("cannot read spec file " + a.specFile);
    std::stringstream ss;
    ss << in.rdbuf();
    const auto st = google::protobuf::util::JsonStringToMessage(ss.str(), &spec);
    if (!st.ok()) throw UsageError("malformed spec " + a.specFile + ": " + std::string(st.message()));
  }
  if (!a.scene.empty()) spec.set_scene(a.scene);
  if (!a.input.empty() || !a.inputId.empty()) {
    if (!a.scene.empty() && a.scene != "initial_conditions")
      throw UsageError("--input / --input-id need the scene initial_conditions, got --scene " + a.scene);
    spec.set_scene("initial_conditions");
  }
  if (!a.inputId.empty()) spec.set_input_file(a.inputId);
  if (a.dimension) spec.set_dimension(*a.dimension);
  for (const std::string& kv : a.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("--param expects NAME=VALUE, got '" + kv + "'");
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(kv.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    // A number goes to scene_parameters; anything else is a name of a choice option (scene_options,
    // checked by the server).
    if (used == 0 || used != kv.size() - eq - 1) (*spec.mutable_scene_options())[kv.substr(0, eq)] = kv.substr(eq + 1);
    else (*spec.mutable_scene_parameters())[kv.substr(0, eq)] = v;
  }
  auto* sc = spec.mutable_scheme();
  if (!a.method.empty()) sc->set_method(a.method);
  if (!a.interpolation.empty()) sc->set_interpolation(a.interpolation);
  if (!a.interfacePressure.empty()) sc->set_interface_pressure(a.interfacePressure);
  if (!a.reconstruction.empty()) sc->set_reconstruction(a.reconstruction);
  if (a.kappa) sc->set_kappa(*a.kappa);
  if (a.cfl) sc->set_cfl(*a.cfl);
  if (a.tEnd) spec.set_t_end(*a.tEnd);
  if (a.outputInterval) spec.set_output_interval(*a.outputInterval);
  if (a.maxWallTime) spec.mutable_limits()->set_max_wall_time_s(*a.maxWallTime);
  if (a.stopOnInstability) spec.set_stop_on_instability(true);
  if (a.ranks) spec.set_ranks(*a.ranks);
  if (spec.scene().empty()) throw UsageError("give a spec file or --scene (see 'gsph scenes')");
  return spec;
}
}  // namespace

Command addSubmit(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<SubmitArgs>();
  CLI::App* s = app.add_subcommand("submit", "submit a job: a JSON spec (gsph.v1.JobSpec) and / or flags");
  s->add_option("spec", a->specFile, "spec file, JSON; flags below override its fields");
  s->add_option("--scene", a->scene, "scene name (gsph scenes)");
  s->add_option("--input", a->input, "initial_conditions HDF5 file: uploaded (stored once per content), scene initial_conditions")
      ->check(CLI::ExistingFile);
  s->add_option("--input-id", a->inputId, "an uploaded input (gsph upload / gsph inputs): sha256:..., scene initial_conditions")
      ->excludes("--input");
  s->add_option("--dim", a->dimension, "dimension where the scene allows a choice");
  s->add_option("-p,--param", a->params, "scene parameter NAME=VALUE (repeatable); VALUE a number or, for a choice, a name (gsph scenes)");
  s->add_option("--method", a->method, "godunov, standard, standard_as (gsph schemes)");
  s->add_option("--interpolation", a->interpolation, "linear, cubic, quintic, auto");
  s->add_option("--interface-pressure", a->interfacePressure, "riemann or mean");
  s->add_option("--reconstruction", a->reconstruction, "Riemann states: first, second or second_centred");
  s->add_option("--kappa", a->kappa, "kernel truncation in h");
  s->add_option("--cfl", a->cfl, "CFL number");
  s->add_option("--t-end", a->tEnd, "end time");
  s->add_option("--output-interval", a->outputInterval, "time between snapshots");
  s->add_option("--max-wall-time", a->maxWallTime, "wall seconds for this job");
  s->add_option("--ranks", a->ranks, "MPI ranks to run the job on (the server's mpirun; default 1, allowed 1..256)");
  s->add_option("--request-id", a->requestId, "idempotency key: a retry with it returns the same job");
  s->add_flag("--stop-on-instability", a->stopOnInstability,
              "end the job FAILED as soon as a run health indicator crosses its threshold (docs/service.md, \"Run health\")");
  s->add_flag("-w,--watch", a->watch, "watch the job to its end (exit code from its final state)");
  s->add_flag("--strict", a->strict,
              "refuse the job when its stability verdict warns (a pressure sign it may meet is predicted unstable)");
  s->add_flag("--dry-run", a->dryRun,
              "validate and print the particle count, estimated steps and CPU time, and the stability verdict; "
              "nothing is queued or stored (an --input file uploaded for it is deleted again unless it was stored before)")
      ->excludes("--watch");
  addJsonFlag(s, ctx);
  return {s, [a, &ctx]() -> int {
            v1::SubmitJobRequest req;
            *req.mutable_spec() = buildSpec(*a);
            req.set_request_id(a->requestId);
            req.set_strict(a->strict);
            req.set_dry_run(a->dryRun);
            Connection conn(ctx.conn);
            // A dry run validates the input on the server, so the file is uploaded; when that
            // stored a new copy, the dry run removes it again: a dry run leaves nothing stored.
            std::string uploadedForDryRun;
            if (!a->input.empty()) {
              std::set<std::string> before;
              if (a->dryRun) {
                const v1::ListInputsResponse stored = conn.inputs();
                for (const v1::InputFile& f : stored.inputs()) before.insert(f.id());
              }
              const std::string id = conn.upload(a->input).id();
              req.mutable_spec()->set_input_file(id);
              if (a->dryRun && !before.count(id)) uploadedForDryRun = id;
            }
            v1::Job job;
            try {
              job = conn.submit(req);
            } catch (...) {
              if (!uploadedForDryRun.empty()) removeQuietly(conn, uploadedForDryRun, *ctx.err);
              throw;
            }
            if (!uploadedForDryRun.empty()) removeQuietly(conn, uploadedForDryRun, *ctx.err);
            if (job.has_stability_verdict() && !job.stability_verdict().warning().empty())
              *ctx.err << "gsph submit: warning: " << job.stability_verdict().field() << ": "
                       << job.stability_verdict().warning() << " (--strict refuses such a job)\n";
            if (ctx.json) *ctx.out << toJson(job) << "\n";
            else if (a->dryRun) printEstimate(ctx, job);
            else *ctx.out << job.id() << "\n";
            if (a->dryRun) return kOk;
            if (!a->watch) return kOk;
            return watchJob(ctx, job.id(), false, 1, 1.0);
          }};
}

}  // namespace gsph::client
