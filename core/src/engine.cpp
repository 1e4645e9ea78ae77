// Run-time dimension switch (see engine.hpp).
#include "gsph/engine.hpp"

namespace gsph {

Engine::Engine(AnySetup setup)
    : sim_(std::visit(
          [](auto&& s) -> Variant {
            using S = std::decay_t<decltype(s)>;
            if constexpr (std::is_same_v<S, SimulationSetup<1>>) return std::make_unique<Simulation<1>>(std::move(s));
            else if constexpr (std::is_same_v<S, SimulationSetup<2>>) return std::make_unique<Simulation<2>>(std::move(s));
            else return std::make_unique<Simulation<3>>(std::move(s));
          },
          std::move(setup))) {}

double Engine::time() const {
  return visit([](const auto& s) { return s.time(); });
}
std::int64_t Engine::step() const {
  return visit([](const auto& s) { return s.step(); });
}
std::size_t Engine::particleCount() const {
  return visit([](const auto& s) { return s.particles().size(); });
}
Diagnostics Engine::diagnostics() const {
  return visit([](const auto& s) { return s.diagnostics(); });
}

}  // namespace gsph
