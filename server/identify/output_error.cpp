#include "output_error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>

#include "core/config_error.hpp"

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
  return load_plant_file(plant.file, plant.name).model;
}

}  // namespace

OutputErrorProblem::OutputErrorProblem(const PlantDefinition& plant, std::vector<IdentExperiment> experiments,
                                       std::vector<std::size_t> params)
    : experiments_(std::move(experiments)), params_(std::move(params)) {
  auto model = clone_model(plant);
  // Parameters set on `plant` since it was loaded (a --start, a structure option) carry over.
  for (std::size_t i = 0; i < model->parameters().size(); ++i) {
    model->parameters().set(std::string(model->parameter_specs()[i].name), plant.model->parameters()[i]);
  }
  model->parameters_changed();
  rest_.assign(model->state_specs().size(), 0.0);
  for (const auto& point : model->operating_points()) {
    if (point.name == "hanging" && point.state.size() == rest_.size()) rest_ = point.state;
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

void OutputErrorProblem::apply(const std::vector<double>& values) {
  ParameterSet& p = sim_->model().parameters();
  for (std::size_t i = 0; i < params_.size(); ++i) p.set(std::string(p.schema()[params_[i]].name), values[i]);
  sim_->parameters_changed();
}

std::vector<std::vector<double>> OutputErrorProblem::run(const IdentExperiment& e) {
  ++simulations_;
  // At rest, with the measured positions of the first sample (a boot's beeps may have nudged it).
  std::vector<double> x0 = rest_;
  for (const auto& c : e.channels) {
    if (c.is_state) x0[c.index] = c.start.value_or(c.values.front());
  }
  sim_->reset(e.input_start_s.front(), x0);
  std::vector<std::vector<double>> out(e.channels.size());
  const auto take = [&] {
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
  };
  for (std::size_t k = 0; k < e.score_end; ++k) {
    sim_->advance_to(e.input_start_s[k]);
    const bool before = e.sample_s[k] <= e.input_start_s[k];
    if (before) take();
    sim_->set_inputs(e.inputs[k]);
    if (!before) {
      sim_->advance_to(e.sample_s[k]);
      take();
    }
    if (!std::isfinite(sim_->state()[0])) throw ConfigError(e.source + ": the simulation diverged at sample " + std::to_string(k));
  }
  return out;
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
