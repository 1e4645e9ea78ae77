// Conversions between gsph.v1 messages and core / job-manager types (see convert.hpp).
#include "convert.hpp"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>

#include "gsph/analysis/solid_dispersion.hpp"
#include "gsph/analysis/solid_stability_table.hpp"
#include "gsph/analysis/stability_table.hpp"
#include "gsph/errors.hpp"
#include "gsph/parameters.hpp"
#include "gsph/scenes/scene.hpp"
#include "gsph/scenes/solid_options.hpp"
#include "gsph/schemes/scheme_registry.hpp"
#include "mpi_launch.hpp"

namespace gsph::server {

namespace {
HealthThresholds toHealthThresholds(const v1::HealthThresholds& h) {
  HealthThresholds t;  // unset fields: the defaults
  if (h.has_max_noise_growth()) t.maxNoiseGrowth = h.max_noise_growth();
  if (h.has_max_bond_stretch()) t.maxBondStretch = h.max_bond_stretch();
  if (h.has_min_pair_distance_over_dx()) t.minPairDistanceOverDx = h.min_pair_distance_over_dx();
  return t;
}
}  // namespace

RunSpec toRunSpec(const v1::JobSpec& in) {
  RunSpec s;
  if (in.scene().empty()) {
    std::string allowed;
    for (const auto& e : sceneTable()) allowed += (allowed.empty() ? "" : ", ") + std::string(e.info.name);
    throw InvalidArgument("scene", "required; allowed: " + allowed);
  }
  const SceneEntry& scene = findScene(in.scene());
  s.scene = in.scene();
  s.dimension = static_cast<int>(in.dimension());
  ParameterValues numbers;
  for (const auto& [name, value] : in.scene_parameters()) numbers[name] = value;
  SceneOptionValues options;
  for (const auto& [name, text] : in.scene_options()) options[name] = text;
  s.sceneParameters = withSceneOptions(scene.info.parameters, numbers, options);  // names -> numbers
  const v1::Scheme& sc = in.scheme();
  s.method = parseMethod(sc.method().empty() ? "godunov" : sc.method(), "scheme.method");
  s.interpolation = parseInterpolation(sc.interpolation().empty() ? "auto" : sc.interpolation(), "scheme.interpolation");
  s.interfacePressure = parseInterfacePressure(sc.interface_pressure().empty() ? "riemann" : sc.interface_pressure(),
                                               "scheme.interface_pressure");
  // Empty: second-order states where they apply (Godunov SPH with the Riemann P*; first for elastic
  // solids, setup.cpp), first elsewhere (docs/equations.md (4.10)).
  const bool secondApplies = s.method == Method::GodunovSPH && s.interfacePressure == InterfacePressure::Riemann;
  s.reconstructionGiven = !sc.reconstruction().empty();
  s.reconstruction = parseReconstruction(
      s.reconstructionGiven ? sc.reconstruction() : (secondApplies ? "second" : "first"), "scheme.reconstruction");
  s.artificialViscosity = sc.artificial_viscosity();
  s.allowUnstable = sc.allow_unstable();
  if (sc.has_kappa()) s.kappa = sc.kappa();
  if (sc.has_cfl()) s.cfl = sc.cfl();
  s.tEnd = in.has_t_end() ? in.t_end() : scene.info.defaultTEnd;
  s.outputInterval = in.output_interval();
  s.inputFile = in.input_file();
  s.stopOnInstability = in.stop_on_instability();
  s.pressureRange.assign(in.pressure_range().begin(), in.pressure_range().end());
  s.healthThresholds = toHealthThresholds(in.health_thresholds());
  if (in.has_ranks()) {
    if (in.ranks() < 1 || in.ranks() > static_cast<std::uint32_t>(kMaxRanks))
      throw InvalidArgument("ranks", "got " + std::to_string(in.ranks()) + ", allowed range [1, " +
                                         std::to_string(kMaxRanks) + "]");
    s.ranks = static_cast<int>(in.ranks());
  }
  return s;
}

v1::JobSpec specFromJson(const std::string& json) {
  v1::JobSpec spec;
  google::protobuf::util::JsonParseOptions opts;
  opts.ignore_unknown_fields = false;
  const auto st = google::protobuf::util::JsonStringToMessage(json, &spec, opts);
  if (!st.ok()) throw InvalidArgument("spec", "malformed JSON: " + std::string(st.message()));
  return spec;
}

std::string specToJson(const v1::JobSpec& spec) {
  std::string out;
  google::protobuf::util::JsonPrintOptions opts;
  opts.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(spec, &out, opts);
  return out;
}

RunSpec decodeStoredSpec(const std::string& json) { return toRunSpec(specFromJson(json)); }

v1::JobState toProto(JobState s) { return static_cast<v1::JobState>(static_cast<int>(s)); }

JobState fromProto(v1::JobState s) {
  if (s < v1::JOB_STATE_QUEUED || s > v1::JOB_STATE_CANCELLED)
    throw InvalidArgument("states", "unknown job state " + std::to_string(int(s)));
  return static_cast<JobState>(static_cast<int>(s));
}

void toProto(const JobRecord& j, v1::Job* out) {
  out->set_id(j.id);
  out->set_request_id(j.requestId);
  try {
    *out->mutable_spec() = specFromJson(j.specJson);
  } catch (const std::exception&) {
  }
  out->set_state(toProto(j.state));
  out->set_created_unix_s(j.created);
  out->set_started_unix_s(j.started);
  out->set_finished_unix_s(j.finished);
  out->set_step(j.step);
  out->set_t(j.t);
  out->set_t_end(j.tEnd);
  out->set_particle_count(j.particles);
  out->set_dimension(static_cast<std::uint32_t>(j.dimension));
  out->set_message(j.message);
  out->set_failure_step(j.failureStep);
  out->set_failure_time(j.failureTime);
  out->set_resumes(static_cast<std::uint32_t>(j.resumes));
  if (j.interpolation) {
    v1::InterpolationRule* r = out->mutable_interpolation_rule();
    r->set_positive(std::string(toString(j.interpolation->positive)));
    r->set_non_positive(std::string(toString(j.interpolation->nonPositive)));
    r->set_safeguard(j.interpolation->safeguard);
  }
  if (j.verdict) {
    const RunVerdict& v = *j.verdict;
    v1::StabilityVerdict* o = out->mutable_stability_verdict();
    o->set_covered(v.covered);
    o->set_note(v.note);
    o->set_dimension(static_cast<std::uint32_t>(v.dimension));
    o->set_eta(v.eta);
    o->set_kappa(v.kappa);
    o->set_p0(v.p0);
    o->set_field(v.field);
    o->set_warning(v.warning());
    for (const SignVerdict& s : v.signs) {
      v1::SignVerdict* g = o->add_signs();
      g->set_sign(s.sign);
      g->set_met(s.met);
      g->set_interpolation(s.interpolation);
      g->set_chosen_by_auto(s.chosenByAuto);
      g->set_stable(s.stable);
      g->set_growth_rate(s.growthRate);
      g->set_e_folding_time(s.eFoldingTime);
      g->set_branch(s.branch);
      g->set_k_at_min(s.kAtMin);
      g->set_tolerated(s.tolerated);
    }
  }
  out->set_final_verdict(j.finalVerdict);
  if (j.health) {  // the thresholds of the stored spec (a stored record's spec is decoded only to run it)
    const HealthThresholds limits = toHealthThresholds(out->spec().health_thresholds());
    for (const std::string& w : j.health->warnings(limits)) out->add_health_warnings(w);
  }
  if (j.estimate) {
    const CostEstimate& c = *j.estimate;
    v1::CostEstimate* o = out->mutable_estimate();
    o->set_particle_count(c.particles);
    o->set_steps(c.steps);
    o->set_initial_dt(c.initialDt);
    o->set_pair_evaluations_per_step(c.pairsPerStep);
    o->set_seconds_per_pair(c.secondsPerPair);
    o->set_cpu_seconds(c.cpuSeconds);
    o->set_calibration(c.calibration);
  }
}

void toProto(const ProgressInfo& p, v1::Progress* out) {
  out->set_step(p.step);
  out->set_t(p.t);
  out->set_t_end(p.tEnd);
  out->set_dt(p.dt);
  out->set_wall_time_s(p.wallTime);
  out->set_eta_s(p.eta);
  auto* d = out->mutable_diagnostics();
  const Diagnostics& g = p.diagnostics;
  d->set_total_mass(g.totalMass);
  for (double m : g.momentum) d->add_momentum(m);
  d->set_kinetic_energy(g.kineticEnergy);
  d->set_max_acceleration(g.maxAcceleration);
  d->set_min_density(g.minDensity);
  d->set_max_density(g.maxDensity);
  d->set_min_pair_distance_over_dx(g.minPairDistanceOverDx);
  d->set_pair_evaluations(g.pairEvaluations);
  v1::RunHealth* h = out->mutable_health();
  h->set_step(p.health.step);
  h->set_t(p.health.t);
  h->set_density_noise(p.health.densityNoise);
  h->set_initial_density_noise(p.health.initialDensityNoise);
  h->set_noise_growth(p.health.noiseGrowth);
  h->set_has_bonds(p.health.hasBonds);
  h->set_max_bond_stretch(p.health.maxBondStretch);
  h->set_min_pair_distance_over_dx(p.health.minPairDistanceOverDx);
  h->set_negative_volume_pairs(p.health.negativeVolumePairs);
  h->set_gradient_order_drops(p.health.gradientOrderDrops);
}

void toProto(const FieldFrameData& f, v1::FieldFrame* out) {
  out->set_step(f.step);
  out->set_t(f.t);
  out->set_dimension(static_cast<std::uint32_t>(f.dimension));
  out->set_stride(f.stride);
  out->mutable_ids()->Add(f.ids.begin(), f.ids.end());
  out->mutable_position()->Add(f.position.begin(), f.position.end());
  out->mutable_velocity()->Add(f.velocity.begin(), f.velocity.end());
  out->mutable_density()->Add(f.density.begin(), f.density.end());
  out->mutable_pressure()->Add(f.pressure.begin(), f.pressure.end());
}

namespace {
void toProto(const ParameterInfo& p, v1::ParameterInfo* out) {
  out->set_name(p.name);
  out->set_default_value(p.defaultValue);
  out->set_min(p.min);
  out->set_max(p.max);
  out->set_unit(p.unit);
  out->set_doc(p.doc);
  out->set_integer(p.integer);
  if (const SolidOption* o = findSolidOption(p.name))  // scenes/solid_options.hpp
    for (const OptionValue& v : o->values) {
      v1::ParameterChoice* c = out->add_choices();
      c->set_name(std::string(v.name));
      c->set_value(v.number);
      c->set_doc(std::string(v.doc));
    }
}
template <class Table>
void addOptions(const Table& table, google::protobuf::RepeatedPtrField<v1::NamedOption>* out) {
  for (const auto& e : table) {
    auto* o = out->Add();
    o->set_name(std::string(e.name));
    o->set_doc(std::string(e.doc));
  }
}
}  // namespace

// The solid table through the service (AnalyzeStabilityRequest.solid).
static void analyzeSolidStability(const v1::AnalyzeStabilityRequest& req, v1::AnalyzeStabilityResponse* out) {
  SolidTableOptions o;
  if (req.eta() != 0) o.eta = req.eta();
  if (!std::isfinite(req.eta())) throw InvalidArgument("eta", "must be finite");
  if (req.scheme().has_kappa()) o.kappa = req.scheme().kappa();
  if (req.samples() != 0) o.nk = static_cast<int>(req.samples());
  if (req.samples() > 64) throw InvalidArgument("samples", "got " + std::to_string(req.samples()) + ", allowed range [1, 64] with solid");
  if (req.dimension() > 3) throw InvalidArgument("dimension", "got " + std::to_string(req.dimension()) + ", allowed 0 (1 and 2), 1, 2, 3");
  o.dimensions = req.dimension() == 0 ? std::vector<int>{1, 2} : std::vector<int>{static_cast<int>(req.dimension())};
  if (!req.solid_mu().empty()) {
    o.mus.clear();
    for (double mu : req.solid_mu()) {
      checkRange("solid_mu", mu, SolidDispersionLimits::muMin, SolidDispersionLimits::muMax);
      o.mus.push_back(mu);
    }
  }
  if (!req.solid_corrections().empty()) {
    o.corrections.clear();
    for (std::uint32_t g : req.solid_corrections()) {
      if (g > 4) throw InvalidArgument("solid_corrections", "got " + std::to_string(g) + ", allowed 0-4");
      o.corrections.push_back(static_cast<GradientCorrection>(g));
    }
  }
  if (req.has_shear_damping()) {
    checkRange("shear_damping", req.shear_damping(), SolidDispersionLimits::shearDampingMin,
               SolidDispersionLimits::shearDampingMax);
    o.shearDamping = req.shear_damping();
  }
  if (!req.scheme().interface_pressure().empty())
    o.interfacePressure = parseInterfacePressure(req.scheme().interface_pressure(), "scheme.interface_pressure");
  if (!req.scheme().interpolation().empty() && req.scheme().interpolation() != "auto")
    o.interpolations = {parseInterpolation(req.scheme().interpolation(), "scheme.interpolation")};
  const SolidStabilityTable t = computeSolidStabilityTable(o);
  for (const SolidTableRow& r : t.rows) {
    auto* row = out->add_solid_table();
    row->set_dimension(static_cast<std::uint32_t>(r.dimension));
    row->set_interpolation(r.interpolation);
    row->set_gradient_correction(static_cast<std::uint32_t>(r.correction));
    row->set_mu(r.mu);
    row->set_shear_damping(r.shearDamping);
    row->set_stable_negative(r.stableNegative);
    row->set_stable_positive(r.stablePositive);
    row->set_longitudinal_negative(r.longitudinalNegative);
    row->set_longitudinal_positive(r.longitudinalPositive);
    row->set_weak_negative(r.weakNegative);
    row->set_weak_positive(r.weakPositive);
    row->set_growth_at_minus_half(r.growthAtMinusHalf);
    for (std::size_t q = 0; q < r.p0.size(); ++q)
      if (std::abs(r.p0[q] + 0.5) < 1e-12) row->set_where_at_minus_half(r.where[q]);
    row->set_growth_at_plus_half(r.growthAtPlusHalf);
  }
  out->set_seconds(t.seconds);
}

void analyzeStability(const v1::AnalyzeStabilityRequest& req, v1::AnalyzeStabilityResponse* out) {
  if (req.solid()) return analyzeSolidStability(req, out);
  TableOptions o;
  if (req.eta() != 0) o.eta = req.eta();
  if (req.p0() != 0) o.p0 = std::abs(req.p0());
  if (req.samples() != 0) o.nk = static_cast<int>(req.samples());
  if (o.nk > 4096) throw InvalidArgument("samples", "got " + std::to_string(o.nk) + ", allowed range [1, 4096]");
  if (req.scheme().has_kappa()) o.kappa = req.scheme().kappa();
  if (!std::isfinite(req.eta()) || !std::isfinite(req.p0())) throw InvalidArgument(!std::isfinite(req.eta()) ? "eta" : "p0", "must be finite");
  if (req.dimension() > 3) throw InvalidArgument("dimension", "got " + std::to_string(req.dimension()) + ", allowed 0 (all), 1, 2, 3");
  if (req.dimension() != 0) o.dimensions = {static_cast<int>(req.dimension())};
  o.allBranches = req.all_branches();
  o.keepCurves = req.include_curves();
  if (!req.scheme().interface_pressure().empty())
    o.interfacePressure = parseInterfacePressure(req.scheme().interface_pressure(), "scheme.interface_pressure");
  const std::string& m = req.scheme().method();
  const std::string& interp = req.scheme().interpolation();
  if (!m.empty()) {
    // A row name, or a scheme (name or alias; schemes/scheme_registry.hpp): a scheme that takes an
    // interpolation selects its row <name>_<interpolation>.
    const auto& rows = stabilityMethods();
    std::string row = m;
    if (std::none_of(rows.begin(), rows.end(), [&](const auto& sm) { return sm.name == m; })) {
      const SchemeInfo* s = nullptr;
      for (const SchemeInfo& e : schemeRegistry()) {
        if (e.name == m) s = &e;
        for (std::string_view a : e.aliases)
          if (a == m) s = &e;
      }
      std::string allowed;
      for (const auto& sm : rows) allowed += (allowed.empty() ? "" : ", ") + sm.name;
      if (!s)
        throw InvalidArgument("scheme.method", "no stability row '" + m + "'; rows: " + allowed +
                                                   " (method godunov + interpolation selects godunov_<interpolation>)");
      row = std::string(s->name);
      if (s->interpolated) row += "_" + (interp.empty() ? std::string("auto") : interp);
      if (std::none_of(rows.begin(), rows.end(), [&](const auto& sm) { return sm.name == row; }))
        throw InvalidArgument("scheme.method", "no stability row '" + row + "'; rows: " + allowed);
    }
    o.methods = {row};
  } else if (!interp.empty()) {
    (void)parseInterpolation(interp, "scheme.interpolation");
    o.methods = {std::string(schemeInfo(Method::GodunovSPH).name) + "_" + interp};
  }
  const StabilityTable t = computeStabilityTable(o);
  for (const StabilityCell& c : t.cells) {
    auto* r = out->add_table();
    r->set_method(c.method);
    r->set_interpolation(c.interpolationUsed);
    r->set_stable(c.stable);
    r->set_max_growth_rate(c.growthRate);
    r->set_dimension(static_cast<std::uint32_t>(c.dimension));
    r->set_sign(c.sign);
    r->set_min_omega2(c.minOmega2);
    r->set_k_at_min(c.kAtMin);
    r->set_branch_at_min(c.branchAtMin);
    r->set_note(c.note);
    for (const BranchCurve& b : c.curves) {
      auto* cv = out->add_curves();
      cv->set_method(c.method);
      cv->set_interpolation(c.interpolationUsed);
      cv->mutable_k()->Add(b.k.begin(), b.k.end());
      cv->mutable_omega2()->Add(b.omega2.begin(), b.omega2.end());
      cv->set_dimension(static_cast<std::uint32_t>(c.dimension));
      cv->set_sign(c.sign);
      cv->set_branch(b.branch);
    }
  }
  out->set_seconds(t.seconds);
}

void listScenes(v1::ListScenesResponse* out) {
  for (const SceneEntry& s : sceneTable()) {
    auto* sc = out->add_scenes();
    sc->set_name(std::string(s.info.name));
    sc->set_doc(std::string(s.info.doc));
    for (int d : s.info.dimensions) sc->add_dimensions(static_cast<std::uint32_t>(d));
    for (const ParameterInfo& p : s.info.parameters) toProto(p, sc->add_parameters());
    sc->set_default_t_end(s.info.defaultTEnd);
    for (std::string_view d : s.info.dimensionDocs) sc->add_dimension_docs(std::string(d));
  }
}

void listSchemes(v1::ListSchemesResponse* out) {
  addOptions(schemeRegistry(), out->mutable_methods());
  for (const SchemeInfo& s : schemeRegistry()) {
    v1::SchemeDescription* d = out->add_schemes();
    d->set_name(std::string(s.name));
    d->set_doc(std::string(s.doc));
    for (std::string_view a : s.aliases) d->add_aliases(std::string(a));
    d->set_cutoff(std::string(toString(s.cutoff)));
    for (std::string_view o : s.options) d->add_options(std::string(o));
    for (const StabilityMethod& r : stabilityMethods())
      if (r.method == s.method) d->add_stability_rows(r.name);
  }
  addOptions(interpolationTable(), out->mutable_interpolations());
  addOptions(interfacePressureTable(), out->mutable_interface_pressures());
  addOptions(reconstructionTable(), out->mutable_reconstructions());
  const RunSpec defaults;
  using L = NumericLimits;
  toProto({"kappa", defaults.kappa, L::kappaMin, L::kappaMax, "h",
           "kernel truncation radius (scheme.kappa); unset: the scene's default (5 for sound_wave, 3 otherwise)"},
          out->add_numerics());
  toProto({"cfl", defaults.cfl, L::cflMin, L::cflMax, "",
           "CFL number C_cfl of the time step (scheme.cfl); unset: the scene's default (0.5 for plate, 0.3 otherwise)"},
          out->add_numerics());
  toProto({"t_end", 0, L::tEndMin, L::tEndMax, "time", "end time; unset: the scene's default_t_end"},
          out->add_numerics());
  toProto({"output_interval", 0, 0, L::tEndMax, "time", "time between snapshots; 0: initial and final only"},
          out->add_numerics());
}

}  // namespace gsph::server
