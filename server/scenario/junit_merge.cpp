#include "junit_merge.hpp"

#include <fstream>
#include <sstream>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include "core/config_error.hpp"

namespace hilbench::scenario {

namespace {

namespace pt = boost::property_tree;

// An attribute as a number (0 when absent); ConfigError naming file and attribute when it is not one.
template <class T>
T attribute(const pt::ptree& node, const std::string& name, const std::string& where) {
  const auto v = node.get_optional<std::string>("<xmlattr>." + name);
  if (!v) return T{};
  std::istringstream in(*v);
  T out{};
  if (!(in >> out) || !in.eof()) throw ConfigError(where + ": <testsuite " + name + "=\"" + *v + "\">: expected a number");
  return out;
}

}  // namespace

JunitTotals merge_junit(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs) {
  if (inputs.empty()) throw ConfigError("junit-merge: no input files");
  JunitTotals totals;
  pt::ptree suites;
  for (const auto& file : inputs) {
    const std::string where = file.string();
    std::ifstream in(file);
    if (!in) throw ConfigError(where + ": cannot read it (a shard that did not write its report?)");
    pt::ptree doc;
    try {
      pt::read_xml(in, doc);
    } catch (const pt::xml_parser_error& e) {
      throw ConfigError(where + ":" + std::to_string(e.line()) + ": invalid XML (" + e.message() + ")");
    }
    std::vector<const pt::ptree*> found;
    if (const auto root = doc.get_child_optional("testsuites")) {
      for (const auto& [name, child] : *root) {
        if (name == "testsuite") found.push_back(&child);
      }
    } else if (const auto one = doc.get_child_optional("testsuite")) {
      found.push_back(&*one);
    } else {
      throw ConfigError(where + ": not a JUnit report (no <testsuites> or <testsuite> root element)");
    }
    for (const pt::ptree* suite : found) {
      totals.tests += attribute<std::size_t>(*suite, "tests", where);
      totals.failures += attribute<std::size_t>(*suite, "failures", where);
      totals.errors += attribute<std::size_t>(*suite, "errors", where);
      totals.skipped += attribute<std::size_t>(*suite, "skipped", where);
      totals.time_s += attribute<double>(*suite, "time", where);
      suites.add_child("testsuite", *suite);
      ++totals.suites;
    }
    ++totals.files;
  }
  pt::ptree root;
  suites.put("<xmlattr>.tests", totals.tests);
  suites.put("<xmlattr>.failures", totals.failures);
  suites.put("<xmlattr>.errors", totals.errors);
  suites.put("<xmlattr>.skipped", totals.skipped);
  suites.put("<xmlattr>.time", totals.time_s);
  // The attributes first, as a reader expects them (ptree writes children in order).
  pt::ptree ordered;
  ordered.add_child("<xmlattr>", suites.get_child("<xmlattr>"));
  for (const auto& [name, child] : suites) {
    if (name != "<xmlattr>") ordered.add_child(name, child);
  }
  root.add_child("testsuites", ordered);
  std::ofstream o(out);
  pt::write_xml(o, root, pt::xml_writer_make_settings<std::string>(' ', 2));
  if (!o) throw ConfigError(out.string() + ": cannot write the merged report");
  return totals;
}

}  // namespace hilbench::scenario
