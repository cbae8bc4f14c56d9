#include "run_outputs.hpp"

#include <algorithm>
#include <fstream>

#include "plot_writer.hpp"

namespace hilbench::scenario {

void write_run_outputs(const ScenarioRunner& runner, RunResult& result, const std::filesystem::path& dir, bool plot) {
  std::filesystem::create_directories(dir);
  const Trace& trace = runner.trace();
  trace.write_csv(dir / "trace.csv");
  if (plot) {
    // One panel per column signal asserted on or listed in "plot", in the file's order.
    std::vector<TracePanel> panels;
    std::vector<std::string> names;
    SignalCatalog catalog;
    for (std::size_t c = 0; c < trace.columns().size(); ++c) catalog.add_column(trace.columns()[c].name, c, trace.columns()[c].unit);
    for (std::size_t c = 0; c < trace.columns().size(); ++c) {
      const std::string& n = trace.columns()[c].name;
      if (n.rfind("telemetry.", 0) == 0) catalog.add_column(n.substr(10), c, trace.columns()[c].unit);
    }
    const auto add = [&](const std::string& name, const Assertion* a) {
      if (!catalog.has(name)) return;  // a counter: no curve
      const SignalRef& ref = catalog.resolve(name, "");
      auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) {
        names.push_back(name);
        panels.push_back({name + (ref.unit.empty() ? "" : " (" + ref.unit + ")"), ref.column + 2, ref.scale, ref.wrap, {}});
        it = names.end() - 1;
      }
      TracePanel& p = panels[static_cast<std::size_t>(it - names.begin())];
      if (a == nullptr) return;
      if (a->near) p.lines.push_back(*a->near);
      if (a->ref && a->ref->constant()) p.lines.push_back(a->ref->steps.front().second);
    };
    for (const auto& a : runner.scenario().assertions) add(a.signal, &a);
    for (const auto& n : runner.scenario().plot) add(n, nullptr);
    std::vector<double> events;
    for (const auto& e : result.events) events.push_back(e.at("fired_at_s").get<double>());
    result.plot_note = write_plot(dir, runner.scenario().name, panels, events);
  } else {
    result.plot_note = "not drawn (--no-plot)";
  }
  std::ofstream(dir / "result.json") << result.to_json().dump(2) << "\n";
}

}  // namespace hilbench::scenario
