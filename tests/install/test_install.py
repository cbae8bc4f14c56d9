#!/usr/bin/python3
"""hilbench installed the three ways a user installs it, each checked by using it:

- `cmake --install BUILD --prefix P`: the installed hilbench runs a shipped scenario and serves from the
  installed fixtures (the settings line names files under P, never the source tree); an out-of-tree CMake
  project (tests/install/consumer) finds the package, links hilbench::client and hilbench::controllers,
  registers two scenarios with hilbench_add_scenarios, and its own ctest passes with JUnit files written;
- `cpack -G DEB`: the .deb builds and `dpkg --contents` lists the binary, fixtures, headers and CMake files;
- `pip install clients/python` into a fresh venv, offline: the package imports from the venv and talks to a
  `hilbench serve --tcp`.

usage: test_install.py SOURCE_DIR BUILD_DIR [unittest args]
Exit 77 (skip) when a tool a step needs is missing (dpkg-deb; Debian's python3-venv).
"""
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE = BUILD = None
SKIP = 77


def run(cmd, cwd=None, env=None, timeout=600):
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    if r.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} exited {r.returncode}\nstdout:\n{r.stdout}\nstderr:\n{r.stderr}")
    return r


def clean_env():
    """The environment without anything that would point hilbench at the source tree."""
    env = dict(os.environ)
    env.pop("HILBENCH_FIXTURES", None)
    env.pop("HILBENCH_PROTOCOL", None)
    return env


