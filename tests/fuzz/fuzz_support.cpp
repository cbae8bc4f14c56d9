#include "fuzz_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <streambuf>
#include <typeinfo>

#include <cxxabi.h>

#include "cli/options.hpp"
#include "core/config_error.hpp"

namespace hilbench::fuzz {

namespace {

class NullBuffer final : public std::streambuf {
 protected:
  int_type overflow(int_type c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

std::string demangled(const std::type_info& type) {
  int status = 0;
  char* name = abi::__cxa_demangle(type.name(), nullptr, nullptr, &status);
  std::string out = status == 0 && name != nullptr ? name : type.name();
  std::free(name);
  return out;
}

}  // namespace

void finding(std::string_view surface, std::string_view what) {
  std::fprintf(stderr, "fuzz finding (%.*s): %.*s\n", static_cast<int>(surface.size()), surface.data(), static_cast<int>(what.size()),
               what.data());
  std::fflush(stderr);
  std::abort();
}

bool in_flight_is_clean_refusal() {
  try {
    throw;
  } catch (const ConfigError&) {
    return true;
  } catch (const cli::UsageError&) {
    return true;
  } catch (...) {
    return false;
  }
}

void unexpected_exception(std::string_view surface) {
  try {
    throw;
  } catch (const std::exception& e) {
    finding(surface, "uncaught " + demangled(typeid(e)) + ": " + e.what());
  } catch (...) {
    finding(surface, "uncaught exception of a type not derived from std::exception");
  }
}

Scratch& Scratch::instance() {
  static Scratch scratch;
  return scratch;
}

Scratch::Scratch() {
  std::string pattern = (std::filesystem::temp_directory_path() / "hilbench-fuzz-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) finding("scratch", "mkdtemp failed");
  dir_ = pattern;
}

Scratch::~Scratch() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

std::filesystem::path Scratch::write(const std::string& name, std::string_view contents) {
  const std::filesystem::path file = dir_ / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  out.close();
  if (!out) finding("scratch", "cannot write " + file.string());
  return file;
}

void silence_streams() {
  static NullBuffer null;
  std::cout.rdbuf(&null);
  std::cerr.rdbuf(&null);
  std::clog.rdbuf(&null);
}

}  // namespace hilbench::fuzz
