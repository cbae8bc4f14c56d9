#include "gnuplot_figure.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <fstream>

extern char** environ;

namespace hilbench {

namespace {

// gnuplot's single-quoted strings take everything literally except a doubled quote.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

void write_script(const PlotFigure& f, std::ostream& gp) {
  int height = 60;
  for (const auto& p : f.panels) height += p.heading.empty() ? 180 : 200;
  gp << "set terminal pngcairo size 1000," << height << " font 'Sans,9' noenhanced\n";
  gp << "set output " << quoted(f.png.string()) << "\n";
  gp << "set datafile separator ','\nset datafile missing ''\nset grid\n";
  gp << "wrap(x) = x - 2*pi*floor((x + pi)/(2*pi))\n";
  gp << "set multiplot layout " << f.panels.size() << ",1 title " << quoted(f.title) << "\n";
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const PlotPanel& p = f.panels[i];
    bool labelled = false;
    for (const auto& c : p.curves) labelled = labelled || !c.label.empty();
    gp << (labelled ? "set key top left opaque\n" : "set key off\n");
    gp << "unset arrow\n";
    for (const double x : p.markers) gp << "set arrow from " << x << ", graph 0 to " << x << ", graph 1 nohead lc rgb '#d08000' dt 2\n";
    gp << "set ylabel " << quoted(p.title) << "\n";
    gp << (p.heading.empty() ? std::string("unset title\n") : "set title " + quoted(p.heading) + "\n");
    if (i + 1 == f.panels.size()) gp << "set xlabel " << quoted(f.x_label) << "\n";
    gp << "plot ";
    for (std::size_t k = 0; k < p.curves.size(); ++k) {
      const PlotCurve& c = p.curves[k];
      const std::string y = c.wrap ? "wrap($" + std::to_string(c.y_column) + ")" : "($" + std::to_string(c.y_column) + ")";
      gp << (k > 0 ? ", " : "") << quoted(c.csv.string()) << " every ::1 using " << c.x_column << ":(" << y << "*" << c.scale << ")"
         << " with lines lw " << c.line_width << " lc rgb " << quoted(c.color) << (c.label.empty() ? " notitle" : " title " + quoted(c.label));
    }
    for (const double v : p.lines) gp << ", " << v << " with lines dt 3 lc rgb '#808080' notitle";
    gp << "\n";
  }
  gp << "unset multiplot\n";
}

// The spawn's file actions, released however the spawn ends.
class SpawnActions {
 public:
  SpawnActions() { posix_spawn_file_actions_init(&actions_); }
  ~SpawnActions() { posix_spawn_file_actions_destroy(&actions_); }
  SpawnActions(const SpawnActions&) = delete;
  SpawnActions& operator=(const SpawnActions&) = delete;
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_{};
};

}  // namespace

std::string write_plot_png(const PlotFigure& figure) {
  if (figure.panels.empty()) return "nothing to plot";
  std::filesystem::path script = figure.script;
  if (script.empty()) script = std::filesystem::path(figure.png).replace_extension(".gp");
  {
    std::ofstream gp(script);
    if (!gp) return "cannot write " + script.string();
    write_script(figure, gp);
    if (!gp) return "cannot write " + script.string();
  }
  const std::string script_path = script.string();
  const std::string log_path = std::filesystem::path(script).replace_extension(".log").string();
  SpawnActions actions;
  posix_spawn_file_actions_addopen(actions.get(), 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(actions.get(), 1, 2);
  char* argv[] = {const_cast<char*>("gnuplot"), const_cast<char*>(script_path.c_str()), nullptr};
  pid_t pid = -1;
  if (posix_spawnp(&pid, "gnuplot", actions.get(), nullptr, argv, environ) != 0) {
    return "gnuplot not found (install Debian gnuplot-nox); " + script_path + " is the script";
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "gnuplot failed, see " + log_path;
  std::error_code ignored;
  std::filesystem::remove(log_path, ignored);
  return "";
}

}  // namespace hilbench