class Installed(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="hilbench-install-")
        cls.prefix = os.path.join(cls.tmp, "prefix")
        run(["cmake", "--install", BUILD, "--prefix", cls.prefix])

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_the_layout_of_the_prefix(self):
        for path in ["bin/hilbench", "share/hilbench/fixtures/plants/aeroshield.json",
                     "share/hilbench/fixtures/devices/aeroshield.json", "share/hilbench/fixtures/protocols/aeroshield.json",
                     "share/hilbench/fixtures/scenarios/aeroshield-pid-steps.json",
                     "include/hilbench/client/aeroshield_host.hpp", "include/hilbench/control_math/pid.hpp",
                     "include/hilbench/core/config_error.hpp", "lib/cmake/hilbench/hilbenchConfig.cmake",
                     "lib/cmake/hilbench/hilbenchConfigVersion.cmake", "lib/cmake/hilbench/hilbenchTargets.cmake",
                     "lib/libhilbench_client.a", "lib/libhilbench_control_math.a", "lib/libhilbench_core.a"]:
            self.assertTrue(os.path.exists(os.path.join(self.prefix, path)), path)
        self.assertFalse(glob.glob(os.path.join(self.prefix, "include/hilbench/client/examples")))

    def test_the_installed_binary_uses_the_installed_fixtures(self):
        hilbench = os.path.join(self.prefix, "bin", "hilbench")
        work = tempfile.mkdtemp(dir=self.tmp)
        scenario = os.path.join(self.prefix, "share/hilbench/fixtures/scenarios/aeroshield-pid-steps.json")
        r = run([hilbench, "run", scenario, "--out", os.path.join(work, "out"), "--no-plot"], cwd=work, env=clean_env())
        self.assertIn("PASS", r.stdout)
        # serve names the device files it read: the installed ones.
        proc = subprocess.Popen([hilbench, "serve", "--tcp", "127.0.0.1:0", "--no-realtime"], cwd=work, env=clean_env(),
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            ready = proc.stdout.readline()
            settings = proc.stdout.readline()
        finally:
            proc.terminate()
            proc.communicate(timeout=30)
        self.assertTrue(ready.startswith("ready socket://"), ready)
        self.assertIn(os.path.join(self.prefix, "share/hilbench/fixtures/devices/aeroshield.json"), settings)
        self.assertNotIn(SOURCE, settings)

    def test_an_out_of_tree_project_finds_links_and_runs_scenarios(self):
        build = os.path.join(self.tmp, "consumer")
        run(["cmake", "-S", os.path.join(SOURCE, "tests/install/consumer"), "-B", build,
             f"-DCMAKE_PREFIX_PATH={self.prefix}", "-DCMAKE_BUILD_TYPE=Release"], env=clean_env())
        run(["cmake", "--build", build, "-j", "2"], env=clean_env())
        listed = run(["ctest", "--test-dir", build, "-N"], env=clean_env()).stdout
        for name in ["consumer.packet_roundtrip", "consumer.aeroshield-pid-steps", "consumer.furuta-lqr-balance"]:
            self.assertIn(name, listed)
        run(["ctest", "--test-dir", build, "-j", "3", "--output-on-failure"], env=clean_env())
        for stem in ["aeroshield-pid-steps", "furuta-lqr-balance"]:
            junit = os.path.join(build, "hilbench-scenarios", stem + ".xml")
            with open(junit) as f:
                self.assertIn('failures="0"', f.read())
        # The scenario tests hold one of two locks each (JOBS 2).
        props = run(["ctest", "--test-dir", build, "--show-only=json-v1"], env=clean_env()).stdout
        self.assertIn("hilbench_scenario_slot_0", props)
        self.assertIn("hilbench_scenario_slot_1", props)

    def test_the_debian_package_holds_binary_fixtures_headers_and_cmake_files(self):
        if not shutil.which("dpkg-deb"):
            self.skipTest("dpkg-deb missing")
        out = os.path.join(self.tmp, "deb")
        run(["cpack", "-G", "DEB", "--config", os.path.join(BUILD, "CPackConfig.cmake"), "-B", out], cwd=BUILD)
        debs = glob.glob(os.path.join(out, "*.deb"))
        self.assertEqual(len(debs), 1, debs)
        contents = run(["dpkg", "--contents", debs[0]]).stdout
        for path in ["./usr/bin/hilbench", "./usr/share/hilbench/fixtures/plants/aeroshield.json",
                     "./usr/include/hilbench/client/aeroshield_host.hpp", "./usr/lib/cmake/hilbench/hilbenchConfig.cmake"]:
            self.assertIn(path, contents)
        info = run(["dpkg-deb", "--field", debs[0], "Package", "Depends"]).stdout
        self.assertIn("Package: hilbench", info)
        self.assertIn("libsundials", info)  # from dpkg-shlibdeps

    def test_pip_installs_the_python_client_into_a_venv_offline(self):
        venv = os.path.join(self.tmp, "venv")
        r = subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv], capture_output=True, text=True)
        if r.returncode != 0:
            self.skipTest("no venv (Debian: python3-venv): " + r.stderr.strip())
        # From a copy: setuptools leaves build/ and *.egg-info beside the sources it builds.
        package = os.path.join(self.tmp, "python-client")
        shutil.copytree(os.path.join(SOURCE, "clients", "python"), package,
                        ignore=shutil.ignore_patterns("__pycache__", "build", "*.egg-info"))
        run([os.path.join(venv, "bin", "pip"), "install", "--no-build-isolation", "--no-index", "--quiet", package],
            cwd=self.tmp)
        code = ("import hilbench_client, sys\n"
                "assert hilbench_client.__file__.startswith(sys.prefix), hilbench_client.__file__\n"
                "h = hilbench_client.AeroShieldHost()\n"
                "boot = h.open(sys.argv[1])\n"
                "p = h.step(12.5)\n"
                "assert p.control == 12.5, p\n"
                "h.close()\n"
                "print('ok', hilbench_client.__file__)\n")
        hilbench = os.path.join(self.prefix, "bin", "hilbench")
        proc = subprocess.Popen([hilbench, "serve", "--tcp", "127.0.0.1:0", "--no-realtime", "--boot-ms", "100"],
                                cwd=self.tmp, env=clean_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            url = proc.stdout.readline().split()[1]
            r = run([os.path.join(venv, "bin", "python"), "-c", code, url], cwd=self.tmp, env=clean_env())
        finally:
            proc.terminate()
            proc.communicate(timeout=30)
        self.assertIn("ok " + venv, r.stdout)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    SOURCE, BUILD = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
