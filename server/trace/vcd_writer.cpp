#include "vcd_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/config_error.hpp"

namespace hilbench {

namespace {

// Identifier codes: printable ASCII 33..126, shortest first, as VCD writers conventionally do.
std::string code_for(std::size_t index) {
  std::string code;
  do {
    code.push_back(static_cast<char>(33 + index % 94));
    index /= 94;
  } while (index > 0);
  return code;
}

std::vector<std::string> split_scope(const std::string& scope) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (begin <= scope.size()) {
    const std::size_t dot = scope.find('.', begin);
    const std::size_t end = dot == std::string::npos ? scope.size() : dot;
    if (end > begin) parts.push_back(scope.substr(begin, end - begin));
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return parts;
}

}  // namespace

VcdWriter::VcdWriter(const std::filesystem::path& file, const std::string& option)
    : file_(file), out_(std::fopen(file.c_str(), "w"), &std::fclose) {
  if (!out_) throw ConfigError(option + " " + file.string() + ": cannot write it (" + std::strerror(errno) + ")");
}

VcdWriter::~VcdWriter() {
  if (closed_) return;
  try {
    close(std::max(newest_, written_until_));
  } catch (const std::exception&) {
    // A destructor must not throw; a full disk shows as a truncated file.
  }
}

VcdWriter::Id VcdWriter::declare(Var v) {
  if (header_written_) throw std::logic_error("VcdWriter: " + v.scope + "." + v.name + " declared after the first change was written");
  v.code = code_for(vars_.size());
  vars_.push_back(std::move(v));
  return vars_.size() - 1;
}

VcdWriter::Id VcdWriter::add_wire(const std::string& scope, const std::string& name, int width, std::uint64_t initial) {
  if (width < 1 || width > 64) throw std::logic_error("VcdWriter: wire width 1..64");
  return declare({scope, name, "", width, initial, 0.0});
}

VcdWriter::Id VcdWriter::add_real(const std::string& scope, const std::string& name, double initial) {
  return declare({scope, name, "", 0, 0, initial});
}

void VcdWriter::set(Id id, std::int64_t t_ns, std::uint64_t value) { queue(t_ns, {id, value, 0.0}); }
void VcdWriter::set_real(Id id, std::int64_t t_ns, double value) { queue(t_ns, {id, 0, value}); }

void VcdWriter::queue(std::int64_t t_ns, Change c) {
  if (closed_) throw std::logic_error("VcdWriter: change after close");
  if (t_ns < written_until_) {
    ++late_;
    t_ns = written_until_;
  }
  pending_.emplace(t_ns, c);
  newest_ = std::max(newest_, t_ns);
  // Bounded memory on long runs: what is a margin older than the newest change can be written.
  if (pending_.size() >= 8192) write_until(newest_ - kReorderMarginNs);
}

void VcdWriter::put(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), out_.get()) != text.size()) {
    throw std::runtime_error("--vcd " + file_.string() + ": write failed (" + std::strerror(errno) + ")");
  }
}

void VcdWriter::write_header() {
  header_written_ = true;
  put("$version hilbench $end\n$timescale 1ns $end\n");
  // Scopes in first-declared order, each var under its scope path.
  std::vector<std::size_t> order(vars_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::vector<std::string> scopes;
  for (const Var& v : vars_) {
    if (std::find(scopes.begin(), scopes.end(), v.scope) == scopes.end()) scopes.push_back(v.scope);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::find(scopes.begin(), scopes.end(), vars_[a].scope) < std::find(scopes.begin(), scopes.end(), vars_[b].scope);
  });
  std::vector<std::string> open;
  for (const std::size_t i : order) {
    const Var& v = vars_[i];
    const std::vector<std::string> path = split_scope(v.scope);
    std::size_t common = 0;
    while (common < open.size() && common < path.size() && open[common] == path[common]) ++common;
    while (open.size() > common) {
      put("$upscope $end\n");
      open.pop_back();
    }
    for (std::size_t k = common; k < path.size(); ++k) {
      put("$scope module " + path[k] + " $end\n");
      open.push_back(path[k]);
    }
    if (v.width == 0) {
      put("$var real 64 " + v.code + " " + v.name + " $end\n");
    } else {
      put("$var wire " + std::to_string(v.width) + " " + v.code + " " + v.name + (v.width > 1 ? " [" + std::to_string(v.width - 1) + ":0]" : "") + " $end\n");
    }
  }
  while (!open.empty()) {
    put("$upscope $end\n");
    open.pop_back();
  }
  put("$enddefinitions $end\n#0\n$dumpvars\n");
  for (std::size_t i = 0; i < vars_.size(); ++i) write_value(vars_[i], {i, vars_[i].initial, vars_[i].initial_real});
  put("$end\n");
  last_stamp_ = 0;
}

void VcdWriter::write_value(Var& v, const Change& c) {
  // A value equal to the one in the file is not a change (a line set high twice, a mode that holds).
  if (v.written && (v.width == 0 ? v.last_real == c.real : v.last == c.value)) return;
  v.written = true;
  v.last = c.value;
  v.last_real = c.real;
  if (v.width == 0) {
    char b[40];
    std::snprintf(b, sizeof b, "r%.17g ", c.real);
    put(b + v.code + "\n");
  } else if (v.width == 1) {
    put(std::string(1, (c.value & 1) != 0 ? '1' : '0') + v.code + "\n");
  } else {
    std::string bits = "b";
    bool leading = true;
    for (int k = v.width - 1; k >= 0; --k) {
      const bool one = ((c.value >> k) & 1) != 0;
      if (one) leading = false;
      if (!leading || k == 0) bits.push_back(one ? '1' : '0');
    }
    put(bits + " " + v.code + "\n");
  }
  ++changes_;
}

void VcdWriter::write_until(std::int64_t t_ns) {
  if (!header_written_) write_header();
  if (t_ns <= written_until_) return;
  auto it = pending_.begin();
  for (; it != pending_.end() && it->first < t_ns; ++it) {
    if (it->first != last_stamp_) {
      put("#" + std::to_string(it->first) + "\n");
      last_stamp_ = it->first;
    }
    write_value(vars_[it->second.id], it->second);
  }
  pending_.erase(pending_.begin(), it);
  written_until_ = t_ns;
}

void VcdWriter::close(std::int64_t end_ns) {
  if (closed_) return;
  write_until(std::max(newest_, end_ns) + 1);
  // The end of the run as a last time stamp, so a viewer shows the final values up to it.
  const std::int64_t end = std::max(end_ns, last_stamp_);
  if (end != last_stamp_) put("#" + std::to_string(end) + "\n");
  closed_ = true;
  if (std::fflush(out_.get()) != 0) throw std::runtime_error("--vcd " + file_.string() + ": write failed (" + std::strerror(errno) + ")");
}

}  // namespace hilbench
