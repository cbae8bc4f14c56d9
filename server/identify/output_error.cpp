#include "output_error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>
#include <stdexcept>

#include "core/config_error.hpp"
#include "plant/sensitivity_plant.hpp"

namespace hilbench {

namespace {

// The spread a channel is normalised by, so that angles in radians and counts of different encoders
// weigh alike: its standard deviation, or 1 for a channel that does not move.
double spread(const std::vector<double>& all, std::size_t begin, std::size_t end) {
  const std::span<const double> v(all.data() + begin, end - begin);
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double sq = 0.0;
  for (double x : v) sq += (x - mean) * (x - mean);
  const double sd = std::sqrt(sq / static_cast<double>(v.size()));
  return sd > 0.0 ? sd : 1.0;
}

std::unique_ptr<PlantModel> clone_model(const PlantDefinition& plant) {
  // A fresh model from the same file keeps every parameter that is not fitted at its preset value.
  auto model = load_plant_file(plant.file, plant.name).model;
  // Parameters set on `plant` since it was loaded (a --start, a structure option) carry over.
  for (std::size_t i = 0; i < model->parameters().size(); ++i) {
    model->parameters().set(std::string(model->parameter_specs()[i].name), plant.model->parameters()[i]);
  }
  model->parameters_changed();
  return model;
}

}  // namespace

OutputErrorProblem::OutputErrorProblem(const PlantDefinition& plant, std::vector<IdentExperiment> experiments,
                                       std::vector<std::size_t> params)
    : experiments_(std::move(experiments)), params_(std::move(params)) {
  auto model = clone_model(plant);
  rest_.assign(model->state_specs().size(), 0.0);
  for (const auto& point : model->operating_points()) {
    if (point.name == "hanging" && point.state.size() == rest_.size()) rest_ = point.state;
  }
  if (plant.integrator.method != IntegratorMethod::rk4) {
    sensitivity_note_ = std::string("the plant integrates with ") + integrator_method_name(plant.integrator.method) +
                        ": sensitivities follow RK4's fixed steps only (an adaptive method would step the augmented system differently "
                        "from the run whose cost is minimised)";
  } else {
    sensitivity_note_ = SensitivityPlant::sensitivity_unavailable(*model, params_);
  }
  for (const auto& e : experiments_) {
    for (const auto& c : e.channels) {
      if (!c.is_state && sensitivity_note_.empty()) sensitivity_note_ = "the measured " + c.signal + " is an output, not a state";
    }
  }
  if (sensitivity_note_.empty()) {
    sensitivity_sim_ = std::make_unique<PlantSimulator>(std::make_unique<SensitivityPlant>(clone_model(plant), params_), plant.integrator);
  }
  sim_ = std::make_unique<PlantSimulator>(std::move(model), plant.integrator);
  for (const auto& e : experiments_) {
    std::vector<double> w;
    for (const auto& c : e.channels) {
      w.push_back(1.0 / spread(c.values, e.score_begin, e.score_end));
      count_ += e.scored();
    }
    weights_.push_back(std::move(w));
  }
}

void OutputErrorProblem::drop_sensitivities(std::string why) {
  sensitivity_sim_.reset();
  sensitivity_note_ = std::move(why);
}

void OutputErrorProblem::apply(const std::vector<double>& values) {
  for (PlantSimulator* sim : {sim_.get(), sensitivity_sim_.get()}) {
    if (sim == nullptr) continue;
    ParameterSet& p = sim->model().parameters();
    for (std::size_t i = 0; i < params_.size(); ++i) p.set(std::string(p.schema()[params_[i]].name), values[i]);
    sim->parameters_changed();
  }
}

template <class Sample>
void OutputErrorProblem::drive(PlantSimulator& sim, const IdentExperiment& e, std::size_t states, Sample sample) {
  // At rest, with the measured positions of the first sample (a boot's beeps may have nudged it); the
  // sensitivities (past the model's states) start at zero: a measured start does not depend on p.
  std::vector<double> x0(states, 0.0);
  std::copy(rest_.begin(), rest_.end(), x0.begin());
  for (const auto& c : e.channels) {
    if (c.is_state) x0[c.index] = c.start.value_or(c.values.front());
  }
  sim.reset(e.input_start_s.front(), x0);
  for (std::size_t k = 0; k < e.score_end; ++k) {
    sim.advance_to(e.input_start_s[k]);
    const bool before = e.sample_s[k] <= e.input_start_s[k];
    if (before) sample(k);
    sim.set_inputs(e.inputs[k]);
    if (!before) {
      sim.advance_to(e.sample_s[k]);
      sample(k);
    }
    if (!std::isfinite(sim.state()[0])) throw ConfigError(e.source + ": the simulation diverged at sample " + std::to_string(k));
  }
}

std::vector<std::vector<double>> OutputErrorProblem::run(const IdentExperiment& e) {
  ++simulations_;
  std::vector<std::vector<double>> out(e.channels.size());
  drive(*sim_, e, rest_.size(), [&](std::size_t) {
    std::vector<double> y;
    bool outputs_read = false;
    for (std::size_t c = 0; c < e.channels.size(); ++c) {
      const MeasuredChannel& ch = e.channels[c];
      if (ch.is_state) {
        out[c].push_back(sim_->state()[ch.index]);
      } else {
        if (!outputs_read) y = sim_->outputs(), outputs_read = true;
        out[c].push_back(y[ch.index]);
      }
    }
  });
  return out;
}

std::vector<double> OutputErrorProblem::residual_jacobian(const std::vector<double>& values) {
  if (!sensitivity_sim_) throw std::logic_error("OutputErrorProblem::residual_jacobian: no sensitivities (" + sensitivity_note_ + ")");
  apply(values);
  const std::size_t n = rest_.size(), np = params_.size();
  std::vector<double> j(count_ * np, 0.0);
  std::size_t row0 = 0;  // the experiment's first residual
  for (std::size_t e = 0; e < experiments_.size(); ++e) {
    const IdentExperiment& x = experiments_[e];
    ++sensitivity_simulations_;
    drive(*sensitivity_sim_, x, n + n * np, [&](std::size_t k) {
      if (k < x.score_begin) return;
      const auto state = sensitivity_sim_->state();
      for (std::size_t c = 0; c < x.channels.size(); ++c) {
        const std::size_t row = row0 + c * x.scored() + (k - x.score_begin);
        const double* s = state.data() + n + x.channels[c].index * np;
        for (std::size_t i = 0; i < np; ++i) j[row * np + i] = s[i] * weights_[e][c];
      }
    });
    row0 += x.channels.size() * x.scored();
  }
  return j;
}

std::vector<std::vector<std::vector<double>>> OutputErrorProblem::simulate(const std::vector<double>& values) {
  apply(values);
  std::vector<std::vector<std::vector<double>>> all;
  for (const auto& e : experiments_) all.push_back(run(e));
  return all;
}

std::vector<double> OutputErrorProblem::residuals(const std::vector<double>& values) {
  const auto all = simulate(values);
  std::vector<double> r;
  r.reserve(count_);
  for (std::size_t e = 0; e < experiments_.size(); ++e) {
    for (std::size_t c = 0; c < experiments_[e].channels.size(); ++c) {
      const auto& measured = experiments_[e].channels[c].values;
      for (std::size_t k = experiments_[e].score_begin; k < experiments_[e].score_end; ++k) r.push_back((all[e][c][k] - measured[k]) * weights_[e][c]);
    }
  }
  return r;
}

}  // namespace hilbench
