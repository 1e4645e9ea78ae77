// gsph watch JOB: a progress bar with ETA and key diagnostics, or --json event lines.
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "commands.hpp"

namespace gsph::client {

namespace {
std::string bar(double fraction, int width) {
  const int filled = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * width));
  return "[" + std::string(filled, '#') + std::string(width - filled, '.') + "]";
}
std::string duration(double s) {
  std::ostringstream o;
  if (!std::isfinite(s)) return "?";
  if (s < 60) o << std::fixed << std::setprecision(1) << s << "s";
  else if (s < 3600) o << int(s / 60) << "m" << std::setw(2) << std::setfill('0') << int(s) % 60 << "s";
  else o << int(s / 3600) << "h" << std::setw(2) << std::setfill('0') << int(s / 60) % 60 << "m";
  return o.str();
}
}  // namespace

int watchJob(Context& ctx, const std::string& jobId, bool fields, unsigned stride, double interval) {
  Connection conn(ctx.conn);
  v1::WatchJobRequest req;
  req.set_job_id(jobId);
  req.set_include_fields(fields);
  req.set_field_stride(stride);
  req.set_field_interval_s(interval);
  const bool tty = ctx.out == &std::cout && isatty(STDOUT_FILENO);
  int state = v1::JOB_STATE_UNSPECIFIED;
  std::string message;
  bool barOpen = false;
  conn.watch(req, [&](const v1::JobEvent& ev) {
    if (ev.has_job()) {
      state = ev.job().state();
      message = ev.job().message();
    }
    if (ctx.json) {
      *ctx.out << toJson(ev) << "\n" << std::flush;
      return true;
    }
    if (ev.has_job()) {
      if (barOpen) *ctx.out << "\n";
      barOpen = false;
      *ctx.out << ev.job().id() << " " << stateName(ev.job().state())
               << (ev.job().message().empty() ? "" : ": " + ev.job().message()) << "\n";
      if (!ev.job().final_verdict().empty()) *ctx.out << "  verdict: " << ev.job().final_verdict() << "\n";
    } else if (ev.has_progress()) {
      const auto& p = ev.progress();
      const auto& d = p.diagnostics();
      std::ostringstream line;
      line << bar(p.t_end() > 0 ? p.t() / p.t_end() : 0, 30) << " " << std::fixed << std::setprecision(1)
           << (p.t_end() > 0 ? 100 * p.t() / p.t_end() : 0) << "%  step " << p.step() << "  t " << std::setprecision(4)
           << p.t() << "/" << p.t_end() << std::scientific << std::setprecision(2) << "  dt " << p.dt()
           << "  KE " << d.kinetic_energy() << "  rho [" << std::fixed << std::setprecision(4) << d.min_density()
           << ", " << d.max_density() << "]";
      if (p.has_health()) {  // the run health indicators (docs/service.md, "Run health")
        const auto& h = p.health();
        line << std::setprecision(3) << std::defaultfloat << "  noise " << h.noise_growth() << "x";
        if (h.has_bonds()) line << "  bonds " << h.max_bond_stretch() << "x";
        line << "  min pair " << h.min_pair_distance_over_dx() << " dx";
        if (h.negative_volume_pairs() > 0) line << "  V<0 pairs " << h.negative_volume_pairs();
        if (h.gradient_order_drops() > 0) line << "  order drops " << h.gradient_order_drops();
      }
      line << "  ETA " << duration(p.eta_s());
      if (tty) {
        *ctx.out << "\r" << line.str() << "\x1b[K" << std::flush;
        barOpen = true;
      } else {
        *ctx.out << line.str() << "\n";
      }
    } else if (ev.has_fields()) {
      if (barOpen) *ctx.out << "\n";
      barOpen = false;
      *ctx.out << "fields: step " << ev.fields().step() << ", " << ev.fields().ids_size() << " particles\n";
    }
    return true;
  });
  if (barOpen) *ctx.out << "\n";
  if (state == v1::JOB_STATE_QUEUED || state == v1::JOB_STATE_RUNNING) {
    *ctx.err << "gsph watch: the stream ended while the job was " << stateName(state)
             << " (server shutting down?)\n";
    return kUnreachable;
  }
  return exitForState(state);
}

Command addWatch(CLI::App& app, Context& ctx) {
  struct Args {
    std::string job;
    bool fields = false;
    unsigned stride = 1;
    double interval = 1.0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* s = app.add_subcommand("watch", "follow a job to its end: progress bar, ETA, diagnostics");
  s->add_option("job", a->job, "job id")->required();
  s->add_flag("--fields", a->fields, "also stream downsampled particle fields");
  s->add_option("--stride", a->stride, "field downsampling: every k-th particle")->capture_default_str();
  s->add_option("--field-interval", a->interval, "wall seconds between field frames")->capture_default_str();
  addJsonFlag(s, ctx);
  return {s, [a, &ctx] { return watchJob(ctx, a->job, a->fields, a->stride, a->interval); }};
}

}  // namespace gsph::client
