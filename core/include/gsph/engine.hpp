// Run-time dimension switch: one Engine holds a Simulation<1>, <2> or <3>.
#pragma once
#include <memory>
#include <utility>
#include <variant>

#include "gsph/any_setup.hpp"
#include "gsph/run_spec.hpp"
#include "gsph/setup/setup.hpp"

namespace gsph {

class Engine {
 public:
  using Variant = std::variant<std::unique_ptr<Simulation<1>>, std::unique_ptr<Simulation<2>>,
                               std::unique_ptr<Simulation<3>>>;

  explicit Engine(AnySetup setup);
  // The engine of buildSetup(spec) (setup/setup.hpp).
  static Engine fromSpec(const RunSpec& spec) { return Engine(buildSetup(spec)); }

  int dimension() const { return static_cast<int>(sim_.index()) + 1; }
  double time() const;
  std::int64_t step() const;
  std::size_t particleCount() const;
  Diagnostics diagnostics() const;

  // Visit the concrete simulation: f(Simulation<D>&).
  template <class F>
  decltype(auto) visit(F&& f) {
    return std::visit([&](auto& s) -> decltype(auto) { return f(*s); }, sim_);
  }
  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit([&](const auto& s) -> decltype(auto) { return f(std::as_const(*s)); }, sim_);
  }

 private:
  Variant sim_;
};

}  // namespace gsph
