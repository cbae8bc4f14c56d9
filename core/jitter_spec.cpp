#include "core/jitter_spec.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

#include "core/config_error.hpp"
#include "core/text.hpp"

namespace hilbench {

JitterSpec JitterSpec::fixed(double value_us) {
  JitterSpec s;
  s.kind_ = Kind::fixed;
  s.a_ = value_us;
  return s;
}

JitterSpec JitterSpec::uniform(double lo_us, double hi_us) {
  JitterSpec s;
  s.kind_ = Kind::uniform;
  s.a_ = lo_us;
  s.b_ = hi_us;
  return s;
}

JitterSpec JitterSpec::parse(const std::string& text, double nominal_us, const std::string& what) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ':');) parts.push_back(part);
  const auto bad = [&](const std::string& why) {
    return ConfigError(what + ": '" + text + "': " + why +
                       " (expected fixed[:US], uniform:LO:HI or normal:MEAN:SD[:LO:HI], in microseconds)");
  };
  if (parts.empty()) throw bad("empty");
  std::vector<double> numbers;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const auto v = parse_finite_double(parts[i]);
    if (!v) throw bad("'" + parts[i] + "' is not a number");
    numbers.push_back(*v);
  }
  JitterSpec s;
  if (parts[0] == "fixed") {
    if (numbers.size() > 1) throw bad("fixed takes at most one value");
    s.kind_ = Kind::fixed;
    s.a_ = numbers.empty() ? nominal_us : numbers[0];
    if (s.a_ < 0) throw bad("negative time");
  } else if (parts[0] == "uniform") {
    if (numbers.size() != 2) throw bad("uniform takes LO:HI");
    s.kind_ = Kind::uniform;
    s.a_ = numbers[0];
    s.b_ = numbers[1];
    if (s.a_ < 0 || s.b_ < s.a_) throw bad("need 0 <= LO <= HI");
  } else if (parts[0] == "normal") {
    if (numbers.size() != 2 && numbers.size() != 4) throw bad("normal takes MEAN:SD or MEAN:SD:LO:HI");
    s.kind_ = Kind::normal;
    s.a_ = numbers[0];
    s.b_ = numbers[1];
    if (s.b_ < 0) throw bad("negative SD");
    s.lo_ = 0.0;  // a duration is never negative
    if (numbers.size() == 4) {
      s.lo_ = numbers[2];
      s.hi_ = numbers[3];
      if (s.lo_ < 0 || s.hi_ <= s.lo_) throw bad("need 0 <= LO < HI");
    }
  } else {
    throw bad("unknown kind '" + parts[0] + "'");
  }
  return s;
}

double JitterSpec::draw_us(RandomSource& rng) const {
  switch (kind_) {
    case Kind::fixed:
      return a_;
    case Kind::uniform:
      return rng.uniform(a_, b_);
    case Kind::normal:
      // Truncation by redrawing; bounded tries, then clamp, so a silly window cannot hang the loop.
      for (int i = 0; i < 64; ++i) {
        const double v = a_ + b_ * rng.normal();
        if (v >= lo_ && v <= hi_) return v;
      }
      return std::clamp(a_, lo_, hi_);
  }
  return a_;
}

double JitterSpec::mean_us() const {
  switch (kind_) {
    case Kind::uniform:
      return 0.5 * (a_ + b_);
    default:
      return a_;
  }
}

std::string JitterSpec::describe() const {
  std::ostringstream out;
  switch (kind_) {
    case Kind::fixed:
      out << "fixed:" << a_;
      break;
    case Kind::uniform:
      out << "uniform:" << a_ << ":" << b_;
      break;
    case Kind::normal:
      out << "normal:" << a_ << ":" << b_;
      if (hi_ < 1e300) out << ":" << lo_ << ":" << hi_;
      break;
  }
  return out.str();
}

}  // namespace hilbench
